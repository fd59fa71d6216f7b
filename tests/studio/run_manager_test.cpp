// RunManager + ExecuteRun (the studio's side of Session::Run) on a small
// simulated box: a run yields a trajectory and metrics; a bad value is an
// error naming it; a newer schedule replaces a pending one and a stale
// batch never reports.

#include <gtest/gtest.h>

#include <QSignalSpy>
#include <QTest>

#include <algorithm>

#include "engine/project/pipeline_run.h"
#include "tests/studio/event_loop_watch.h"
#include "tests/testing/registry.h"
#include "tests/testing/test_data.h"
#include "widgets/studio/run_manager.h"

namespace locstudio {
namespace {

constexpr const char* kScenario = R"(
scenario: {name: small-box, seed: 3, duration: 12}
world:
  walls:
    - {box: [0, 0, 12, 3]}
    - {box: [4, 1.2, 4.6, 1.8]}
robot:
  speed: 0.8
  waypoints: [[1, 1.5], [3.5, 0.6], [5.1, 0.6], [10, 1.5], [10, 0.8]]  # around the pillar
lidar: {rate: 10, beams: 180, fov: 6.283185307179586, range_max: 15}
odometry: {rate: 50}
)";

// The small box as a project: simulated, the world's grid as the map,
// every registry pipeline.
std::shared_ptr<const Session> OpenBox(const std::string& file, const std::string& scenario) {
  static testing::TempDir dir;
  testing::WriteText(dir.File(file), scenario);
  Project project;
  project.name = "small-box";
  project.base_dir = dir.path().string();
  project.input.simulate = file;
  project.map.build = "world";
  project.pipelines = DefaultPipelines(*testing::Registry());
  auto s = Session::Open(std::move(project), testing::Registry());
  EXPECT_TRUE(s.ok()) << s.status().message();
  return std::shared_ptr<const Session>(std::move(*s));
}

std::shared_ptr<const Session> Small() {
  static const std::shared_ptr<const Session> session = OpenBox("small.yaml", kScenario);
  return session;
}

// The same box driven up and down its corridor for ten minutes: a run on it
// takes far longer than any debounce, so a newer schedule always finds it
// still running (every pipeline does work while the robot moves).
std::shared_ptr<const Session> Long() {
  static const std::shared_ptr<const Session> session = [] {
    std::string scenario = kScenario;
    const auto replace = [&](const std::string& from, const std::string& to) {
      scenario.replace(scenario.find(from), from.size(), to);
    };
    replace("duration: 12}", "duration: 600}");
    std::string legs;
    for (int i = 0; i < 60; ++i) legs += i % 2 == 0 ? ", [10, 0.8], [1, 0.8]" : ", [1, 2.2], [10, 2.2]";
    replace("[10, 0.8]]", "[10, 0.8]" + legs + "]");
    return OpenBox("long.yaml", scenario);
  }();
  return session;
}

RunRequest Request(const std::string& pipeline, const std::string& set,
                   std::shared_ptr<const Session> session = Small()) {
  RunRequest r;
  r.session = session;
  r.spec = session->project().pipelines[static_cast<std::size_t>(session->project().FindPipeline(pipeline))];
  r.parameter_set = set;
  return r;
}

TEST(ExecuteRun, AmclOnTheSmallBoxGivesATrajectoryAndAnAte) {
  auto run = ExecuteRun(Request("amcl", "default"), {}, {});
  ASSERT_TRUE(run.ok()) << run.status().message();
  ASSERT_TRUE(run->result);
  EXPECT_GT(run->result->trajectory.size(), 50u);
  EXPECT_TRUE(std::isfinite(run->metrics.ate_rmse_m));
  EXPECT_LT(run->metrics.ate_rmse_m, 0.5);
  EXPECT_FALSE(std::isfinite(run->metrics.gt_rmse_xy_m)) << "no GT points, no GT-point RMSE";
  const Trajectory& gt = Small()->ground_truth();
  GroundTruthPoint p;
  p.stamp = gt[gt.size() / 2].stamp;
  p.x_m = gt[gt.size() / 2].pose.translation().x() + 1.0;  // 1 m off
  p.y_m = gt[gt.size() / 2].pose.translation().y();
  p.has_yaw = false;
  UpdateGtPointMetrics(*run, *Small(), {p});
  EXPECT_NEAR(run->metrics.gt_rmse_xy_m, 1.0, 0.3);
  ASSERT_TRUE(run->gt_points.has_value());
  EXPECT_EQ(run->gt_points->points.size(), 1u);
}

TEST(ExecuteRun, AnInvalidAssignmentIsAnErrorNamingTheKey) {
  RunRequest r = Request("amcl", "bad");
  r.spec.Set("amcl", "max_particles", "-5");
  auto run = ExecuteRun(r, {}, {});
  ASSERT_FALSE(run.ok());
  EXPECT_NE(run.status().message().find("max_particles"), std::string::npos) << run.status().message();
}

TEST(RunManager, ANewerScheduleReplacesThePendingOneAndStaleRunsNeverReport) {
  RunManager manager;
  manager.setDebounceMs(50);
  std::vector<std::string> finished_sets;
  QObject::connect(&manager, &RunManager::runFinished,
                   [&](std::shared_ptr<RunRecord> r) { finished_sets.push_back(r->parameter_set); });
  QStringList superseded;
  QObject::connect(&manager, &RunManager::runCancelled,
                   [&](int, const QString& pipeline, const QString& why) { superseded << pipeline + " " + why; });
  QSignalSpy done(&manager, &RunManager::allFinished);
  manager.startNow({Request("amcl", "stale", Long()), Request("lidar_odom", "stale", Long())});
  manager.schedule({Request("amcl", "pending")});
  manager.schedule({Request("amcl", "fresh"), Request("lidar_odom", "fresh")});
  EXPECT_EQ(manager.activeCount(), 4) << "two pending, two running";
  testing::EventLoopWatch watch;
  watch.Start();
  ASSERT_TRUE(testing::WaitUntil([&] { return !manager.isBusy() && done.count() >= 1; }));
  const double gap = watch.Stop();  // GUI-thread CPU time between two beats
  EXPECT_EQ(finished_sets, (std::vector<std::string>{"fresh", "fresh"}));
  EXPECT_EQ(done.count(), 1);
  superseded.sort();
  EXPECT_EQ(superseded, (QStringList{"amcl superseded", "lidar_odom superseded"}));
  RecordProperty("max_event_loop_gap_ms", std::to_string(gap));
  EXPECT_LT(gap, testing::kGuiBlockedMs) << "runs must not block the GUI thread";
}

TEST(RunManager, ARequestForOnePipelineLeavesTheOthersRunning) {
  RunManager manager;
  manager.setDebounceMs(10);
  std::vector<std::string> finished;
  QObject::connect(&manager, &RunManager::runFinished,
                   [&](std::shared_ptr<RunRecord> r) { finished.push_back(r->pipeline + " " + r->parameter_set); });
  // amcl a runs the long session, so it is still running when b replaces it.
  manager.startNow({Request("lidar_odom", "a"), Request("amcl", "a", Long())});
  manager.schedule({Request("amcl", "b")});
  ASSERT_TRUE(testing::WaitUntil([&] { return !manager.isBusy(); }));
  std::sort(finished.begin(), finished.end());
  EXPECT_EQ(finished, (std::vector<std::string>{"amcl b", "lidar_odom a"}));
}

TEST(RunManager, CancelStopsEveryRunAndSaysSo) {
  RunManager manager;
  manager.setDebounceMs(10000);
  QSignalSpy finished(&manager, &RunManager::runFinished);
  QStringList cancelled;
  QObject::connect(&manager, &RunManager::runCancelled, [&](int id, const QString& pipeline, const QString& why) {
    cancelled << QString("%1 %2 %3").arg(pipeline).arg(id > 0 ? "running" : "pending").arg(why);
  });
  QSignalSpy active(&manager, &RunManager::activeChanged);
  manager.startNow({Request("amcl", "a")});
  manager.schedule({Request("lidar_odom", "a")});
  ASSERT_EQ(manager.activeCount(), 2);
  manager.cancel();
  EXPECT_EQ(manager.activeCount(), 0);
  ASSERT_FALSE(active.isEmpty());
  EXPECT_EQ(active.last().at(0).toInt(), 0) << "the window hides its progress bar";
  cancelled.sort();
  EXPECT_EQ(cancelled, (QStringList{"amcl running cancelled", "lidar_odom pending cancelled before it started"}));
  QTest::qWait(300);
  EXPECT_EQ(finished.count(), 0) << "a cancelled run never reports";
}

TEST(RunManager, AFailedRunIsARecordWithItsError) {
  RunManager manager;
  std::shared_ptr<RunRecord> failed;
  QObject::connect(&manager, &RunManager::runFailed, [&](std::shared_ptr<RunRecord> r) { failed = r; });
  RunRequest r = Request("amcl", "bad");
  r.spec.Set("amcl", "max_particles", "300");  // below min_particles (500)
  manager.startNow({r});
  ASSERT_TRUE(testing::WaitUntil([&] { return !manager.isBusy(); }));
  ASSERT_NE(failed, nullptr);
  EXPECT_EQ(failed->pipeline, "amcl");
  EXPECT_EQ(failed->parameter_set, "bad");
  EXPECT_EQ(failed->result, nullptr);
  EXPECT_NE(failed->error.find("min_particles"), std::string::npos) << failed->error;
}

TEST(RunManager, ARunOverSeedsReportsOnceWithEachSeedsOwnRunAndTheirMean) {
  RunManager manager;
  manager.setDebounceMs(10);
  std::vector<std::shared_ptr<RunRecord>> finished;
  QObject::connect(&manager, &RunManager::runFinished, [&](std::shared_ptr<RunRecord> r) { finished.push_back(r); });
  std::vector<RunRequest> seeds;
  for (std::uint64_t seed : {5u, 6u, 7u}) {
    RunRequest r = Request("amcl", "three seeds");
    r.spec.seed = seed;
    seeds.push_back(r);
  }
  manager.runSeeds(seeds);
  // A re-run of the same pipeline meanwhile supersedes none of the seeds.
  manager.schedule({Request("amcl", "single")});
  ASSERT_TRUE(testing::WaitUntil([&] { return !manager.isBusy(); }));
  ASSERT_EQ(finished.size(), 2u);
  const auto group = std::find_if(finished.begin(), finished.end(), [](const auto& r) { return r->isSeedGroup(); });
  ASSERT_NE(group, finished.end());
  const RunRecord& g = **group;
  EXPECT_EQ(g.parameter_set, "three seeds");
  ASSERT_EQ(g.seed_runs.size(), 3u);
  double sum = 0;
  for (std::size_t i = 0; i < 3; ++i) {
    EXPECT_EQ(g.seed_runs[i]->seed, 5u + i);
    // The seed's run is the one the engine's run path gives for that seed.
    auto alone = ExecuteRun(seeds[i], {}, {});
    ASSERT_TRUE(alone.ok()) << alone.status().message();
    EXPECT_EQ(g.seed_runs[i]->metrics.ate_rmse_m, alone->metrics.ate_rmse_m) << "seed " << 5 + i;
    sum += alone->metrics.ate_rmse_m;
  }
  EXPECT_NEAR(g.metrics.ate_rmse_m, sum / 3, 1e-12);
  EXPECT_GT(g.metrics_std.ate_rmse_m, 0.0) << "three seeds, three particle sets";
}

}  // namespace
}  // namespace locstudio
