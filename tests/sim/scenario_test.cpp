#include "engine/sim/scenario.h"

#include <gtest/gtest.h>

#include <cmath>

#include "engine/core/config_io.h"
#include "tests/sim/sim_test_util.h"
#include "tests/testing/mutations.h"
#include "tests/testing/test_data.h"

namespace locstudio {
namespace {

const char* kValid = R"(scenario:
  name: demo
  seed: 7
  duration: 30
world:
  resolution: 0.1
  appearance: plain
  walls:
    - [0, 0, 10, 0]
    - {points: [[10, 0], [10, 4], [0, 4]], appearance: textured}
    - {points: [[0, 4], [0, 0]]}
    - {box: [4, 1.5, 5, 2.5]}
  regions:
    - {box: [0, 0, 5, 4], appearance: textured}
robot:
  speed: 0.9
  turn: in_place
  waypoints:
    - [1, 1]
    - {x: 8, y: 1, speed: 1.5}
    - {x: 8, y: 3, pause: 2}
people:
  - {count: 2, motion: random_walk, spawn_box: [6, 0.5, 9, 3.5], speed: 1.0, radius: 0.2}
  - {count: 1, motion: path, path: [[1, 3], [9, 3]], lateral_spread: 0.2}
kidnaps:
  - {t: 10, pose: [2, 3, 1.5]}
  - {t: 20, pose: [7, 1, 0], resume: 1}
lidar:
  rate: 20
  beams: 360
  fov: 6.283185307179586
odometry:
  alpha3: 0.01
imu:
  rate: 200
)";

TEST(ScenarioTest, ReadsEverySectionAndList) {
  auto sc = ParseScenarioYaml(kValid, "s.yaml");
  ASSERT_TRUE(sc.ok()) << sc.status().ToString();
  EXPECT_EQ(sc->settings.name, "demo");
  EXPECT_EQ(sc->settings.seed, 7);
  EXPECT_EQ(sc->world.resolution_m, 0.1);
  // 1 segment + a 3-point polyline (2) + 2-point polyline (1) + a box (4).
  ASSERT_EQ(sc->walls.size(), 8u);
  EXPECT_EQ(sc->walls[1].a, Eigen::Vector2d(10, 0));
  EXPECT_EQ(sc->walls[2].b, Eigen::Vector2d(0, 4));
  EXPECT_EQ(sc->walls[1].appearance, "textured");
  EXPECT_EQ(sc->walls[0].appearance, "");              // resolved later from regions / world default
  EXPECT_EQ(sc->walls[7].b, Eigen::Vector2d(4, 1.5));  // the box closes
  ASSERT_EQ(sc->regions.size(), 1u);
  ASSERT_EQ(sc->waypoints.size(), 3u);
  EXPECT_EQ(sc->waypoints[1].speed_mps, 1.5);
  EXPECT_EQ(sc->waypoints[2].pause_s, 2.0);
  EXPECT_EQ(sc->robot.turn, "in_place");
  ASSERT_EQ(sc->people.size(), 2u);
  EXPECT_TRUE(sc->people[0].has_spawn_box);
  EXPECT_EQ(sc->people[1].path.size(), 2u);
  EXPECT_EQ(sc->PeopleCount(), 3);
  ASSERT_EQ(sc->kidnaps.size(), 2u);
  EXPECT_EQ(sc->kidnaps[1].resume, 1);
  EXPECT_EQ(sc->kidnaps[0].resume, -1);
  EXPECT_EQ(sc->kidnaps[0].pose.yaw(), 1.5);
  EXPECT_EQ(sc->lidar.beams, 360);
  EXPECT_EQ(sc->odometry.alpha3, 0.01);
  EXPECT_EQ(sc->imu.rate_hz, 200.0);
}

Status ErrorOf(const std::string& text) {
  auto sc = ParseScenarioYaml(text, "bad.yaml");
  return sc.ok() ? Status::Ok() : sc.status();
}

// The size guards run on the scenario as it will be simulated (after overrides).
Status SizeErrorOf(const std::string& text) {
  auto sc = ParseScenarioYaml(text, "big.yaml");
  return sc.ok() ? sc->Validate() : sc.status();
}

TEST(ScenarioTest, UnknownKeyIsAnErrorNamingKeyFileAndLine) {
  std::string text = kValid;
  text.replace(text.find("  speed: 0.9"), 12, "  sped: 0.9");
  Status s = ErrorOf(text);
  ASSERT_FALSE(s.ok());
  EXPECT_NE(s.message().find("bad.yaml:16"), std::string::npos) << s.message();
  EXPECT_NE(s.message().find("robot.sped"), std::string::npos) << s.message();

  // Inside a nested list item.
  text = kValid;
  text.replace(text.find("lateral_spread"), 14, "lateral_sprd");
  s = ErrorOf(text);
  EXPECT_NE(s.message().find("bad.yaml:24"), std::string::npos) << s.message();
  EXPECT_NE(s.message().find("people[1].lateral_sprd"), std::string::npos) << s.message();

  text = kValid;
  text.replace(text.find("{t: 10,"), 7, "{time: 10,");
  s = ErrorOf(text);
  EXPECT_NE(s.message().find("bad.yaml:26"), std::string::npos) << s.message();
  EXPECT_NE(s.message().find("kidnaps[0].time"), std::string::npos) << s.message();

  s = ErrorOf(std::string(kValid) + "sonar:\n  rate: 30\n");
  EXPECT_NE(s.message().find("bad.yaml:36"), std::string::npos) << s.message();
  EXPECT_NE(s.message().find("unknown section 'sonar'"), std::string::npos) << s.message();

  s = ErrorOf(std::string(kValid) + "camera:\n  rate: 30\n  zoom: 2\n");
  EXPECT_NE(s.message().find("bad.yaml:38"), std::string::npos) << s.message();
  EXPECT_NE(s.message().find("camera.zoom"), std::string::npos) << s.message();

  s = ErrorOf(std::string(kValid) + "odometry:\n  alpha1: 0.1\n");
  EXPECT_NE(s.message().find("duplicate key"), std::string::npos) << s.message();
}

TEST(ScenarioTest, BadValuesAreErrorsNamingTheField) {
  struct Case {
    const char* from;
    const char* to;
    const char* expect;
  };
  const Case cases[] = {
      {"  beams: 360", "  beams: many", "lidar.beams"},
      {"  beams: 360", "  beams: 1e12", "lidar.beams"},
      {"  rate: 20", "  rate: -3", "lidar.rate"},
      {"  duration: 30", "  duration: nan", "scenario.duration"},
      {"  turn: in_place", "  turn: sideways", "robot.turn"},
      {"{x: 8, y: 1, speed: 1.5}", "{x: 8, y: 1, speed: 99}", "waypoints[1].speed"},
      {"{x: 8, y: 3, pause: 2}", "{x: 8, pause: 2}", "needs x and y"},
      {"[0, 0, 10, 0]", "[0, 0, 10]", "walls[0]"},
      {"{box: [4, 1.5, 5, 2.5]}", "{box: [5, 1.5, 4, 2.5]}", "min < max"},
      {"count: 2,", "count: 100000,", "people[0].count"},
      {"radius: 0.2", "radius: 0", "people[0].radius"},
      {"motion: random_walk", "motion: fly", "people[0].motion"},
      {"{t: 20, pose: [7, 1, 0], resume: 1}", "{t: 5, pose: [7, 1, 0]}", "kidnaps[1].t"},
      {"resume: 1", "resume: 7", "kidnaps[1].resume"},
      {"{t: 10, pose: [2, 3, 1.5]}", "{t: 10, pose: [2, 3]}", "kidnaps[0].pose"},
      {"  alpha3: 0.01", "  alpha3: [1, 2]", "odometry.alpha3"},
      {"  appearance: plain", "  appearance: shiny", "world.appearance"},
  };
  for (const Case& c : cases) {
    std::string text = kValid;
    const auto at = text.find(c.from);
    ASSERT_NE(at, std::string::npos) << c.from;
    text.replace(at, std::strlen(c.from), c.to);
    const Status s = ErrorOf(text);
    ASSERT_FALSE(s.ok()) << c.to;
    EXPECT_NE(s.message().find("bad.yaml"), std::string::npos) << s.message();
    EXPECT_NE(s.message().find(c.expect), std::string::npos) << c.to << " -> " << s.message();
  }
}

TEST(ScenarioTest, WorldNeedsWallsOrAMapAndSizesAreCapped) {
  EXPECT_NE(ErrorOf("robot: {waypoints: [[0, 0]]}\n").message().find("either a map or a list of walls"),
            std::string::npos);
  EXPECT_NE(
      ErrorOf("world: {map: m.yaml, walls: [[0, 0, 1, 0]]}\nrobot: {waypoints: [[0, 0]]}\n").message().find("not both"),
      std::string::npos);
  EXPECT_NE(ErrorOf("world: {walls: [[0, 0, 1, 0]]}\n").message().find("robot.waypoints"), std::string::npos);
  // 86400 s of 20000-beam scans at 200 Hz would be 3.5e11 floats.
  const std::string base =
      "scenario: {duration: 86400}\nworld: {walls: [[0, 0, 1, 0]]}\nrobot: {waypoints: [[0, 0]]}\n";
  Status s = SizeErrorOf(base + "lidar: {rate: 200, beams: 20000}\n");
  EXPECT_NE(s.message().find("range readings"), std::string::npos) << s.message();
  s = SizeErrorOf(base + "imu: {rate: 2000}\n");
  EXPECT_NE(s.message().find("sensor events"), std::string::npos) << s.message();
  EXPECT_TRUE(SizeErrorOf(base + "lidar: {enabled: false}\nimu: {rate: 100}\n").ok());
}

TEST(ScenarioTest, MapPathIsResolvedAgainstTheScenarioFile) {
  testing::TempDir dir;
  testing::WriteText(dir.File("s.yaml"), "world: {map: maps/m.yaml}\nrobot: {waypoints: [[0, 0]]}\n");
  auto sc = LoadScenarioFile(dir.File("s.yaml"));
  ASSERT_TRUE(sc.ok()) << sc.status().ToString();
  EXPECT_EQ(sc->world.map, (dir.path() / "maps" / "m.yaml").string());
  EXPECT_FALSE(LoadScenarioFile(dir.File("missing.yaml")).ok());
}

TEST(ScenarioTest, FlatSectionsAreConfigViewsForOverridesAndSaving) {
  auto sc = ParseScenarioYaml(kValid, "s.yaml");
  ASSERT_TRUE(sc.ok());
  std::vector<ConfigView> views = sc->Views();
  ASSERT_TRUE(ApplyOverride("lidar.range_sigma=0.05", views).ok());
  EXPECT_EQ(sc->lidar.range_sigma_m, 0.05);
  EXPECT_FALSE(ApplyOverride("lidar.range_sigma=-1", views).ok());
  const std::string yaml = ConfigToYaml(views, false);
  EXPECT_NE(yaml.find("range_sigma: 0.05"), std::string::npos) << yaml;
}

// Every number an accepted scenario holds is finite, and it passes its own checks.
void ExpectFiniteAndValid(Scenario& sc, const std::string& what) {
  EXPECT_TRUE(sc.Validate().ok()) << what << ": " << sc.Validate().message();
  for (const ConfigView& v : sc.Views()) EXPECT_TRUE(v.CheckRanges().ok()) << what << ": " << v.CheckRanges().message();
  const auto finite = [](const Eigen::Vector2d& p) { return p.allFinite(); };
  for (const auto& w : sc.walls) EXPECT_TRUE(finite(w.a) && finite(w.b)) << what;
  for (const auto& r : sc.regions) EXPECT_TRUE(finite(r.min) && finite(r.max)) << what;
  for (const auto& w : sc.waypoints) {
    EXPECT_TRUE(std::isfinite(w.x_m) && std::isfinite(w.y_m) && std::isfinite(w.speed_mps) && std::isfinite(w.pause_s))
        << what;
  }
  for (const auto& g : sc.people) {
    for (const auto& p : g.path) EXPECT_TRUE(finite(p)) << what;
    EXPECT_TRUE(finite(g.spawn_min) && finite(g.spawn_max) && finite(g.start) && std::isfinite(g.speed_mps) &&
                std::isfinite(g.radius_m))
        << what;
  }
  for (const auto& k : sc.kidnaps) {
    EXPECT_TRUE(std::isfinite(k.t_s) && std::isfinite(k.pose.x()) && std::isfinite(k.pose.y()) &&
                std::isfinite(k.pose.yaw()))
        << what;
  }
}

TEST(ScenarioTest, MutatedFilesGiveAValueOrAnErrorNamingTheFile) {
  int variants = 0, errors = 0;
  for (std::uint64_t seed = 11; seed <= 13; ++seed) {
    for (const auto& m : testing::Mutate(kValid, seed)) {
      auto sc = ParseScenarioYaml(m.text, "mut.yaml");
      ++variants;
      if (sc.ok()) {
        ExpectFiniteAndValid(*sc, m.name);
        continue;
      }
      ++errors;
      EXPECT_EQ(sc.status().message().rfind("mut.yaml", 0), 0u) << m.name << ": " << sc.status().message();
    }
  }
  EXPECT_GT(errors, variants / 4);  // the mutations do reach the checks
  EXPECT_LT(errors, variants);      // and harmless ones are accepted
}

TEST(ScenarioTest, EveryPresetLoads) {
  for (const auto& name : sim_testing::PresetNames()) {
    auto sc = LoadScenarioFile((sim_testing::PresetDir(name) / "scenario.yaml").string());
    EXPECT_TRUE(sc.ok()) << name << ": " << sc.status().ToString();
    if (sc.ok()) {
      EXPECT_EQ(sc->settings.name, name);
    }
  }
}

}  // namespace
}  // namespace locstudio
