#include "widgets/studio/runs_view.h"

#include <algorithm>

#include <QAction>
#include <QHeaderView>
#include <QItemSelectionModel>

#include "widgets/studio/compare_dialog.h"
#include "widgets/studio/run_compare.h"
#include "widgets/studio/run_job.h"
#include "widgets/studio/runs_model.h"

namespace locstudio {

RunsView::RunsView(RunsModel* model, QWidget* parent)
    : QTableView(parent),
      model_(model),
      pin_(new QAction(tr("Pin as baseline"), this)),
      unpin_(new QAction(tr("Unpin baseline"), this)),
      compare_(new QAction(tr("Compare selected runs…"), this)) {
  setModel(model_);
  setSelectionBehavior(QAbstractItemView::SelectRows);
  setSelectionMode(QAbstractItemView::ExtendedSelection);
  setTextElideMode(Qt::ElideRight);
  setWordWrap(false);
  QHeaderView* header = horizontalHeader();
  header->setSectionResizeMode(QHeaderView::Interactive);
  header->setStretchLastSection(true);  // the parameter diff
  header->setMinimumSectionSize(28);
  // Wide enough for their values ("0.123 ± 0.010", "+0.123") and headers ("Δ ATE vs #12").
  const int em = fontMetrics().horizontalAdvance(QLatin1Char('0'));
  const std::pair<int, int> widths[] = {
      {RunsModel::kId, 3},       {RunsModel::kPipeline, 11}, {RunsModel::kSet, 9},        {RunsModel::kSeed, 5},
      {RunsModel::kMap, 12},     {RunsModel::kAte, 13},      {RunsModel::kAteDelta, 12},  {RunsModel::kGt, 13},
      {RunsModel::kGtDelta, 11}, {RunsModel::kLost, 11},     {RunsModel::kLostDelta, 12}, {RunsModel::kUpdateMs, 10},
      {RunsModel::kWall, 7}};
  for (const auto& [column, chars] : widths) header->resizeSection(column, chars * em + 16);
  verticalHeader()->hide();
  verticalHeader()->setDefaultSectionSize(22);

  setContextMenuPolicy(Qt::ActionsContextMenu);
  addAction(pin_);
  addAction(unpin_);
  addAction(compare_);
  connect(pin_, &QAction::triggered, this, [this] { (void)pinCurrent(); });
  connect(unpin_, &QAction::triggered, this, [this] {
    model_->setBaseline(0);
    emit baselineChanged(0);
    updateActions();
  });
  connect(compare_, &QAction::triggered, this, [this] { (void)compareSelected(); });
  // A click on a GT xy cell marked as recomputed acknowledges it (runs_model.h).
  connect(this, &QTableView::clicked, this, [this](const QModelIndex& index) {
    if (index.column() == RunsModel::kGt) model_->acknowledgeGtRecompute(index.row());
  });
  connect(selectionModel(), &QItemSelectionModel::selectionChanged, this, &RunsView::updateActions);
  connect(selectionModel(), &QItemSelectionModel::currentChanged, this, &RunsView::updateActions);
  updateActions();
}

std::vector<const RunRecord*> RunsView::selectedRuns() const {
  std::vector<int> rows;
  for (const QModelIndex& i : selectionModel()->selectedRows()) rows.push_back(i.row());
  std::sort(rows.begin(), rows.end());
  std::vector<const RunRecord*> out;
  for (int row : rows) {
    if (const RunRecord* r = model_->runAt(row)) out.push_back(r);
  }
  return out;
}

bool RunsView::pinCurrent() {
  const RunRecord* r = model_->runAt(currentIndex().row());
  if (r == nullptr || !model_->setBaseline(r->id)) return false;
  emit baselineChanged(r->id);
  updateActions();
  return true;
}

QDialog* RunsView::compareSelected() {
  std::vector<const RunRecord*> runs = selectedRuns();
  std::erase_if(runs, [](const RunRecord* r) { return !r->error.empty(); });
  if (runs.size() < 2) return nullptr;
  QStringList ids;
  for (const RunRecord* r : runs) ids << "#" + QString::number(r->id);
  auto* dialog = new CompareDialog(CompareRuns(runs), tr("Runs %1").arg(ids.join(", ")), this);
  dialog->setAttribute(Qt::WA_DeleteOnClose);
  dialog->show();
  return dialog;
}

void RunsView::updateActions() {
  const RunRecord* r = model_->runAt(currentIndex().row());
  pin_->setEnabled(r != nullptr && r->error.empty() && r->id != model_->baselineId());
  unpin_->setEnabled(model_->baselineId() != 0);
  compare_->setEnabled(selectionModel()->selectedRows().size() >= 2);
}

}  // namespace locstudio
