#pragma once
// RunsModel: every finished run (pipeline, parameter set, seed, the map
// edit it used, metrics) with the change of each metric against its
// reference run: the pinned baseline when the user pinned one (any run),
// else the previous run of the same pipeline; a Δ is green when better
// (lower) and red when worse, and the last column says which parameters
// differ from the reference's. A run over several seeds is one row with
// mean ± std (its tooltip lists the seeds); a failed run is a row too, in
// red, with its error.

#include <cstdint>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include <QAbstractTableModel>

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
};

}  // namespace locstudio
