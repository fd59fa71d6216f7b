// camera_covers: the frames of a covered lens are black with no valid
// depth, the others as rendered; the list is read from the scenario YAML
// and checked. And `base:`, a scenario made from another one (the kidnap
// variants of the presets).

#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <fstream>

#include "engine/sim/scenario.h"
#include "engine/sim/simulator.h"
#include "tests/sim/sim_test_util.h"

namespace locstudio {
namespace {

Scenario Room() {
  Scenario sc = sim_testing::RoomScenario(10, 6);
  sc.settings.duration_s = 1.0;
  sc.waypoints = {{1, 1, 0, 0}, {8, 4, 0, 0}};
  sc.camera.enabled = true;
  sc.camera.rate_hz = 10;
  sc.camera.width = 160;
  sc.camera.height = 120;
  sc.camera.fx = sc.camera.fy = 130;
  return sc;
}

bool Black(const RgbdFrame& f) {
  const Image& rgb = **f.Rgb();
  const Image& depth = **f.Depth();
  return std::all_of(rgb.data.begin(), rgb.data.end(), [](std::uint8_t v) { return v == 4; }) &&
         std::all_of(depth.data.begin(), depth.data.end(), [](std::uint8_t v) { return v == 0; });
}

TEST(CameraCoverTest, FramesInsideACoverAreBlackWithoutDepth) {
  Scenario sc = Room();
  sc.camera_covers = {{0.3, 0.25}};  // frames at 0.3 and 0.5 s
  ASSERT_TRUE(sc.Validate().ok());
  auto r = Simulate(sc);
  ASSERT_TRUE(r.ok()) << r.status().ToString();
  const auto frames = r->log.All<RgbdFrame>();
  ASSERT_EQ(frames.size(), 11u);
  for (std::size_t i = 0; i < frames.size(); ++i) {
    const double t = StampToSeconds(frames[i]->stamp - frames[0]->stamp);
    const bool covered = t >= 0.3 - 1e-9 && t < 0.55;
    EXPECT_EQ(Black(*frames[i]), covered) << "frame at " << t << " s";
    EXPECT_EQ((*frames[i]->Rgb())->width, 160);
  }
}

TEST(CameraCoverTest, ReadFromTheScenarioAndChecked) {
  const char* text =
      "scenario: {name: c, seed: 1, duration: 10}\n"
      "world: {walls: [{box: [0, 0, 6, 4]}]}\n"
      "robot: {waypoints: [[1, 1], [5, 3]]}\n"
      "camera_covers: [{t: 2, duration: 1.5}, {t: 7, duration: 0.5}]\n";
  auto sc = ParseScenarioYaml(text, "c.yaml");
  ASSERT_TRUE(sc.ok()) << sc.status().ToString();
  ASSERT_EQ(sc->camera_covers.size(), 2u);
  EXPECT_DOUBLE_EQ(sc->camera_covers[0].duration_s, 1.5);
  EXPECT_DOUBLE_EQ(sc->camera_covers[1].t_s, 7.0);
  auto missing = ParseScenarioYaml(std::string(text) + "  - {t: 8}\n", "c.yaml");
  EXPECT_FALSE(missing.ok());
  Scenario bad = *sc;
  bad.camera_covers[1].duration_s = 0.0;
  EXPECT_FALSE(bad.Validate().ok());
}

TEST(ScenarioBaseTest, ADerivedScenarioOverridesKeysAndReplacesLists) {
  const auto dir = std::filesystem::temp_directory_path() / "locstudio_scenario_base_test";
  std::filesystem::create_directories(dir / "sub");
  std::ofstream(dir / "base.yaml") << "scenario: {name: b, seed: 3, duration: 20}\n"
                                      "world: {walls: [{box: [0, 0, 6, 4]}]}\n"
                                      "robot: {speed: 0.5, waypoints: [[1, 1], [5, 3]]}\n"
                                      "kidnaps: [{t: 5, pose: [2, 2, 0]}]\n";
  std::ofstream(dir / "sub" / "kidnap.yaml") << "base: ../base.yaml\n"
                                                "scenario: {duration: 30}\n"
                                                "kidnaps: [{t: 10, pose: [4, 2, 1]}, {t: 20, pose: [1, 3, 0]}]\n"
                                                "camera_covers: [{t: 9, duration: 2}]\n";
  auto sc = LoadScenarioFile((dir / "sub" / "kidnap.yaml").string());
  ASSERT_TRUE(sc.ok()) << sc.status().ToString();
  EXPECT_EQ(sc->settings.name, "b");              // from the base
  EXPECT_DOUBLE_EQ(sc->settings.duration_s, 30);  // overridden
  EXPECT_EQ(sc->settings.seed, 3);
  EXPECT_EQ(sc->walls.size(), 4u);  // the base's box
  EXPECT_EQ(sc->waypoints.size(), 2u);
  ASSERT_EQ(sc->kidnaps.size(), 2u);  // replaced, not appended
  EXPECT_DOUBLE_EQ(sc->kidnaps[0].t_s, 10);
  EXPECT_EQ(sc->camera_covers.size(), 1u);
  EXPECT_TRUE(sc->Validate().ok());
  std::ofstream(dir / "loop.yaml") << "base: loop.yaml\n";
  EXPECT_FALSE(LoadScenarioFile((dir / "loop.yaml").string()).ok());
  std::filesystem::remove_all(dir);
}

// The kidnap variants of the presets load from their bases, carry their
// kidnaps (and covers), and put the robot down in free space of the world.
TEST(ScenarioBaseTest, TheKidnapPresetsLoad) {
  const std::vector<std::pair<std::string, std::size_t>> variants = {{"static-corridor-kidnap", 3},
                                                                     {"static-corridor-kidnap-covered", 3},
                                                                     {"dynamic-corridor-kidnap", 3},
                                                                     {"dynamic-corridor-kidnap-covered", 3},
                                                                     {"long-featureless-corridor-kidnap", 2},
                                                                     {"long-featureless-corridor-kidnap-covered", 2},
                                                                     {"office-kidnap-covered", 3}};
  for (const auto& [name, kidnaps] : variants) {
    auto sc = LoadScenarioFile((sim_testing::PresetDir(name) / "scenario.yaml").string());
    ASSERT_TRUE(sc.ok()) << name << ": " << sc.status().ToString();
    EXPECT_TRUE(sc->Validate().ok()) << name << ": " << sc->Validate().ToString();
    EXPECT_EQ(sc->kidnaps.size(), kidnaps) << name;
    EXPECT_EQ(!sc->camera_covers.empty(), name.find("covered") != std::string::npos) << name;
    auto world = BuildWorld(*sc);
    ASSERT_TRUE(world.ok()) << name;
    for (const KidnapSpec& k : sc->kidnaps) {
      const auto cell = world->grid().WorldToCell(k.pose.translation());
      ASSERT_TRUE(cell.has_value()) << name;
      EXPECT_LT(world->grid().At(cell->x(), cell->y()), 50) << name << ": kidnap at t " << k.t_s << " into an obstacle";
    }
  }
}

}  // namespace
}  // namespace locstudio
