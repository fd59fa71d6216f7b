// Hostile and odd inputs to the real locstudio-batch binary: every one ends
// in the exit code --help documents and a message naming the file, never in
// an internal error or a silent wrong result.

#include <gtest/gtest.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>
#include <zlib.h>

#include <array>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <string>

#include "tests/testing/test_data.h"

namespace locstudio {
namespace {

using Result = testing::CommandResult;  // output: stdout + stderr

Result Batch(const std::string& args) { return testing::RunCommand(std::string(LOCSTUDIO_BATCH) + " " + args); }

bool Has(const Result& r, const std::string& text) { return r.output.find(text) != std::string::npos; }

std::string Source(const std::string& rel) {
  const char* src = std::getenv("LOCSTUDIO_SOURCE_DIR");
  return std::string(src != nullptr ? src : ".") + "/" + rel;
}

// A 20 x 4 m box with the robot driving along it.
constexpr const char* kBoxWalls =
    "world:\n  resolution: 0.05\n  margin: 1.0\n  walls:\n"
    "    - {points: [[0, 0], [20, 0], [20, 4], [0, 4], [0, 0]]}\n";

std::string BoxScenario(const std::string& extra_scenario, const std::string& waypoints) {
  return "scenario: {name: box, seed: 3, duration: 5" + extra_scenario + "}\n" + kBoxWalls +
         "robot:\n  waypoints: " + waypoints + "\n";
}

// A simulated log (no camera) and a map built from its ground truth.
struct SimulatedBox {
  explicit SimulatedBox(const testing::TempDir& dir, double duration_s = 5.0)
      : scenario(dir.File("box.yaml")), log(dir.File("box")), map(dir.File("box_map.yaml")) {
    testing::WriteText(scenario, BoxScenario(", ground_truth_rate: 50", "[[1, 2], [18, 2]]"));
    const Result s = Batch("simulate " + scenario + " --set camera.enabled=false --set scenario.duration=" +
                           std::to_string(duration_s) + " --out " + log);
    EXPECT_EQ(s.exit_code, 0) << s.output;
    const Result m = Batch("build-map " + log + " --poses gt --out " + map);
    EXPECT_EQ(m.exit_code, 0) << m.output;
  }
  std::string scenario, log, map;
};

TEST(BatchInputsTest, HelpListsEveryExitCodeWithRegression) {
  const Result r = Batch("--help");
  ASSERT_EQ(r.exit_code, 0);
  for (const char* line : {"0  success", "1  input error", "2  usage error", "3  output error", "4  internal error",
                           "5  report --fail-on-regression", "130, 143  stopped by SIGINT or SIGTERM"}) {
    EXPECT_TRUE(Has(r, line)) << line << "\n" << r.output;
  }
}

TEST(BatchInputsTest, DevicesAndFifosWhereAFileIsExpectedAreInputErrors) {
  testing::TempDir dir;
  const std::string fifo = dir.File("pipe");
  ASSERT_EQ(::mkfifo(fifo.c_str(), 0600), 0);
  testing::WriteText(dir.File("sim.yaml"),
                     "name: p\ninput:\n  simulate: /dev/zero\npipelines:\n"
                     "  - {name: lo, pipeline: lidar_odom}\n");
  const std::string cases[] = {
      "simulate /dev/zero --out " + dir.File("o"),
      "report /dev/zero --out " + dir.File("o"),
      "render /dev/zero --out " + dir.File("o.png"),
      "localize " + dir.File("none") + " --pipeline lidar_odom --params /dev/zero --out " + dir.File("o"),
      "evaluate --gt /dev/zero --est /dev/zero --out " + dir.File("o"),
      "evaluate --gt " + fifo + " --est " + fifo + " --config /dev/zero --out " + dir.File("o"),
      "info " + fifo,
      "info /dev/zero",
      "build-map " + fifo + " --poses gt --out " + dir.File("m.yaml"),
      "report " + dir.File("sim.yaml") + " --out " + dir.File("o"),
  };
  for (const auto& args : cases) {
    const auto t0 = std::chrono::steady_clock::now();
    const Result r = Batch(args);
    EXPECT_EQ(r.exit_code, 1) << args << "\n" << r.output;
    EXPECT_TRUE(Has(r, "expected a regular file")) << args << "\n" << r.output;
    EXPECT_FALSE(Has(r, "internal error")) << args;
    EXPECT_LT(std::chrono::steady_clock::now() - t0, std::chrono::seconds(20)) << args << ": read the device?";
  }
}

TEST(BatchInputsTest, ADirectoryWhereAFileIsExpectedIsAnInputErrorNotAnOutputError) {
  testing::TempDir dir;
  SimulatedBox box(dir);
  const std::string d = dir.path().string();
  const std::string cases[] = {
      "simulate " + d + " --out " + dir.File("o"),
      "report " + d + " --out " + dir.File("o"),
      "render " + d + " --out " + dir.File("o.png"),
      "localize " + box.log + " --pipeline amcl --map " + d + " --out " + dir.File("o"),
      "localize " + box.log + " --pipeline lidar_odom --params " + d + " --out " + dir.File("o"),
  };
  for (const auto& args : cases) {
    const Result r = Batch(args);
    EXPECT_EQ(r.exit_code, 1) << args << "\n" << r.output;
    EXPECT_TRUE(Has(r, d + ": is a directory")) << args << "\n" << r.output;
  }
}

TEST(BatchInputsTest, AnUnreadableLogSaysWhyNotUnrecognizedFormat) {
  testing::TempDir dir;
  // A socket-like non-file: the reason, not "unrecognized format".
  const std::string fifo = dir.File("log.clf");
  ASSERT_EQ(::mkfifo(fifo.c_str(), 0600), 0);
  Result r = Batch("info " + fifo);
  EXPECT_EQ(r.exit_code, 1) << r.output;
  EXPECT_TRUE(Has(r, fifo + ": is a FIFO")) << r.output;
  EXPECT_FALSE(Has(r, "unrecognized")) << r.output;
  if (::geteuid() == 0) GTEST_SKIP() << "runs as root, who reads a chmod 000 file; the FIFO above covers the message";
  testing::WriteText(dir.File("locked.log"), "ODOM 0 0 0 0 0 0 0 h 0\n");
  ASSERT_EQ(::chmod(dir.File("locked.log").c_str(), 0), 0);
  r = Batch("info " + dir.File("locked.log"));
  EXPECT_EQ(r.exit_code, 1) << r.output;
  EXPECT_TRUE(Has(r, "Permission denied")) << r.output;
}

TEST(BatchInputsTest, ConfigsOfMegabytesAreRefusedWithTheLimit) {
  testing::TempDir dir;
  std::string big = "evaluate:\n  align: se3\n";
  while (big.size() < (std::size_t{3} << 20)) big += "# padding padding padding padding padding padding padding\n";
  testing::WriteText(dir.File("big.yaml"), big);
  ASSERT_EQ(Batch("example --out " + dir.File("in")).exit_code, 0);
  const std::string pair = " --gt " + dir.File("in/ground_truth.tum") + " --est " + dir.File("in/estimate.tum");
  for (const std::string& args : {"evaluate" + pair + " --config " + dir.File("big.yaml") + " --out " + dir.File("o"),
                                  "simulate " + dir.File("big.yaml") + " --out " + dir.File("o"),
                                  "report " + dir.File("big.yaml") + " --out " + dir.File("o")}) {
    const Result r = Batch(args);
    EXPECT_EQ(r.exit_code, 1) << args << "\n" << r.output;
    EXPECT_TRUE(Has(r, dir.File("big.yaml") + ": larger than 1 MiB")) << r.output;
  }
}

TEST(BatchInputsTest, ASmallGzipThatExpandsToMillionsOfLinesIsRefused) {
  testing::TempDir dir;
  const std::string path = dir.File("bomb.log.gz");
  gzFile gz = gzopen(path.c_str(), "wb9");
  ASSERT_NE(gz, nullptr);
  // A CARMEN log by its first line, then comment lines past the limit.
  ASSERT_GT(gzputs(gz, "ODOM 0 0 0 0 0 0 0 h 0\n"), 0);
  std::string chunk;
  for (int i = 0; i < 100000; ++i) chunk += "#\n";
  for (int i = 0; i < 51; ++i) ASSERT_GT(gzwrite(gz, chunk.data(), static_cast<unsigned>(chunk.size())), 0);
  gzclose(gz);
  ASSERT_LT(std::filesystem::file_size(path), std::uintmax_t{1} << 20);
  for (const std::string& args : {"info " + path, "build-map " + path + " --poses gt --out " + dir.File("m.yaml")}) {
    const Result r = Batch(args);
    EXPECT_EQ(r.exit_code, 1) << args << "\n" << r.output;
    EXPECT_TRUE(Has(r, path + ": larger than 5000000 lines")) << r.output;
  }
}

TEST(BatchInputsTest, TheScenarioSizeCheckRunsAfterTheOverrides) {
  testing::TempDir dir;
  // An hour with the default camera (640 x 480 at 30 Hz) would be too much data ...
  std::string text = BoxScenario("", "[[1, 2], [18, 2]]");
  text.replace(text.find("duration: 5"), 11, "duration: 3600");
  testing::WriteText(dir.File("hour.yaml"), text + "camera: {enabled: true}\n");
  Result r = Batch("simulate " + dir.File("hour.yaml") + " --out " + dir.File("o"));
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_TRUE(Has(r, "12 GB")) << r.output;
  // ... but not once the command line turns the camera off and shortens it.
  r = Batch("simulate " + dir.File("hour.yaml") + " --set camera.enabled=false --set scenario.duration=3 --out " +
            dir.File("o"));
  EXPECT_EQ(r.exit_code, 0) << r.output;
  // And an override that makes a small scenario too large is refused.
  testing::WriteText(dir.File("short.yaml"), BoxScenario("", "[[1, 2], [18, 2]]"));
  r = Batch("simulate " + dir.File("short.yaml") + " --set scenario.duration=3600 --set camera.enabled=true --out " +
            dir.File("o2"));
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_TRUE(Has(r, "12 GB")) << r.output;
}

TEST(BatchInputsTest, AnInitialPoseOutsideTheMapIsAUsageError) {
  testing::TempDir dir;
  SimulatedBox box(dir);
  Result r =
      Batch("localize " + box.log + " --map " + box.map + " --pipeline amcl --init 1e308,0,0 --out " + dir.File("o"));
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_TRUE(Has(r, "outside the map")) << r.output;
  EXPECT_FALSE(std::filesystem::exists(dir.File("o/trajectory.tum")));
  r = Batch("localize " + box.log + " --pipeline lidar_odom --init 1e308,0,0 --out " + dir.File("o"));
  EXPECT_EQ(r.exit_code, 2) << r.output;
  r = Batch("localize " + box.log + " --map " + box.map + " --pipeline amcl --init 5,2,0 --out " + dir.File("ok"));
  EXPECT_EQ(r.exit_code, 0) << r.output;
  // The same in a project.
  testing::WriteText(dir.File("project.yaml"),
                     "name: far\ninput:\n  log: box\nmap:\n  file: box_map.yaml\n"
                     "pipelines:\n  - {name: amcl, pipeline: amcl, init: '1e308,0,0'}\n");
  r = Batch("report " + dir.File("project.yaml") + " --out " + dir.File("report"));
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_TRUE(Has(r, "outside the map")) << r.output;
}

TEST(BatchInputsTest, EvaluationDataProblemsAreInputErrors) {
  testing::TempDir dir;
  testing::WriteText(dir.File("gt.tum"), "0 0 0 0 0 0 0 1\n1 1 0 0 0 0 0 1\n2 2 0 0 0 0 0 1\n");
  testing::WriteText(dir.File("later.tum"), "100 0 0 0 0 0 0 1\n101 1 0 0 0 0 0 1\n");
  testing::WriteText(dir.File("one.tum"), "1 1 0 0 0 0 0 1\n");
  Result r =
      Batch("evaluate --gt " + dir.File("gt.tum") + " --est " + dir.File("later.tum") + " --out " + dir.File("o"));
  EXPECT_EQ(r.exit_code, 1) << r.output;
  EXPECT_TRUE(Has(r, "no pose of the estimate")) << r.output;
  r = Batch("evaluate --gt " + dir.File("gt.tum") + " --est " + dir.File("one.tum") + " --out " + dir.File("o"));
  EXPECT_EQ(r.exit_code, 1) << r.output;
  EXPECT_TRUE(Has(r, "at least 2")) << r.output;
}

TEST(BatchInputsTest, LocalizingAOneScanLogSucceedsWithAWarningAndNoMetrics) {
  testing::TempDir dir;
  testing::WriteText(dir.File("short.yaml"), BoxScenario("", "[[1, 2], [18, 2]]"));
  Result r =
      Batch("simulate " + dir.File("short.yaml") +
            " --set camera.enabled=false --set scenario.duration=0.1 --set lidar.rate=5 " + "--out " + dir.File("log"));
  ASSERT_EQ(r.exit_code, 0) << r.output;
  ASSERT_TRUE(Has(r, "1 laser scans")) << r.output;
  r = Batch("localize " + dir.File("log") + " --pipeline lidar_odom --out " + dir.File("o"));
  EXPECT_EQ(r.exit_code, 0) << r.output;
  EXPECT_TRUE(Has(r, "warning: no metrics.json")) << r.output;
  EXPECT_TRUE(std::filesystem::exists(dir.File("o/trajectory.tum")));
  EXPECT_FALSE(std::filesystem::exists(dir.File("o/metrics.json")));
}

TEST(BatchInputsTest, ConflictingDuplicateStampsInATrajectoryAreRejectedWithBothLines) {
  testing::TempDir dir;
  testing::WriteText(dir.File("est.tum"), "0 0 0 0 0 0 0 1\n1 1 0 0 0 0 0 1\n2 2 0 0 0 0 0 1\n3 3 0 0 0 0 0 1\n");
  testing::WriteText(dir.File("dup.tum"),
                     "# gt\n0 0 0 0 0 0 0 1\n1 1 0 0 0 0 0 1\n1 25 0 0 0 0 0 1\n2 2 0 0 0 0 0 1\n3 3 0 0 0 0 0 1\n");
  Result r =
      Batch("evaluate --gt " + dir.File("dup.tum") + " --est " + dir.File("est.tum") + " --out " + dir.File("o"));
  EXPECT_EQ(r.exit_code, 1) << r.output;
  EXPECT_TRUE(Has(r, dir.File("dup.tum") + ":4: timestamp 1.0 is also on line 3")) << r.output;
  // The same pose twice (or a millimetre apart, as in the TUM benchmark's files) is fine.
  testing::WriteText(dir.File("same.tum"),
                     "0 0 0 0 0 0 0 1\n1 1 0 0 0 0 0 1\n1 1.001 0 0 0 0 0 1\n2 2 0 0 0 0 0 1\n3 3 0 0 0 0 0 1\n");
  r = Batch("evaluate --gt " + dir.File("same.tum") + " --est " + dir.File("est.tum") + " --out " + dir.File("o"));
  EXPECT_EQ(r.exit_code, 0) << r.output;
}

TEST(BatchInputsTest, AWaypointBeyondAWallIsRefusedNamingTheWaypointAndTheWall) {
  testing::TempDir dir;
  testing::WriteText(dir.File("out.yaml"), BoxScenario("", "[[1, 2], [10, 2], [30, 2]]"));
  const Result r = Batch("simulate " + dir.File("out.yaml") + " --set camera.enabled=false --out " + dir.File("o"));
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_TRUE(Has(r, "robot.waypoints[2] (30, 2)")) << r.output;
  EXPECT_TRUE(Has(r, "the wall (20, 0)-(20, 4) at (20, 2)")) << r.output;
}

TEST(BatchInputsTest, EveryShippedPresetPassesTheWallCheck) {
  testing::TempDir dir;
  for (const char* preset :
       {"dynamic-corridor", "static-corridor", "fast-textureless", "long-featureless-corridor", "office-kidnap"}) {
    const Result r = Batch("simulate " + Source(std::string("projects/") + preset + "/scenario.yaml") +
                           " --set camera.enabled=false --set lidar.enabled=false --out " + dir.File(preset));
    EXPECT_EQ(r.exit_code, 0) << preset << ": " << r.output;
  }
}

TEST(BatchInputsTest, OneSeedRuleForTheCommandLineAndTheScenario) {
  testing::TempDir dir;
  testing::WriteText(dir.File("s.yaml"), BoxScenario("", "[[1, 2], [18, 2]]"));
  Result r = Batch("simulate " + dir.File("s.yaml") + " --seed -1 --out " + dir.File("o"));
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_TRUE(Has(r, "--seed")) << r.output;
  std::string text = BoxScenario("", "[[1, 2], [18, 2]]");
  text.replace(text.find("seed: 3"), 7, "seed: -1");
  testing::WriteText(dir.File("neg.yaml"), text);
  r = Batch("simulate " + dir.File("neg.yaml") + " --out " + dir.File("o"));
  EXPECT_NE(r.exit_code, 0) << r.output;
  EXPECT_TRUE(Has(r, "seed")) << r.output;
}

TEST(BatchInputsTest, ContradictoryOrMissingOptionsAreUsageErrors) {
  testing::TempDir dir;
  SimulatedBox box(dir);
  Result r =
      Batch("localize " + box.log + " --map " + box.map + " --map-from-gt --pipeline amcl --out " + dir.File("o"));
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_TRUE(Has(r, "--map and --map-from-gt")) << r.output;
  // A bare PGM does not say its resolution.
  const std::string pgm = std::filesystem::path(box.map).replace_extension(".pgm").string();
  ASSERT_TRUE(std::filesystem::exists(pgm)) << pgm;
  r = Batch("convert " + pgm + " " + dir.File("bare.yaml"));
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_TRUE(Has(r, "--resolution")) << r.output;
  r = Batch("convert " + pgm + " " + dir.File("bare.yaml") + " --resolution 0.05");
  EXPECT_EQ(r.exit_code, 0) << r.output;
  // render writes PNG only, at a real time.
  r = Batch("render " + box.map + " --out " + dir.File("a.jpg"));
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_TRUE(Has(r, ".png")) << r.output;
  EXPECT_FALSE(std::filesystem::exists(dir.File("a.jpg")));
  r = Batch("render " + box.map + " --time nan --out " + dir.File("a.png"));
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_TRUE(Has(r, "--time")) << r.output;
}

TEST(BatchInputsTest, AReportOfAProjectWithoutPipelinesNamesTheFileAndLine) {
  testing::TempDir dir;
  SimulatedBox box(dir);
  testing::WriteText(dir.File("empty.yaml"), "name: empty\ninput:\n  log: box\npipelines: []\n");
  const Result r = Batch("report " + dir.File("empty.yaml") + " --out " + dir.File("report"));
  EXPECT_EQ(r.exit_code, 1) << r.output;
  EXPECT_TRUE(Has(r, dir.File("empty.yaml") + ":4: pipelines")) << r.output;
}

TEST(BatchInputsTest, DenseGroundTruthPointsCostLinearTime) {
  // 10 s of ground truth at 100 Hz, a point every 1 ms: 10 001 points (the
  // bar chart of each point took minutes for this many; quadratic in them).
  testing::TempDir dir;
  SimulatedBox box(dir, 10.0);
  testing::WriteText(dir.File("dense.yaml"),
                     "name: dense\ninput:\n  log: box\nmap:\n  file: box_map.yaml\nground_truth_points:\n"
                     "  every: 0.001\npipelines:\n  - {name: lo, pipeline: lidar_odom}\n");
  const auto t0 = std::chrono::steady_clock::now();
  const Result r = Batch("report " + dir.File("dense.yaml") + " --out " + dir.File("report"));
  const double s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  EXPECT_EQ(r.exit_code, 0) << r.output;
  EXPECT_LT(s, 60.0) << "report with 10 001 ground-truth points";
}

}  // namespace
}  // namespace locstudio
