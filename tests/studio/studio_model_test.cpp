// Model-level pieces of the studio: the parameter panel built from a
// project's pipelines (names, values, seeds, initial poses), its sets and
// their import/export, keyframe selection on a hand-made log, and undoable
// GT-point edits on a QUndoStack. (The parameter-sets file itself is tested
// in tests/project/parameter_sets_test.cpp.)

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include <QCheckBox>
#include <QSignalSpy>
#include <QSpinBox>
#include <QUndoStack>

#include "engine/project/project.h"
#include "tests/testing/registry.h"
#include "tests/testing/test_data.h"
#include "widgets/studio/gt_points_model.h"
#include "widgets/studio/keyframes.h"
#include "widgets/studio/parameter_panel.h"
#include "widgets/studio/run_compare.h"
#include "widgets/studio/seed_group.h"

namespace locstudio {
namespace {

std::vector<PipelineSpec> AmclAndEmcl2() {
  PipelineSpec amcl;
  amcl.name = "amcl";
  amcl.pipeline = "amcl";
  amcl.seed = 4;
  PipelineSpec emcl2;
  emcl2.name = "emcl2_fast";
  emcl2.pipeline = "emcl2";
  emcl2.seed = 4;
  emcl2.init = "global";
  emcl2.Set("emcl2", "num_particles", "500");
  return {amcl, emcl2};
}

TEST(ParameterPanelSets, TheProjectsPipelinesByTheirNamesWithTheirValuesSeedsAndInitialPoses) {
  ParameterPanel panel;
  ASSERT_TRUE(panel.setPipelines(testing::Registry(), AmclAndEmcl2()).isEmpty());
  EXPECT_EQ(panel.pipelines(), (std::vector<std::string>{"amcl", "emcl2_fast"}));
  EXPECT_EQ(panel.selectedPipelines(), panel.pipelines()) << "every project pipeline runs at open";
  EXPECT_EQ(panel.value("emcl2_fast", "emcl2.num_particles"), "500");
  EXPECT_EQ(panel.assignments("emcl2_fast"), (std::vector<std::string>{"emcl2.num_particles=500"}));
  EXPECT_EQ(panel.seed(), 4u);
  EXPECT_EQ(panel.currentSetLabel(), "project");
  const PipelineSpec spec = panel.spec("emcl2_fast");
  EXPECT_EQ(spec.pipeline, "emcl2");
  EXPECT_EQ(spec.init, "global");
  EXPECT_EQ(spec.seed, 4u);
  ASSERT_EQ(spec.params.size(), 1u);
  EXPECT_EQ(spec.params[0].section + "." + spec.params[0].key + "=" + spec.params[0].value, "emcl2.num_particles=500");
  EXPECT_EQ(panel.compareSets("default", "project").toStdString(),
            "amcl:\n  seed: 1 | 4\nemcl2_fast:\n  seed: 1 | 4\n  emcl2.num_particles: 1000 | 500");
  // The tick boxes carry the project's names.
  QStringList ticks;
  for (QCheckBox* cb : panel.findChildren<QCheckBox*>()) {
    if (cb->text() == "amcl" || cb->text() == "emcl2_fast") ticks << cb->text();
  }
  EXPECT_EQ(ticks.size(), 2);
  // "project" is built in: not exported, not overwritten by the user.
  EXPECT_FALSE(panel.saveSet("project"));
  EXPECT_TRUE(panel.exportSets().empty());
  // A bad project value is reported, the others still apply.
  auto bad = AmclAndEmcl2();
  bad[1].params.clear();
  bad[1].Set("emcl2", "num_particles", "-3");
  EXPECT_TRUE(panel.setPipelines(testing::Registry(), bad).contains("num_particles"));
}

TEST(ParameterPanelSets, SeedsPerPipelineTheSeedBoxSetsThemAllAndSetsRoundTrip) {
  ParameterPanel panel;
  ASSERT_TRUE(panel.setPipelines(testing::Registry(), AmclAndEmcl2()).isEmpty());
  QSignalSpy saved(&panel, &ParameterPanel::setsChanged);
  ASSERT_TRUE(panel.setValue("amcl", "amcl.max_particles", "1500").isEmpty());
  panel.seedBox()->setValue(9);
  EXPECT_EQ(panel.seedOf("amcl"), 9u);
  EXPECT_EQ(panel.seedOf("emcl2_fast"), 9u);
  panel.setSeedOf("emcl2_fast", 2);
  EXPECT_EQ(panel.seedBox()->value(), -1) << "the seed box says the seeds differ";
  EXPECT_EQ(panel.seedBox()->text(), "mixed");
  EXPECT_EQ(panel.spec("emcl2_fast").seed, 2u);
  EXPECT_EQ(panel.currentSetLabel(), "project*");
  ASSERT_TRUE(panel.saveSet("nine"));
  EXPECT_EQ(saved.count(), 1);
  EXPECT_EQ(panel.currentSetLabel(), "nine");
  ASSERT_TRUE(panel.loadSet("project"));
  EXPECT_EQ(panel.seed(), 4u);
  EXPECT_EQ(panel.compareSets("project", "nine").toStdString(),
            "amcl:\n  seed: 4 | 9\n  amcl.max_particles: 2000 | 1500\nemcl2_fast:\n  seed: 4 | 2");
  const auto exported = panel.exportSets();
  ASSERT_EQ(exported.size(), 1u);
  EXPECT_EQ(exported[0].SeedOf("amcl"), 9u);
  EXPECT_EQ(exported[0].SeedOf("emcl2_fast"), 2u);
  ParameterPanel other;
  ASSERT_TRUE(other.setPipelines(testing::Registry(), AmclAndEmcl2()).isEmpty());
  other.importSets(exported);
  EXPECT_TRUE(other.setNames().contains("nine"));
  ASSERT_TRUE(other.loadSet("nine"));
  EXPECT_EQ(other.seedOf("amcl"), 9u);
  EXPECT_EQ(other.seedOf("emcl2_fast"), 2u);
  EXPECT_EQ(other.value("amcl", "amcl.max_particles"), "1500");
  EXPECT_EQ(other.value("emcl2_fast", "emcl2.num_particles"), "500");
}

// A log with a camera frame every 0.2 m along x (1 m/s, 5 Hz), then a turn
// in place of 20 degrees at the end.
TEST(Keyframes, AMarkerEachTimeTheCameraMovedHalfAMetreOrTurned15Degrees) {
  SensorLog log;
  log.has_camera = true;
  Trajectory gt;
  for (int i = 0; i <= 15; ++i) {
    const Timestamp t = SecondsToStamp(0.2 * i);
    gt.Add(t, Pose2(0.2 * i, 0.0, 0.0));
    RgbdFrame f;
    f.stamp = t;
    log.Add(f);
  }
  const Timestamp turn = SecondsToStamp(3.4);
  gt.Add(turn, Pose2(3.0, 0.0, 20.0 * std::numbers::pi / 180.0));
  RgbdFrame f;
  f.stamp = turn;
  log.Add(f);
  const auto k = SelectKeyframes(log, gt);
  // x = 0, 0.6, 1.2, 1.8, 2.4, 3.0 (0.4 m is not enough), then the turn.
  ASSERT_EQ(k.size(), 7u);
  EXPECT_NEAR(k[1].T_map_camera.x(), 0.6, 1e-9);
  EXPECT_NEAR(k[5].T_map_camera.x(), 3.0, 1e-9);
  EXPECT_EQ(k[6].stamp, turn);
  EXPECT_EQ(NearestKeyframe(k, {1.25, 0.05}, 0.2), 2);
  EXPECT_EQ(NearestKeyframe(k, {1.5, 1.0}, 0.2), -1);
  log.has_camera = false;
  EXPECT_TRUE(SelectKeyframes(log, gt).empty());
}

TEST(GtPointsUndo, EveryEditIsOneUndoableCommand) {
  std::vector<GroundTruthPoint> points;
  GtPointsModel model;
  QUndoStack stack;
  model.reset(&points, 0);
  model.setUndoStack(&stack);
  QSignalSpy changed(&model, &GtPointsModel::pointsChanged);
  GroundTruthPoint p;
  p.x_m = 1.0;
  p.y_m = 2.0;
  model.addPoint(p);
  ASSERT_EQ(points.size(), 1u);
  EXPECT_EQ(points[0].name, "P1");
  model.movePoint(0, 3.0, 4.0);
  model.setHeading(0, std::numbers::pi / 2);
  ASSERT_TRUE(model.setData(model.index(0, GtPointsModel::kTime), "2.5", Qt::EditRole));
  EXPECT_FALSE(model.setData(model.index(0, GtPointsModel::kX), "abc", Qt::EditRole));
  EXPECT_EQ(stack.count(), 4);
  EXPECT_EQ(points[0].stamp, SecondsToStamp(2.5));
  stack.undo();
  EXPECT_EQ(points[0].stamp, 0);
  stack.undo();
  EXPECT_NEAR(points[0].yaw_rad, 0.0, 1e-12);
  stack.undo();
  EXPECT_EQ(points[0].x_m, 1.0);
  EXPECT_EQ(points[0].y_m, 2.0);
  stack.redo();
  EXPECT_EQ(points[0].x_m, 3.0);
  model.removeRows({0});
  EXPECT_TRUE(points.empty());
  stack.undo();
  ASSERT_EQ(points.size(), 1u);
  EXPECT_EQ(points[0].x_m, 3.0);
  EXPECT_EQ(model.rowCount(), 1);
  EXPECT_GE(changed.count(), 9);
}

TEST(RunCompare, TheDiffNamesEachChangedValueBeforeAndAfterWithItsSectionOnce) {
  RunRecord base, run;
  base.pipeline = run.pipeline = "amcl";
  base.params = {{"amcl.alpha1", "0.2"}, {"amcl.alpha2", "0.2"}, {"amcl.max_particles", "2000"}, {"lost.window", "5"}};
  run.params = {{"amcl.alpha1", "0.6"}, {"amcl.alpha2", "0.2"}, {"amcl.max_particles", "500"}, {"lost.window", "7"}};
  run.seed = 7;
  EXPECT_EQ(ParameterDiff(base, run), "amcl.alpha1 0.2→0.6, max_particles 2000→500, lost.window 5→7, seed 1→7");
  EXPECT_EQ(ParameterDiff(base, base), "same parameters");
  RunRecord mcl;
  mcl.pipeline = "mcl";
  mcl.params = {{"mcl.particles", "1000"}};
  EXPECT_EQ(ParameterDiff(base, mcl), "pipeline amcl→mcl");
}

TEST(RunCompare, ATableRowDiffersWhenItsValuesAreNotAllEqual) {
  const ParameterTable t = CompareParameters(
      {"a", "b"}, {{{"amcl", {{"seed", "1"}, {"amcl.x", "2"}}}}, {{"amcl", {{"seed", "1"}, {"amcl.x", "3"}}}}});
  ASSERT_EQ(t.rows.size(), 2u);
  EXPECT_FALSE(t.rows[0].differs);
  EXPECT_TRUE(t.rows[1].differs);
  EXPECT_EQ(t.differing(), 1);
  EXPECT_EQ(DifferencesText(t), "amcl:\n  amcl.x: 2 | 3");
}

TEST(SeedGroup, MeanAndSampleStdOverTheSeedsAndTheBandAtTheStampsEverySeedHas) {
  // Three seeds' ATE errors: at t = 1 s 1, 2 and 3 m (mean 2, sample std 1);
  // the third has no pose at t = 2 s, so the band leaves that stamp out.
  std::vector<EvaluationResult> evals(3);
  std::vector<std::shared_ptr<RunRecord>> seeds;
  const double ate[] = {0.1, 0.2, 0.6};
  for (int i = 0; i < 3; ++i) {
    evals[i].ate.stamps = {SecondsToStamp(101.0)};
    evals[i].ate.errors_m = {1.0 + i};
    if (i < 2) evals[i].ate.stamps.push_back(SecondsToStamp(102.0)), evals[i].ate.errors_m.push_back(5.0);
    auto r = std::make_shared<RunRecord>();
    r->pipeline = "amcl";
    r->seed = static_cast<std::uint64_t>(i + 1);
    r->evaluation = &evals[i];
    r->metrics.ate_rmse_m = ate[i];
    seeds.push_back(r);
  }
  const RunRecord group = MakeSeedGroup(seeds, {});
  ASSERT_TRUE(group.isSeedGroup());
  EXPECT_NEAR(group.metrics.ate_rmse_m, 0.3, 1e-12);
  EXPECT_NEAR(group.metrics_std.ate_rmse_m, std::sqrt((0.04 + 0.01 + 0.09) / 2), 1e-12);
  EXPECT_TRUE(std::isnan(group.metrics.gt_rmse_xy_m)) << "no seed has GT-point errors";
  EXPECT_EQ(SeedText(group), "1–3");
  const ErrorBand band = SeedErrorBand(group, SecondsToStamp(100.0));
  ASSERT_EQ(band.t_s.size(), 1u);
  EXPECT_DOUBLE_EQ(band.t_s[0], 1.0);
  EXPECT_DOUBLE_EQ(band.mean_m[0], 2.0);
  EXPECT_DOUBLE_EQ(band.std_m[0], 1.0);
}

}  // namespace
}  // namespace locstudio
