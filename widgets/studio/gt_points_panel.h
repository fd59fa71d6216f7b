#pragma once
// GtPointsPanel: the ground-truth points table (edit in place), buttons to
// place a point on the map, bind the selected points to the timeline cursor,
// delete, import/export CSV (engine/io/gt_points_io), and below it the
// RMSE-at-GT-points table of the runs on display (VACF paper, Eq. (7)).
//
// The reference combo chooses what new and moved points are timed from
// (GtPointsModel::setReference): "ground truth" when the log has one, or any
// run of the runs table by its label ("amcl #3"). Until the user picks one
// it follows the default — the ground truth, else the pinned baseline, else
// the latest run — and a picked run that leaves the table falls back to it.
// Beside it: the distance beyond which a point is flagged as far from every
// pass, and "Use pass heading" for the selected points.

#include <memory>
#include <string>
#include <vector>

#include <QWidget>

#include "engine/core/status.h"

class QComboBox;
class QDoubleSpinBox;
class QTableView;
class QTableWidget;
class QPushButton;
class QLabel;

namespace locstudio {

class GtPointsModel;
class RunsModel;
class Trajectory;
struct RunRecord;

class GtPointsPanel : public QWidget {
  Q_OBJECT

 public:
  GtPointsPanel(GtPointsModel* model, QWidget* parent = nullptr);

  void setRuns(const std::vector<const RunRecord*>& runs);
  void setCursorStamp(long long stamp) { cursor_ = stamp; }
  // The reference candidates: the log's ground truth (null or empty: none;
  // a new project, so the choice goes back to the default) and the runs.
  void setGroundTruth(std::shared_ptr<const Trajectory> ground_truth);
  void setRunsModel(const RunsModel* runs);
  Status importCsv(const std::string& path);
  Status exportCsv(const std::string& path) const;
  QTableView* table() const { return table_; }
  QTableWidget* rmseTable() const { return rmse_; }
  QPushButton* placeButton() const { return place_; }
  QComboBox* referenceCombo() const { return reference_; }
  QDoubleSpinBox* farThresholdBox() const { return far_; }
  QPushButton* passHeadingButton() const { return pass_heading_; }

 signals:
  void placeToggled(bool on);
  void message(const QString& text);

 private:
  void bindSelectedToCursor();
  void deleteSelected();
  std::vector<int> selectedRows() const;
  // Rebuilds the reference combo from the candidates, keeping the user's pick.
  void refreshReferences();
  int defaultReferenceId() const;  // 0: ground truth, > 0: a run, -1: none
  void applyReference();
  GtPointsModel* model_;
  QTableView* table_;
  QTableWidget* rmse_;
  QPushButton* place_;
  QComboBox* reference_;
  QDoubleSpinBox* far_;
  QPushButton* pass_heading_;
  QLabel* status_;
  long long cursor_ = 0;
  std::shared_ptr<const Trajectory> ground_truth_;
  const RunsModel* runs_ = nullptr;
  int picked_id_ = -1;  // the reference the user picked (-1: none picked, follow the default)
};

}  // namespace locstudio
