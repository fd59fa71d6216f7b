#pragma once
// GtPointsModel: the workspace's ground-truth points as an editable table
// (name, time s from the log start, x m, y m, heading deg — empty heading =
// none). Edits go straight into the borrowed vector and emit pointsChanged.

#include <vector>

#include <QAbstractTableModel>

#include "engine/core/time.h"
#include "engine/sensors/sensor_types.h"

namespace locstudio {

class GtPointsModel : public QAbstractTableModel {
  Q_OBJECT

 public:
  enum Column { kName, kTime, kX, kY, kYaw, kColumns };
  explicit GtPointsModel(QObject* parent = nullptr);

  void reset(std::vector<GroundTruthPoint>* points, Timestamp log_start);
  const std::vector<GroundTruthPoint>* points() const { return points_; }
  void addPoint(const GroundTruthPoint& p);
  void removeRows(const std::vector<int>& rows);
  void setStamp(int row, Timestamp stamp);
  void replaceAll(std::vector<GroundTruthPoint> points);

  int rowCount(const QModelIndex& parent = {}) const override;
  int columnCount(const QModelIndex& parent = {}) const override;
  QVariant data(const QModelIndex& index, int role) const override;
  QVariant headerData(int section, Qt::Orientation orientation, int role) const override;
  bool setData(const QModelIndex& index, const QVariant& value, int role) override;
  Qt::ItemFlags flags(const QModelIndex& index) const override;

 signals:
  void pointsChanged();
  void editRejected(const QString& message);

 private:
  std::vector<GroundTruthPoint>* points_ = nullptr;
  Timestamp start_ = 0;
};

}  // namespace locstudio
