#include "widgets/studio/gt_points_model.h"

#include <cmath>
#include <limits>
#include <numbers>

#include <QApplication>
#include <QBrush>
#include <QColor>
#include <QStyle>
#include <QUndoCommand>
#include <QUndoStack>

#include "engine/core/parse.h"
#include "engine/eval/nearest_pass.h"

namespace locstudio {

namespace {
constexpr double kDegPerRad = 180.0 / std::numbers::pi;
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
}  // namespace

namespace {

// Stores the points (and how each was timed) before and after (a project
// has tens of points).
class GtEditCommand : public QUndoCommand {
 public:
  struct State {
    std::vector<GroundTruthPoint> points;
    std::vector<GtPointTime> times;
  };
  GtEditCommand(GtPointsModel* model, State before, State after, const QString& text)
      : QUndoCommand(text), model_(model), before_(std::move(before)), after_(std::move(after)) {}
  void redo() override { model_->applyPoints(after_.points, after_.times); }
  void undo() override { model_->applyPoints(before_.points, before_.times); }

 private:
  GtPointsModel* model_;
  State before_, after_;
};

bool ValidRow(const std::vector<GroundTruthPoint>* points, int row) {
  return points && row >= 0 && static_cast<std::size_t>(row) < points->size();
}

bool Same(const GroundTruthPoint& a, const GroundTruthPoint& b) {
  return a.name == b.name && a.stamp == b.stamp && a.x_m == b.x_m && a.y_m == b.y_m && a.yaw_rad == b.yaw_rad &&
         a.has_yaw == b.has_yaw;
}

QString Name(const GroundTruthPoint& p) { return QString::fromStdString(p.name); }

}  // namespace

GtPointsModel::GtPointsModel(QObject* parent) : QAbstractTableModel(parent) {}

void GtPointsModel::reset(std::vector<GroundTruthPoint>* points, Timestamp log_start) {
  beginResetModel();
  points_ = points;
  start_ = log_start;
  times_.assign(points ? points->size() : 0, GtPointTime::kGiven);
  updatePassDistances();
  endResetModel();
}

void GtPointsModel::applyPoints(const std::vector<GroundTruthPoint>& points, const std::vector<GtPointTime>& times) {
  if (!points_) return;
  if (points.size() == points_->size()) {
    *points_ = points;
    times_ = times;
    updatePassDistances();
    if (!points.empty()) emit dataChanged(index(0, 0), index(rowCount() - 1, kColumns - 1));
  } else {
    beginResetModel();
    *points_ = points;
    times_ = times;
    updatePassDistances();
    endResetModel();
  }
  emit pointsChanged();
}

void GtPointsModel::commit(std::vector<GroundTruthPoint> after, std::vector<GtPointTime> times, const QString& text) {
  if (!points_) return;
  times.resize(after.size(), GtPointTime::kGiven);
  if (undo_ == nullptr) {
    applyPoints(after, times);
    return;
  }
  // push() calls redo()
  undo_->push(new GtEditCommand(this, {*points_, times_}, {std::move(after), std::move(times)}, text));
}

bool GtPointsModel::timeFromPass(GroundTruthPoint& p) const {
  if (!hasReference()) return false;
  const auto pass = FindNearestPass(*reference_, {p.x_m, p.y_m});
  if (!pass.ok()) return false;
  p.stamp = pass->stamp;
  return true;
}

void GtPointsModel::addPoint(const GroundTruthPoint& p) {
  if (!points_) return;
  std::vector<GroundTruthPoint> after = *points_;
  after.push_back(p);
  if (after.back().name.empty()) after.back().name = "P" + std::to_string(after.size());
  const QString text = tr("Add GT point %1").arg(Name(after.back()));
  std::vector<GtPointTime> times = times_;
  times.push_back(GtPointTime::kGiven);
  commit(std::move(after), std::move(times), text);
}

void GtPointsModel::placePoint(double x_m, double y_m, double yaw_rad, bool has_yaw, Timestamp cursor) {
  if (!points_) return;
  GroundTruthPoint p;
  p.name = "P" + std::to_string(points_->size() + 1);
  p.x_m = x_m;
  p.y_m = y_m;
  p.has_yaw = has_yaw;
  p.yaw_rad = has_yaw ? std::remainder(yaw_rad, 2.0 * std::numbers::pi) : 0.0;
  const bool from_pass = timeFromPass(p);
  if (!from_pass) p.stamp = cursor;
  std::vector<GroundTruthPoint> after = *points_;
  after.push_back(p);
  std::vector<GtPointTime> times = times_;
  times.push_back(from_pass ? GtPointTime::kPass : GtPointTime::kCursor);
  commit(std::move(after), std::move(times), tr("Add GT point %1").arg(Name(p)));
  const int row = rowCount() - 1;
  if (from_pass) {
    emit message(tr("GT point %1 timed %2 s from the nearest pass of %3 (%4 m away)")
                     .arg(Name(p), seconds(p.stamp), reference_label_)
                     .arg(passDistance(row), 0, 'f', 2));
  } else {
    emit message(tr("GT point %1: no reference trajectory (no ground truth, no run) to time it from; it takes "
                    "the cursor time %2 s")
                     .arg(Name(p), seconds(p.stamp)));
  }
  reportIfFar(row);
}

void GtPointsModel::removeRows(const std::vector<int>& rows) {
  if (!points_ || rows.empty()) return;
  std::vector<bool> drop(points_->size(), false);
  for (int r : rows) {
    if (r >= 0 && static_cast<std::size_t>(r) < drop.size()) drop[static_cast<std::size_t>(r)] = true;
  }
  std::vector<GroundTruthPoint> kept;
  std::vector<GtPointTime> times;
  for (std::size_t i = 0; i < points_->size(); ++i) {
    if (drop[i]) continue;
    kept.push_back((*points_)[i]);
    times.push_back(times_[i]);
  }
  if (kept.size() == points_->size()) return;
  commit(std::move(kept), std::move(times), tr("Delete %n GT point(s)", nullptr, static_cast<int>(rows.size())));
}

void GtPointsModel::setStamp(int row, Timestamp stamp) {
  if (!ValidRow(points_, row)) return;
  const auto i = static_cast<std::size_t>(row);
  if ((*points_)[i].stamp == stamp && times_[i] == GtPointTime::kGiven) return;
  std::vector<GroundTruthPoint> after = *points_;
  after[i].stamp = stamp;
  std::vector<GtPointTime> times = times_;
  times[i] = GtPointTime::kGiven;
  commit(std::move(after), std::move(times), tr("Set GT point time"));
}

void GtPointsModel::movePoint(int row, double x_m, double y_m) {
  if (!ValidRow(points_, row)) return;
  const auto i = static_cast<std::size_t>(row);
  std::vector<GroundTruthPoint> after = *points_;
  std::vector<GtPointTime> times = times_;
  GroundTruthPoint& p = after[i];
  p.x_m = x_m;
  p.y_m = y_m;
  const bool retime = times[i] != GtPointTime::kGiven && timeFromPass(p);
  if (retime) times[i] = GtPointTime::kPass;
  const QString name = Name(p);
  const Timestamp stamp = p.stamp;
  commit(std::move(after), std::move(times), tr("Move GT point %1").arg(name));
  if (retime) {
    emit message(
        tr("GT point %1 moved: re-timed %2 s from the nearest pass of %3").arg(name, seconds(stamp), reference_label_));
  }
  reportIfFar(row);
}

void GtPointsModel::setHeading(int row, double yaw_rad) {
  if (!ValidRow(points_, row) || !std::isfinite(yaw_rad)) return;
  std::vector<GroundTruthPoint> after = *points_;
  after[static_cast<std::size_t>(row)].yaw_rad = std::remainder(yaw_rad, 2.0 * std::numbers::pi);
  after[static_cast<std::size_t>(row)].has_yaw = true;
  const QString text = tr("Turn GT point %1").arg(Name(after[static_cast<std::size_t>(row)]));
  commit(std::move(after), times_, text);
}

void GtPointsModel::usePassHeading(const std::vector<int>& rows) {
  if (!points_ || !hasReference()) {
    emit message(tr("no reference trajectory to take a pass heading from"));
    return;
  }
  std::vector<GroundTruthPoint> after = *points_;
  int changed = 0;
  for (int row : rows) {
    if (!ValidRow(points_, row)) continue;
    GroundTruthPoint& p = after[static_cast<std::size_t>(row)];
    const auto pass = FindNearestPass(*reference_, {p.x_m, p.y_m});
    if (!pass.ok()) continue;
    p.yaw_rad = pass->yaw_rad;
    p.has_yaw = true;
    ++changed;
  }
  if (changed == 0) return;
  commit(std::move(after), times_, tr("Use the pass heading for %n GT point(s)", nullptr, changed));
  emit message(tr("%n GT point(s) take the heading of the nearest pass of %1", nullptr, changed).arg(reference_label_));
}

void GtPointsModel::replaceAll(std::vector<GroundTruthPoint> points, const QString& text) {
  if (!points_) return;
  commit(std::move(points), {}, text.isEmpty() ? tr("Replace GT points") : text);
}

void GtPointsModel::setReference(std::shared_ptr<const Trajectory> trajectory, const QString& label) {
  if (trajectory == reference_ && label == reference_label_) return;
  reference_ = std::move(trajectory);
  reference_label_ = label;
  updatePassDistances();
  if (rowCount() > 0) emit dataChanged(index(0, 0), index(rowCount() - 1, kColumns - 1));
}

void GtPointsModel::setFarThreshold(double distance_m) {
  if (!(distance_m > 0.0) || distance_m == far_m_) return;
  far_m_ = distance_m;
  if (rowCount() > 0) emit dataChanged(index(0, 0), index(rowCount() - 1, kColumns - 1));
}

void GtPointsModel::updatePassDistances() {
  pass_distance_m_.assign(points_ ? points_->size() : 0, kNaN);
  if (!points_ || !hasReference()) return;
  for (std::size_t i = 0; i < points_->size(); ++i) {
    const auto pass = FindNearestPass(*reference_, {(*points_)[i].x_m, (*points_)[i].y_m});
    if (pass.ok()) pass_distance_m_[i] = pass->distance_m;
  }
}

GtPointTime GtPointsModel::timeSource(int row) const {
  return row >= 0 && static_cast<std::size_t>(row) < times_.size() ? times_[static_cast<std::size_t>(row)]
                                                                   : GtPointTime::kGiven;
}

double GtPointsModel::passDistance(int row) const {
  return row >= 0 && static_cast<std::size_t>(row) < pass_distance_m_.size()
             ? pass_distance_m_[static_cast<std::size_t>(row)]
             : kNaN;
}

bool GtPointsModel::isFar(int row) const { return passDistance(row) > far_m_; }  // false for NaN

void GtPointsModel::reportIfFar(int row) {
  if (!isFar(row)) return;
  emit message(tr("GT point %1 is %2 m from every pass of %3 (flagged beyond %4 m): check its place")
                   .arg(Name((*points_)[static_cast<std::size_t>(row)]))
                   .arg(passDistance(row), 0, 'f', 2)
                   .arg(reference_label_)
                   .arg(far_m_, 0, 'f', 2));
}

QString GtPointsModel::seconds(Timestamp stamp) const {
  return QString::fromStdString(FormatSeconds(stamp - start_, 3));
}

int GtPointsModel::rowCount(const QModelIndex& parent) const {
  return parent.isValid() || !points_ ? 0 : static_cast<int>(points_->size());
}
int GtPointsModel::columnCount(const QModelIndex& parent) const { return parent.isValid() ? 0 : kColumns; }

QVariant GtPointsModel::data(const QModelIndex& index, int role) const {
  if (!points_ || !index.isValid()) return {};
  const GroundTruthPoint& p = (*points_)[static_cast<std::size_t>(index.row())];
  const bool far = isFar(index.row());
  if (role == Qt::DecorationRole) {
    if (!far || index.column() != kName) return {};
    return QApplication::style()->standardIcon(QStyle::SP_MessageBoxWarning);
  }
  if (role == Qt::BackgroundRole) return far ? QVariant(QBrush(QColor(0xfde3c0))) : QVariant();
  if (role == Qt::ToolTipRole) {
    QStringList lines;
    if (far) {
      lines << tr("%1 m from the nearest pass of %2 (flagged beyond %3 m)")
                   .arg(passDistance(index.row()), 0, 'f', 2)
                   .arg(reference_label_)
                   .arg(far_m_, 0, 'f', 2);
    }
    if (index.column() == kTime) {
      switch (timeSource(index.row())) {
        case GtPointTime::kGiven:
          lines << tr("time given (project, file, table or Bind to cursor): kept when moved");
          break;
        case GtPointTime::kPass: lines << tr("timed from the reference's nearest pass: re-timed when moved"); break;
        case GtPointTime::kCursor:
          lines << tr("the cursor time (there was no reference): re-timed from a pass when moved");
          break;
      }
    }
    return lines.isEmpty() ? QVariant() : QVariant(lines.join('\n'));
  }
  if (role != Qt::DisplayRole && role != Qt::EditRole) return {};
  switch (index.column()) {
    case kName: return QString::fromStdString(p.name);
    case kTime: return seconds(p.stamp);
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
  std::vector<GtPointTime> times = times_;
  const auto row = static_cast<std::size_t>(index.row());
  GroundTruthPoint& p = after[row];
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
    times[row] = GtPointTime::kGiven;  // typed by hand: kept when the point moves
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
    // A move typed in the table re-times the point as a drag does.
    if ((index.column() == kX || index.column() == kY) && times[row] != GtPointTime::kGiven && timeFromPass(p))
      times[row] = GtPointTime::kPass;
    if (index.column() == kYaw) {
      p.yaw_rad = std::remainder(*v / kDegPerRad, 2.0 * std::numbers::pi);
      p.has_yaw = true;
    }
  }
  if (Same(after[row], (*points_)[row]) && times[row] == times_[row]) return true;
  const QString what =
      tr("Edit GT point %1").arg(headerData(index.column(), Qt::Horizontal, Qt::DisplayRole).toString());
  commit(std::move(after), std::move(times), what);
  if (index.column() == kX || index.column() == kY) reportIfFar(index.row());
  return true;
}

Qt::ItemFlags GtPointsModel::flags(const QModelIndex& index) const {
  return QAbstractTableModel::flags(index) | Qt::ItemIsEditable;
}

}  // namespace locstudio
