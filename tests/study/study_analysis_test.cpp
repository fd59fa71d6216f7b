// What a study's rows say, on hand-made rows with hand-computed answers:
// means over runs, the Pareto front (minimized and maximized objectives),
// the best and the balanced point, sensitivity (per value; quantile bins
// of a sampled range), grid heat maps, the best sets as param_sets.yaml
// entries the project accepts, and the study report's files.

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>

#include "engine/core/file_util.h"
#include "engine/core/sha256.h"
#include "engine/study/study_analysis.h"
#include "engine/study/study_report.h"
#include "tests/study/study_fixture.h"
#include "tests/testing/qt_plots.h"
#include "tests/testing/registry.h"
#include "tests/testing/test_data.h"

namespace locstudio {
namespace {

namespace fs = std::filesystem;

Study TwoObjectives() {
  Study s;
  s.name = "t";
  s.pipelines = {"amcl"};
  s.seeds = {1, 2};
  StudyParameter a;
  a.section = "amcl", a.key = "laser_z_hit";
  a.values = {"0.6", "0.9"};
  StudyParameter b;
  b.section = "amcl", b.key = "max_particles", b.integer = true;
  b.values = {"200", "400"};
  s.parameters = {a, b};
  s.metrics = {"ate", "cpu_per_update"};
  s.objectives = {{"ate", true}, {"cpu_per_update", true}};
  return s;
}

std::vector<StudyRow> FourPoints() { return testing::FourSyntheticPoints(); }

TEST(StudyAnalysisTest, MeansFrontAndBestPoints) {
  const Study s = TwoObjectives();
  std::vector<StudyRow> rows = FourPoints();
  StudyRow failed = testing::SyntheticStudyRow(3, 3, "0.9", "400", 100.0, 100.0);
  failed.ok = false;
  rows.push_back(failed);  // counts as a run, in no mean
  const std::vector<PointSummary> points = SummarizePoints(s, rows);
  ASSERT_EQ(points.size(), 4u);
  EXPECT_DOUBLE_EQ(points[0].Mean("ate"), 1.0);
  EXPECT_NEAR(points[0].metrics.at("ate").std, std::sqrt(0.5), 1e-12);
  EXPECT_DOUBLE_EQ(points[3].Mean("cpu_per_update"), 10.0);
  EXPECT_EQ(points[3].runs, 3);
  EXPECT_EQ(points[3].failed, 1);
  EXPECT_TRUE(std::isnan(points[0].Mean("kidnap_time")));

  const std::vector<std::size_t> front = ParetoFront(points, s.objectives);
  EXPECT_EQ(front, (std::vector<std::size_t>{3, 0, 1}));  // D, A, B by ate; C is beaten by B
  // Maximizing the CPU time instead: D beats every point in both.
  EXPECT_EQ(ParetoFront(points, {{"ate", true}, {"cpu_per_update", false}}), (std::vector<std::size_t>{3}));

  const std::vector<BestPoint> best = BestPoints(points, front, s.objectives);
  ASSERT_EQ(best.size(), 3u);
  EXPECT_EQ(best[0].why, "best ate");
  EXPECT_EQ(best[0].summary, 3u);
  EXPECT_EQ(best[1].summary, 1u);  // best cpu_per_update: B
  // Balanced: scaled over the front, ate D 0, A 1/3, B 1; cpu D 1, A 3/8, B 0: A is nearest (0, 0).
  EXPECT_EQ(best[2].why, "balanced (ate, cpu_per_update)");
  EXPECT_EQ(best[2].summary, 0u);
}

TEST(StudyAnalysisTest, SensitivityPerValueAndPerQuantileBin) {
  const Study s = TwoObjectives();
  const std::vector<StudyRow> rows = FourPoints();
  const SensitivityCurve c = Sensitivity(s, rows, 0, "ate");
  EXPECT_FALSE(c.binned);
  ASSERT_EQ(c.labels, (std::vector<std::string>{"0.6", "0.9"}));
  EXPECT_DOUBLE_EQ(c.y[0].mean, (0.5 + 1.5 + 2 + 2) / 4.0);
  EXPECT_DOUBLE_EQ(c.y[1].mean, (3 + 3 + 0.5 + 0.5) / 4.0);
  EXPECT_EQ(c.y[1].n, 4);
  // Quartiles of {0.5, 0.5, 3, 3} (z_hit 0.9): linear between order statistics.
  EXPECT_DOUBLE_EQ(c.quartiles[1][0], 0.5);
  EXPECT_DOUBLE_EQ(c.quartiles[1][1], 1.75);
  EXPECT_DOUBLE_EQ(c.quartiles[1][2], 3.0);
  // {0.5, 1.5, 2, 2} (z_hit 0.6): 25 % at 0.75 of the way from 0.5 to 1.5.
  EXPECT_DOUBLE_EQ(c.quartiles[0][0], 1.25);
  EXPECT_DOUBLE_EQ(c.quartiles[0][1], 1.75);
  EXPECT_DOUBLE_EQ(c.quartiles[0][2], 2.0);
  // A sampled range: eight runs at 1..8, ate = the value: four bins of two.
  Study lhs = s;
  lhs.method = SamplingMethod::kLhs;
  lhs.parameters[0].values.clear();
  lhs.parameters[0].has_range = true, lhs.parameters[0].low = 1, lhs.parameters[0].high = 8;
  std::vector<StudyRow> sampled;
  for (int i = 1; i <= 8; ++i) {
    StudyRow r = testing::SyntheticStudyRow(i, 1, std::to_string(i), "200", i, 1.0);
    r.params.resize(1);
    sampled.push_back(r);
  }
  const SensitivityCurve b = Sensitivity(lhs, sampled, 0, "ate", 4);
  EXPECT_TRUE(b.binned);
  ASSERT_EQ(b.x.size(), 4u);
  EXPECT_DOUBLE_EQ(b.x[0], 1.5);
  EXPECT_DOUBLE_EQ(b.y[3].mean, 7.5);
  EXPECT_EQ(b.labels[1], "3-4");
}

// The Pareto plot's axis: the front's worst x3, unless that hides nothing.
TEST(StudyAnalysisTest, FrontAxisEndsNearTheFrontWhenFewPointsAreFarOff) {
  const Study s = TwoObjectives();
  std::vector<StudyRow> rows = FourPoints();  // ate means A 1, B 2, C 3, D 0.5; front D, A, B
  std::vector<PointSummary> points = SummarizePoints(s, rows);
  const std::vector<std::size_t> front = ParetoFront(points, s.objectives);
  EXPECT_TRUE(std::isinf(FrontAxisEnd(points, front, "ate")));  // C at 3 < 2 x (3 x 2)
  // C lost: 100 m. The axis ends at 3 x the front's worst (B, 2 m).
  for (StudyRow& r : rows) {
    if (r.point == 2) r.metrics["ate"] = 100.0;
  }
  points = SummarizePoints(s, rows);
  EXPECT_DOUBLE_EQ(FrontAxisEnd(points, ParetoFront(points, s.objectives), "ate"), 6.0);
}

TEST(StudyAnalysisTest, GridHeatMapsHoldEachCellsMean) {
  const Study s = TwoObjectives();
  const std::vector<HeatMap> maps = GridHeatMaps(s, FourPoints(), "ate");
  ASSERT_EQ(maps.size(), 1u);
  const HeatMap& h = maps[0];
  EXPECT_EQ(h.x_parameter, "amcl.laser_z_hit");
  EXPECT_EQ(h.ys, (std::vector<std::string>{"200", "400"}));
  EXPECT_DOUBLE_EQ(h.cells[0][0].mean, 1.0);  // z_hit 0.6, 200 particles: A
  EXPECT_DOUBLE_EQ(h.cells[1][1].mean, 0.5);  // 0.9, 400: D
  Study random = s;
  random.method = SamplingMethod::kRandom;
  EXPECT_TRUE(GridHeatMaps(random, FourPoints(), "ate").empty());
}

std::string ProjectYaml() { return testing::StudyProjectYaml(LOCSTUDIO_STUDY_TEST_SOURCE_DIR); }

TEST(StudyAnalysisTest, BestSetsKeepTheProjectsSettingsAndLoadAsParameterSets) {
  testing::TempDir dir;
  testing::WriteText(dir.File("project.yaml"), ProjectYaml());
  auto project = Project::Load(dir.File("project.yaml"), *testing::Registry());
  ASSERT_TRUE(project.ok()) << project.status().ToString();
  const Study s = TwoObjectives();
  const std::vector<PointSummary> points = SummarizePoints(s, FourPoints());
  const std::vector<BestPoint> best = BestPoints(points, ParetoFront(points, s.objectives), s.objectives);
  const std::vector<ParameterSet> sets = BestParameterSets(s, *project, points, best);
  ASSERT_EQ(sets.size(), 3u);
  EXPECT_EQ(sets[0].name, "t best ate (point 3)");
  EXPECT_EQ(sets[0].assignments.at("amcl"),
            (std::vector<std::string>{"amcl.max_particles=400", "amcl.min_particles=100", "amcl.laser_z_hit=0.9"}));
  EXPECT_EQ(sets[0].assignments.count("odom"), 0u);
  EXPECT_EQ(sets[0].SeedOf("amcl"), 3u);
  auto back =
      ParseParameterSets(ParameterSetsToYaml(sets), "param_sets.yaml", project->pipelines, *testing::Registry());
  ASSERT_TRUE(back.ok()) << back.status().ToString();
  ASSERT_EQ(back->size(), 3u);
  std::vector<PipelineSpec> pipelines = project->pipelines;
  ASSERT_TRUE(ApplyParameterSet((*back)[2], &pipelines).ok());
  EXPECT_EQ(pipelines[0].seed, 3u);
}

TEST(StudyReportTest, WritesThePageThePlotsTheFrontAndTheSets) {
  testing::TempDir dir;
  testing::WriteSyntheticStudyFolder(dir, LOCSTUDIO_STUDY_TEST_SOURCE_DIR);
  const std::string text = testing::kSyntheticStudyYaml;
  auto summary = WriteStudyReport(dir.File("run"), dir.File("report"), *testing::Registry(), testing::PlotRenderer());
  ASSERT_TRUE(summary.ok()) << summary.status().ToString();
  EXPECT_EQ(summary->rows, 8u);
  EXPECT_EQ(summary->points, 4u);
  EXPECT_EQ(summary->front, 3u);
  EXPECT_EQ(summary->sets, 3u);
  auto html = ReadFileToString(dir.File("report/index.html"));
  ASSERT_TRUE(html.ok());
  EXPECT_NE(html->find("Pareto front: min ate against min cpu_per_update"), std::string::npos);
  EXPECT_NE(html->find("data:image/png;base64,"), std::string::npos);
  EXPECT_NE(html->find("class=\"heat\""), std::string::npos);
  EXPECT_NE(html->find("t balanced (ate, cpu_per_update) (point 0)"), std::string::npos);
  EXPECT_TRUE(fs::exists(dir.File("report/plots/pareto_1.png")));
  EXPECT_TRUE(fs::exists(dir.File("report/plots/sensitivity_0.png")));
  auto pareto = ReadFileToString(dir.File("report/pareto.csv"));
  ASSERT_TRUE(pareto.ok());
  EXPECT_EQ(std::count(pareto->begin(), pareto->end(), '\n'), 4);  // header + D, A, B
  EXPECT_EQ(pareto->find("3,amcl,0.9,400,0.5,0,"), pareto->find('\n') + 1) << *pareto;
  auto sets =
      ReadParameterSets(dir.File("report/param_sets.yaml"),
                        Project::Load(dir.File("project.yaml"), *testing::Registry())->pipelines, *testing::Registry());
  ASSERT_TRUE(sets.ok()) << sets.status().ToString();
  EXPECT_EQ(sets->size(), 3u);
  // A folder run from another version of the study file is refused.
  testing::WriteText(dir.File("study.yaml"), text + "# edited\n");
  EXPECT_FALSE(
      WriteStudyReport(dir.File("run"), dir.File("report2"), *testing::Registry(), testing::PlotRenderer()).ok());
}

}  // namespace
}  // namespace locstudio
