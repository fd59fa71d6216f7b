// The map-change layer (engine/mapping/map_change.h) on the dynamic-corridor
// preset (VACF paper, Sec. 4.1: "whether the door is open or closed, changes
// in static obstacles, and dynamic objects"): over the whole simulated log,
// at the ground truth's poses, against the map the robot is given (the
// building before its changes), every wall the scenario marks `change` —
// the doors closed and opened, the carts moved — has changed cells of its
// kind on it (added: appeared, removed: vanished), and the 20 people
// walking the corridors leave few changed cells anywhere else.

#include <gtest/gtest.h>

#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <string>
#include <vector>

#include "engine/io/format.h"
#include "engine/mapping/map_change.h"
#include "engine/sim/simulator.h"

namespace locstudio {
namespace {

// Distance from p to the segment ab.
double SegmentDistance(const Eigen::Vector2d& p, const Eigen::Vector2d& a, const Eigen::Vector2d& b) {
  const Eigen::Vector2d ab = b - a;
  const double t = ab.squaredNorm() > 0.0 ? std::clamp((p - a).dot(ab) / ab.squaredNorm(), 0.0, 1.0) : 0.0;
  return (a + t * ab - p).norm();
}

TEST(MapChangePresetTest, DynamicCorridorDoorsAndCartsAreFoundAndPeopleAreNot) {
  auto scenario = LoadScenarioFile(
      (std::filesystem::path(LOCSTUDIO_PROJECT_TEST_SOURCE_DIR) / "projects/dynamic-corridor/scenario.yaml").string());
  ASSERT_TRUE(scenario.ok()) << scenario.status().ToString();
  scenario->settings.duration_s = 125.0;  // as the project runs it: both corridors
  scenario->camera.enabled = false;
  const auto sim = Simulate(*scenario);
  ASSERT_TRUE(sim.ok()) << sim.status().ToString();
  const auto change =
      DetectMapChanges(*StreamOf(sim->log), sim->world_grid, GroundTruthTrajectory(sim->log), MapChangeConfig{});
  ASSERT_TRUE(change.ok()) << change.status().ToString();

  // Changed walls, grouped: a box is four segments of one change.
  constexpr double kNear = 0.2;  // m from the changed wall
  std::vector<bool> claimed(change->cells.size(), false);
  int changed_walls = 0;
  for (const WallSegment& w : scenario->walls) {
    if (w.change == WallChange::kNone) continue;
    ++changed_walls;
    const MapChangeKind kind = w.change == WallChange::kAdded ? MapChangeKind::kAppeared : MapChangeKind::kVanished;
    for (std::size_t i = 0; i < change->cells.size(); ++i) {
      if (change->cells[i].kind == kind && SegmentDistance(change->CellCenter(change->cells[i]), w.a, w.b) <= kNear) {
        claimed[i] = true;
      }
    }
  }
  ASSERT_GT(changed_walls, 0);
  // Each change has its cells: a door's segment, and a cart's box (its four
  // sides, in order in the list; the side away from the robot stays hidden).
  int box_cells = 0, box_sides = 0;
  for (const WallSegment& w : scenario->walls) {
    if (w.change == WallChange::kNone) continue;
    const MapChangeKind kind = w.change == WallChange::kAdded ? MapChangeKind::kAppeared : MapChangeKind::kVanished;
    int near = 0;
    for (const MapChangeCell& c : change->cells) {
      near += c.kind == kind && SegmentDistance(change->CellCenter(c), w.a, w.b) <= kNear ? 1 : 0;
    }
    std::printf("%s (%.2f, %.2f)-(%.2f, %.2f): %d cells\n", w.change == WallChange::kAdded ? "added" : "removed",
                w.a.x(), w.a.y(), w.b.x(), w.b.y(), near);
    const std::string where = std::string(w.change == WallChange::kAdded ? "added" : "removed") + " wall at (" +
                              std::to_string(w.a.x()) + ", " + std::to_string(w.a.y()) + ")";
    if ((w.b - w.a).norm() >= 0.99) {  // a door
      EXPECT_GE(near, 5) << where;
      continue;
    }
    box_cells += near;
    if (++box_sides == 4) {
      EXPECT_GE(box_cells, 15) << "the cart whose last side is the " << where;
      box_cells = box_sides = 0;
    }
  }
  EXPECT_EQ(box_sides, 0);
  int stray = 0;
  for (std::size_t i = 0; i < claimed.size(); ++i) stray += claimed[i] ? 0 : 1;
  std::printf("changed cells %zu (appeared %zu, vanished %zu), %d away from the scenario's changes, %zu scans\n",
              change->cells.size(), change->appeared, change->vanished, stray, change->scans);
  EXPECT_LE(stray, static_cast<int>(change->cells.size() / 10)) << "people or noise flagged as changes";
}

}  // namespace
}  // namespace locstudio
