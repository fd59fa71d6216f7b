#include "widgets/studio/runs_model.h"

#include <cmath>

#include <QBrush>
#include <QColor>
#include <QFont>

#include "widgets/studio/run_compare.h"
#include "widgets/studio/run_job.h"

namespace locstudio {

namespace {

// The metrics with a Δ column: what, in which unit, shown how.
struct Metric {
  int value_column;
  int delta_column;
  double RunMetrics::*member;
  double scale;  // shown as value * scale
  int decimals;
  const char* name;
};
constexpr Metric kMetrics[] = {
    {RunsModel::kAte, RunsModel::kAteDelta, &RunMetrics::ate_rmse_m, 1.0, 3, "ATE [m]"},
    {RunsModel::kGt, RunsModel::kGtDelta, &RunMetrics::gt_rmse_xy_m, 1.0, 3, "GT xy [m]"},
    {RunsModel::kLost, RunsModel::kLostDelta, &RunMetrics::lost_share, 100.0, 1, "lost [%]"},
};

const Metric* MetricOf(int column) {
  for (const Metric& m : kMetrics) {
    if (m.value_column == column || m.delta_column == column) return &m;
  }
  return nullptr;
}

QString Num(double v, int decimals) {
  return std::isfinite(v) ? QString::number(v, 'f', decimals) : QStringLiteral("–");
}

// The change shown to `decimals`: signed, or "0.000" when it rounds to nothing.
double Rounded(double d, int decimals) { return std::round(d * std::pow(10.0, decimals)) / std::pow(10.0, decimals); }

QString Delta(double now, double before, int decimals) {
  if (!std::isfinite(now) || !std::isfinite(before)) return {};
  const double d = Rounded(now - before, decimals);
  return (d > 0 ? "+" : "") + QString::number(d == 0.0 ? 0.0 : d, 'f', decimals);
}

// "0.123", or "0.123 ± 0.010" for a run over seeds.
QString Value(const RunRecord& r, const Metric& m) {
  const double v = r.metrics.*m.member * m.scale;
  if (!r.isSeedGroup() || !std::isfinite(v)) return Num(v, m.decimals);
  return Num(v, m.decimals) + " ± " + Num(r.metrics_std.*m.member * m.scale, m.decimals);
}

QString RefName(const RunRecord& ref, bool baseline) {
  return baseline ? QObject::tr("the baseline #%1").arg(ref.id)
                  : QObject::tr("#%1, the previous %2 run").arg(ref.id).arg(QString::fromStdString(ref.pipeline));
}

// One line per seed: "seed 3: ATE 0.123 m, GT xy 0.101 m, lost 0.0 %".
QString SeedLines(const RunRecord& r) {
  QStringList lines;
  for (const auto& s : r.seed_runs) {
    QStringList parts;
    for (const Metric& m : kMetrics) {
      parts << QStringLiteral("%1 %2").arg(QString::fromLatin1(m.name),
                                           Num(s->metrics.*m.member * m.scale, m.decimals));
    }
    lines << QObject::tr("seed %1 (#%2): %3").arg(s->seed).arg(s->id).arg(parts.join(", "));
  }
  for (const auto& e : r.seed_errors) lines << QString::fromStdString(e);
  return lines.join('\n');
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
  baseline_id_ = 0;
  recomputed_.clear();
  endResetModel();
  emit headerDataChanged(Qt::Horizontal, 0, kColumns - 1);
}

void RunsModel::metricsChanged() {
  if (!runs_.empty()) emit dataChanged(index(0, 0), index(rowCount() - 1, kColumns - 1));
}

namespace {
// Equal figures, NaN (not evaluated) equal to NaN.
bool SameFigure(double a, double b) { return std::isnan(a) ? std::isnan(b) : a == b; }
}  // namespace

std::vector<int> RunsModel::recomputeGtPoints(const std::function<void(RunRecord&)>& evaluate, const QTime& at) {
  std::vector<int> changed;
  for (const auto& r : runs_) {
    if (!r->result) continue;  // failed: nothing to evaluate
    const RunMetrics before = r->metrics;
    evaluate(*r);
    if (SameFigure(before.gt_rmse_xy_m, r->metrics.gt_rmse_xy_m) &&
        SameFigure(before.gt_rmse_yaw_deg, r->metrics.gt_rmse_yaw_deg))
      continue;
    changed.push_back(r->id);
    auto it = recomputed_.find(r->id);
    if (it == recomputed_.end()) {
      recomputed_[r->id] = {before.gt_rmse_xy_m, before.gt_rmse_yaw_deg, at};
    } else if (SameFigure(it->second.was_xy_m, r->metrics.gt_rmse_xy_m) &&
               SameFigure(it->second.was_yaw_deg, r->metrics.gt_rmse_yaw_deg)) {
      recomputed_.erase(it);  // undone back to the figures it had
    } else {
      it->second.at = at;
    }
  }
  metricsChanged();
  return changed;
}

bool RunsModel::isGtRecomputed(int row) const {
  const RunRecord* r = runAt(row);
  return r != nullptr && recomputed_.count(r->id) > 0;
}

void RunsModel::acknowledgeGtRecompute(int row) {
  const RunRecord* r = runAt(row);
  if (r == nullptr || recomputed_.erase(r->id) == 0) return;
  emit dataChanged(index(row, kGt), index(row, kGt));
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

bool RunsModel::setBaseline(int id) {
  const RunRecord* r = runAt(rowOfId(id));
  if (id != 0 && (r == nullptr || !r->error.empty())) return false;
  baseline_id_ = id;
  metricsChanged();
  emit headerDataChanged(Qt::Horizontal, 0, kColumns - 1);
  return true;
}

const RunRecord* RunsModel::baseline() const { return baseline_id_ == 0 ? nullptr : runAt(rowOfId(baseline_id_)); }

const RunRecord* RunsModel::referenceOf(int row) const {
  if (const RunRecord* b = baseline()) return b == runAt(row) ? nullptr : b;
  return previousOf(row);
}

int RunsModel::rowCount(const QModelIndex& parent) const {
  return parent.isValid() ? 0 : static_cast<int>(runs_.size());
}
int RunsModel::columnCount(const QModelIndex& parent) const { return parent.isValid() ? 0 : kColumns; }

QVariant RunsModel::IdentityData(const RunRecord& r, int column) {
  switch (column) {
    case kId: return r.id;
    case kPipeline: return QString::fromStdString(r.pipeline);
    case kSet: return QString::fromStdString(r.parameter_set);
    case kSeed: return QString::fromStdString(SeedText(r));
    case kMap: return QString::fromStdString(r.map_revision);
    default: return {};
  }
}

QVariant RunsModel::FailedData(const RunRecord& r, int column, int role) {
  if (role == Qt::DisplayRole) {
    if (QVariant id = IdentityData(r, column); id.isValid()) return id;
    if (column == kAte) return tr("failed");
    if (column == kDiff) return QString::fromStdString(r.error);
    return {};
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

QVariant RunsModel::displayData(const RunRecord& r, const RunRecord* ref, int column) const {
  if (const Metric* m = MetricOf(column)) {
    if (column == kGt && recomputed_.count(r.id) > 0) return Value(r, *m) + QStringLiteral(" ↻");
    if (column == m->value_column) return Value(r, *m);
    if (ref == nullptr) return {};
    return Delta(r.metrics.*m->member * m->scale, ref->metrics.*m->member * m->scale, m->decimals);
  }
  if (QVariant id = IdentityData(r, column); id.isValid()) return id;
  switch (column) {
    case kUpdateMs: return Num(r.metrics.update_median_ms, 2);
    case kWall: return Num(r.metrics.wall_s, 2);
    case kDiff:
      if (ref == nullptr) return baseline_id_ == r.id ? tr("baseline") : QString();
      return QString::fromStdString(ParameterDiff(*ref, r));
    default: return {};
  }
}

QVariant RunsModel::toolTip(const RunRecord& r, const RunRecord* ref, int column) const {
  const bool against_baseline = ref != nullptr && ref->id == baseline_id_;
  if (const Metric* m = MetricOf(column); m && column == m->delta_column && ref) {
    return tr("against %1").arg(RefName(*ref, against_baseline));
  }
  if (column == kDiff && ref) {
    return tr("what differs from %1:\n%2")
        .arg(RefName(*ref, against_baseline), QString::fromStdString(ParameterDiff(*ref, r)).replace(", ", "\n"));
  }
  if (const auto it = recomputed_.find(r.id); column == kGt && it != recomputed_.end()) {
    QString tip = tr("recomputed after a GT point edit at %1; was %2 m")
                      .arg(it->second.at.toString("HH:mm:ss"), Num(it->second.was_xy_m, 3));
    if (!SameFigure(it->second.was_yaw_deg, r.metrics.gt_rmse_yaw_deg)) {
      tip += tr(" (heading %1 deg, now %2 deg)").arg(Num(it->second.was_yaw_deg, 2), Num(r.metrics.gt_rmse_yaw_deg, 2));
    }
    return tip + tr("\nclick to acknowledge");
  }
  if (r.isSeedGroup() && (MetricOf(column) || column == kSeed)) return SeedLines(r);
  QString tip;
  for (const auto& a : r.assignments) tip += QString::fromStdString(a) + "\n";
  return tip.isEmpty() ? tr("all parameters at their defaults") : tip.trimmed();
}

QVariant RunsModel::data(const QModelIndex& index, int role) const {
  if (!index.isValid()) return {};
  const RunRecord& r = *runs_[static_cast<std::size_t>(index.row())];
  if (role == Qt::DecorationRole && index.column() == kPipeline) {
    const auto it = shown_rgb_.find(r.id);
    return it == shown_rgb_.end() ? QVariant() : QVariant(QColor(static_cast<QRgb>(it->second)));
  }
  if (!r.error.empty()) return FailedData(r, index.column(), role);
  const RunRecord* ref = referenceOf(index.row());
  const int column = index.column();
  switch (role) {
    case Qt::DisplayRole: return displayData(r, ref, column);
    case Qt::ToolTipRole: return toolTip(r, ref, column);
    case Qt::FontRole:
      if (r.id == baseline_id_) {
        QFont bold;
        bold.setBold(true);
        return bold;
      }
      return {};
    case Qt::BackgroundRole: return r.id == baseline_id_ ? QVariant(QBrush(QColor(0xfff3c4))) : QVariant();
    case Qt::ForegroundRole: {
      if (column == kGt && recomputed_.count(r.id) > 0) return QBrush(QColor(0xd35400));
      const Metric* m = MetricOf(column);
      if (m == nullptr || column != m->delta_column || ref == nullptr) return {};
      const double now = r.metrics.*m->member * m->scale, before = ref->metrics.*m->member * m->scale;
      if (!std::isfinite(now) || !std::isfinite(before) || Rounded(now - before, m->decimals) == 0.0) return {};
      return QBrush(now < before ? QColor(0x1e8449) : QColor(0xc0392b));  // lower error = better
    }
    case Qt::TextAlignmentRole:
      if (column >= kAte && column < kDiff) return int(Qt::AlignRight | Qt::AlignVCenter);
      return {};
    default: return {};
  }
}

QVariant RunsModel::headerData(int section, Qt::Orientation orientation, int role) const {
  if (orientation != Qt::Horizontal || section < 0 || section >= kColumns)
    return QAbstractTableModel::headerData(section, orientation, role);
  static const char* const kNames[] = {"#",       "pipeline",    "parameters", "seed",   "map",
                                       "ATE [m]", "Δ ATE",       "GT xy [m]",  "Δ GT",   "lost [%]",
                                       "Δ lost",  "update [ms]", "wall [s]",   "differs"};
  const QString against =
      baseline_id_ != 0 ? tr("the baseline #%1").arg(baseline_id_) : tr("the previous run of the same pipeline");
  const Metric* m = MetricOf(section);
  const bool delta = (m && section == m->delta_column) || section == kDiff;
  if (role == Qt::DisplayRole) {
    const QString name = tr(kNames[section]);
    return delta && baseline_id_ != 0 ? tr("%1 vs #%2").arg(name).arg(baseline_id_) : name;
  }
  if (role == Qt::ToolTipRole) {
    if (delta) return tr("against %1 (pin a baseline: right-click a run)").arg(against);
    if (section == kMap) return tr("the map edit the run used: original, edit N (+ mask)");
  }
  return QAbstractTableModel::headerData(section, orientation, role);
}

}  // namespace locstudio
