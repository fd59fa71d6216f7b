#pragma once
// A small simulated project for the report tests: the static corridor cut
// to 8 s with a coarse scanner, AMCL with few particles and LiDAR odometry.

#include <filesystem>
#include <string>

#include "tests/testing/test_data.h"

namespace locstudio::testing {

inline std::string SmallProjectYaml(int amcl_particles = 300) {
  const std::string scenario =
      (std::filesystem::path(LOCSTUDIO_REPORT_TEST_SOURCE_DIR) / "projects/static-corridor/scenario.yaml").string();
  return "schema_version: 1\nname: small\ninput:\n  simulate: " + scenario +
         "\n  set: [scenario.duration=8, lidar.beams=120, camera.enabled=false]\n"
         "map: {build: ground_truth}\n"
         "ground_truth_points: {every: 2}\n"
         "report: {title: Small corridor, map_width: 640, map_height: 320, plot_width: 480, plot_height: 240}\n"
         "pipelines:\n"
         "  - {name: amcl, pipeline: amcl, seed: 3, params: {amcl: {max_particles: " +
         std::to_string(amcl_particles) +
         ", min_particles: 100}}}\n"
         "  - {name: odom, pipeline: lidar_odom}\n";
}

}  // namespace locstudio::testing
