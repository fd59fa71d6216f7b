#include "widgets/studio/gt_points_model.h"

#include <cmath>
#include <numbers>

#include <QUndoCommand>
#include <QUndoStack>

#include "engine/core/parse.h"

namespace locstudio {

namespace {
constexpr double kDegPerRad = 180.0 / std::numbers::pi;
}

namespace {

// Stores the points before and after (a project has tens of points).
class GtEditCommand : public QUndoCommand {
 public:
  GtEditCommand(GtPointsModel* model, std::vector<GroundTruthPoint> before, std::vector<GroundTruthPoint> after,
                const QString& text)
      : QUndoCommand(text), model_(model), before_(std::move(before)), after_(std::move(after)) {}
  void redo() override { model_->applyPoints(after_); }
  void undo() override { model_->applyPoints(before_); }

 private:
  GtPointsModel* model_;
  std::vector<GroundTruthPoint> before_, after_;
};

bool ValidRow(const std::vector<GroundTruthPoint>* points, int row) {
  return points && row >= 0 && static_cast<std::size_t>(row) < points->size();
}

bool Same(const GroundTruthPoint& a, const GroundTruthPoint& b) {
  return a.name == b.name && a.stamp == b.stamp && a.x_m == b.x_m && a.y_m == b.y_m && a.yaw_rad == b.yaw_rad &&
         a.has_yaw == b.has_yaw;
}

}  // namespace

GtPointsModel::GtPointsModel(QObject* parent) : QAbstractTableModel(parent) {}

void GtPointsModel::reset(std::vector<GroundTruthPoint>* points, Timestamp log_start) {
  beginResetModel();
  points_ = points;
  start_ = log_start;
  endResetModel();
}

void GtPointsModel::applyPoints(const std::vector<GroundTruthPoint>& points) {
  if (!points_) return;
  if (points.size() == points_->size()) {
    *points_ = points;
    if (!points.empty()) emit dataChanged(index(0, 0), index(rowCount() - 1, kColumns - 1));
  } else {
    beginResetModel();
    *points_ = points;
    endResetModel();
  }
  emit pointsChanged();
}

void GtPointsModel::commit(std::vector<GroundTruthPoint> after, const QString& text) {
  if (!points_) return;
  if (undo_ == nullptr) {
    applyPoints(after);
    return;
  }
  undo_->push(new GtEditCommand(this, *points_, std::move(after), text));  // push() calls redo()
}

void GtPointsModel::addPoint(const GroundTruthPoint& p) {
  if (!points_) return;
  std::vector<GroundTruthPoint> after = *points_;
  after.push_back(p);
  if (after.back().name.empty()) after.back().name = "P" + std::to_string(after.size());
  const QString text = tr("Add GT point %1").arg(QString::fromStdString(after.back().name));
  commit(std::move(after), text);
}

void GtPointsModel::removeRows(const std::vector<int>& rows) {
  if (!points_ || rows.empty()) return;
  std::vector<bool> drop(points_->size(), false);
  for (int r : rows) {
    if (r >= 0 && static_cast<std::size_t>(r) < drop.size()) drop[static_cast<std::size_t>(r)] = true;
  }
  std::vector<GroundTruthPoint> kept;
  for (std::size_t i = 0; i < points_->size(); ++i) {
    if (!drop[i]) kept.push_back((*points_)[i]);
  }
  if (kept.size() == points_->size()) return;
  commit(std::move(kept), tr("Delete %n GT point(s)", nullptr, static_cast<int>(rows.size())));
}

void GtPointsModel::setStamp(int row, Timestamp stamp) {
  if (!ValidRow(points_, row) || (*points_)[static_cast<std::size_t>(row)].stamp == stamp) return;
  std::vector<GroundTruthPoint> after = *points_;
  after[static_cast<std::size_t>(row)].stamp = stamp;
  commit(std::move(after), tr("Set GT point time"));
}

void GtPointsModel::movePoint(int row, double x_m, double y_m) {
  if (!ValidRow(points_, row)) return;
  std::vector<GroundTruthPoint> after = *points_;
  after[static_cast<std::size_t>(row)].x_m = x_m;
  after[static_cast<std::size_t>(row)].y_m = y_m;
  const QString text = tr("Move GT point %1").arg(QString::fromStdString(after[static_cast<std::size_t>(row)].name));
  commit(std::move(after), text);
}

void GtPointsModel::setHeading(int row, double yaw_rad) {
  if (!ValidRow(points_, row) || !std::isfinite(yaw_rad)) return;
  std::vector<GroundTruthPoint> after = *points_;
  after[static_cast<std::size_t>(row)].yaw_rad = std::remainder(yaw_rad, 2.0 * std::numbers::pi);
  after[static_cast<std::size_t>(row)].has_yaw = true;
  const QString text = tr("Turn GT point %1").arg(QString::fromStdString(after[static_cast<std::size_t>(row)].name));
  commit(std::move(after), text);
}

void GtPointsModel::replaceAll(std::vector<GroundTruthPoint> points, const QString& text) {
  if (!points_) return;
  commit(std::move(points), text.isEmpty() ? tr("Replace GT points") : text);
}

int GtPointsModel::rowCount(const QModelIndex& parent) const {
  return parent.isValid() || !points_ ? 0 : static_cast<int>(points_->size());
}
int GtPointsModel::columnCount(const QModelIndex& parent) const { return parent.isValid() ? 0 : kColumns; }

QVariant GtPointsModel::data(const QModelIndex& index, int role) const {
  if (!points_ || !index.isValid() || (role != Qt::DisplayRole && role != Qt::EditRole)) return {};
  const GroundTruthPoint& p = (*points_)[static_cast<std::size_t>(index.row())];
  switch (index.column()) {
    case kName: return QString::fromStdString(p.name);
    case kTime: return QString::fromStdString(FormatSeconds(p.stamp - start_, 3));
    case kX: return QString::number(p.x_m, 'f', 3);
    case kY: return QString::number(p.y_m, 'f', 3);
    case kYaw: return p.has_yaw ? QString::number(p.yaw_rad * kDegPerRad, 'f', 1) : QString();
    default: return {};
  }
}

QVariant GtPointsModel::headerData(int section, Qt::Orientation orientation, int role) const {
  if (role != Qt::DisplayRole || orientation != Qt::Horizontal)
    return QAbstractTableModel::headerData(section, orientation, role);
  static const char* const kNames[] = {"name", "time [s]", "x [m]", "y [m]", "heading [deg]"};
  return section >= 0 && section < kColumns ? tr(kNames[section]) : QVariant();
}

bool GtPointsModel::setData(const QModelIndex& index, const QVariant& value, int role) {
  if (!points_ || !index.isValid() || role != Qt::EditRole) return false;
  std::vector<GroundTruthPoint> after = *points_;
  GroundTruthPoint& p = after[static_cast<std::size_t>(index.row())];
  const std::string text = value.toString().trimmed().toStdString();
  if (index.column() == kName) {
    p.name = text;
  } else if (index.column() == kTime) {
    const auto t = ParseSeconds(text);
    if (!t) {
      emit editRejected(tr("time: expected seconds from the log start, got '%1'").arg(QString::fromStdString(text)));
      return false;
    }
    p.stamp = start_ + *t;
  } else if (index.column() == kYaw && text.empty()) {
    p.has_yaw = false;
    p.yaw_rad = 0.0;
  } else {
    const auto v = ParseDouble(text);
    if (!v) {
      emit editRejected(tr("%1: expected a number, got '%2'")
                            .arg(headerData(index.column(), Qt::Horizontal, Qt::DisplayRole).toString(),
                                 QString::fromStdString(text)));
      return false;
    }
    if (index.column() == kX) p.x_m = *v;
    if (index.column() == kY) p.y_m = *v;
    if (index.column() == kYaw) {
      p.yaw_rad = std::remainder(*v / kDegPerRad, 2.0 * std::numbers::pi);
      p.has_yaw = true;
    }
  }
  if (Same(after[static_cast<std::size_t>(index.row())], (*points_)[static_cast<std::size_t>(index.row())]))
    return true;
  const QString what =
      tr("Edit GT point %1").arg(headerData(index.column(), Qt::Horizontal, Qt::DisplayRole).toString());
  commit(std::move(after), what);
  return true;
}

Qt::ItemFlags GtPointsModel::flags(const QModelIndex& index) const {
  return QAbstractTableModel::flags(index) | Qt::ItemIsEditable;
}

}  // namespace locstudio
