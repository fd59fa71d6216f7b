// locstudio-batch report and render as a user runs them, with no display
// (DISPLAY unset, no Xvfb, no QT_QPA_PLATFORM): the plots' QApplication and
// the OSMesa map renders must both work headless.

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>
#include <sys/wait.h>

#include <array>
#include <cstdio>
#include <filesystem>
#include <fstream>

#include "engine/core/file_util.h"
#include "tests/testing/test_data.h"

namespace locstudio {
namespace {

namespace fs = std::filesystem;

using Result = testing::CommandResult;

Result Headless(const std::string& args) {
  return testing::RunCommand("env -u DISPLAY -u WAYLAND_DISPLAY -u QT_QPA_PLATFORM " + std::string(LOCSTUDIO_BATCH) +
                             " " + args);
}

std::string SmallProject(const testing::TempDir& dir, int particles) {
  const std::string path = dir.File("project_" + std::to_string(particles) + ".yaml");
  const std::string scenario = std::string(LOCSTUDIO_SOURCE_ROOT) + "/projects/static-corridor/scenario.yaml";
  testing::WriteText(path, "name: cli\ninput:\n  simulate: " + scenario +
                               "\n  set: [scenario.duration=6, lidar.beams=90, camera.enabled=false]\n"
                               "map: {build: ground_truth}\nground_truth_points: {every: 2}\n"
                               "report: {map_width: 400, map_height: 240, plot_width: 320, plot_height: 200}\n"
                               "pipelines:\n  - {name: amcl, pipeline: amcl, params: {amcl: {max_particles: " +
                               std::to_string(particles) + ", min_particles: 50}}}\n");
  return path;
}

// Width and height from a PNG's IHDR chunk.
std::pair<int, int> PngSize(const std::string& path) {
  auto bytes = ReadFileToString(path);
  if (!bytes.ok() || bytes->size() < 24) return {0, 0};
  auto be32 = [&](std::size_t i) {
    return (static_cast<unsigned char>((*bytes)[i]) << 24) | (static_cast<unsigned char>((*bytes)[i + 1]) << 16) |
           (static_cast<unsigned char>((*bytes)[i + 2]) << 8) | static_cast<unsigned char>((*bytes)[i + 3]);
  };
  return {be32(16), be32(20)};
}

TEST(ReportCliTest, ReportRunsWithoutADisplayAndPrintsWhereTheReportIs) {
  testing::TempDir dir;
  const std::string out = dir.File("report");
  const auto r = Headless("report " + SmallProject(dir, 200) + " --out " + out);
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_NE(r.output.find("report: " + out + "/index.html"), std::string::npos) << r.output;
  EXPECT_TRUE(fs::exists(out + "/index.html"));
  EXPECT_TRUE(fs::exists(out + "/plots/ate_over_time.png"));
  EXPECT_EQ(PngSize(out + "/map.png"), std::make_pair(400, 240));
  EXPECT_EQ(PngSize(out + "/plots/ate_cdf.png"), std::make_pair(320, 200));
  // Again with --reuse: nothing runs.
  const auto again = Headless("report " + SmallProject(dir, 200) + " --out " + out + " --reuse");
  ASSERT_EQ(again.exit_code, 0) << again.output;
  EXPECT_NE(again.output.find("0 pipeline run(s), 1 reused"), std::string::npos) << again.output;
}

TEST(ReportCliTest, SeedsTakesListsAndRangesAndRefusesAnythingElse) {
  testing::TempDir dir;
  const std::string project = SmallProject(dir, 100);
  const auto r = Headless("report " + project + " --out " + dir.File("r") + " --seeds 2,4-5");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  const auto metrics = nlohmann::json::parse(ReadFileToString(dir.File("r/metrics.json")).value());
  EXPECT_EQ(metrics.at("seed_table").at("seeds"), nlohmann::json({2, 4, 5}));
  EXPECT_TRUE(fs::exists(dir.File("r/seeds.md")));
  for (const char* bad : {"x", "3-1", "-2", "1,,2", "4-"}) {
    const auto e = Headless("report " + project + " --out " + dir.File("bad") + " --seeds=" + bad);
    EXPECT_EQ(e.exit_code, 2) << bad << ": " << e.output;
    EXPECT_NE(e.output.find("--seeds: expected"), std::string::npos) << e.output;
  }
  EXPECT_FALSE(fs::exists(dir.File("bad")));
}

TEST(ReportCliTest, FailOnRegressionIsTheOnlyWayACompareFails) {
  testing::TempDir dir;
  const std::string old_dir = dir.File("old"), new_dir = dir.File("new");
  ASSERT_EQ(Headless("report " + SmallProject(dir, 400) + " --out " + old_dir).exit_code, 0);
  // Fewer particles change the metrics; without the flag the exit code stays 0.
  const auto plain = Headless("report " + SmallProject(dir, 60) + " --out " + new_dir + " --compare " + old_dir);
  ASSERT_EQ(plain.exit_code, 0) << plain.output;
  EXPECT_TRUE(fs::exists(new_dir + "/compare.json"));
  const auto json = nlohmann::json::parse(ReadFileToString(new_dir + "/compare.json").value());
  bool any_worse = false;
  for (const auto& d : json["diffs"]) any_worse = any_worse || (d["accuracy"].get<bool>() && d["verdict"] == "worse");
  const auto strict = Headless("report " + SmallProject(dir, 60) + " --out " + new_dir + " --compare " + old_dir +
                               " --fail-on-regression 0");
  EXPECT_EQ(strict.exit_code, any_worse ? 5 : 0) << strict.output;
  // Against itself nothing is worse.
  const auto same = Headless("report " + SmallProject(dir, 400) + " --out " + dir.File("same") + " --compare " +
                             old_dir + " --fail-on-regression 0");
  EXPECT_EQ(same.exit_code, 0) << same.output;
  EXPECT_EQ(Headless("report " + SmallProject(dir, 400) + " --out " + old_dir + " --fail-on-regression 5").exit_code,
            2);
}

// A regression made on purpose: the same project started 1.5 m off the true
// start pose. Its ATE is worse whatever the filter does afterwards, so
// --fail-on-regression must exit with 5 (and --help must say what 5 means).
TEST(ReportCliTest, ARegressionMadeOnPurposeExitsWithFive) {
  testing::TempDir dir;
  const std::string good = SmallProject(dir, 300);
  auto text = ReadFileToString(good);
  ASSERT_TRUE(text.ok());
  std::string off = *text;
  const std::string entry = "{name: amcl, pipeline: amcl, ";
  ASSERT_NE(off.find(entry), std::string::npos);
  off.replace(off.find(entry), entry.size(), entry + "init: [3.0, 1.2, 0.0], ");  // the start is (1.5, 1.2)
  const std::string bad = dir.File("off.yaml");
  testing::WriteText(bad, off);
  ASSERT_EQ(Headless("report " + good + " --out " + dir.File("good")).exit_code, 0);
  const auto r = Headless("report " + bad + " --out " + dir.File("bad") + " --compare " + dir.File("good") +
                          " --fail-on-regression 10");
  EXPECT_EQ(r.exit_code, 5) << r.output;
  EXPECT_NE(r.output.find("worse: amcl"), std::string::npos) << r.output;
  const auto help = Headless("--help");
  EXPECT_NE(help.output.find("5  report --fail-on-regression"), std::string::npos) << help.output;
}

// A parameter set the studio saved beside the project, applied with
// --param-set: the run uses its values and seeds, the manifest names it, and
// an unknown set is an error naming the sets there are.
TEST(ReportCliTest, ParamSetRunsTheProjectWithAStudioSet) {
  testing::TempDir dir;
  const std::string project = SmallProject(dir, 300);
  testing::WriteText(dir.File("param_sets.yaml"),
                     "schema_version: 1\nsets:\n  - name: few\n    seed: 9\n    params:\n"
                     "      amcl: {amcl.max_particles: 80, amcl.min_particles: 40}\n");
  const auto r = Headless("report " + project + " --param-set few --out " + dir.File("few"));
  ASSERT_EQ(r.exit_code, 0) << r.output;
  const auto manifest = nlohmann::json::parse(ReadFileToString(dir.File("few/manifest.json")).value());
  EXPECT_EQ(manifest["param_set"], "few");
  EXPECT_EQ(manifest["pipelines"][0]["seed"], 9);
  EXPECT_NE(manifest["pipelines"][0]["params"].get<std::string>().find("max_particles: 80"), std::string::npos);
  const auto unknown = Headless("report " + project + " --param-set many --out " + dir.File("many"));
  EXPECT_EQ(unknown.exit_code, 1) << unknown.output;
  EXPECT_NE(unknown.output.find("no parameter set 'many'"), std::string::npos) << unknown.output;
  EXPECT_NE(unknown.output.find("'few'"), std::string::npos) << unknown.output;
}

TEST(ReportCliTest, RenderAMapAndAProjectToPng) {
  testing::TempDir dir;
  const std::string map = std::string(LOCSTUDIO_SOURCE_ROOT) + "/projects/office-kidnap/map.yaml";
  const auto r = Headless("render " + map + " --out " + dir.File("map.png") + " --size 320x200");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_EQ(PngSize(dir.File("map.png")), std::make_pair(320, 200));
  const auto p = Headless("render " + SmallProject(dir, 200) + " --out " + dir.File("project.png") +
                          " --size 480x320 --layers grid,trajectories,gt_points,particles,scan,people --time 3");
  ASSERT_EQ(p.exit_code, 0) << p.output;
  EXPECT_EQ(PngSize(dir.File("project.png")), std::make_pair(480, 320));
  const auto v3 = Headless("render " + map + " --out " + dir.File("map3d.png") + " --size 320x200 --view 3d");
  EXPECT_EQ(v3.exit_code, 0) << v3.output;
  EXPECT_EQ(Headless("render " + map + " --out " + dir.File("x.png") + " --layers grid,walls").exit_code, 2);
  EXPECT_EQ(Headless("render " + map + " --out " + dir.File("x.png") + " --size 10").exit_code, 2);
  EXPECT_NE(Headless("render " + dir.File("missing.yaml") + " --out " + dir.File("x.png")).exit_code, 0);
}

}  // namespace
}  // namespace locstudio
