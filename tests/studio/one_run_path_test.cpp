// One run path: a project opened in the studio's model (OpenWorkspace, the
// parameter panel's specs, ExecuteRun as the RunManager calls it) and the
// same project run by the real `locstudio-batch report` give the same
// trajectories bit for bit and the same metrics — on the simulated dynamic
// corridor and on a real CARMEN log, with the project's own parameters and
// with a parameter set and a mask the studio saved beside the project
// (`report --param-set`, the command "Copy batch command" prints).

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>
#include <sys/wait.h>

#include <array>
#include <cstdio>
#include <filesystem>
#include <fstream>

#include "engine/core/file_util.h"
#include "engine/io/trajectory_io.h"
#include "engine/pipeline/default_registry.h"
#include "engine/project/mask.h"
#include "tests/studio/corridor_project.h"
#include "tests/testing/test_data.h"
#include "widgets/studio/batch_command.h"
#include "widgets/studio/map_tools.h"
#include "widgets/studio/parameter_panel.h"
#include "widgets/studio/run_job.h"
#include "widgets/studio/workspace.h"

namespace locstudio {
namespace {

namespace fs = std::filesystem;

using BatchResult = testing::CommandResult;

BatchResult RunShell(const std::string& command) { return testing::RunCommand(command); }

std::shared_ptr<const LocalizerRegistry> Registry() {
  static const auto registry = std::make_shared<const LocalizerRegistry>(MakeDefaultRegistry());
  return registry;
}

// The studio's runs of every pipeline the panel ticks, as the window makes them.
std::vector<RunRecord> StudioRuns(const Workspace& ws, const ParameterPanel& panel) {
  std::vector<RunRecord> out;
  const auto map = std::make_shared<const OccupancyGrid>(MaskedMap(ws.map, ws.mask));
  for (const std::string& name : panel.selectedPipelines()) {
    RunRequest r;
    r.session = ws.session;
    r.spec = panel.spec(name);
    r.parameter_set = panel.currentSetLabel().toStdString();
    r.assignments = panel.assignments(name);
    r.map = map;
    r.gt_points = ws.gt_points;
    auto record = ExecuteRun(r, {}, {});
    EXPECT_TRUE(record.ok()) << name << ": " << record.status().message();
    if (record.ok()) out.push_back(std::move(*record));
  }
  return out;
}

std::string TumText(const Trajectory& t, const testing::TempDir& tmp) {
  const std::string path = tmp.File("studio.tum");
  EXPECT_TRUE(WriteTumTrajectory(path, t).ok());
  auto text = ReadFileToString(path);
  return text.ok() ? *text : std::string();
}

// The batch report's figures for `name` against the studio's record.
void ExpectSameAsBatch(const RunRecord& studio, const std::string& report_dir, const testing::TempDir& tmp) {
  SCOPED_TRACE(studio.pipeline);
  const auto batch_tum = ReadFileToString(report_dir + "/runs/" + studio.pipeline + "/trajectory.tum");
  ASSERT_TRUE(batch_tum.ok()) << batch_tum.status().message();
  ASSERT_FALSE(studio.result->trajectory.empty());
  EXPECT_TRUE(*batch_tum == TumText(studio.result->trajectory, tmp)) << "trajectories differ";
  std::ifstream in(report_dir + "/metrics.json");
  const nlohmann::json metrics = nlohmann::json::parse(in);
  const nlohmann::json* entry = nullptr;
  for (const auto& p : metrics["pipelines"]) {
    if (p["name"] == studio.pipeline) entry = &p;
  }
  ASSERT_NE(entry, nullptr);
  const auto& m = (*entry)["metrics"];
  EXPECT_EQ(m["ate_rmse_m"].get<double>(), studio.metrics.ate_rmse_m);
  EXPECT_EQ(m["ate_max_m"].get<double>(), studio.metrics.ate_max_m);
  if (studio.gt_points) {
    EXPECT_EQ(m["gt_rmse_xy_m"].get<double>(), studio.metrics.gt_rmse_xy_m);
    EXPECT_EQ(m["gt_rmse_yaw_deg"].get<double>(), studio.metrics.gt_rmse_yaw_deg);
  }
  EXPECT_EQ((*entry)["seed"].get<std::uint64_t>(), studio.seed);
}

BatchResult Report(const std::string& args) { return RunShell(std::string(LOCSTUDIO_BATCH) + " report " + args); }

class OneRunPath : public ::testing::Test {
 protected:
  // Opens `project_file` in the studio's model, runs every pipeline and the
  // batch report (`extra` arguments), and compares them.
  void Compare(Workspace& ws, ParameterPanel& panel, const std::string& batch_args) {
    const auto studio = StudioRuns(ws, panel);
    ASSERT_EQ(studio.size(), panel.pipelines().size());
    const std::string out = tmp_.File("report-" + std::to_string(++reports_));
    const auto r = Report(batch_args + " --out " + out);
    ASSERT_EQ(r.exit_code, 0) << r.output;
    for (const RunRecord& record : studio) ExpectSameAsBatch(record, out, tmp_);
  }

  testing::TempDir tmp_;
  int reports_ = 0;
};

TEST_F(OneRunPath, DynamicCorridorWithTheProjectsParametersThenATunedSetAndAMask) {
  const fs::path dir = tmp_.path() / "corridor";
  ASSERT_TRUE(testing::CopyCorridorProject(dir, 60));
  const std::string project = (dir / "project.yaml").string();
  auto ws = OpenWorkspace(project, Registry());
  ASSERT_TRUE(ws.ok()) << ws.status().message();
  ParameterPanel panel;
  ASSERT_TRUE(panel.setPipelines(Registry(), ws->pipelines()).isEmpty());
  // The studio runs what the project lists, by its names.
  EXPECT_EQ(panel.selectedPipelines(), (std::vector<std::string>{"mcl", "amcl", "emcl2", "lidar_odom"}));
  EXPECT_EQ(panel.value("emcl2", "emcl2.num_particles"), "500");
  Compare(*ws, panel, project);

  // Tuned in the studio: two values, another seed, a painted mask; saved
  // beside the project as the studio saves them.
  ASSERT_TRUE(panel.setValue("amcl", "amcl.max_particles", "1200").isEmpty());
  ASSERT_TRUE(panel.setValue("mcl", "mcl.particles", "700").isEmpty());
  panel.setSeed(7);
  ASSERT_TRUE(panel.saveSet("tuned"));
  ASSERT_TRUE(WriteParameterSets(ParameterSetsPath(*ws), panel.exportSets()).ok());
  for (int i : RectCells(ws->map, ClampedCell(ws->map, {8.0, -1.0}), ClampedCell(ws->map, {20.0, 3.5}))) {
    ws->mask.mutable_cells()[static_cast<std::size_t>(i)] = OccupancyGrid::kOccupied;
  }
  ASSERT_TRUE(SaveMask(*ws).ok());
  BatchCommandInputs in;
  in.project_file = project;
  in.param_set = "tuned";
  const auto command = BatchCommand(in);
  ASSERT_TRUE(command.ok()) << command.status().message();
  EXPECT_NE(command->find("report " + project + " --param-set tuned"), std::string::npos) << *command;
  Compare(*ws, panel, project + " --param-set tuned");
}

TEST_F(OneRunPath, RealCarmenLogWithAmclAndMcl) {
  LS_REQUIRE_DATA("carmen/aces-corrected.log.gz");
  const std::string project = tmp_.File("project.yaml");
  testing::WriteText(project, "schema_version: 1\nname: aces\ninput:\n  log: " +
                                  testing::DataPath("carmen/aces-corrected.log.gz").string() +
                                  "\nmap: {build: ground_truth}\nground_truth_points: {every: 60}\npipelines:\n"
                                  "  - name: amcl\n    pipeline: amcl\n    seed: 1\n"
                                  "    params: {amcl: {laser_model_type: likelihood_field_prob, alpha1: 0.05, "
                                  "alpha2: 0.05, alpha3: 0.05, alpha4: 0.05}}\n"
                                  "  - {name: mcl, pipeline: mcl, seed: 1}\n");
  auto ws = OpenWorkspace(project, Registry());
  ASSERT_TRUE(ws.ok()) << ws.status().message();
  ParameterPanel panel;
  ASSERT_TRUE(panel.setPipelines(Registry(), ws->pipelines()).isEmpty());
  EXPECT_EQ(panel.selectedPipelines(), (std::vector<std::string>{"amcl", "mcl"}));
  Compare(*ws, panel, project);
}

}  // namespace
}  // namespace locstudio
