// The lost-track detector on simulated runs of the office
// (projects/office-kidnap): MCL, which has no recovery, tracks a clean run
// throughout and is flagged lost from the kidnap on in a kidnapped one; an
// estimate started in the wrong room is lost for the whole run.

#include "engine/pipeline/lost_track.h"

#include <gtest/gtest.h>

#include <cstdio>
#include <cstdlib>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "engine/core/config_io.h"
#include "engine/io/format.h"
#include "engine/pipeline/default_registry.h"
#include "engine/pipeline/runner.h"
#include "engine/sim/scenario.h"
#include "engine/sim/simulator.h"

namespace locstudio {
namespace {

struct SimRun {
  SimulationResult sim;
  RunResult run;
  LostTrackResult lost;
};

// The office for 55 s with its first kidnap (30 s) or none; MCL with its
// settings of projects/carmen/params.yaml from `init` (the first ground-truth pose when unset).
SimRun RunOffice(bool kidnap, std::optional<Pose2> init = std::nullopt) {
  SimRun out;
  const char* source_dir = std::getenv("LOCSTUDIO_SOURCE_DIR");  // set by locstudio_add_test
  EXPECT_NE(source_dir, nullptr);
  if (source_dir == nullptr) return out;
  auto scenario = LoadScenarioFile(std::string(source_dir) + "/projects/office-kidnap/scenario.yaml");
  EXPECT_TRUE(scenario.ok()) << scenario.status().ToString();
  if (!scenario.ok()) return out;
  scenario->camera.enabled = false;
  scenario->settings.duration_s = 55.0;
  scenario->kidnaps.resize(kidnap ? 1 : 0);
  auto sim = Simulate(*scenario);
  EXPECT_TRUE(sim.ok()) << sim.status().ToString();
  if (!sim.ok()) return out;
  out.sim = std::move(*sim);
  const Trajectory gt = GroundTruthTrajectory(out.sim.log);
  const LocalizerRegistry registry = MakeDefaultRegistry();
  auto factory = registry.MakeFactory("mcl");
  EXPECT_TRUE(factory.ok());
  // Motion noise and laser model as in projects/carmen/params.yaml.
  std::vector<ConfigView> views = (*factory)->Parameters();
  for (const char* o : {"mcl.alpha1=0.05", "mcl.alpha2=0.05", "mcl.alpha3=0.05", "mcl.alpha4=0.05",
                        "mcl.laser_model_type=likelihood_field_prob"}) {
    EXPECT_TRUE(ApplyOverride(o, views).ok()) << o;
  }
  auto map = std::make_shared<const OccupancyGrid>(out.sim.world_grid);
  auto localizer = (*factory)->Create(map, 1);
  EXPECT_TRUE(localizer.ok()) << localizer.status().ToString();
  auto run = RunLocalizer(out.sim.log, **localizer, InitialPose::At(init.value_or(gt[0].pose.ToPose2()), gt[0].stamp));
  EXPECT_TRUE(run.ok()) << run.status().ToString();
  if (!run.ok()) return out;
  out.run = std::move(*run);
  out.lost = DetectLostTrack(out.sim.log, *map, out.run.trajectory, out.run.diagnostics, LostTrackConfig{});
  for (const auto& line : LostTrackSummary("mcl", out.lost)) std::printf("%s\n", line.c_str());
  return out;
}

double SecondsFromStart(const SimRun& r, Timestamp t) { return StampToSeconds(t - r.lost.log_start); }

TEST(LostTrackTest, CleanRunIsNotFlagged) {
  const SimRun r = RunOffice(/*kidnap=*/false);
  ASSERT_FALSE(r.run.trajectory.empty());
  EXPECT_TRUE(r.lost.stretches.empty());
  EXPECT_FALSE(r.lost.whole_run_lost);
  EXPECT_EQ(LostTrackSummary("mcl", r.lost), std::vector<std::string>{"mcl: track held"});
}

TEST(LostTrackTest, KidnappedRunIsFlaggedFromTheKidnap) {
  const SimRun r = RunOffice(/*kidnap=*/true);
  ASSERT_EQ(r.sim.kidnaps.size(), 1u);
  ASSERT_FALSE(r.lost.stretches.empty());
  const double kidnap_s = SecondsFromStart(r, r.sim.kidnaps[0].stamp);
  const LostStretch& first = r.lost.stretches.front();
  // Nothing before the kidnap; flagged within 3 s of it, and for most of
  // the 25 s after it (MCL has no way back).
  EXPECT_GE(SecondsFromStart(r, first.start), kidnap_s);
  EXPECT_LE(SecondsFromStart(r, first.start), kidnap_s + 3.0);
  EXPECT_GT(r.lost.lost_s, 15.0);
  EXPECT_FALSE(r.lost.whole_run_lost);
  const std::string line = LostTrackSummary("mcl", r.lost).front();
  EXPECT_EQ(line.rfind("mcl: track lost ", 0), 0u) << line;
}

TEST(LostTrackTest, RunStartedInTheWrongRoomIsLostThroughoutWithAdvice) {
  // The first room's neighbour across the hallway, 8 m off the true start.
  const SimRun r = RunOffice(/*kidnap=*/false, Pose2(12.0, 12.0, 0.0));
  EXPECT_TRUE(r.lost.whole_run_lost);
  const auto lines = LostTrackSummary("mcl", r.lost);
  EXPECT_NE(lines.back().find("whole run"), std::string::npos) << lines.back();
  EXPECT_NE(lines.back().find("parameter file"), std::string::npos) << lines.back();
}

TEST(LostTrackTest, ConfigFieldsAreInTheTable) {
  LostTrackConfig c;
  ConfigView view = Bind("lost_track", c);
  ASSERT_TRUE(view.SetFromText("min_duration_s", "5").ok());
  EXPECT_EQ(c.min_duration_s, 5.0);
  EXPECT_FALSE(view.SetFromText("min_agreement", "2").ok() && ValidateConfig(c, "lost_track").ok());
}

}  // namespace
}  // namespace locstudio
