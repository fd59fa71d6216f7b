#include "widgets/studio/gt_points_panel.h"

#include <algorithm>
#include <cmath>

#include <QComboBox>
#include <QDoubleSpinBox>
#include <QFileDialog>
#include <QHBoxLayout>
#include <QHeaderView>
#include <QLabel>
#include <QPushButton>
#include <QTableView>
#include <QTableWidget>
#include <QVBoxLayout>

#include "engine/io/gt_points_io.h"
#include "widgets/studio/gt_points_model.h"
#include "widgets/studio/run_job.h"
#include "widgets/studio/runs_model.h"

namespace locstudio {

namespace {

QString Metric(double v, int decimals = 3) {
  return std::isfinite(v) ? QString::number(v, 'f', decimals) : QStringLiteral("–");
}

// A run as the runs table and the RMSE table name it: "amcl #3".
QString RunLabel(const RunRecord& r) { return QString::fromStdString(r.pipeline) + " #" + QString::number(r.id); }

bool HasTrajectory(const RunRecord& r) { return r.result && !r.result->trajectory.empty(); }

}  // namespace

GtPointsPanel::GtPointsPanel(GtPointsModel* model, QWidget* parent)
    : QWidget(parent),
      model_(model),
      table_(new QTableView(this)),
      rmse_(new QTableWidget(this)),
      place_(new QPushButton(tr("Place"), this)),
      reference_(new QComboBox(this)),
      far_(new QDoubleSpinBox(this)),
      pass_heading_(new QPushButton(tr("Use pass heading"), this)),
      status_(new QLabel(this)) {
  auto* layout = new QVBoxLayout(this);
  layout->setContentsMargins(4, 4, 4, 4);
  auto* buttons = new QHBoxLayout;
  place_->setCheckable(true);
  place_->setToolTip(
      tr("Click on the map to place a point, timed from the nearest pass of the reference; drag to give it a heading"));
  auto* bind = new QPushButton(tr("To cursor"), this);
  bind->setToolTip(tr("Set the selected points' time to the timeline cursor"));
  auto* del = new QPushButton(tr("Delete"), this);
  auto* imp = new QPushButton(tr("Import…"), this);
  auto* exp = new QPushButton(tr("Export…"), this);
  // Short labels and rows, so the panel fits the right dock's default
  // width (400 px) and leaves the bottom docks their height.
  for (QPushButton* b : {place_, bind, del, imp, exp}) {
    b->setMinimumWidth(b->fontMetrics().horizontalAdvance(b->text()) + 20);  // not the style's 80 px
    buttons->addWidget(b);
  }
  buttons->addStretch();
  layout->addLayout(buttons);
  auto* timing = new QHBoxLayout;
  reference_->setObjectName("gt_reference");
  reference_->setToolTip(tr("New and moved points take the time of this trajectory's nearest pass"));
  // Run labels grow with the runs: the combo does not widen the dock.
  reference_->setSizeAdjustPolicy(QComboBox::AdjustToMinimumContentsLengthWithIcon);
  reference_->setMinimumContentsLength(14);
  far_->setObjectName("gt_far_threshold");
  far_->setRange(0.05, 50.0);
  far_->setSingleStep(0.25);
  far_->setDecimals(2);
  far_->setSuffix(tr(" m"));
  far_->setValue(model_->farThreshold());
  far_->setToolTip(tr("Flag a point farther than this from every pass of the reference"));
  pass_heading_->setObjectName("use_pass_heading");
  pass_heading_->setToolTip(
      tr("Give the selected points the reference's heading at their nearest pass (a point's heading is otherwise "
         "what you measured: none until dragged or typed)"));
  timing->addWidget(new QLabel(tr("Time from"), this));
  timing->addWidget(reference_, 1);
  layout->addLayout(timing);
  auto* flagging = new QHBoxLayout;
  flagging->addWidget(new QLabel(tr("Flag beyond"), this));
  flagging->addWidget(far_);
  flagging->addWidget(pass_heading_);
  flagging->addStretch();
  layout->addLayout(flagging);
  table_->setModel(model_);
  table_->setSelectionBehavior(QAbstractItemView::SelectRows);
  table_->horizontalHeader()->setSectionResizeMode(QHeaderView::Stretch);
  table_->verticalHeader()->setDefaultSectionSize(22);
  layout->addWidget(table_, 3);
  layout->addWidget(status_);
  auto* rmse_label = new QLabel(tr("RMSE at ground-truth points"), this);
  rmse_label->setStyleSheet("font-weight: bold");
  layout->addWidget(rmse_label);
  rmse_->setColumnCount(6);
  rmse_->setHorizontalHeaderLabels(
      {tr("run"), tr("matched"), tr("x [m]"), tr("y [m]"), tr("xy [m]"), tr("heading [deg]")});
  rmse_->horizontalHeader()->setSectionResizeMode(QHeaderView::Stretch);
  rmse_->verticalHeader()->hide();
  rmse_->verticalHeader()->setDefaultSectionSize(22);
  rmse_->setEditTriggers(QAbstractItemView::NoEditTriggers);
  layout->addWidget(rmse_, 2);

  connect(place_, &QPushButton::toggled, this, &GtPointsPanel::placeToggled);
  connect(bind, &QPushButton::clicked, this, &GtPointsPanel::bindSelectedToCursor);
  connect(del, &QPushButton::clicked, this, &GtPointsPanel::deleteSelected);
  connect(imp, &QPushButton::clicked, this, [this] {
    const QString path = QFileDialog::getOpenFileName(this, tr("Import ground-truth points"), {}, tr("CSV (*.csv)"));
    if (path.isEmpty()) return;
    if (Status s = importCsv(path.toStdString()); !s.ok()) emit message(QString::fromStdString(s.message()));
  });
  connect(exp, &QPushButton::clicked, this, [this] {
    const QString path =
        QFileDialog::getSaveFileName(this, tr("Export ground-truth points"), "gt_points.csv", tr("CSV (*.csv)"));
    if (path.isEmpty()) return;
    if (Status s = exportCsv(path.toStdString()); !s.ok()) emit message(QString::fromStdString(s.message()));
  });
  connect(model_, &GtPointsModel::editRejected, this, [this](const QString& m) {
    status_->setText(m);
    status_->setStyleSheet("color: #c0392b");
  });
  connect(model_, &GtPointsModel::pointsChanged, this, [this] { status_->clear(); });
  connect(model_, &GtPointsModel::message, this, &GtPointsPanel::message);
  connect(reference_, &QComboBox::currentIndexChanged, this, [this] {
    picked_id_ = reference_->currentData().toInt();  // refreshReferences blocks this: a pick by the user
    applyReference();
  });
  connect(far_, &QDoubleSpinBox::valueChanged, model_, &GtPointsModel::setFarThreshold);
  connect(pass_heading_, &QPushButton::clicked, this, [this] { model_->usePassHeading(selectedRows()); });
  refreshReferences();
}

void GtPointsPanel::setGroundTruth(std::shared_ptr<const Trajectory> ground_truth) {
  ground_truth_ = std::move(ground_truth);
  picked_id_ = -1;
  refreshReferences();
}

void GtPointsPanel::setRunsModel(const RunsModel* runs) {
  if (runs_) runs_->disconnect(this);
  runs_ = runs;
  if (runs_) {
    connect(runs_, &QAbstractItemModel::rowsInserted, this, &GtPointsPanel::refreshReferences);
    connect(runs_, &QAbstractItemModel::modelReset, this, &GtPointsPanel::refreshReferences);
    connect(runs_, &QAbstractItemModel::headerDataChanged, this, &GtPointsPanel::refreshReferences);  // the baseline
  }
  refreshReferences();
}

int GtPointsPanel::defaultReferenceId() const {
  if (ground_truth_ && !ground_truth_->empty()) return 0;
  if (!runs_) return -1;
  if (const RunRecord* b = runs_->baseline(); b && HasTrajectory(*b)) return b->id;
  for (auto it = runs_->runs().rbegin(); it != runs_->runs().rend(); ++it) {
    if (HasTrajectory(**it)) return (*it)->id;
  }
  return -1;
}

void GtPointsPanel::refreshReferences() {
  {
    const QSignalBlocker block(reference_);
    reference_->clear();
    if (ground_truth_ && !ground_truth_->empty()) reference_->addItem(tr("ground truth"), 0);
    if (runs_) {
      for (const auto& r : runs_->runs()) {
        if (HasTrajectory(*r)) reference_->addItem(RunLabel(*r), r->id);
      }
    }
    if (reference_->count() == 0) reference_->addItem(tr("none: the cursor time"), -1);
    int at = picked_id_ >= 0 ? reference_->findData(picked_id_) : -1;
    if (at < 0) {
      picked_id_ = -1;  // nothing picked, or the pick is gone: the default
      at = std::max(0, reference_->findData(defaultReferenceId()));
    }
    reference_->setCurrentIndex(at);
  }
  applyReference();
}

void GtPointsPanel::applyReference() {
  const int id = reference_->currentData().toInt();
  if (id == 0) {
    model_->setReference(ground_truth_, tr("ground truth"));
    return;
  }
  const RunRecord* run = runs_ && id > 0 ? runs_->runAt(runs_->rowOfId(id)) : nullptr;
  if (run == nullptr || !HasTrajectory(*run)) {
    model_->setReference(nullptr, {});
    return;
  }
  model_->setReference(std::shared_ptr<const Trajectory>(run->result, &run->result->trajectory), RunLabel(*run));
}

void GtPointsPanel::setRuns(const std::vector<const RunRecord*>& runs) {
  rmse_->setRowCount(static_cast<int>(runs.size()));
  for (std::size_t i = 0; i < runs.size(); ++i) {
    const RunRecord& r = *runs[i];
    const GtPointsResult* gt = r.gt_points ? &*r.gt_points : nullptr;
    const QStringList cells = {RunLabel(r),
                               gt ? QString("%1/%2").arg(gt->matched).arg(gt->points.size()) : "0",
                               gt ? Metric(gt->rmse_x_m) : "–",
                               gt ? Metric(gt->rmse_y_m) : "–",
                               gt ? Metric(gt->rmse_xy_m) : "–",
                               gt ? Metric(gt->rmse_yaw_deg, 2) : "–"};
    for (int c = 0; c < cells.size(); ++c) rmse_->setItem(static_cast<int>(i), c, new QTableWidgetItem(cells[c]));
  }
}

Status GtPointsPanel::importCsv(const std::string& path) {
  LS_ASSIGN_OR_RETURN(std::vector<GroundTruthPoint> points, ReadGtPointsCsv(path));
  model_->replaceAll(std::move(points));
  emit message(tr("imported %1 ground-truth points from %2").arg(model_->rowCount()).arg(QString::fromStdString(path)));
  return Status::Ok();
}

Status GtPointsPanel::exportCsv(const std::string& path) const {
  if (!model_->points()) return InvalidArgument("no project is open");
  return WriteGtPointsCsv(path, *model_->points());
}

void GtPointsPanel::bindSelectedToCursor() {
  for (int row : selectedRows()) model_->setStamp(row, cursor_);
}

std::vector<int> GtPointsPanel::selectedRows() const {
  std::vector<int> rows;
  for (const QModelIndex& i : table_->selectionModel()->selectedRows()) rows.push_back(i.row());
  return rows;
}

void GtPointsPanel::deleteSelected() { model_->removeRows(selectedRows()); }

}  // namespace locstudio
