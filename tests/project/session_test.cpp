// Session: a project's inputs materialized, runs kept by index, live tuning.

#include <gtest/gtest.h>

#include <filesystem>

#include "engine/project/session.h"
#include "tests/testing/test_data.h"

namespace locstudio {
namespace {

namespace fs = std::filesystem;

// The static corridor preset, cut to 8 s with a coarser scanner.
Project SmallProject(const std::string& map_yaml) {
  const std::string scenario =
      (fs::path(LOCSTUDIO_PROJECT_TEST_SOURCE_DIR) / "projects/static-corridor/scenario.yaml").string();
  const std::string text = "name: small\ninput:\n  simulate: " + scenario +
                           "\n  set: [scenario.duration=8, lidar.beams=120]\nmap:\n" + map_yaml +
                           "ground_truth_points: {every: 2}\n"
                           "pipelines:\n"
                           "  - {name: amcl, pipeline: amcl, params: {amcl: {max_particles: 300, min_particles: 100}}}\n"
                           "  - {name: odom, pipeline: lidar_odom}\n";
  auto p = Project::Parse(text, "small/project.yaml");
  EXPECT_TRUE(p.ok()) << p.status().ToString();
  return p.ok() ? *p : Project{};
}

TEST(SessionTest, OpensASimulatedProjectWithAMapBuiltFromGroundTruth) {
  std::vector<double> fractions;
  auto s = Session::Open(SmallProject("  build: ground_truth\n"),
                         [&](double f, std::string_view) { fractions.push_back(f); });
  ASSERT_TRUE(s.ok()) << s.status().ToString();
  const Session& session = **s;
  EXPECT_GT(session.log().Count(SensorKind::kLaserScan), 70u);  // 10 Hz over 8 s
  EXPECT_FALSE(session.ground_truth().empty());
  ASSERT_TRUE(session.map() != nullptr);
  EXPECT_GT(session.map()->Count().occupied, 100u);
  // every 2 s over [0, 8]: P1..P5 at 0, 2, 4, 6, 8 s.
  ASSERT_EQ(session.gt_points().size(), 5u);
  EXPECT_EQ(session.gt_points()[4].name, "P5");
  EXPECT_EQ(session.gt_points()[4].stamp, SecondsToStamp(8.0));
  EXPECT_EQ(session.info().map_source, "built from ground truth");
  ASSERT_FALSE(fractions.empty());
  EXPECT_DOUBLE_EQ(fractions.back(), 1.0);
}

TEST(SessionTest, RunPipelineKeepsTheResultAndEvaluatesIt) {
  auto s = Session::Open(SmallProject("  build: ground_truth\n"));
  ASSERT_TRUE(s.ok()) << s.status().ToString();
  Session& session = **s;
  EXPECT_EQ(session.Result(0), nullptr);
  auto run = session.RunPipeline(0);
  ASSERT_TRUE(run.ok()) << run.status().ToString();
  EXPECT_EQ(session.Result(0), *run);
  EXPECT_EQ((*run)->run.pipeline, "amcl");
  EXPECT_GT((*run)->run.trajectory.size(), 50u);
  ASSERT_TRUE((*run)->evaluation.has_value()) << (*run)->evaluation_error;
  // Tracking from the true start pose on a map of the same world: centimetres.
  EXPECT_LT((*run)->evaluation->ate.translation_m.rmse, 0.3);
  ASSERT_TRUE((*run)->evaluation->gt_points.has_value());
  EXPECT_EQ((*run)->evaluation->gt_points->points.size(), 5u);
  EXPECT_NE((*run)->params_yaml.find("max_particles: 300"), std::string::npos);
  EXPECT_FALSE(session.RunPipeline(2).ok());
}

TEST(SessionTest, RunWithModifiedParametersLeavesTheKeptResultsAlone) {
  auto s = Session::Open(SmallProject("  build: ground_truth\n"));
  ASSERT_TRUE(s.ok());
  Session& session = **s;
  PipelineSpec tuned = session.project().pipelines[0];
  tuned.Set("amcl", "max_particles", "150");
  tuned.Set("amcl", "min_particles", "150");
  auto run = session.Run(tuned);
  ASSERT_TRUE(run.ok()) << run.status().ToString();
  EXPECT_NE((*run)->params_yaml.find("max_particles: 150"), std::string::npos);
  EXPECT_EQ(session.Result(0), nullptr);
  for (const auto& d : (*run)->run.diagnostics) {
    if (d.particles >= 0) {
      EXPECT_LE(d.particles, 150);
    }
  }
  tuned.Set("amcl", "max_particles", "-1");
  EXPECT_FALSE(session.Run(tuned).ok());
}

TEST(SessionTest, ACancelledRunReturnsCancelled) {
  auto s = Session::Open(SmallProject("  build: ground_truth\n"));
  ASSERT_TRUE(s.ok());
  CancelToken cancel;
  cancel.Cancel();
  auto run = (*s)->RunPipeline(1, {}, cancel);
  ASSERT_FALSE(run.ok());
  EXPECT_EQ(run.status().code(), StatusCode::kCancelled);
}

TEST(SessionTest, AMissingMapFileIsAnError) {
  auto s = Session::Open(SmallProject("  file: no/such/map.yaml\n"));
  ASSERT_FALSE(s.ok());
  EXPECT_NE(s.status().message().find("no/such/map.yaml"), std::string::npos) << s.status().message();
}

TEST(SessionTest, SampleGtPointsEveryStepFromTheStart) {
  Trajectory gt;
  for (int i = 0; i <= 10; ++i) gt.Add(SecondsToStamp(100.0 + i), Pose2(i, 2.0 * i, 0.1));
  const auto points = SampleGtPoints(gt, 4.0, false);
  ASSERT_EQ(points.size(), 3u);  // 100, 104, 108 s
  EXPECT_EQ(points[1].name, "P2");
  EXPECT_EQ(points[1].stamp, SecondsToStamp(104.0));
  EXPECT_DOUBLE_EQ(points[2].x_m, 8.0);
  EXPECT_DOUBLE_EQ(points[2].y_m, 16.0);
  EXPECT_FALSE(points[2].has_yaw);
  EXPECT_TRUE(SampleGtPoints(gt, 0.0, true).empty());
}

}  // namespace
}  // namespace locstudio
