#pragma once
// Registry of localization pipelines by name ("mcl", "amcl", "emcl2",
// "lidar_odom", ...). A factory owns the pipeline's configuration structs:
// Parameters() exposes them as ConfigViews (for YAML files, --set
// overrides, the GUI panel and defaults.yaml); Create() validates them and
// builds a Localizer on a map.
//
// No global registry: callers build one with MakeDefaultRegistry() and pass
// it where it is needed.

#include <cstdint>
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "engine/core/config.h"
#include "engine/pipeline/localizer.h"
#include "maps/occupancy_grid.h"

namespace locstudio {

class LocalizerFactory {
 public:
  virtual ~LocalizerFactory() = default;
  // Views onto this factory's config instances, editable in place.
  virtual std::vector<ConfigView> Parameters() = 0;
  // The checks Create makes on the parameters (ranges and the cross-field
  // ones, e.g. amcl.min_particles <= max_particles), without building: for
  // the studio's panel, which flags an inconsistent set before a run.
  virtual Status Validate() const { return Status::Ok(); }
  // Validates the parameters and builds the localizer. `map` may be null for
  // localizers that need none (LiDAR odometry). `seed` seeds the run's Rng.
  virtual Expected<std::unique_ptr<Localizer>> Create(std::shared_ptr<const OccupancyGrid> map, std::uint64_t seed) = 0;
};

struct LocalizerEntry {
  std::string name;
  std::string description;
  bool needs_map = true;
  std::function<std::unique_ptr<LocalizerFactory>()> make_factory;
  bool needs_camera = false;  // consumes the log's RGB-D frames
  // Retrieves from the hybrid map's keyframe library (Localizer::SetHybridMap):
  // a run without a hybrid map that has keyframes is refused.
  bool needs_keyframes = false;
};

class LocalizerRegistry {
 public:
  void Add(LocalizerEntry entry);
  const LocalizerEntry* Find(const std::string& name) const;
  std::vector<std::string> Names() const;
  // A fresh factory with default parameters; error naming the known pipelines.
  Expected<std::unique_ptr<LocalizerFactory>> MakeFactory(const std::string& name) const;

 private:
  std::vector<LocalizerEntry> entries_;
};

}  // namespace locstudio
