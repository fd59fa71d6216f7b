#pragma once
// RunsView: the runs table. Columns the user resizes (sensible widths to
// start with, the parameter diff taking the rest, long text elided with the
// whole in the tooltip); a context menu to pin the run under the cursor as
// the baseline (or unpin it) and to compare the selected runs' parameters
// value by value (CompareDialog). A click on a GT xy cell marked "↻"
// (recomputed after a GT point edit) acknowledges it.

#include <vector>

#include <QTableView>

class QAction;

namespace locstudio {

class RunsModel;
struct RunRecord;

class RunsView : public QTableView {
  Q_OBJECT

 public:
  explicit RunsView(RunsModel* model, QWidget* parent = nullptr);

  // The selected runs, in table order.
  std::vector<const RunRecord*> selectedRuns() const;
  // Pins the current row's run (false when it has none or failed).
  bool pinCurrent();
  // Opens the comparison of the selected runs (at least two); returns it.
  QDialog* compareSelected();
  QAction* pinAction() const { return pin_; }
  QAction* unpinAction() const { return unpin_; }
  QAction* compareAction() const { return compare_; }

 signals:
  void baselineChanged(int id);

 private:
  void updateActions();
  RunsModel* model_;
  QAction* pin_;
  QAction* unpin_;
  QAction* compare_;
};

}  // namespace locstudio
