// Drives the real locstudio-batch binary as a user would.

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>
#include <sys/wait.h>

#include <array>
#include <cstdio>
#include <cstdlib>
#include <fstream>

#include "engine/core/config_io.h"
#include "engine/eval/evaluation.h"
#include "engine/io/carmen_log.h"
#include "engine/io/format.h"
#include "engine/io/trajectory_io.h"
#include "engine/sim/synthetic_run.h"
#include "engine/mapping/grid_mapper.h"
#include "engine/mapping/octomap_builder.h"
#include "engine/mapping/slam/slam_config.h"
#include "engine/pipeline/default_registry.h"
#include "engine/pipeline/lost_track.h"
#include "engine/vision/keyframe_builder.h"
#include "tests/testing/test_data.h"

namespace locstudio {
namespace {

using RunResult = testing::CommandResult;  // output: stdout + stderr

RunResult RunBatch(const std::string& args) { return testing::RunCommand(std::string(LOCSTUDIO_BATCH) + " " + args); }

nlohmann::json ReadJson(const std::string& path) {
  std::ifstream in(path);
  return nlohmann::json::parse(in);
}

TEST(BatchCliTest, HelpDocumentsExitCodes) {
  const auto r = RunBatch("--help");
  EXPECT_EQ(r.exit_code, 0);
  EXPECT_NE(r.output.find("Exit codes"), std::string::npos);
  for (const char* sub : {"evaluate", "info", "convert", "defaults", "example"}) {
    EXPECT_NE(r.output.find(sub), std::string::npos) << sub;
  }
}

TEST(BatchCliTest, ExampleThenEvaluateWritesMetricsAndTables) {
  testing::TempDir dir;
  const std::string in = dir.File("in"), out = dir.File("report");
  ASSERT_EQ(RunBatch("example --out " + in).exit_code, 0);
  const auto r = RunBatch("evaluate --gt " + in + "/ground_truth.tum --est " + in + "/estimate.tum --gt-points " + in +
                          "/gt_points.csv --align se2 --out " + out);
  ASSERT_EQ(r.exit_code, 0) << r.output;
  for (const char* f : {"metrics.json", "metrics.md", "metrics.csv", "metrics.tex", "ate_errors.csv", "rpe_errors.csv",
                        "gt_points.csv", "evaluate.yaml"}) {
    EXPECT_TRUE(std::filesystem::exists(out + "/" + f)) << f;
  }
  const auto j = ReadJson(out + "/metrics.json");
  // The example estimate drifts and is corrected every 10 s: errors are
  // centimetres to decimetres, never zero and never metres.
  const double ate = j["ate"]["rmse_m"].get<double>();
  EXPECT_GT(ate, 0.005);
  EXPECT_LT(ate, 1.0);
  EXPECT_EQ(j["ate"]["pairs"].get<int>(), 1201);
  EXPECT_EQ(j["gt_points"]["matched"].get<int>(), 8);
  // The same numbers as the library computes directly.
  SyntheticRunConfig config;
  const SyntheticRun run = MakeSyntheticRun(config);
  EvaluationConfig ec;
  ec.align = "se2";
  const auto direct = Evaluate(run.ground_truth, run.estimate, ec, &run.gt_points);
  ASSERT_TRUE(direct.ok());
  EXPECT_NEAR(direct->ate.translation_m.rmse, ate, 1e-6);
}

TEST(BatchCliTest, EvaluateMatchesTumReferenceOnRealData) {
  LS_REQUIRE_DATA("tum/groundtruth/rgbd_dataset_freiburg1_xyz-groundtruth.txt");
  testing::TempDir dir;
  const auto gt = testing::DataPath("tum/groundtruth/rgbd_dataset_freiburg1_xyz-groundtruth.txt").string();
  const auto est = testing::DataPath("tum/estimates/freiburg1_xyz-rgbdslam.txt").string();
  const auto r = RunBatch("evaluate --gt " + gt + " --est " + est + " --delta 1 --delta-unit s --out " + dir.File("o"));
  ASSERT_EQ(r.exit_code, 0) << r.output;
  const auto j = ReadJson(dir.File("o/metrics.json"));
  EXPECT_EQ(j["ate"]["pairs"].get<int>(), 786);
  EXPECT_NEAR(j["ate"]["rmse_m"].get<double>(), 0.013473, 1e-5);
  EXPECT_EQ(j["rpe"]["pairs"].get<int>(), 753);
}

TEST(BatchCliTest, InfoDescribesARealLogAndMap) {
  LS_REQUIRE_DATA("carmen/intel-corrected.log.gz");
  const auto log = RunBatch("info --json " + testing::DataPath("carmen/intel-corrected.log.gz").string());
  ASSERT_EQ(log.exit_code, 0) << log.output;
  const auto j = nlohmann::json::parse(log.output);
  EXPECT_EQ(j["format"], "carmen");
  EXPECT_EQ(j["log"]["messages"]["laser_scan"].get<int>(), 910);
  EXPECT_EQ(j["log"]["lasers"]["front"]["beams"].get<int>(), 180);
  const auto map = RunBatch("info --json " + testing::DataPath("maps/nav2_sim/warehouse.yaml").string());
  ASSERT_EQ(map.exit_code, 0) << map.output;
  const auto m = nlohmann::json::parse(map.output);
  EXPECT_DOUBLE_EQ(m["map"]["resolution_m"].get<double>(), 0.03);
  EXPECT_DOUBLE_EQ(m["map"]["origin"][0].get<double>(), -15.1);
  EXPECT_GT(m["map"]["cells"]["free"].get<int>(), 0);
  const auto text = RunBatch("info " + testing::DataPath("carmen/aces-corrected.log.gz").string());
  EXPECT_NE(text.output.find("laser_scan: 440"), std::string::npos) << text.output;
}

TEST(BatchCliTest, ConvertRoundTripsLogsTrajectoriesAndMaps) {
  testing::TempDir dir;
  ASSERT_EQ(RunBatch("example --out " + dir.File("in")).exit_code, 0);
  ASSERT_EQ(RunBatch("convert " + dir.File("in/estimate.tum") + " " + dir.File("e.kitti")).exit_code, 0);
  ASSERT_EQ(RunBatch("convert " + dir.File("e.kitti") + " " + dir.File("back.tum") + " --from kitti").exit_code, 0);
  const auto a = ReadTumTrajectory(dir.File("in/estimate.tum"));
  const auto b = ReadTumTrajectory(dir.File("back.tum"));
  ASSERT_TRUE(a.ok() && b.ok());
  ASSERT_EQ(a->size(), b->size());
  EXPECT_TRUE((*a)[100].pose.translation().isApprox((*b)[100].pose.translation(), 1e-9));
  EXPECT_EQ((*a)[100].stamp, (*b)[100].stamp);
}

TEST(BatchCliTest, ConvertRoundTripsARealLogAndMap) {
  LS_REQUIRE_DATA("carmen/aces-corrected.log.gz");
  LS_REQUIRE_DATA("maps/nav2_sim/depot.yaml");
  testing::TempDir dir;
  const auto src = testing::DataPath("carmen/aces-corrected.log.gz").string();
  ASSERT_EQ(RunBatch("convert " + src + " " + dir.File("aces")).exit_code, 0);
  ASSERT_EQ(RunBatch("convert " + dir.File("aces") + " " + dir.File("aces.log")).exit_code, 0);
  const auto back = ReadCarmenLog(dir.File("aces.log"));
  ASSERT_TRUE(back.ok()) << back.status().ToString();
  EXPECT_EQ(back->Count(SensorKind::kLaserScan), 440u);
  const auto map = testing::DataPath("maps/nav2_sim/depot.yaml").string();
  ASSERT_EQ(RunBatch("convert " + map + " " + dir.File("depot.yaml")).exit_code, 0);
  const auto i1 = RunBatch("info --json " + map), i2 = RunBatch("info --json " + dir.File("depot.yaml"));
  EXPECT_EQ(nlohmann::json::parse(i1.output)["map"]["cells"], nlohmann::json::parse(i2.output)["map"]["cells"]);
}

TEST(BatchCliTest, ExitCodesNameTheProblem) {
  testing::TempDir dir;
  auto r = RunBatch("info " + dir.File("missing.log"));
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_NE(r.output.find("missing.log"), std::string::npos);
  testing::WriteText(dir.File("bad.tum"), "0 0 0 0 0 0 0 1\n1 0 0 x 0 0 0 1\n");
  r = RunBatch("evaluate --gt " + dir.File("bad.tum") + " --est " + dir.File("bad.tum") + " --out " + dir.File("o"));
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_NE(r.output.find("bad.tum:2"), std::string::npos) << r.output;
  EXPECT_EQ(RunBatch("evaluate --nonsense").exit_code, 2);
  ASSERT_EQ(RunBatch("example --out " + dir.File("in")).exit_code, 0);
  r = RunBatch("evaluate --gt " + dir.File("in/ground_truth.tum") + " --est " + dir.File("in/estimate.tum") +
               " --align sideways --out " + dir.File("o"));
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.output.find("evaluate.align"), std::string::npos) << r.output;
  r = RunBatch("example --set synthetic_run.rate=-5 --out " + dir.File("x"));
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.output.find("synthetic_run.rate"), std::string::npos) << r.output;
  testing::WriteText(dir.File("file"), "x");
  r = RunBatch("evaluate --gt " + dir.File("in/ground_truth.tum") + " --est " + dir.File("in/estimate.tum") +
               " --out " + dir.File("file/sub"));
  EXPECT_EQ(r.exit_code, 3) << r.output;
}

TEST(BatchCliTest, GeneratedDefaultsLoadBackStrictlyAndEqualTheStructDefaults) {
  EvaluationConfig evaluate;
  SyntheticRunConfig synthetic;
  evaluate.rpe_delta = 42;  // must be overwritten by the file's default
  synthetic.seed = 99;
  std::vector<ConfigView> views{Bind("evaluate", evaluate), Bind("synthetic_run", synthetic)};
  // The other sections (mapping, every pipeline's) are checked by loading the
  // file strictly with all of them in the next test.
  ASSERT_TRUE(LoadConfigYamlFile(LOCSTUDIO_DEFAULTS_YAML, views, /*allow_unknown_sections=*/true).ok());
  EXPECT_EQ(evaluate.rpe_delta, EvaluationConfig{}.rpe_delta);
  EXPECT_EQ(synthetic.seed, SyntheticRunConfig{}.seed);
}

}  // namespace
}  // namespace locstudio

namespace locstudio {
namespace {

std::string SourceDir() {
  const char* src = std::getenv("LOCSTUDIO_SOURCE_DIR");
  return src != nullptr ? src : ".";
}

TEST(BatchCliTest, SimulateBuildMapAndLocalizeEndToEnd) {
  testing::TempDir dir;
  const std::string data = dir.File("corridor");
  auto r = RunBatch("simulate " + SourceDir() + "/projects/dynamic-corridor/scenario.yaml --set scenario.duration=30 " +
                    "--set camera.enabled=false --seed 3 --out " + data);
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_NE(r.output.find("laser scans"), std::string::npos);
  r = RunBatch("build-map " + data + " --poses gt --out " + dir.File("map.yaml"));
  ASSERT_EQ(r.exit_code, 0) << r.output;
  // Tracking from the known start along a corridor with moving people. The
  // corridor leaves the along-track direction weakly constrained (the VACF
  // paper's failure case), so the bounds are decimetres: EMCL2 with its
  // defaults, AMCL with odometry noise set near the simulated one (nav2's
  // default alphas of 0.2 let it slide by a metre here).
  const std::pair<const char*, std::pair<const char*, double>> runs[] = {
      {"emcl2", {"", 0.3}},
      {"amcl", {" --set amcl.alpha1=0.05 --set amcl.alpha2=0.05 --set amcl.alpha3=0.05 --set amcl.alpha4=0.05", 0.5}}};
  for (const auto& [pipeline, setup] : runs) {
    const std::string out = dir.File(std::string("run_") + pipeline);
    r = RunBatch("localize " + data + " --map " + dir.File("map.yaml") + " --pipeline " + pipeline + setup.first +
                 " --out " + out);
    ASSERT_EQ(r.exit_code, 0) << pipeline << ": " << r.output;
    const auto j = ReadJson(out + "/metrics.json");
    EXPECT_LT(j["ate"]["rmse_m"].get<double>(), setup.second) << pipeline;
    EXPECT_TRUE(std::filesystem::exists(out + "/diagnostics.csv"));
    EXPECT_TRUE(std::filesystem::exists(out + "/trajectory.tum"));
  }
  r = RunBatch("localize " + data + " --pipeline amcl --out " + dir.File("x"));
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.output.find("needs a map"), std::string::npos);
  r = RunBatch("localize " + data + " --map " + dir.File("map.yaml") + " --pipeline amcl --set amcl.max_particles=0 " +
               "--out " + dir.File("x"));
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.output.find("amcl.max_particles"), std::string::npos) << r.output;
}

}  // namespace
}  // namespace locstudio

namespace locstudio {
namespace {

TEST(BatchCliTest, SimulateWithTheCameraStreamsFramesThatTheDatasetReadsBack) {
  // The camera's images are written while the simulation runs; the folder
  // must read back with every frame's colour and depth image.
  testing::TempDir dir;
  const std::string data = dir.File("corridor");
  auto r = RunBatch("simulate " + SourceDir() + "/projects/dynamic-corridor/scenario.yaml --set scenario.duration=2 " +
                    "--set camera.width=160 --set camera.height=120 --set camera.fx=131 --set camera.fy=131 " +
                    "--seed 4 --out " + data);
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_NE(r.output.find("61 rgb-d frames"), std::string::npos) << r.output;
  auto log = LoadSensorLog(data);
  ASSERT_TRUE(log.ok()) << log.status().ToString();
  std::size_t frames = 0;
  for (const RgbdFrame* f : log->All<RgbdFrame>()) {
    auto rgb = f->Rgb();
    auto depth = f->Depth();
    ASSERT_TRUE(rgb.ok() && depth.ok()) << frames;
    EXPECT_EQ((*rgb)->width, 160);
    EXPECT_EQ((*depth)->height, 120);
    ++frames;
  }
  EXPECT_EQ(frames, 61u);
  for (const auto& entry : std::filesystem::directory_iterator(data)) {
    EXPECT_EQ(entry.path().filename().string().rfind(".locstudio-staging", 0), std::string::npos) << entry.path();
  }
}

TEST(BatchCliTest, GeneratedDefaultsCoverEveryPipelineAndLoadStrictly) {
  EvaluationConfig evaluate;
  SyntheticRunConfig synthetic;
  GridMapperConfig mapping;
  KeyframeBuilderConfig keyframes;
  OctomapConfig octomap;
  SlamConfig slam;
  LostTrackConfig lost_track;
  std::vector<ConfigView> views{Bind("evaluate", evaluate),    Bind("synthetic_run", synthetic),
                                Bind("mapping", mapping),      Bind("keyframes", keyframes),
                                Bind("octomap", octomap),      Bind("slam", slam),
                                Bind("lost_track", lost_track)};
  const LocalizerRegistry registry = MakeDefaultRegistry();
  std::vector<std::unique_ptr<LocalizerFactory>> factories;
  for (const auto& name : registry.Names()) {
    factories.push_back(std::move(registry.MakeFactory(name).value()));
    for (auto& v : factories.back()->Parameters()) views.push_back(v);
  }
  const Status s = LoadConfigYamlFile(LOCSTUDIO_DEFAULTS_YAML, views);  // strict: every section must be known
  EXPECT_TRUE(s.ok()) << s.ToString();
  const auto text = RunBatch("defaults");
  for (const char* section :
       {"amcl:", "emcl2:", "mcl:", "lidar_odom:", "mapping:", "keyframes:", "octomap:", "slam:", "lost_track:",
        "alpha1:", "laser_z_hit:", "vo:", "vo_opencv_rgbd:", "vio_ekf:", "vacf:"}) {
    EXPECT_NE(text.output.find(section), std::string::npos) << section;
  }
}

}  // namespace
}  // namespace locstudio
