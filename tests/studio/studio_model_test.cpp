// Qt-free and model-level pieces of the studio: the parameter-sets file
// (round trip, strict errors with file:line, fuzzed variants), the parameter
// panel's project set, seed and set import/export, keyframe selection on a
// hand-made log, and undoable GT-point edits on a QUndoStack.

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include <QSignalSpy>
#include <QSpinBox>
#include <QUndoStack>

#include "engine/core/config_io.h"
#include "engine/pipeline/default_registry.h"
#include "engine/project/project.h"
#include "tests/testing/mutations.h"
#include "tests/testing/test_data.h"
#include "tests/testing/yaml_values.h"
#include "widgets/studio/gt_points_model.h"
#include "widgets/studio/keyframes.h"
#include "widgets/studio/parameter_panel.h"
#include "widgets/studio/parameter_sets.h"

namespace locstudio {
namespace {

std::vector<ParameterSet> TwoSets() {
  ParameterSet a;
  a.name = "fewer particles";
  a.seed = 7;
  a.assignments["amcl"] = {"amcl.max_particles=1500", "amcl.laser_z_hit=0.9"};
  ParameterSet b;
  b.name = "emcl2: wide";
  b.assignments["emcl2"] = {"emcl2.num_particles=300"};
  return {a, b};
}

TEST(ParameterSetsFile, RoundTripsThroughAnAtomicWrite) {
  testing::TempDir tmp;
  const std::string path = tmp.File(kParameterSetsFile);
  ASSERT_TRUE(WriteParameterSets(path, TwoSets()).ok());
  auto back = ReadParameterSets(path);
  ASSERT_TRUE(back.ok()) << back.status().message();
  EXPECT_EQ(*back, TwoSets());
}

TEST(ParameterSetsFile, AwkwardNamesRoundTrip) {
  std::vector<ParameterSet> sets;
  for (const std::string& v : testing::AwkwardYamlStrings()) {
    if (v.empty()) continue;  // a set needs a name
    ParameterSet s;
    s.name = v;
    s.seed = sets.size();
    s.assignments["amcl"] = {"amcl.laser_model_type=beam"};
    s.assignments["emcl2"] = {};
    sets.push_back(s);
  }
  const std::string yaml = ParameterSetsToYaml(sets);
  auto back = ParseParameterSets(yaml, "sets.yaml");
  ASSERT_TRUE(back.ok()) << back.status().message() << "\n" << yaml;
  EXPECT_EQ(*back, sets) << yaml;
  auto none = ParseParameterSets(ParameterSetsToYaml({}), "sets.yaml");
  ASSERT_TRUE(none.ok());
  EXPECT_TRUE(none->empty());
}

TEST(ParameterSetsFile, AMissingFileIsNoSets) {
  testing::TempDir tmp;
  auto sets = ReadParameterSets(tmp.File("nothing.yaml"));
  ASSERT_TRUE(sets.ok());
  EXPECT_TRUE(sets->empty());
}

TEST(ParameterSetsFile, BadValuesAreErrorsNamingFileAndLine) {
  const std::string head = "schema_version: 1\nsets:\n  - name: a\n    params:\n      amcl:\n";
  auto out_of_range = ParseParameterSets(head + "        amcl.max_particles: -5\n", "sets.yaml");
  ASSERT_FALSE(out_of_range.ok());
  EXPECT_NE(out_of_range.status().message().find("sets.yaml:6"), std::string::npos) << out_of_range.status().message();
  EXPECT_NE(out_of_range.status().message().find("max_particles"), std::string::npos);
  auto unknown_key = ParseParameterSets(head + "        amcl.no_such_key: 1\n", "sets.yaml");
  ASSERT_FALSE(unknown_key.ok());
  EXPECT_NE(unknown_key.status().message().find("sets.yaml:6"), std::string::npos) << unknown_key.status().message();
  auto unknown_pipeline = ParseParameterSets("sets:\n  - name: a\n    params: {nope: {}}\n", "sets.yaml");
  ASSERT_FALSE(unknown_pipeline.ok());
  EXPECT_NE(unknown_pipeline.status().message().find("sets.yaml:3"), std::string::npos)
      << unknown_pipeline.status().message();
  auto duplicate = ParseParameterSets("sets:\n  - {name: a}\n  - {name: a}\n", "sets.yaml");
  ASSERT_FALSE(duplicate.ok());
  EXPECT_NE(duplicate.status().message().find("sets.yaml:3: sets: duplicate name 'a'"), std::string::npos)
      << duplicate.status().message();
  EXPECT_FALSE(ParseParameterSets("sets:\n  - {name: a, colour: red}\n", "sets.yaml").ok());
  EXPECT_FALSE(ParseParameterSets("schema_version: 2\n", "sets.yaml").ok());
}

TEST(ParameterSetsFile, FuzzedVariantsGiveSetsOrAnErrorNamingTheFile) {
  const std::string valid = ParameterSetsToYaml(TwoSets());
  const LocalizerRegistry registry = MakeDefaultRegistry();
  int variants = 0, errors = 0;
  for (std::uint64_t seed = 5; seed <= 7; ++seed) {
    for (const auto& m : testing::Mutate(valid, seed)) {
      auto sets = ParseParameterSets(m.text, "fuzz.yaml");
      ++variants;
      if (!sets.ok()) {
        ++errors;
        EXPECT_EQ(sets.status().message().rfind("fuzz.yaml", 0), 0u) << m.name << ": " << sets.status().message();
        continue;
      }
      // Accepted: named sets whose every value applies and is finite and in range.
      for (const ParameterSet& set : *sets) {
        EXPECT_FALSE(set.name.empty()) << m.name;
        for (const auto& [pipeline, list] : set.assignments) {
          auto factory = registry.MakeFactory(pipeline);
          ASSERT_TRUE(factory.ok()) << m.name << ": " << pipeline;
          std::vector<ConfigView> views = (*factory)->Parameters();
          for (const std::string& a : list) EXPECT_TRUE(ApplyOverride(a, views).ok()) << m.name << ": " << a;
          for (const ConfigView& v : views) {
            EXPECT_TRUE(v.CheckRanges().ok()) << m.name << ": " << v.CheckRanges().message();
          }
        }
      }
    }
  }
  EXPECT_GT(errors, variants / 4);  // the mutations do reach the checks
  EXPECT_LT(errors, variants);      // and harmless ones are accepted
}

TEST(ParameterPanelSets, TheProjectsPipelineParametersBecomeTheCurrentProjectSet) {
  ParameterPanel panel;
  PipelineSpec amcl;
  amcl.name = "amcl";
  amcl.pipeline = "amcl";
  amcl.seed = 4;
  PipelineSpec emcl2;
  emcl2.name = "emcl2";
  emcl2.pipeline = "emcl2";
  emcl2.Set("emcl2", "num_particles", "500");
  ASSERT_TRUE(panel.applyProject({amcl, emcl2}).isEmpty());
  EXPECT_EQ(panel.value("emcl2", "emcl2.num_particles"), "500");
  EXPECT_EQ(panel.assignments("emcl2"), (std::vector<std::string>{"emcl2.num_particles=500"}));
  EXPECT_EQ(panel.seed(), 4u);
  EXPECT_EQ(panel.currentSetLabel(), "project");
  EXPECT_EQ(panel.compareSets("default", "project"), "emcl2.emcl2.num_particles: default | 500\nseed: 1 | 4");
  // "project" is built in: not exported, not overwritten by the user.
  EXPECT_FALSE(panel.saveSet("project"));
  EXPECT_TRUE(panel.exportSets().empty());
  // A bad project value is reported, the others still apply.
  PipelineSpec bad = emcl2;
  bad.params.clear();
  bad.Set("emcl2", "num_particles", "-3");
  EXPECT_TRUE(panel.applyProject({bad}).contains("num_particles"));
}

TEST(ParameterPanelSets, SetsCarryTheSeedAndExportImportRoundTrips) {
  ParameterPanel panel;
  QSignalSpy saved(&panel, &ParameterPanel::setsChanged);
  ASSERT_TRUE(panel.setValue("amcl", "amcl.max_particles", "1500").isEmpty());
  panel.seedBox()->setValue(9);
  EXPECT_EQ(panel.currentSetLabel(), "default*");
  ASSERT_TRUE(panel.saveSet("nine"));
  EXPECT_EQ(saved.count(), 1);
  EXPECT_EQ(panel.currentSetLabel(), "nine");
  ASSERT_TRUE(panel.loadSet("default"));
  EXPECT_EQ(panel.seed(), 1u);
  EXPECT_EQ(panel.compareSets("default", "nine"), "amcl.amcl.max_particles: default | 1500\nseed: 1 | 9");
  const auto exported = panel.exportSets();
  ASSERT_EQ(exported.size(), 1u);
  ParameterPanel other;
  other.importSets(exported);
  EXPECT_TRUE(other.setNames().contains("nine"));
  ASSERT_TRUE(other.loadSet("nine"));
  EXPECT_EQ(other.seed(), 9u);
  EXPECT_EQ(other.value("amcl", "amcl.max_particles"), "1500");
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

}  // namespace
}  // namespace locstudio
