// The study view in the main window: a study folder opens into the Pareto
// plot and the front's table; a point chosen there (as a click does) loads
// its values into the parameter panel and re-runs its pipeline live, and
// a click on the plot picks the nearest point.

#include <gtest/gtest.h>

#include <QChartView>
#include <QTest>

#include <cstdlib>
#include <filesystem>

#include "app/gui/studio_window.h"
#include "engine/core/sha256.h"
#include "engine/study/study_rows.h"
#include "tests/studio/open_project.h"
#include "tests/testing/test_data.h"
#include "widgets/studio/parameter_panel.h"
#include "widgets/studio/runs_model.h"
#include "widgets/studio/study_view.h"

namespace locstudio {
namespace {

namespace fs = std::filesystem;

StudyRow Row(int point, int seed, const std::string& z_hit, const std::string& particles, double ate, double cpu) {
  StudyRow r;
  r.point = point;
  r.project = "project.yaml";
  r.pipeline = "amcl";
  r.seed = seed;
  r.params = {{"amcl.laser_z_hit", z_hit}, {"amcl.max_particles", particles}};
  r.metrics = {{"ate", ate}, {"cpu_per_update", cpu}};
  r.ok = true;
  r.run_key = "k" + std::to_string(point) + "_" + std::to_string(seed);
  return r;
}

// dir/project.yaml (a short corridor, amcl and odom), dir/study.yaml and
// the folder dir/run with four points' rows: A (ate 1, cpu 5), B (2, 2),
// C (3, 3), D (0.5, 10); the front D, A, B.
void WriteStudyFolder(const testing::TempDir& dir) {
  const std::string scenario =
      (fs::path(LOCSTUDIO_TEST_SOURCE_DIR) / "projects/static-corridor/scenario.yaml").string();
  testing::WriteText(dir.File("project.yaml"),
                     "schema_version: 1\nname: small\ninput:\n  simulate: " + scenario +
                         "\n  set: [scenario.duration=4, lidar.beams=90, camera.enabled=false]\n"
                         "map: {build: ground_truth}\nground_truth_points: {every: 2}\npipelines:\n"
                         "  - {name: amcl, pipeline: amcl, seed: 3, params: {amcl: {max_particles: 200, "
                         "min_particles: 100}}}\n  - {name: odom, pipeline: lidar_odom}\n");
  const std::string text =
      "schema_version: 1\nname: t\nproject: project.yaml\npipelines: [amcl]\n"
      "parameters:\n  amcl.laser_z_hit: {values: [0.6, 0.9]}\n  amcl.max_particles: {values: [200, 400]}\n"
      "seeds: [1]\nobjectives: [{metric: ate}, {metric: cpu_per_update}]\n";
  testing::WriteText(dir.File("study.yaml"), text);
  fs::create_directories(dir.File("run"));
  testing::WriteText(dir.File("run/study.yaml"), text);
  testing::WriteText(dir.File("run/manifest.json"),
                     "{\"study_file\": \"" + dir.File("study.yaml") + "\", \"study_sha256\": \"" + Sha256Hex(text) +
                         "\", \"program_version\": \"x\", \"git_id\": \"y\", \"shard\": \"1/1\"}\n");
  std::string jsonl;
  for (const StudyRow& r : {Row(0, 1, "0.6", "200", 1, 5), Row(1, 1, "0.6", "400", 2, 2), Row(2, 1, "0.9", "200", 3, 3),
                            Row(3, 1, "0.9", "400", 0.5, 10)}) {
    jsonl += StudyRowJson(r) + "\n";
  }
  testing::WriteText(dir.File("run/rows.jsonl"), jsonl);
}

TEST(StudyViewTest, AChosenPointIsLoadedAndRunLive) {
  testing::TempDir dir;
  WriteStudyFolder(dir);
  StudioWindow window;
  ASSERT_TRUE(testing::ShowAndOpen(&window, dir.File("project.yaml"), 2));
  const int runs_before = window.runsModel()->rowCount();
  EXPECT_FALSE(window.openStudy(QString::fromStdString(dir.File("nowhere"))).isEmpty());
  ASSERT_EQ(window.openStudy(QString::fromStdString(dir.File("run"))), QString());
  StudyView* view = window.studyView();
  ASSERT_NE(view, nullptr);
  ASSERT_TRUE(QTest::qWaitForWindowExposed(view));
  EXPECT_EQ(view->points().size(), 4u);
  EXPECT_EQ(view->front(), (std::vector<std::size_t>{3, 0, 1}));
  // The plot's coordinates are (cpu, ate): (9.8, 0.6) is nearest D.
  EXPECT_EQ(view->pointAt(QPointF(9.8, 0.6)), 3);
  EXPECT_EQ(view->pointAt(QPointF(2.1, 2.2)), 1);
  if (const char* shots = std::getenv("LOCSTUDIO_SCREENSHOT_DIR"))
    view->grab().save(QString(shots) + "/study_view.png");
  view->choosePoint(3);
  EXPECT_EQ(window.parameterPanel()->value("amcl", "amcl.laser_z_hit"), "0.9");
  EXPECT_EQ(window.parameterPanel()->value("amcl", "amcl.max_particles"), "400");
  EXPECT_EQ(window.parameterPanel()->selectedPipelines(), (std::vector<std::string>{"amcl"}));
  ASSERT_TRUE(testing::WaitForRuns(&window, runs_before + 1));
  const RunRecord& latest = *window.runsModel()->runs().back();
  EXPECT_EQ(latest.pipeline, "amcl");
  ASSERT_TRUE(latest.result) << latest.error;
  const auto has = [&](const std::string& a) {
    return std::find(latest.assignments.begin(), latest.assignments.end(), a) != latest.assignments.end();
  };
  EXPECT_TRUE(has("amcl.laser_z_hit=0.9"));
  EXPECT_TRUE(has("amcl.max_particles=400"));
  // A point of a pipeline the project does not have is refused.
  PointSummary other = view->points()[0];
  other.pipeline = "emcl2";
  EXPECT_FALSE(window.applyStudyPoint(other));
}

}  // namespace
}  // namespace locstudio
