#pragma once
// GtPointsModel: the workspace's ground-truth points as an editable table
// (name, time s from the log start, x m, y m, heading deg — empty heading =
// none). Every edit (add, move, delete, time, heading, import, table edit)
// is one command on the undo stack given with setUndoStack (the map's, so
// Ctrl+Z undoes edits in the order they were made, map or points); without
// a stack edits apply directly. Each change emits pointsChanged.

#include <vector>

#include <QAbstractTableModel>

class QUndoStack;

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
  void movePoint(int row, double x_m, double y_m);
  void setHeading(int row, double yaw_rad);
  void replaceAll(std::vector<GroundTruthPoint> points, const QString& text = {});
  void setUndoStack(QUndoStack* stack) { undo_ = stack; }
  // Used by the undo command: makes the points `points`.
  void applyPoints(const std::vector<GroundTruthPoint>& points);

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
  // One undoable edit from the current points to `after`.
  void commit(std::vector<GroundTruthPoint> after, const QString& text);
  std::vector<GroundTruthPoint>* points_ = nullptr;
  QUndoStack* undo_ = nullptr;
  Timestamp start_ = 0;
};

}  // namespace locstudio
