#pragma once
// RunsModel: every finished run (pipeline, parameter set, seed, the map
// edit it used, metrics) with the change of each metric against its
// reference run: the pinned baseline when the user pinned one (any run),
// else the previous run of the same pipeline; a Δ is green when better
// (lower) and red when worse, and the last column says which parameters
// differ from the reference's. A run over several seeds is one row with
// mean ± std (its tooltip lists the seeds); a failed run is a row too, in
// red, with its error.
//
// GT-point edits re-evaluate finished runs (recomputeGtPoints), and a run
// whose point figures changed says so until the user acknowledges it: its
// GT xy cell reads "0.412 ↻", in orange, with the tooltip "recomputed after
// a GT point edit at HH:MM:SS; was 0.362 m" (the figure it finished with, or
// last acknowledged). A click on the cell acknowledges it (RunsView); an
// edit undone back to that figure clears it; a new run starts without one,
// being evaluated at the points as they are.

#include <cstdint>
#include <functional>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include <QAbstractTableModel>
#include <QTime>

namespace locstudio {

struct RunRecord;

class RunsModel : public QAbstractTableModel {
  Q_OBJECT

 public:
  enum Column {
    kId,
    kPipeline,
    kSet,
    kSeed,
    kMap,
    kAte,
    kAteDelta,
    kGt,
    kGtDelta,
    kLost,
    kLostDelta,
    kUpdateMs,
    kWall,
    kDiff,
    kColumns
  };
  explicit RunsModel(QObject* parent = nullptr);
  ~RunsModel() override;

  void addRun(std::shared_ptr<RunRecord> run);
  void clear();
  void metricsChanged();  // after GT points changed the records' metrics
  // Re-evaluates every finished run with `evaluate` (UpdateGtPointMetrics
  // at the edited points) and marks those whose GT-point RMSE (xy or
  // heading) changed, at `at`; returns their ids, in table order.
  std::vector<int> recomputeGtPoints(const std::function<void(RunRecord&)>& evaluate, const QTime& at);
  bool isGtRecomputed(int row) const;
  void acknowledgeGtRecompute(int row);  // clears the row's marker
  // The colours (0xRRGGBB) of the runs on display, by run id: a swatch
  // beside their pipeline, as in the map view and the plots.
  void setShownColors(std::map<int, std::uint32_t> rgb_by_id);
  const std::vector<std::shared_ptr<RunRecord>>& runs() const { return runs_; }
  RunRecord* runAt(int row) const;
  int rowOfId(int id) const;
  // The run before `row` with the same pipeline, or null.
  const RunRecord* previousOf(int row) const;
  // Pins run `id` as the baseline every Δ and diff is against (0: none,
  // back to the previous run of each pipeline). A failed run is no baseline.
  bool setBaseline(int id);
  int baselineId() const { return baseline_id_; }
  const RunRecord* baseline() const;
  // What row `row` is compared with: the baseline (null for the baseline
  // itself), or without one the previous run of its pipeline.
  const RunRecord* referenceOf(int row) const;

  int rowCount(const QModelIndex& parent = {}) const override;
  int columnCount(const QModelIndex& parent = {}) const override;
  QVariant data(const QModelIndex& index, int role) const override;
  QVariant headerData(int section, Qt::Orientation orientation, int role) const override;

 private:
  // The columns that name a run (id, pipeline, set, seed, map); invalid for the others.
  static QVariant IdentityData(const RunRecord& r, int column);
  // A failed run's row: its pipeline, set and seed, "failed" and the error.
  static QVariant FailedData(const RunRecord& r, int column, int role);
  QVariant displayData(const RunRecord& r, const RunRecord* ref, int column) const;
  QVariant toolTip(const RunRecord& r, const RunRecord* ref, int column) const;
  std::vector<std::shared_ptr<RunRecord>> runs_;
  std::map<int, std::uint32_t> shown_rgb_;
  int baseline_id_ = 0;
  // A run's GT-point figures before the edits not yet acknowledged, and the last edit's time.
  struct GtRecompute {
    double was_xy_m = 0.0;
    double was_yaw_deg = 0.0;
    QTime at;
  };
  std::map<int, GtRecompute> recomputed_;  // by run id
};

}  // namespace locstudio
