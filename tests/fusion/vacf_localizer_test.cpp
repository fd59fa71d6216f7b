// The vacf pipeline's wiring (engine/pipeline/vacf_localizer.h) on scripted
// inputs: the consensus per scan of LOE and PL (no people counted yet: the
// LiDAR branch of Algorithm 3), the odometry feedback that re-bases LOE on
// the fused pose, and PL's re-seeding where it strays.

#include "engine/pipeline/vacf_localizer.h"

#include <cmath>
#include <memory>
#include <vector>

#include <gtest/gtest.h>

namespace locstudio {
namespace {

// An input whose pose moves by `step` per scan from where Reset put it.
class ScriptedInput : public Localizer {
 public:
  explicit ScriptedInput(Pose2 step, Pose2 offset = Pose2()) : step_(step), offset_(offset) {}
  std::string Name() const override { return "scripted"; }
  Status Reset(const InitialPose& initial) override {
    pose_ = initial.T_map_base * offset_;
    resets.push_back(initial.T_map_base);
    return Status::Ok();
  }
  void Process(const SensorEvent& event) override {
    if (std::holds_alternative<LaserScan>(event)) pose_ = pose_ * step_;
  }
  std::optional<PoseEstimate> Estimate() const override {
    return PoseEstimate{0, pose_, Eigen::Matrix3d::Identity() * 0.01, std::nullopt};
  }
  StepDiagnostics Diagnostics() const override { return {}; }

  std::vector<Pose2> resets;

 private:
  Pose2 step_, offset_, pose_;
};

struct Rig {
  ScriptedInput* loe = nullptr;
  ScriptedInput* pl = nullptr;
  std::unique_ptr<VacfLocalizer> vacf;
};

Rig MakeRig(const VacfPipelineConfig& config, Pose2 loe_step, Pose2 pl_step, Pose2 pl_offset = Pose2()) {
  Rig r;
  auto loe = std::make_unique<ScriptedInput>(loe_step);
  auto pl = std::make_unique<ScriptedInput>(pl_step, pl_offset);
  r.loe = loe.get();
  r.pl = pl.get();
  r.vacf = std::make_unique<VacfLocalizer>(config, std::move(loe), std::move(pl),
                                           std::make_unique<ScriptedInput>(Pose2()), 1);
  SensorLogInfo info;
  info.has_camera = true;
  EXPECT_TRUE(r.vacf->SetLogInfo(info).ok());
  EXPECT_TRUE(r.vacf->Reset(InitialPose::At(Pose2(0, 0, 0), 0)).ok());
  return r;
}

void Scan(VacfLocalizer& vacf, int k) {
  LaserScan scan;
  scan.stamp = SecondsToStamp(0.1 * k);
  vacf.Process(SensorEvent(scan));
}

TEST(VacfLocalizerTest, FeedbackOdometryAppliesLoesIncrementToTheFusedPose) {
  // LOE moves 0.1 m per scan; PL sticks at the start (a corridor's slide).
  VacfPipelineConfig config;
  config.pl_reseed_distance_m = 0.0;
  Rig r = MakeRig(config, Pose2(0.1, 0, 0), Pose2());
  // fused_k = (fused_{k-1} + 0.1 + 0) / 2: 0.05, 0.075, 0.0875, ... -> 0.1,
  // one step's motion ahead of PL.
  double expected = 0.0;
  for (int k = 1; k <= 20; ++k) {
    Scan(*r.vacf, k);
    const double previous = expected;
    expected = (expected + 0.1) / 2.0;
    const StepDiagnostics d = r.vacf->Diagnostics();
    ASSERT_TRUE(r.vacf->Estimate().has_value());
    EXPECT_NEAR(r.vacf->Estimate()->T_map_base.x(), expected, 1e-12) << k;
    EXPECT_EQ(d.consensus_mode, static_cast<int>(ConsensusMode::kLidar));
    EXPECT_EQ(d.people, -1);
    EXPECT_NEAR(d.inputs[1].x, 0.0, 1e-12);             // PL as it is
    EXPECT_NEAR(d.inputs[0].x, previous + 0.1, 1e-12);  // LOE re-based: previous output + its 0.1 m
    EXPECT_NEAR(d.inputs[2].x, previous, 1e-12);        // VOE (not in this branch) re-based, standing still
  }
  EXPECT_NEAR(r.vacf->Estimate()->T_map_base.x(), 0.1, 1e-5);

  // Without feedback the consensus averages LOE's own pose: 0.1 k / 2.
  config.feedback = VacfFeedback::kNone;
  Rig n = MakeRig(config, Pose2(0.1, 0, 0), Pose2());
  for (int k = 1; k <= 20; ++k) Scan(*n.vacf, k);
  EXPECT_NEAR(n.vacf->Estimate()->T_map_base.x(), 1.0, 1e-12);
}

TEST(VacfLocalizerTest, PlStrayingPastTheDistanceIsReseededAtTheFusedPose) {
  VacfPipelineConfig config;
  config.feedback = VacfFeedback::kNone;
  config.pl_reseed_distance_m = 0.5;
  // PL drifts sideways 0.3 m per scan; LOE holds the start.
  Rig r = MakeRig(config, Pose2(), Pose2(0, 0.3, 0));
  Scan(*r.vacf, 1);  // PL at 0.3, fused 0.15: gap 0.15
  Scan(*r.vacf, 2);  // PL at 0.6, fused 0.3: gap 0.3
  EXPECT_EQ(r.vacf->pl_reseeds(), 0);
  Scan(*r.vacf, 3);  // PL at 0.9, fused 0.45: gap 0.45
  EXPECT_EQ(r.vacf->pl_reseeds(), 0);
  Scan(*r.vacf, 4);  // PL at 1.2, fused 0.6: gap 0.6 > 0.5: PL reset at 0.6
  EXPECT_EQ(r.vacf->pl_reseeds(), 1);
  ASSERT_EQ(r.pl->resets.size(), 2u);  // the run's start and the re-seed
  EXPECT_NEAR(r.pl->resets.back().y(), 0.6, 1e-12);
  EXPECT_TRUE(r.vacf->Diagnostics().reset);
  EXPECT_NEAR(r.vacf->input(VacfInput::kPl).Estimate()->T_map_base.y(), 0.6, 1e-12);
}

}  // namespace
}  // namespace locstudio
