#include "widgets/studio/runs_model.h"

#include <cmath>

#include <QBrush>
#include <QColor>

#include "widgets/studio/run_job.h"

namespace locstudio {

namespace {

QString Num(double v, int decimals) {
  return std::isfinite(v) ? QString::number(v, 'f', decimals) : QStringLiteral("–");
}

QString Delta(double now, double before, int decimals) {
  if (!std::isfinite(now) || !std::isfinite(before)) return {};
  const double d = now - before;
  return (d > 0 ? "+" : "") + QString::number(d, 'f', decimals);
}

}  // namespace

RunsModel::RunsModel(QObject* parent) : QAbstractTableModel(parent) {}
RunsModel::~RunsModel() = default;

void RunsModel::addRun(std::shared_ptr<RunRecord> run) {
  const int row = static_cast<int>(runs_.size());
  beginInsertRows({}, row, row);
  runs_.push_back(std::move(run));
  endInsertRows();
}

void RunsModel::clear() {
  beginResetModel();
  runs_.clear();
  endResetModel();
}

void RunsModel::metricsChanged() {
  if (!runs_.empty()) emit dataChanged(index(0, 0), index(rowCount() - 1, kColumns - 1));
}

RunRecord* RunsModel::runAt(int row) const {
  return row >= 0 && row < rowCount() ? runs_[static_cast<std::size_t>(row)].get() : nullptr;
}

int RunsModel::rowOfId(int id) const {
  for (std::size_t i = 0; i < runs_.size(); ++i) {
    if (runs_[i]->id == id) return static_cast<int>(i);
  }
  return -1;
}

const RunRecord* RunsModel::previousOf(int row) const {
  for (int i = row - 1; i >= 0; --i) {
    const RunRecord& r = *runs_[static_cast<std::size_t>(i)];
    if (r.pipeline == runs_[static_cast<std::size_t>(row)]->pipeline && r.error.empty()) {
      return runs_[static_cast<std::size_t>(i)].get();
    }
  }
  return nullptr;
}

int RunsModel::rowCount(const QModelIndex& parent) const {
  return parent.isValid() ? 0 : static_cast<int>(runs_.size());
}
int RunsModel::columnCount(const QModelIndex& parent) const { return parent.isValid() ? 0 : kColumns; }

QVariant RunsModel::FailedData(const RunRecord& r, int column, int role) {
  if (role == Qt::DisplayRole) {
    switch (column) {
      case kId: return r.id;
      case kPipeline: return QString::fromStdString(r.pipeline);
      case kSet: return QString::fromStdString(r.parameter_set);
      case kSeed: return QString::number(r.seed);
      case kAte: return tr("failed");
      case kAteDelta: return QString::fromStdString(r.error);
      default: return {};
    }
  }
  if (role == Qt::ForegroundRole) return QBrush(QColor(0xc0392b));
  if (role == Qt::ToolTipRole) return QString::fromStdString(r.error);
  return {};
}

void RunsModel::setShownColors(std::map<int, std::uint32_t> rgb_by_id) {
  if (rgb_by_id == shown_rgb_) return;
  shown_rgb_ = std::move(rgb_by_id);
  if (!runs_.empty()) emit dataChanged(index(0, kPipeline), index(rowCount() - 1, kPipeline), {Qt::DecorationRole});
}

QVariant RunsModel::data(const QModelIndex& index, int role) const {
  if (!index.isValid()) return {};
  const RunRecord& r = *runs_[static_cast<std::size_t>(index.row())];
  if (role == Qt::DecorationRole && index.column() == kPipeline) {
    const auto it = shown_rgb_.find(r.id);
    return it == shown_rgb_.end() ? QVariant() : QVariant(QColor(static_cast<QRgb>(it->second)));
  }
  const RunRecord* prev = previousOf(index.row());
  const double prev_ate = prev ? prev->metrics.ate_rmse_m : std::nan(""),
               prev_gt = prev ? prev->metrics.gt_rmse_xy_m : std::nan("");
  if (!r.error.empty()) return FailedData(r, index.column(), role);
  if (role == Qt::DisplayRole) {
    switch (index.column()) {
      case kId: return r.id;
      case kPipeline: return QString::fromStdString(r.pipeline);
      case kSet: return QString::fromStdString(r.parameter_set);
      case kSeed: return QString::number(r.seed);
      case kAte: return Num(r.metrics.ate_rmse_m, 3);
      case kAteDelta: return Delta(r.metrics.ate_rmse_m, prev_ate, 3);
      case kGt: return Num(r.metrics.gt_rmse_xy_m, 3);
      case kGtDelta: return Delta(r.metrics.gt_rmse_xy_m, prev_gt, 3);
      case kUpdateMs: return Num(r.metrics.update_median_ms, 2);
      case kWall: return Num(r.metrics.wall_s, 2);
      default: return {};
    }
  }
  if (role == Qt::ForegroundRole && (index.column() == kAteDelta || index.column() == kGtDelta)) {
    const double now = index.column() == kAteDelta ? r.metrics.ate_rmse_m : r.metrics.gt_rmse_xy_m;
    const double before = index.column() == kAteDelta ? prev_ate : prev_gt;
    if (!std::isfinite(now) || !std::isfinite(before) || now == before) return {};
    return QBrush(now < before ? QColor(0x1e8449) : QColor(0xc0392b));  // lower error = better
  }
  if (role == Qt::ToolTipRole) {
    QString tip;
    for (const auto& a : r.assignments) tip += QString::fromStdString(a) + "\n";
    return tip.isEmpty() ? tr("all parameters at their defaults") : tip.trimmed();
  }
  if (role == Qt::TextAlignmentRole && index.column() >= kSeed) return int(Qt::AlignRight | Qt::AlignVCenter);
  return {};
}

QVariant RunsModel::headerData(int section, Qt::Orientation orientation, int role) const {
  if (role != Qt::DisplayRole || orientation != Qt::Horizontal)
    return QAbstractTableModel::headerData(section, orientation, role);
  static const char* const kNames[] = {"#",     "pipeline",  "parameters", "seed",        "ATE [m]",
                                       "Δ ATE", "GT xy [m]", "Δ GT",       "update [ms]", "wall [s]"};
  return section >= 0 && section < kColumns ? tr(kNames[section]) : QVariant();
}

}  // namespace locstudio
