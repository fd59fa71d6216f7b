// Map accuracy against the simulator's true world (tests/mapping/world_truth.h):
//
//  * the OctoMap built from simulated depth at ground-truth poses
//    (engine/mapping/octomap_builder.h): the share of occupied voxels whose
//    centre lies within one voxel size (the leaf's edge) of a true surface
//    (a wall, the floor or the ceiling) must be >= 95 %, and so must the
//    share within one voxel size of a wall among the voxels off the floor
//    and the ceiling (centre farther than a voxel size from both);
//  * the occupancy grid built from ground-truth poses (BuildGridMap) agrees
//    with the true walls in >= 98 % of its observed (known) cells.
//
// Agreement of a grid cell, with d the distance from the cell's centre to
// the nearest wall segment and r the resolution:
//   occupied agrees when d <= 1.5 r: the wall passes through the cell
//            (d <= r/2 for an axis-aligned wall) or through a neighbouring
//            cell (the one-cell tolerance at wall boundaries: a wall on a
//            cell edge, or range noise, may put the hit one cell off);
//   free     agrees when no wall passes through the cell's interior
//            (d >= r/2; a wall exactly on its edge is a boundary: either)
//            and the centre lies in the world's free space (the
//            simulator's world grid: what the robot's waypoints reach
//            without crossing a wall), or within 1.5 r of a wall (the
//            same one-cell tolerance). So seeing through a wall, or free
//            space drawn beyond it, disagrees.
// Walls of the presets lie on multiples of 0.05 m, which BuildGridMap's
// cells have as their edges, so d = r/2 exactly at the cells beside a wall.
// A short drive of each preset keeps each test under a minute; the camera
// runs at 5 Hz instead of 30 (fewer frames, same images).

#include <gtest/gtest.h>

#include <chrono>
#include <cstdio>
#include <filesystem>

#include "engine/io/format.h"
#include "engine/io/image_io.h"
#include "engine/mapping/grid_mapper.h"
#include "engine/mapping/octomap_builder.h"
#include "engine/render/octomap_scene.h"
#include "engine/render/render_to_image.h"
#include "engine/report/octomap_render.h"
#include "engine/sim/simulator.h"
#include "maps/octomap_voxels.h"
#include "tests/mapping/world_truth.h"

namespace locstudio {
namespace {

using mapping_testing::DistancesToSurfaces;
using mapping_testing::WallDistance2D;

std::filesystem::path SourceDir() {
  if (const char* env = std::getenv("LOCSTUDIO_SOURCE_DIR"); env != nullptr && *env != '\0') return env;
  return LOCSTUDIO_MAPPING_TEST_SOURCE_DIR;
}

Scenario Preset(const std::string& name, double duration_s, bool camera) {
  auto sc = LoadScenarioFile((SourceDir() / "projects" / name / "scenario.yaml").string());
  EXPECT_TRUE(sc.ok()) << name << ": " << sc.status().ToString();
  if (!sc.ok()) return {};
  sc->settings.duration_s = duration_s;
  // A short drive ends before the later kidnaps (and ground truth jumps at each).
  std::erase_if(sc->kidnaps, [&](const KidnapSpec& k) { return k.t_s >= duration_s; });
  sc->camera.enabled = camera;
  sc->camera.rate_hz = 5.0;
  return *sc;
}

struct OctomapFigures {
  std::size_t voxels = 0;
  double near_surface = 0.0;          // share within one voxel size of a wall, the floor or the ceiling
  double near_surface_half = 0.0;     // ... within half a voxel size (the voxel contains an axis-aligned surface)
  double near_wall = 0.0;             // share within one voxel size of a wall
  std::size_t mid_height = 0;         // voxels off the floor and the ceiling (centre more than a voxel size away)
  double mid_height_near_wall = 0.0;  // share of those within one voxel size of a wall
  double seconds = 0.0;
};

OctomapFigures CheckOctomap(const SimulationResult& sim, const Scenario& sc, const OctomapResult& built) {
  auto voxels = ReadOctomapVoxels(built.bt);
  EXPECT_TRUE(voxels.ok()) << voxels.status().ToString();
  OctomapFigures f;
  if (!voxels.ok()) return f;
  std::size_t near = 0, near_half = 0, wall = 0, mid_wall = 0;
  for (const OctomapVoxel& v : voxels->occupied) {
    const auto d = DistancesToSurfaces(v.center, sim.walls, sc.camera.wall_height_m);
    near += d.Min() <= v.size_m;
    near_half += d.Min() <= 0.5 * v.size_m + 1e-9;
    wall += d.wall <= v.size_m;
    if (d.floor > v.size_m && d.ceiling > v.size_m) {
      ++f.mid_height;
      mid_wall += d.wall <= v.size_m;
    }
  }
  f.mid_height_near_wall = static_cast<double>(mid_wall) / std::max<double>(1.0, static_cast<double>(f.mid_height));
  f.voxels = voxels->occupied.size();
  const double n = std::max<double>(1.0, static_cast<double>(f.voxels));
  f.near_surface = static_cast<double>(near) / n;
  f.near_surface_half = static_cast<double>(near_half) / n;
  f.near_wall = static_cast<double>(wall) / n;
  return f;
}

struct OctomapRun {
  SimulationResult sim;
  Scenario scenario;
  OctomapResult built;
  OctomapFigures figures;
};

// The trajectory moved by `offset` in the map frame (a map built at wrong poses).
Trajectory Shifted(const Trajectory& t, const Eigen::Vector3d& offset) {
  Trajectory out;
  for (const StampedPose& p : t) out.Add(p.stamp, Pose3(p.pose.rotation(), p.pose.translation() + offset));
  return out;
}

OctomapRun BuildAndCheckOctomap(const std::string& preset, double duration_s) {
  OctomapRun run;
  run.scenario = Preset(preset, duration_s, /*camera=*/true);
  auto sim = Simulate(run.scenario);
  EXPECT_TRUE(sim.ok()) << preset << ": " << sim.status().ToString();
  if (!sim.ok()) return run;
  run.sim = std::move(*sim);
  const Trajectory gt = GroundTruthTrajectory(run.sim.log);
  auto log = InMemoryLogSource(std::make_shared<const SensorLog>(run.sim.log));
  OctomapConfig config;
  config.source = "frames";
  const auto start = std::chrono::steady_clock::now();
  auto built = BuildOctomap(*log, gt, config);
  const std::chrono::duration<double> took = std::chrono::steady_clock::now() - start;
  EXPECT_TRUE(built.ok()) << preset << ": " << built.status().ToString();
  if (!built.ok()) return run;
  run.built = std::move(*built);
  run.figures = CheckOctomap(run.sim, run.scenario, run.built);
  run.figures.seconds = took.count();
  std::printf(
      "%s OctoMap (%.1f s drive, %zu depth images, %zu points inserted): %zu occupied voxels at %.2f m; "
      "within one voxel of a surface %.2f %%, within half a voxel %.2f %%, within one voxel of a wall "
      "%.2f %% (of the %zu off the floor and ceiling: %.2f %%); built in %.2f s\n",
      preset.c_str(), duration_s, run.built.images, run.built.points_inserted, run.figures.voxels,
      run.built.resolution_m, 100.0 * run.figures.near_surface, 100.0 * run.figures.near_surface_half,
      100.0 * run.figures.near_wall, run.figures.mid_height, 100.0 * run.figures.mid_height_near_wall,
      run.figures.seconds);
  return run;
}

// The check can fail: the same drive mapped at poses 0.15 m off (3 voxels,
// sideways in the corridors) puts most wall voxels off the walls.
void ExpectShiftedPosesFail(const OctomapRun& run) {
  auto log = InMemoryLogSource(std::make_shared<const SensorLog>(run.sim.log));
  OctomapConfig config;
  config.source = "frames";
  config.frame_stride = 4;
  auto built = BuildOctomap(*log, Shifted(GroundTruthTrajectory(run.sim.log), {0.0, 0.15, 0.0}), config);
  ASSERT_TRUE(built.ok()) << built.status().ToString();
  const OctomapFigures f = CheckOctomap(run.sim, run.scenario, *built);
  std::printf("  at poses 0.15 m off: within one voxel of a surface %.2f %%, of a wall %.2f %%\n",
              100.0 * f.near_surface, 100.0 * f.near_wall);
  EXPECT_LT(f.near_surface, 0.95);
}

TEST(MapAccuracyTest, OctomapOfStaticCorridorLiesOnTheWorldsSurfaces) {
  const OctomapRun run = BuildAndCheckOctomap("static-corridor", 12.0);
  EXPECT_GT(run.figures.voxels, 5000u);
  EXPECT_GE(run.figures.near_surface, 0.95);
  EXPECT_GT(run.figures.near_wall, 0.3);  // the walls are seen, not only floor and ceiling
  EXPECT_GE(run.figures.mid_height_near_wall, 0.95);
  ExpectShiftedPosesFail(run);
}

TEST(MapAccuracyTest, OctomapOfFastTexturelessLiesOnTheWorldsSurfaces) {
  const OctomapRun run = BuildAndCheckOctomap("fast-textureless", 12.0);
  EXPECT_GT(run.figures.voxels, 5000u);
  EXPECT_GE(run.figures.near_surface, 0.95);
  EXPECT_GT(run.figures.near_wall, 0.3);
  EXPECT_GE(run.figures.mid_height_near_wall, 0.95);
}

// The OctoMap as the 3-D voxel layer shows it, rendered offscreen to a PNG
// (left in the render output folder for a human to look at): voxels drawn.
TEST(MapAccuracyTest, OctomapRendersInTheVoxelLayer) {
  const OctomapRun run = BuildAndCheckOctomap("office-kidnap", 10.0);
  ASSERT_FALSE(run.built.bt.empty());
  EXPECT_GE(run.figures.near_surface, 0.95);
  EXPECT_GE(run.figures.mid_height_near_wall, 0.95);
  HybridMap map;
  map.grids.emplace(kLocalizationGrid, run.sim.world_grid);
  map.octomap_bt = run.built.bt;
  // The ceiling (2.5 m) is found and left out, to see into the rooms; the walls stay.
  auto voxels = ReadOctomapVoxels(run.built.bt);
  ASSERT_TRUE(voxels.ok());
  const std::optional<double> ceiling = CeilingHeight(*voxels);
  ASSERT_TRUE(ceiling.has_value());
  EXPECT_NEAR(*ceiling, run.scenario.camera.wall_height_m, 0.05);
  OctomapViewOptions view;
  view.hide_ceiling = true;
  auto scene = OctomapScene(map, "office-kidnap: OctoMap (10 s drive)", view);
  ASSERT_TRUE(scene.ok()) << scene.status().ToString();
  EXPECT_GT(scene->voxels.size(), 1000u);
  float top = 0.0f;
  for (const auto& v : scene->voxels) top = std::max(top, v.center.z());
  EXPECT_LT(top, 2.45f);
  EXPECT_GT(top, 2.2f);
  // The report's render of the same map.
  auto render = RenderOctomapImage(map, "office-kidnap: OctoMap (10 s drive)", 960, 640);
  ASSERT_TRUE(render.ok()) << render.status().ToString();
  ASSERT_TRUE(render->has_value());
  std::printf("caption: %s\n", (*render)->caption.c_str());
  EXPECT_NE((*render)->caption.find(std::to_string(voxels->occupied.size()) + " occupied voxels"), std::string::npos);
  EXPECT_NE((*render)->caption.find("ceiling at 2.5"), std::string::npos) << (*render)->caption;
  const Image* image = &(*render)->image;
  const char* out_env = std::getenv("LOCSTUDIO_RENDER_OUT");
  const std::filesystem::path dir = out_env != nullptr && *out_env != '\0'
                                        ? std::filesystem::path(out_env)
                                        : std::filesystem::temp_directory_path() / "locstudio_render_test";
  std::filesystem::create_directories(dir);
  const std::string png = (dir / "octomap_office_kidnap.png").string();
  ASSERT_TRUE(WritePng(png, *image).ok());
  std::printf("rendered %s\n", png.c_str());
  // Voxels are coloured by height (blue .. red): count strongly coloured pixels.
  std::size_t coloured = 0;
  for (std::size_t i = 0; i + 2 < image->data.size(); i += 3) {
    const int r = image->data[i], g = image->data[i + 1], b = image->data[i + 2];
    coloured += std::max({r, g, b}) - std::min({r, g, b}) > 80;
  }
  EXPECT_GT(coloured, static_cast<std::size_t>(image->width) * image->height / 100);
  // No OctoMap, or garbled bytes: an error, not a scene.
  map.octomap_bt.reset();
  EXPECT_FALSE(OctomapScene(map, "").ok());
  auto none = RenderOctomapImage(map, "", 64, 64);
  ASSERT_TRUE(none.ok());
  EXPECT_FALSE(none->has_value());
  map.octomap_bt = std::string("# Octomap OcTree binary file\nid OcTree\nsize 9\nres 0.05\ndata\n\x03");
  EXPECT_FALSE(OctomapScene(map, "").ok());
  EXPECT_FALSE(RenderOctomapImage(map, "", 64, 64).ok());
}

struct GridFigures {
  std::size_t known = 0, occupied = 0, free = 0;
  double agreement = 0.0;
  double occupied_agreement = 0.0;
  double free_agreement = 0.0;
};

GridFigures CheckGrid(const std::string& preset, double duration_s, const Eigen::Vector3d& pose_offset) {
  GridFigures f;
  const Scenario sc = Preset(preset, duration_s, /*camera=*/false);
  auto sim = Simulate(sc);
  EXPECT_TRUE(sim.ok()) << preset << ": " << sim.status().ToString();
  if (!sim.ok()) return f;
  const Trajectory gt = Shifted(GroundTruthTrajectory(sim->log), pose_offset);
  auto built = BuildGridMap(sim->log, gt, GridMapperConfig{});
  EXPECT_TRUE(built.ok()) << preset << ": " << built.status().ToString();
  if (!built.ok()) return f;
  const OccupancyGrid& g = built->grid;
  const double r = g.resolution();
  std::size_t occ_ok = 0, free_ok = 0, occ_strict = 0;
  for (int iy = 0; iy < g.height(); ++iy) {
    for (int ix = 0; ix < g.width(); ++ix) {
      const int v = g.At(ix, iy);
      if (v < 0) continue;
      const double d = WallDistance2D(g.CellCenter(ix, iy), sim->walls);
      if (v >= 100) {
        ++f.occupied;
        occ_ok += d <= 1.5 * r;
        occ_strict += d <= 0.5 * r + 1e-9;  // the wall on the cell itself, no tolerance
      } else {
        ++f.free;
        const auto truth = sim->world_grid.WorldToCell(g.CellCenter(ix, iy));
        const bool in_free_space = truth && sim->world_grid.At(truth->x(), truth->y()) == 0;
        free_ok += d >= 0.5 * r - 1e-9 && (in_free_space || d <= 1.5 * r);
      }
    }
  }
  f.known = f.occupied + f.free;
  f.agreement = static_cast<double>(occ_ok + free_ok) / std::max<double>(1.0, static_cast<double>(f.known));
  f.occupied_agreement = static_cast<double>(occ_ok) / std::max<double>(1.0, static_cast<double>(f.occupied));
  f.free_agreement = static_cast<double>(free_ok) / std::max<double>(1.0, static_cast<double>(f.free));
  std::printf(
      "%s grid from ground truth%s (%.0f s drive, %zu scans): %zu known cells (%zu occupied, %zu free) at "
      "%.2f m; agreement %.3f %% (occupied %.2f %%, free %.3f %%; occupied with the wall on the cell itself %.2f %%)\n",
      preset.c_str(), pose_offset.isZero() ? "" : " 0.1 m off", duration_s, built->scans_used, f.known, f.occupied,
      f.free, r, 100.0 * f.agreement, 100.0 * f.occupied_agreement, 100.0 * f.free_agreement,
      100.0 * static_cast<double>(occ_strict) / std::max<double>(1.0, static_cast<double>(f.occupied)));
  return f;
}

TEST(MapAccuracyTest, GridFromGroundTruthAgreesWithTheWorld) {
  // office-kidnap: up to its first kidnap (30 s), as ground truth jumps there.
  for (const auto& [preset, duration] : std::vector<std::pair<std::string, double>>{
           {"static-corridor", 60.0}, {"fast-textureless", 60.0}, {"office-kidnap", 29.0}}) {
    const GridFigures f = CheckGrid(preset, duration, Eigen::Vector3d::Zero());
    EXPECT_GT(f.known, 10000u) << preset;
    EXPECT_GT(f.occupied, 500u) << preset;
    EXPECT_GE(f.agreement, 0.98) << preset;
    EXPECT_GE(f.occupied_agreement, 0.9) << preset;
  }
  // The check can fail: poses 0.1 m (2 cells) off diagonally put the walls off by more than the tolerance.
  const GridFigures off = CheckGrid("fast-textureless", 60.0, {0.1, 0.1, 0.0});
  EXPECT_LT(off.agreement, 0.98);
}

}  // namespace
}  // namespace locstudio
