#pragma once
// GtPointsPanel: the ground-truth points table (edit in place), buttons to
// place a point on the map, bind the selected points to the timeline cursor,
// delete, import/export CSV (engine/io/gt_points_io), and below it the
// RMSE-at-GT-points table of the runs on display (VACF paper, Eq. (7)).

#include <string>
#include <vector>

#include <QWidget>

#include "engine/core/status.h"

class QTableView;
class QTableWidget;
class QPushButton;
class QLabel;

namespace locstudio {

class GtPointsModel;
struct RunRecord;

class GtPointsPanel : public QWidget {
  Q_OBJECT

 public:
  GtPointsPanel(GtPointsModel* model, QWidget* parent = nullptr);

  void setRuns(const std::vector<const RunRecord*>& runs);
  void setCursorStamp(long long stamp) { cursor_ = stamp; }
  Status importCsv(const std::string& path);
  Status exportCsv(const std::string& path) const;
  QTableView* table() const { return table_; }
  QTableWidget* rmseTable() const { return rmse_; }
  QPushButton* placeButton() const { return place_; }

 signals:
  void placeToggled(bool on);
  void message(const QString& text);

 private:
  void bindSelectedToCursor();
  void deleteSelected();
  GtPointsModel* model_;
  QTableView* table_;
  QTableWidget* rmse_;
  QPushButton* place_;
  QLabel* status_;
  long long cursor_ = 0;
};

}  // namespace locstudio
