// AMCL as a new user runs it: default parameters, no parameter file, on
// real corrected CARMEN logs outside projects/carmen/params.yaml's tuning
// (fhw, freiburg-101, seattle). The map is built from the corrected poses,
// the filter starts at the first one and runs on the raw odometry; the
// trajectory is evaluated against the corrected poses (no alignment). Where
// the lost-track detector reports a stretch, the filter is allowed to be
// off; everywhere else it must hold the track (ATE <= 0.30 m).
// nav2's own defaults (projects/nav2/amcl_defaults.yaml) lose these logs
// (ATE ~21 m); the detector must then report the whole run lost.

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <memory>
#include <string>

#include "engine/eval/evaluation.h"
#include "engine/io/format.h"
#include "engine/io/nav2_params.h"
#include "engine/mapping/grid_mapper.h"
#include "engine/pipeline/default_registry.h"
#include "engine/pipeline/lost_track.h"
#include "engine/pipeline/runner.h"
#include "tests/testing/test_data.h"

namespace locstudio {
namespace {

struct Outcome {
  double ate_rmse_m = std::nan("");      // over every pose
  double tracked_rmse_m = std::nan("");  // over the poses outside the reported lost stretches
  std::size_t tracked = 0;
  LostTrackResult lost;
};

bool InStretch(const LostTrackResult& lost, Timestamp t) {
  for (const auto& s : lost.stretches) {
    if (t >= s.start && t <= s.end) return true;
  }
  return false;
}

// AMCL on `rel` with its defaults, or with a nav2 params file.
Outcome RunAmcl(const std::string& rel, const std::string& nav2_file = "") {
  Outcome out;
  auto log = LoadSensorLog(testing::DataPath(rel));
  EXPECT_TRUE(log.ok()) << log.status().ToString();
  if (!log.ok()) return out;
  const Trajectory gt = GroundTruthTrajectory(*log);
  auto built = BuildGridMap(*log, gt, GridMapperConfig{});
  EXPECT_TRUE(built.ok()) << built.status().ToString();
  if (!built.ok()) return out;
  auto map = std::make_shared<const OccupancyGrid>(std::move(built->grid));
  const LocalizerRegistry registry = MakeDefaultRegistry();
  auto factory = registry.MakeFactory("amcl");
  EXPECT_TRUE(factory.ok());
  if (!nav2_file.empty()) {
    std::vector<ConfigView> views = (*factory)->Parameters();
    const Status s = LoadNav2AmclParams(nav2_file, views.front());
    EXPECT_TRUE(s.ok()) << s.ToString();
  }
  auto localizer = (*factory)->Create(map, 1);
  EXPECT_TRUE(localizer.ok()) << localizer.status().ToString();
  if (!localizer.ok()) return out;
  auto run = RunLocalizer(*log, **localizer, InitialPose::At(gt[0].pose.ToPose2(), gt[0].stamp));
  EXPECT_TRUE(run.ok()) << run.status().ToString();
  if (!run.ok()) return out;
  EvaluationConfig eval;
  eval.align = "none";
  auto result = Evaluate(gt, run->trajectory, eval);
  EXPECT_TRUE(result.ok()) << result.status().ToString();
  if (!result.ok()) return out;
  out.lost = DetectLostTrack(*log, *map, run->trajectory, run->diagnostics, LostTrackConfig{});
  out.ate_rmse_m = result->ate.translation_m.rmse;
  double sse = 0.0;
  for (std::size_t i = 0; i < result->ate.stamps.size(); ++i) {
    if (InStretch(out.lost, result->ate.stamps[i])) continue;
    sse += result->ate.errors_m[i] * result->ate.errors_m[i];
    ++out.tracked;
  }
  out.tracked_rmse_m = out.tracked > 0 ? std::sqrt(sse / static_cast<double>(out.tracked)) : std::nan("");
  std::printf(
      "%s amcl %s: ATE %.3f m over %zu poses; %.3f m over the %zu outside %zu lost stretch(es) (%.1f of "
      "%.1f s)\n",
      rel.c_str(), nav2_file.empty() ? "defaults" : "nav2 defaults", out.ate_rmse_m, result->ate.pairs,
      out.tracked_rmse_m, out.tracked, out.lost.stretches.size(), out.lost.lost_s, out.lost.run_s);
  for (const auto& line : LostTrackSummary("amcl", out.lost)) std::printf("  %s\n", line.c_str());
  return out;
}

class CarmenDefaultsTest : public ::testing::TestWithParam<const char*> {};

TEST_P(CarmenDefaultsTest, AmclDefaultsHoldTheTrackOrReportItLost) {
  LS_REQUIRE_DATA(GetParam());
  const Outcome o = RunAmcl(GetParam());
  EXPECT_FALSE(o.lost.whole_run_lost);
  EXPECT_GT(o.tracked, 100u);
  EXPECT_LE(o.tracked_rmse_m, 0.30);
}

TEST_P(CarmenDefaultsTest, Nav2DefaultsLoseTheTrackAndTheDetectorSaysSo) {
  LS_REQUIRE_DATA(GetParam());
  const char* source_dir = std::getenv("LOCSTUDIO_SOURCE_DIR");  // set by locstudio_add_test
  ASSERT_NE(source_dir, nullptr);
  const Outcome o = RunAmcl(GetParam(), std::string(source_dir) + "/projects/nav2/amcl_defaults.yaml");
  EXPECT_GT(o.ate_rmse_m, 1.0);
  // Lost for 90-98 % of these runs: reported as a whole run lost, with the
  // advice to use a parameter file. (Between the stretches the estimate is
  // still off, 1.3-17 m, where it happens to fit the map.)
  EXPECT_TRUE(o.lost.whole_run_lost);
}

INSTANTIATE_TEST_SUITE_P(Logs, CarmenDefaultsTest,
                         ::testing::Values("carmen/fhw-corrected.log.gz", "carmen/freiburg-101-corrected.log.gz",
                                           "carmen/seattle-corrected.log.gz"),
                         [](const auto& test_info) {
                           std::string name = test_info.param;
                           name = name.substr(name.find('/') + 1);
                           name = name.substr(0, name.find("-corrected"));
                           for (char& c : name) c = c == '-' ? '_' : c;
                           return name;
                         });

}  // namespace
}  // namespace locstudio
