#pragma once
// GtPointsModel: the workspace's ground-truth points as an editable table
// (name, time s from the log start, x m, y m, heading deg — empty heading =
// none). Every edit (add, place, move, delete, time, heading, import, table
// edit) is one command on the undo stack given with setUndoStack (the map's,
// so Ctrl+Z undoes edits in the order they were made, map or points);
// without a stack edits apply directly. Each change emits pointsChanged.
//
// Timing from a reference (setReference: the log's ground truth or a run's
// trajectory, engine/eval/nearest_pass.h). A point placed on the map takes
// the stamp of the reference's nearest pass by it, not the timeline cursor
// (the cursor only when there is no reference, and the log says so). Each
// point remembers how it got its time (GtPointTime): a point timed from a
// pass (or the cursor) is re-timed from the nearest pass whenever it is
// moved; a point whose time was given — read from the project or a CSV,
// typed in the table, or bound to the cursor — keeps it, since that time is
// what the user recorded.
//
// Heading: what the user measured, so none unless given — dragged while
// placing, typed in the table, turned on the map, or taken on request from
// the reference's pass (usePassHeading).
//
// A point farther than farThreshold() from every pass of the reference is
// flagged: a warning icon and colour on its row, its distance in the
// tooltip, and a log line when it is placed or moved there.

#include <memory>
#include <vector>

#include <QAbstractTableModel>
#include <QString>

class QUndoStack;

#include "engine/core/time.h"
#include "engine/core/trajectory.h"
#include "engine/sensors/sensor_types.h"

namespace locstudio {

// How a point got its time: whether moving it re-times it.
enum class GtPointTime {
  kGiven,   // project, CSV, table or Bind to cursor: kept when the point moves
  kPass,    // the reference's nearest pass: re-timed when the point moves
  kCursor,  // the timeline cursor, for want of a reference: re-timed when moved (from a pass, if there is one then)
};

class GtPointsModel : public QAbstractTableModel {
  Q_OBJECT

 public:
  enum Column { kName, kTime, kX, kY, kYaw, kColumns };
  static constexpr double kDefaultFarThresholdM = 1.0;
  explicit GtPointsModel(QObject* parent = nullptr);

  // The points to edit (every one's time given); the reference is kept.
  void reset(std::vector<GroundTruthPoint>* points, Timestamp log_start);
  const std::vector<GroundTruthPoint>* points() const { return points_; }
  void addPoint(const GroundTruthPoint& p);  // as given, time included
  // A new point at (x, y) timed from the reference's nearest pass, else at
  // `cursor`; with `yaw_rad` when `has_yaw` (a drag while placing).
  void placePoint(double x_m, double y_m, double yaw_rad, bool has_yaw, Timestamp cursor);
  void removeRows(const std::vector<int>& rows);
  void setStamp(int row, Timestamp stamp);
  // Moves the point; re-times it from the nearest pass unless its time was given.
  void movePoint(int row, double x_m, double y_m);
  void setHeading(int row, double yaw_rad);
  // The headings of the reference at the rows' nearest passes (one edit).
  void usePassHeading(const std::vector<int>& rows);
  void replaceAll(std::vector<GroundTruthPoint> points, const QString& text = {});
  void setUndoStack(QUndoStack* stack) { undo_ = stack; }
  // Used by the undo command: makes the points `points`, timed as `times`.
  void applyPoints(const std::vector<GroundTruthPoint>& points, const std::vector<GtPointTime>& times);

  // The trajectory new and moved points are timed from (null: none), and
  // its name in messages ("ground truth", "amcl #3").
  void setReference(std::shared_ptr<const Trajectory> trajectory, const QString& label);
  bool hasReference() const { return reference_ && !reference_->empty(); }
  QString referenceLabel() const { return reference_label_; }
  void setFarThreshold(double distance_m);
  double farThreshold() const { return far_m_; }
  GtPointTime timeSource(int row) const;
  // Distance from the row's point to the reference's nearest pass (NaN: no reference).
  double passDistance(int row) const;
  bool isFar(int row) const;

  int rowCount(const QModelIndex& parent = {}) const override;
  int columnCount(const QModelIndex& parent = {}) const override;
  QVariant data(const QModelIndex& index, int role) const override;
  QVariant headerData(int section, Qt::Orientation orientation, int role) const override;
  bool setData(const QModelIndex& index, const QVariant& value, int role) override;
  Qt::ItemFlags flags(const QModelIndex& index) const override;

 signals:
  void pointsChanged();
  void editRejected(const QString& message);
  void message(const QString& text);  // for the log: how a point was timed, a point far from every pass

 private:
  // One undoable edit from the current points to `after`.
  void commit(std::vector<GroundTruthPoint> after, std::vector<GtPointTime> times, const QString& text);
  // Gives `p` the stamp of the reference's nearest pass by it; false without a reference.
  bool timeFromPass(GroundTruthPoint& p) const;
  void updatePassDistances();
  void reportIfFar(int row);
  QString seconds(Timestamp stamp) const;
  std::vector<GroundTruthPoint>* points_ = nullptr;
  std::vector<GtPointTime> times_;       // per point
  std::vector<double> pass_distance_m_;  // per point, NaN without a reference
  std::shared_ptr<const Trajectory> reference_;
  QString reference_label_;
  double far_m_ = kDefaultFarThresholdM;
  QUndoStack* undo_ = nullptr;
  Timestamp start_ = 0;
};

}  // namespace locstudio
