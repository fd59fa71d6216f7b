#include "widgets/studio/gt_points_model.h"

#include <cmath>
#include <numbers>

#include "engine/core/parse.h"

namespace locstudio {

namespace {
constexpr double kDegPerRad = 180.0 / std::numbers::pi;
}

GtPointsModel::GtPointsModel(QObject* parent) : QAbstractTableModel(parent) {}

void GtPointsModel::reset(std::vector<GroundTruthPoint>* points, Timestamp log_start) {
  beginResetModel();
  points_ = points;
  start_ = log_start;
  endResetModel();
}

void GtPointsModel::addPoint(const GroundTruthPoint& p) {
  if (!points_) return;
  const int row = static_cast<int>(points_->size());
  beginInsertRows({}, row, row);
  points_->push_back(p);
  if (points_->back().name.empty()) points_->back().name = "P" + std::to_string(row + 1);
  endInsertRows();
  emit pointsChanged();
}

void GtPointsModel::removeRows(const std::vector<int>& rows) {
  if (!points_ || rows.empty()) return;
  beginResetModel();
  std::vector<bool> drop(points_->size(), false);
  for (int r : rows) {
    if (r >= 0 && static_cast<std::size_t>(r) < drop.size()) drop[static_cast<std::size_t>(r)] = true;
  }
  std::vector<GroundTruthPoint> kept;
  for (std::size_t i = 0; i < points_->size(); ++i) {
    if (!drop[i]) kept.push_back((*points_)[i]);
  }
  *points_ = std::move(kept);
  endResetModel();
  emit pointsChanged();
}

void GtPointsModel::setStamp(int row, Timestamp stamp) {
  if (!points_ || row < 0 || static_cast<std::size_t>(row) >= points_->size()) return;
  (*points_)[static_cast<std::size_t>(row)].stamp = stamp;
  emit dataChanged(index(row, kTime), index(row, kTime));
  emit pointsChanged();
}

void GtPointsModel::replaceAll(std::vector<GroundTruthPoint> points) {
  if (!points_) return;
  beginResetModel();
  *points_ = std::move(points);
  endResetModel();
  emit pointsChanged();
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
  if (role != Qt::DisplayRole || orientation != Qt::Horizontal) return QAbstractTableModel::headerData(section, orientation, role);
  static const char* const kNames[] = {"name", "time [s]", "x [m]", "y [m]", "heading [deg]"};
  return section >= 0 && section < kColumns ? tr(kNames[section]) : QVariant();
}

bool GtPointsModel::setData(const QModelIndex& index, const QVariant& value, int role) {
  if (!points_ || !index.isValid() || role != Qt::EditRole) return false;
  GroundTruthPoint& p = (*points_)[static_cast<std::size_t>(index.row())];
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
  emit dataChanged(index, index);
  emit pointsChanged();
  return true;
}

Qt::ItemFlags GtPointsModel::flags(const QModelIndex& index) const {
  return QAbstractTableModel::flags(index) | Qt::ItemIsEditable;
}

}  // namespace locstudio
