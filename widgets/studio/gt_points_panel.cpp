#include "widgets/studio/gt_points_panel.h"

#include <cmath>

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

namespace locstudio {

namespace {

QString Metric(double v, int decimals = 3) {
  return std::isfinite(v) ? QString::number(v, 'f', decimals) : QStringLiteral("–");
}

}  // namespace

GtPointsPanel::GtPointsPanel(GtPointsModel* model, QWidget* parent)
    : QWidget(parent),
      model_(model),
      table_(new QTableView(this)),
      rmse_(new QTableWidget(this)),
      place_(new QPushButton(tr("Place on map"), this)),
      status_(new QLabel(this)) {
  auto* layout = new QVBoxLayout(this);
  layout->setContentsMargins(4, 4, 4, 4);
  auto* buttons = new QHBoxLayout;
  place_->setCheckable(true);
  place_->setToolTip(tr("Click on the map to place a point at the timeline time; drag to give it a heading"));
  auto* bind = new QPushButton(tr("Bind to cursor"), this);
  bind->setToolTip(tr("Set the selected points' time to the timeline cursor"));
  auto* del = new QPushButton(tr("Delete"), this);
  auto* imp = new QPushButton(tr("Import…"), this);
  auto* exp = new QPushButton(tr("Export…"), this);
  for (QPushButton* b : {place_, bind, del, imp, exp}) buttons->addWidget(b);
  buttons->addStretch();
  layout->addLayout(buttons);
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
}

void GtPointsPanel::setRuns(const std::vector<const RunRecord*>& runs) {
  rmse_->setRowCount(static_cast<int>(runs.size()));
  for (std::size_t i = 0; i < runs.size(); ++i) {
    const RunRecord& r = *runs[i];
    const GtPointsResult* gt = r.gt_points ? &*r.gt_points : nullptr;
    const QStringList cells = {QString::fromStdString(r.pipeline) + " #" + QString::number(r.id),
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
  for (const QModelIndex& i : table_->selectionModel()->selectedRows()) model_->setStamp(i.row(), cursor_);
}

void GtPointsPanel::deleteSelected() {
  std::vector<int> rows;
  for (const QModelIndex& i : table_->selectionModel()->selectedRows()) rows.push_back(i.row());
  model_->removeRows(rows);
}

}  // namespace locstudio
