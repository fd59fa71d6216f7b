#pragma once
// RecoveryStore: autosaved edits (the map, its mask and the ground-truth
// points) of the open project in a recovery folder, so a crash or a killed
// session loses at most one autosave interval. Each file is written
// atomically; `info.ini` names the project and the time.

#include <string>
#include <vector>

#include <QDateTime>
#include <QString>

#include "engine/core/status.h"
#include "engine/sensors/sensor_types.h"
#include "maps/occupancy_grid.h"

namespace locstudio {

struct RecoveredEdits {
  QString project_path;
  QDateTime saved_at;
  OccupancyGrid map;
  OccupancyGrid mask;
  bool has_mask = false;
  std::vector<GroundTruthPoint> gt_points;
};

class RecoveryStore {
 public:
  explicit RecoveryStore(QString dir);  // empty: the per-user app data folder
  const QString& dir() const { return dir_; }

  bool exists() const;
  Status save(const QString& project_path, const OccupancyGrid& map, const OccupancyGrid& mask,
              const std::vector<GroundTruthPoint>& points) const;
  Expected<RecoveredEdits> load() const;
  void clear() const;

 private:
  QString dir_;
};

}  // namespace locstudio
