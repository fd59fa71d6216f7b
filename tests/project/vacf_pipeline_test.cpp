// The "vacf" pipeline (Kang & Lee, "Robust robot localization with visually
// adaptive consensus filters in dynamic corridor environments", Sec. 3):
// its parameters reach the inner pipelines' sections, it refuses what it
// cannot run, and on a short cut of the simulated dynamic corridor
// (projects/dynamic-corridor, Sec. 4.1's setting) it runs end to end through
// a session as the batch tool and the studio run it, reports its
// diagnostics, and is judged at ground-truth points (Eq. 7) against its own
// inputs run alone.

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <map>
#include <set>

#include "engine/core/config_io.h"
#include "engine/pipeline/vacf_localizer.h"
#include "engine/project/session.h"
#include "maps/occupancy_grid.h"
#include "tests/testing/project_session.h"
#include "tests/testing/registry.h"

namespace locstudio {
namespace {

namespace fs = std::filesystem;

TEST(VacfPipelineTest, ParametersAreItsSectionAndItsInputsOnce) {
  auto factory = testing::Registry()->MakeFactory("vacf");
  ASSERT_TRUE(factory.ok()) << factory.status().ToString();
  std::vector<ConfigView> views = (*factory)->Parameters();
  std::vector<std::string> sections;
  for (const auto& v : views) sections.push_back(v.section());
  EXPECT_EQ(sections, (std::vector<std::string>{"vacf", "lidar_odom", "mcl", "emcl2", "vio_ekf", "vo"}));
  // The filter's, the pipeline's and the camera nodes' keys.
  for (const char* key : {"human_min", "human_max", "epsilon", "iterations", "graph", "heading", "direction_source",
                          "max_linear_velocity", "correction_gain", "correction", "pl", "voe", "feedback",
                          "pl_reseed_distance", "people.detector", "people.rate", "flow.threshold"}) {
    EXPECT_NE(views[0].Find(key), nullptr) << "vacf." << key;
  }
  // Overrides reach the sections, bad values are refused naming the key.
  EXPECT_TRUE(ApplyOverride("vacf.voe=vio_ekf", views).ok());
  EXPECT_TRUE(ApplyOverride("vo.on_failure=hold", views).ok());
  EXPECT_TRUE(ApplyOverride("emcl2.num_particles=300", views).ok());
  EXPECT_TRUE((*factory)->Validate().ok());
  ASSERT_TRUE(ApplyOverride("vacf.epsilon=0.5", views).ok());  // in range, but Eq. 5 would not converge
  const Status s = (*factory)->Validate();
  ASSERT_FALSE(s.ok());
  EXPECT_NE(s.message().find("vacf.epsilon"), std::string::npos) << s.message();

  const LocalizerEntry* entry = testing::Registry()->Find("vacf");
  ASSERT_NE(entry, nullptr);
  EXPECT_TRUE(entry->needs_map);
  EXPECT_TRUE(entry->needs_camera);
}

TEST(VacfPipelineTest, RefusesALogWithoutCameraAndAGlobalStart) {
  auto factory = testing::Registry()->MakeFactory("vacf");
  ASSERT_TRUE(factory.ok());
  auto grid = std::make_shared<OccupancyGrid>(100, 100, 0.05, Pose2());
  auto localizer = (*factory)->Create(grid, 1);
  ASSERT_TRUE(localizer.ok()) << localizer.status().ToString();
  SensorLogInfo info;
  Status s = (*localizer)->SetLogInfo(info);
  ASSERT_FALSE(s.ok());
  EXPECT_NE(s.message().find("no camera"), std::string::npos) << s.message();
  info.has_camera = true;
  info.extrinsics.push_back({"camera", Pose3()});
  ASSERT_TRUE((*localizer)->SetLogInfo(info).ok());
  s = (*localizer)->Reset(InitialPose::Global());
  ASSERT_FALSE(s.ok());
  EXPECT_NE(s.message().find("start pose"), std::string::npos) << s.message();
  EXPECT_TRUE((*localizer)->Reset(InitialPose::At(Pose2(1, 1, 0))).ok());
  EXPECT_EQ((*localizer)->StepKind(), SensorKind::kLaserScan);
}

// A cut of the dynamic corridor with the pipelines `pipelines` (name and
// params) and the inputs run alone: lidar_odom, emcl2, mcl, vo.
std::unique_ptr<Session> OpenCorridorCut(double duration_s,
                                         const std::vector<std::pair<std::string, std::string>>& vacf_runs) {
  const std::string scenario =
      (fs::path(LOCSTUDIO_PROJECT_TEST_SOURCE_DIR) / "projects" / "dynamic-corridor" / "scenario.yaml").string();
  std::string text =
      "name: dynamic-corridor-cut\ninput:\n  simulate: " + scenario +
      "\n  set: [scenario.duration=" + std::to_string(duration_s) +
      ", camera.enabled=true]\nmap:\n  build: ground_truth\nground_truth_points:\n  every: 2\npipelines:\n";
  for (const auto& [name, params] : vacf_runs) {
    text += "  - {name: " + name + ", pipeline: vacf, seed: 1, init: gt, params: {vacf: {" + params + "}}}\n";
  }
  for (const char* input : {"lidar_odom", "emcl2", "mcl", "vo"}) {
    text += std::string("  - {name: ") + input + ", pipeline: " + input + ", seed: 1, init: gt}\n";
  }
  return testing::OpenProjectText(text, "dynamic-corridor/project.yaml");
}

// The run, when it has an evaluation at the ground-truth points.
std::shared_ptr<const PipelineRun> RunEvaluated(Session& session, std::size_t index) {
  auto run = testing::RunEvaluated(session, index);
  return run && run->evaluation->gt_points ? run : nullptr;
}

std::string RmseLine(const std::string& name, const GtPointsResult& g) {
  char line[160];
  std::snprintf(line, sizeof line, "%-10s RMSE x %.3f y %.3f yaw %.2f deg xy %.3f m\n", name.c_str(), g.rmse_x_m,
                g.rmse_y_m, g.rmse_yaw_deg, g.rmse_xy_m);
  return line;
}

// The first 20 s of the corridor: VACF with its defaults (EMCL2 as PL)
// and with MCL as PL, against the inputs run alone. With feedback odometry
// PL is the one absolute input and the consensus follows it: here EMCL2
// lags along the corridor (the worst input) and vacf is as good as it;
// with MCL, which holds, vacf is as good as the best input (within 10 %
// and 5 mm, the ground-truth points' own scatter at this length). Measured
// (seed 1, the corridor with its rooms): lidar_odom 0.042, emcl2 0.132,
// mcl 0.029, vo 0.024; vacf 0.130, vacf with mcl 0.027 m xy.
TEST(VacfPipelineTest, DynamicCorridorCutFollowsItsAbsoluteInput) {
  auto session = OpenCorridorCut(
      20.0, {{"vacf", "people.detector: simulated"}, {"vacf_mcl", "people.detector: simulated, pl: mcl"}});
  ASSERT_NE(session, nullptr);
  const std::size_t scans = session->log().Count(SensorKind::kLaserScan);
  const auto vacf = RunEvaluated(*session, 0);
  ASSERT_NE(vacf, nullptr);

  // One step per scan, each with the consensus's diagnostics.
  const auto& diags = vacf->run.diagnostics;
  EXPECT_EQ(vacf->run.trajectory.size(), scans);
  ASSERT_EQ(diags.size(), scans);
  std::set<int> modes, directions;
  int counted = 0, with_inputs = 0;
  for (const StepDiagnostics& d : diags) {
    modes.insert(d.consensus_mode);
    directions.insert(d.flow_direction);
    if (d.people >= 0) ++counted;
    if (std::isfinite(d.inputs[0].x) && std::isfinite(d.inputs[1].x) && std::isfinite(d.inputs[2].x)) ++with_inputs;
    EXPECT_TRUE(std::isfinite(d.update_time_ms));
  }
  EXPECT_GT(counted, static_cast<int>(scans) * 9 / 10);  // the counter's first result comes after one period
  EXPECT_EQ(with_inputs, static_cast<int>(scans));
  EXPECT_TRUE(directions.count(static_cast<int>(FlowDirection::kForward)))
      << "the robot drives the corridor forward at 1 m/s";
  EXPECT_GE(modes.size(), 2u) << "people come and go in view: more than one branch of Algorithm 3";
  EXPECT_FALSE(vacf->run.snapshots.empty()) << "PL's particles";

  const auto vacf_mcl = RunEvaluated(*session, 1);
  ASSERT_NE(vacf_mcl, nullptr);
  std::map<std::string, double> rmse;
  std::string report;
  for (std::size_t i = 2; i < 6; ++i) {
    const auto input = RunEvaluated(*session, i);
    ASSERT_NE(input, nullptr);
    rmse[input->spec.name] = input->evaluation->gt_points->rmse_xy_m;
    report += RmseLine(input->spec.name, *input->evaluation->gt_points);
  }
  const GtPointsResult& g = *vacf->evaluation->gt_points;
  const GtPointsResult& g_mcl = *vacf_mcl->evaluation->gt_points;
  report += RmseLine("vacf", g) + RmseLine("vacf_mcl", g_mcl);
  std::fputs(report.c_str(), stdout);
  EXPECT_GE(g.matched, 9u);
  const double worst = std::max({rmse["lidar_odom"], rmse["emcl2"], rmse["vo"]});
  EXPECT_LE(g.rmse_xy_m, worst) << report;
  EXPECT_LE(g.rmse_xy_m, 1.1 * rmse["emcl2"]) << report;
  const double best_mcl = std::min({rmse["lidar_odom"], rmse["mcl"], rmse["vo"]});
  EXPECT_LE(g_mcl.rmse_xy_m, 1.1 * best_mcl + 0.005) << report;
}

TEST(VacfPipelineTest, HogOnItsWorkerRunsTheSameTwice) {
  // The people counter's worker is pipelined, never raced: the same seed
  // gives the same trajectory and counts bit for bit.
  auto session = OpenCorridorCut(4.0, {{"vacf", "people.detector: hog"}});
  ASSERT_NE(session, nullptr);
  auto a = session->RunPipeline(0);
  auto b = session->RunPipeline(0);
  ASSERT_TRUE(a.ok() && b.ok());
  const Trajectory& ta = (*a)->run.trajectory;
  const Trajectory& tb = (*b)->run.trajectory;
  ASSERT_EQ(ta.size(), tb.size());
  ASSERT_GT(ta.size(), 30u);
  for (std::size_t i = 0; i < ta.size(); ++i) {
    ASSERT_EQ(ta.poses()[i].stamp, tb.poses()[i].stamp);
    ASSERT_EQ(ta.poses()[i].pose.translation(), tb.poses()[i].pose.translation()) << i;
  }
  int counted = 0;
  for (std::size_t i = 0; i < (*a)->run.diagnostics.size(); ++i) {
    EXPECT_EQ((*a)->run.diagnostics[i].people, (*b)->run.diagnostics[i].people) << i;
    EXPECT_EQ((*a)->run.diagnostics[i].flow_direction, (*b)->run.diagnostics[i].flow_direction) << i;
    if ((*a)->run.diagnostics[i].people >= 0) ++counted;
  }
  EXPECT_GT(counted, 0);
}

}  // namespace
}  // namespace locstudio
