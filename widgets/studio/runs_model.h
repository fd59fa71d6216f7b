#pragma once
// RunsModel: every finished run (pipeline, parameter set, seed, metrics)
// with the change of each metric against the previous run of the same
// pipeline, coloured green when better (lower) and red when worse; a failed
// run is a row too, in red, with its error.

#include <cstdint>
#include <map>
#include <memory>
#include <vector>

#include <QAbstractTableModel>

namespace locstudio {

struct RunRecord;

class RunsModel : public QAbstractTableModel {
  Q_OBJECT

 public:
  enum Column { kId, kPipeline, kSet, kSeed, kAte, kAteDelta, kGt, kGtDelta, kUpdateMs, kWall, kColumns };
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

  int rowCount(const QModelIndex& parent = {}) const override;
  int columnCount(const QModelIndex& parent = {}) const override;
  QVariant data(const QModelIndex& index, int role) const override;
  QVariant headerData(int section, Qt::Orientation orientation, int role) const override;

 private:
  // A failed run's row: its pipeline, set and seed, "failed" and the error.
  static QVariant FailedData(const RunRecord& r, int column, int role);
  std::vector<std::shared_ptr<RunRecord>> runs_;
  std::map<int, std::uint32_t> shown_rgb_;
};

}  // namespace locstudio
