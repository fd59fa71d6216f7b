#pragma once
// The .lsmap file: a HybridMap (maps/hybrid_map.h) as one SQLite database.
// Tables, columns and blob layouts are in docs/formats.md (".lsmap"); in
// short: meta (format, schema_version, writer_version, created_utc),
// provenance (one row), grids (one row per named grid, cells as a blob),
// mask (zero or one grid row), keyframes (one row each; images as PNG
// blobs, GIST, keypoints, descriptors and points as little-endian blobs),
// gt_points, regions, octomap (zero or one row). Every row carries a CRC-32
// of its values, so damage inside a row is an error, not a different map.
//
// Saving is atomic: WriteLsmap writes `<path>.tmp.<pid>` beside `path` in one
// transaction (flock-ed while it is written), fsyncs it, renames it over
// `path` and fsyncs the folder. A save that is killed leaves the previous
// file intact and never a partial file under `path`; its temporary is
// ignored by readers and removed by the next save into that folder
// (RemoveStaleStaging, engine/core/published_output.h), as for every file
// WriteFileAtomic writes.
//
// Reading never trusts the file: a missing, empty, truncated, garbled,
// non-SQLite or newer-schema file, a missing table or column, a blob of the
// wrong size or a row whose CRC differs is an error Status whose message
// starts with the path ("map.lsmap: keyframe 12: gist blob is 100 bytes,
// expected 3840").

#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

#include "engine/core/progress.h"
#include "engine/core/status.h"
#include "maps/hybrid_map.h"

namespace locstudio {

// The schema this program writes and the only one it reads.
inline constexpr int kLsmapSchemaVersion = 1;
// SQLite's application_id of an .lsmap file: "LSMP".
inline constexpr std::uint32_t kLsmapApplicationId = 0x4C534D50;

// What ReadLsmapInfo reads: counts and provenance, no images or features.
struct LsmapInfo {
  struct Grid {
    std::string name;
    int width = 0;
    int height = 0;
    double resolution_m = 0.0;
  };
  int schema_version = 0;
  std::string writer_version;  // locstudio version that wrote the file
  std::string created_utc;     // "2026-12-24T03:50:00Z"
  std::vector<Grid> grids;     // in name order
  std::size_t keyframes = 0;
  std::size_t keypoints = 0;        // over all keyframes
  std::size_t keypoint_points = 0;  // keypoints with a 3-D point
  std::size_t image_bytes = 0;      // RGB and depth PNG bytes over all keyframes
  std::size_t gt_points = 0;
  std::size_t regions = 0;
  bool has_mask = false;
  bool has_octomap = false;
  std::size_t octomap_bytes = 0;
  // The OctoMap's occupied leaves and leaf size (maps/octomap_voxels.h), or
  // why its bytes do not read as an OctoMap (the counts then stay 0).
  std::size_t octomap_voxels = 0;
  double octomap_resolution_m = 0.0;
  std::string octomap_problem;
  MapProvenance provenance;
};

// Validates `map` (HybridMap::Validate) and saves it atomically. `progress`
// sees the fraction of keyframes written, then "committing", "syncing" and
// "publishing" (the kill tests stop a save at each).
Status WriteLsmap(const std::string& path, const HybridMap& map, const ProgressFn& progress = {});

// The whole map, after SQLite's quick_check of every page and each row's CRC.
Expected<HybridMap> ReadLsmap(const std::string& path);

// Counts and provenance without reading images, features or cells (and
// without the page check: a damaged keyframe row shows only in ReadLsmap).
Expected<LsmapInfo> ReadLsmapInfo(const std::string& path);

}  // namespace locstudio
