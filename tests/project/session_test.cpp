// Session: a project's inputs materialized, runs kept by index, live tuning.

#include <gtest/gtest.h>

#include <filesystem>

#include "engine/core/file_util.h"
#include "engine/io/native_dataset.h"
#include "engine/project/mask.h"
#include "engine/project/session.h"
#include "tests/testing/registry.h"
#include "tests/testing/test_data.h"

namespace locstudio {
namespace {

namespace fs = std::filesystem;

// The static corridor preset, cut to 8 s with a coarser scanner.
Project SmallProject(const std::string& map_yaml) {
  const std::string scenario =
      (fs::path(LOCSTUDIO_PROJECT_TEST_SOURCE_DIR) / "projects/static-corridor/scenario.yaml").string();
  const std::string text =
      "name: small\ninput:\n  simulate: " + scenario + "\n  set: [scenario.duration=8, lidar.beams=120]\nmap:\n" +
      map_yaml +
      "ground_truth_points: {every: 2}\n"
      "pipelines:\n"
      "  - {name: amcl, pipeline: amcl, params: {amcl: {max_particles: 300, min_particles: 100}}}\n"
      "  - {name: odom, pipeline: lidar_odom}\n";
  auto p = Project::Parse(text, "small/project.yaml", *testing::Registry());
  EXPECT_TRUE(p.ok()) << p.status().ToString();
  return p.ok() ? *p : Project{};
}

TEST(SessionTest, OpensASimulatedProjectWithAMapBuiltFromGroundTruth) {
  std::vector<double> fractions;
  auto s = Session::Open(SmallProject("  build: ground_truth\n"), testing::Registry(), {},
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
  auto s = Session::Open(SmallProject("  build: ground_truth\n"), testing::Registry());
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
  auto s = Session::Open(SmallProject("  build: ground_truth\n"), testing::Registry());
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
  auto s = Session::Open(SmallProject("  build: ground_truth\n"), testing::Registry());
  ASSERT_TRUE(s.ok());
  CancelToken cancel;
  cancel.Cancel();
  auto run = (*s)->RunPipeline(1, {}, cancel);
  ASSERT_FALSE(run.ok());
  EXPECT_EQ(run.status().code(), StatusCode::kCancelled);
}

TEST(SessionTest, AMissingMapFileIsAnError) {
  auto s = Session::Open(SmallProject("  file: no/such/map.yaml\n"), testing::Registry());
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

// Bit-for-bit equal stamps and poses.
bool SamePoses(const Trajectory& a, const Trajectory& b) {
  if (a.size() != b.size()) return false;
  for (std::size_t i = 0; i < a.size(); ++i) {
    if (a[i].stamp != b[i].stamp || a[i].pose.translation() != b[i].pose.translation() ||
        a[i].pose.rotation().coeffs() != b[i].pose.rotation().coeffs()) {
      return false;
    }
  }
  return true;
}

// The small project in a folder of its own, so files beside it (the mask) count.
Project SmallProjectIn(const testing::TempDir& dir, const std::string& map_yaml) {
  Project p = SmallProject(map_yaml);
  p.base_dir = dir.path().string();
  return p;
}

TEST(SessionTest, TheMaskBesideTheProjectIsAppliedToTheMapEveryRunUses) {
  testing::TempDir dir;
  auto plain = Session::Open(SmallProjectIn(dir, "  build: ground_truth\n"), testing::Registry());
  ASSERT_TRUE(plain.ok()) << plain.status().message();
  EXPECT_EQ((*plain)->run_map(), (*plain)->map()) << "no mask: the runs use the map itself";
  EXPECT_EQ((*plain)->mask(), nullptr);
  // Mask the left half of the map.
  OccupancyGrid mask = EmptyMask(*(*plain)->map());
  for (int y = 0; y < mask.height(); ++y) {
    for (int x = 0; x < mask.width() / 2; ++x)
      mask.mutable_cells()[static_cast<std::size_t>(y * mask.width() + x)] = 100;
  }
  ASSERT_TRUE(WriteMask(dir.File(kMaskFile), mask).ok());
  auto masked = Session::Open(SmallProjectIn(dir, "  build: ground_truth\n"), testing::Registry());
  ASSERT_TRUE(masked.ok()) << masked.status().message();
  const Session& s = **masked;
  ASSERT_NE(s.mask(), nullptr);
  EXPECT_EQ(*s.mask(), mask);
  EXPECT_EQ(s.info().mask_source, dir.File(kMaskFile));
  EXPECT_EQ(s.info().masked_cells, MaskedCellCount(mask));
  EXPECT_EQ(*s.map(), *(*plain)->map()) << "the map itself is unchanged";
  ASSERT_NE(s.run_map(), nullptr);
  EXPECT_EQ(*s.run_map(), MaskedMap(*s.map(), mask));
  EXPECT_LT(s.run_map()->Count().occupied, s.map()->Count().occupied);
  // The runs see it: the same spec and seed give another trajectory.
  auto a = (*plain)->RunPipeline(0), b = (*masked)->RunPipeline(0);
  ASSERT_TRUE(a.ok() && b.ok());
  EXPECT_FALSE(SamePoses((*a)->run.trajectory, (*b)->run.trajectory));
  // The studio reads the mask itself.
  SessionOptions options;
  options.read_mask = false;
  auto unread = Session::Open(SmallProjectIn(dir, "  build: ground_truth\n"), testing::Registry(), options);
  ASSERT_TRUE(unread.ok());
  EXPECT_EQ((*unread)->mask(), nullptr);
}

TEST(SessionTest, AMaskOfAnotherGeometryIsAnErrorNamingTheFile) {
  testing::TempDir dir;
  ASSERT_TRUE(WriteMask(dir.File(kMaskFile), OccupancyGrid(10, 10, 0.05, Pose2(), OccupancyGrid::kFree)).ok());
  auto s = Session::Open(SmallProjectIn(dir, "  build: ground_truth\n"), testing::Registry());
  ASSERT_FALSE(s.ok());
  EXPECT_NE(s.status().message().find(dir.File(kMaskFile) + ": the mask is 10 x 10 cells"), std::string::npos)
      << s.status().message();
  testing::WriteText(dir.File(kMaskFile), "image: mask.pgm\nresolution: -1\n");
  auto bad = Session::Open(SmallProjectIn(dir, "  build: ground_truth\n"), testing::Registry());
  ASSERT_FALSE(bad.ok());
  EXPECT_NE(bad.status().message().find(kMaskFile), std::string::npos) << bad.status().message();
}

TEST(SessionTest, TheSimulatedWorldsGridCanBeTheMap) {
  auto s = Session::Open(SmallProject("  build: world\n"), testing::Registry());
  ASSERT_TRUE(s.ok()) << s.status().message();
  EXPECT_EQ((*s)->info().map_source, "simulated world");
  ASSERT_NE((*s)->map(), nullptr);
  EXPECT_GT((*s)->map()->Count().occupied, 100u);
  Project recorded = SmallProject("  build: world\n");
  recorded.input.simulate.clear();
  recorded.input.set.clear();
  recorded.input.log = "some.log";
  const Status invalid = recorded.Validate(*testing::Registry());
  ASSERT_FALSE(invalid.ok());
  EXPECT_NE(invalid.message().find("input.simulate"), std::string::npos) << invalid.message();
}

TEST(SessionTest, RunTakesTheCallersMapAndPointsAndEvaluatesLikeTheSession) {
  auto s = Session::Open(SmallProject("  build: ground_truth\n"), testing::Registry());
  ASSERT_TRUE(s.ok());
  const Session& session = **s;
  const PipelineSpec& spec = session.project().pipelines[0];
  auto base = session.Run(spec);
  ASSERT_TRUE(base.ok());
  // An empty map of the same geometry: the run cannot follow the walls.
  RunOverrides blank;
  blank.map = std::make_shared<const OccupancyGrid>(EmptyMask(*session.map()));
  auto on_blank = session.Run(spec, blank);
  ASSERT_TRUE(on_blank.ok()) << on_blank.status().message();
  EXPECT_FALSE(SamePoses((*on_blank)->run.trajectory, (*base)->run.trajectory));
  // Other GT points: one, 1 m off the truth at 4 s.
  GroundTruthPoint p;
  p.name = "off";
  p.stamp = SecondsToStamp(4.0);
  const Pose2 truth = session.ground_truth().At(p.stamp)->ToPose2();
  p.x_m = truth.x() + 1.0;
  p.y_m = truth.y();
  std::vector<GroundTruthPoint> points{p};
  RunOverrides with_points;
  with_points.gt_points = &points;
  auto run = session.Run(spec, with_points);
  ASSERT_TRUE(run.ok());
  ASSERT_TRUE((*run)->evaluation && (*run)->evaluation->gt_points);
  EXPECT_EQ((*run)->evaluation->gt_points->points.size(), 1u);
  EXPECT_NEAR((*run)->evaluation->gt_points->rmse_xy_m, 1.0, 0.3);
  EXPECT_TRUE(SamePoses((*run)->run.trajectory, (*base)->run.trajectory)) << "points do not change the run";
  // EvaluateGtPoints judges as the run did.
  auto again = session.EvaluateGtPoints((*run)->run.trajectory, points);
  ASSERT_TRUE(again.ok());
  EXPECT_EQ(again->rmse_xy_m, (*run)->evaluation->gt_points->rmse_xy_m);
}

TEST(SessionTest, AStreamedLogRunsLikeTheLogHeldInMemory) {
  // The simulated input written as a dataset, then opened both ways.
  auto simulated = Session::Open(SmallProject("  build: ground_truth\n"), testing::Registry());
  ASSERT_TRUE(simulated.ok());
  testing::TempDir tmp;
  const std::string folder = (tmp.path() / "ds").string();
  ASSERT_TRUE(WriteNativeDataset(folder, (*simulated)->log()).ok());
  Project recorded = (*simulated)->project();
  recorded.input.simulate.clear();
  recorded.input.set.clear();
  recorded.input.log = folder;
  auto held = Session::Open(recorded, testing::Registry());
  auto streamed = Session::Open(recorded, testing::Registry(), {.stream_log = true});
  ASSERT_TRUE(held.ok()) << held.status().message();
  ASSERT_TRUE(streamed.ok()) << streamed.status().message();
  EXPECT_TRUE((*held)->log_in_memory());
  EXPECT_FALSE((*streamed)->log_in_memory());
  const SessionInfo &a = (*held)->info(), &b = (*streamed)->info();
  EXPECT_EQ(a.log_start, b.log_start);
  EXPECT_EQ(a.log_end, b.log_end);
  EXPECT_EQ(a.event_counts, b.event_counts);
  EXPECT_EQ(b.count(SensorKind::kLaserScan), (*held)->log().Count(SensorKind::kLaserScan));
  EXPECT_TRUE(SamePoses((*held)->ground_truth(), (*streamed)->ground_truth()));
  ASSERT_TRUE((*held)->map() && (*streamed)->map());
  EXPECT_EQ((*held)->map()->cells(), (*streamed)->map()->cells());  // built from the ground truth in two passes
  for (std::size_t i = 0; i < recorded.pipelines.size(); ++i) {
    auto x = (*held)->RunPipeline(i);
    auto y = (*streamed)->RunPipeline(i);
    ASSERT_TRUE(x.ok() && y.ok());
    EXPECT_TRUE(SamePoses((*x)->run.trajectory, (*y)->run.trajectory)) << recorded.pipelines[i].name;
    ASSERT_TRUE((*x)->evaluation && (*y)->evaluation);
    EXPECT_EQ((*x)->evaluation->ate.translation_m.rmse, (*y)->evaluation->ate.translation_m.rmse);
    ASSERT_TRUE((*x)->lost_track && (*y)->lost_track);
    EXPECT_EQ((*x)->lost_track->agreement.size(), (*y)->lost_track->agreement.size());
    EXPECT_EQ((*x)->lost_track->lost_s, (*y)->lost_track->lost_s);
  }
  // A row broken after the open: the run fails, naming the file and line.
  const std::string odometry = folder + "/odometry.csv";
  std::string text = *ReadFileToString(odometry);
  text += "999999999999,1,2\n";
  testing::WriteText(odometry, text);
  auto broken = (*streamed)->Run(recorded.pipelines[1]);
  ASSERT_FALSE(broken.ok());
  EXPECT_NE(broken.status().message().find(odometry + ":"), std::string::npos) << broken.status().message();
}

}  // namespace
}  // namespace locstudio
