// The visually adaptive consensus filter of Kang & Lee, "Robust robot
// localization with visually adaptive consensus filters in dynamic corridor
// environments", Sec. 3.3: Eq. 5's average consensus converges to the
// average below the step bound and fails above it (which Validate rejects),
// Algorithm 3's branches at the T_human thresholds, the heading average
// across +-pi, and Eq. 6's optical-flow correction on hand-computed cases.

#include "engine/fusion/vacf.h"

#include <cmath>
#include <numbers>
#include <vector>

#include <gtest/gtest.h>

#include "engine/core/config.h"

namespace locstudio {
namespace {

constexpr double kPi = std::numbers::pi;

Eigen::MatrixXd Column(std::initializer_list<double> values) {
  Eigen::MatrixXd m(static_cast<Eigen::Index>(values.size()), 1);
  Eigen::Index i = 0;
  for (double v : values) m(i++, 0) = v;
  return m;
}

TEST(AverageConsensusTest, PathOfFiveConvergesToTheAverageBelowTheStepBound) {
  // Path 0-1-2-3-4: largest degree 2, so eps < 1/2 converges.
  const ConsensusGraph path = ConsensusGraph::Path(5);
  EXPECT_EQ(path.MaxDegree(), 2);
  EXPECT_TRUE(CheckConsensusStep(path, 0.45).ok());
  const Eigen::MatrixXd a0 = Column({1.0, 5.0, -2.0, 8.0, 3.0});  // average 3
  const ConsensusResult r = AverageConsensus(a0, path, 0.45, 300);
  for (Eigen::Index i = 0; i < 5; ++i) EXPECT_NEAR(r.states(i, 0), 3.0, 1e-9) << "node " << i;
  EXPECT_NEAR(r.average(0), 3.0, 1e-12);
  // Hand-computed first round at node 1: 5 + 0.45 * ((1 - 5) + (-2 - 5)) = 0.05.
  const ConsensusResult one = AverageConsensus(a0, path, 0.45, 1);
  EXPECT_NEAR(one.states(1, 0), 0.05, 1e-12);
  EXPECT_NEAR(one.states(0, 0), 1.0 + 0.45 * 4.0, 1e-12);
}

TEST(AverageConsensusTest, TheNodesAverageIsKeptAtEveryRound) {
  // On an undirected graph Eq. 5 keeps the sum: Eq. 6's 1/N sum a_i is the
  // inputs' average after any number of rounds.
  const Eigen::MatrixXd a0 = Column({0.0, 4.0, 11.0, -3.0});  // average 3
  for (int k : {0, 1, 2, 7}) {
    const ConsensusResult r = AverageConsensus(a0, ConsensusGraph::Ring(4), 0.3, k);
    EXPECT_NEAR(r.average(0), 3.0, 1e-12) << k << " rounds";
  }
  // The nodes themselves only agree after enough rounds.
  const ConsensusResult few = AverageConsensus(a0, ConsensusGraph::Ring(4), 0.3, 2);
  EXPECT_GT(std::abs(few.states(2, 0) - 3.0), 0.5);
}

TEST(AverageConsensusTest, StepsAtOrAboveTheBoundOscillateOrDivergeAndAreRejected) {
  // Ring of 4: Laplacian eigenvalues 0, 2, 2, 4; I - eps Lap has the
  // eigenvalue 1 - 4 eps: -1 at eps = 1/2 (the alternating mode oscillates
  // for ever), -1.4 at eps = 0.6 (it grows).
  const ConsensusGraph ring = ConsensusGraph::Ring(4);
  const Eigen::MatrixXd alternating = Column({1.0, -1.0, 1.0, -1.0});
  const ConsensusResult oscillating = AverageConsensus(alternating, ring, 0.5, 101);
  EXPECT_NEAR(oscillating.states(0, 0), -1.0, 1e-12);  // flipped sign, amplitude kept
  const ConsensusResult diverging = AverageConsensus(alternating, ring, 0.6, 20);
  EXPECT_GT(std::abs(diverging.states(0, 0)), 100.0);
  const ConsensusResult converging = AverageConsensus(alternating, ring, 0.45, 100);
  EXPECT_NEAR(converging.states(0, 0), 0.0, 1e-6);

  EXPECT_FALSE(CheckConsensusStep(ring, 0.5).ok());
  EXPECT_FALSE(CheckConsensusStep(ring, 0.6).ok());
  EXPECT_FALSE(CheckConsensusStep(ring, 0.0).ok());
  EXPECT_TRUE(CheckConsensusStep(ring, 0.49).ok());

  // The filter's config: three inputs, largest degree 2 on both graphs.
  VacfConfig config;
  config.epsilon = 0.5;
  Status s = ValidateConfig(config, "vacf");
  ASSERT_FALSE(s.ok());
  EXPECT_NE(s.message().find("vacf.epsilon"), std::string::npos) << s.message();
  config.graph = ConsensusGraphKind::kPath;
  EXPECT_FALSE(ValidateConfig(config, "vacf").ok());
  config.epsilon = 0.49;
  EXPECT_TRUE(ValidateConfig(config, "vacf").ok());
}

TEST(VacfModeTest, BranchesAtTheHumanThresholds) {
  VacfConfig config;
  config.human_min = 1;
  config.human_max = 4;
  EXPECT_EQ(SelectMode(-1, config), ConsensusMode::kLidar);  // no count yet: 0
  EXPECT_EQ(SelectMode(0, config), ConsensusMode::kLidar);
  EXPECT_EQ(SelectMode(1, config), ConsensusMode::kLidar);  // <= T_min
  EXPECT_EQ(SelectMode(2, config), ConsensusMode::kAll);
  EXPECT_EQ(SelectMode(3, config), ConsensusMode::kAll);
  EXPECT_EQ(SelectMode(4, config), ConsensusMode::kVisual);  // >= T_max
  EXPECT_EQ(SelectMode(9, config), ConsensusMode::kVisual);

  config.human_max = 1;  // the middle branch could never run
  Status s = ValidateConfig(config, "vacf");
  ASSERT_FALSE(s.ok());
  EXPECT_NE(s.message().find("vacf.human_min"), std::string::npos) << s.message();
}

TEST(VacfModeTest, ParticipantsAreTheModesInputsThatHaveAPose) {
  using A = std::array<bool, kVacfInputs>;
  EXPECT_EQ(Participants(ConsensusMode::kLidar, A{true, true, true}), (A{true, true, false}));
  EXPECT_EQ(Participants(ConsensusMode::kAll, A{true, true, true}), (A{true, true, true}));
  EXPECT_EQ(Participants(ConsensusMode::kVisual, A{true, true, true}), (A{false, false, true}));
  EXPECT_EQ(Participants(ConsensusMode::kAll, A{true, false, true}), (A{true, false, true}));
  EXPECT_EQ(Participants(ConsensusMode::kLidar, A{false, true, true}), (A{false, true, false}));
  // None of the mode's inputs has a pose: whatever has one.
  EXPECT_EQ(Participants(ConsensusMode::kVisual, A{true, true, false}), (A{true, true, false}));
}

TEST(VacfConsensusTest, HeadingIsAveragedAcrossPi) {
  for (HeadingAveraging heading : {HeadingAveraging::kCircular, HeadingAveraging::kReference}) {
    VacfConfig config;
    config.heading = heading;
    // Two headings 0.2 rad apart straddling +-pi: the average is pi, not 0.
    const ConsensusPose two = ConsensusOfPoses({Pose2(0, 0, kPi - 0.1), Pose2(2, 4, -kPi + 0.1)}, config);
    EXPECT_NEAR(std::abs(AngleDiff(two.T_map_base.yaw(), kPi)), 0.0, 1e-9);
    EXPECT_NEAR(two.T_map_base.x(), 1.0, 1e-12);
    EXPECT_NEAR(two.T_map_base.y(), 2.0, 1e-12);
    // 3.0, -3.0 (= 3.2832), 3.1: the arithmetic mean on the circle is
    // 3.1277; the circular mean of headings this close agrees to 1e-3.
    const ConsensusPose three = ConsensusOfPoses({Pose2(0, 0, 3.0), Pose2(0, 0, -3.0), Pose2(0, 0, 3.1)}, config);
    const double expected = (3.0 + (2.0 * kPi - 3.0) + 3.1) / 3.0;
    EXPECT_NEAR(AngleDiff(three.T_map_base.yaw(), expected), 0.0,
                heading == HeadingAveraging::kReference ? 1e-9 : 1e-3);
  }
}

TEST(VacfConsensusTest, OutputIsTheAverageAndRoundsOnlyShrinkTheDisagreement) {
  VacfConfig config;
  const std::vector<Pose2> poses{Pose2(1.0, 0.0, 0.1), Pose2(1.3, 0.3, 0.0), Pose2(0.7, -0.6, -0.1)};
  config.iterations = 0;
  const ConsensusPose none = ConsensusOfPoses(poses, config);
  config.iterations = 30;
  const ConsensusPose many = ConsensusOfPoses(poses, config);
  EXPECT_NEAR(none.T_map_base.x(), 1.0, 1e-12);
  EXPECT_NEAR(none.T_map_base.y(), -0.1, 1e-12);
  EXPECT_NEAR(none.T_map_base.yaw(), 0.0, 1e-12);
  EXPECT_NEAR(many.T_map_base.x(), none.T_map_base.x(), 1e-12);
  EXPECT_NEAR(many.T_map_base.y(), none.T_map_base.y(), 1e-12);
  // Farthest node before any round: (0.7, -0.6) from (1, -0.1).
  EXPECT_NEAR(none.disagreement_m, std::hypot(0.3, 0.5), 1e-12);
  EXPECT_LT(many.disagreement_m, 1e-6);
}

TEST(VacfDirectionTest, MotionIsNamedTurnsFirst) {
  VacfConfig config;  // speed_min 0.05 m/s, turn_rate_min 0.3 rad/s
  EXPECT_EQ(ClassifyMotion(Pose2(0.1, 0, 0), 0.1, config), MotionDirection::kForward);
  EXPECT_EQ(ClassifyMotion(Pose2(-0.1, 0, 0), 0.1, config), MotionDirection::kBack);
  EXPECT_EQ(ClassifyMotion(Pose2(0.004, 0.0, 0.0), 0.1, config), MotionDirection::kStop);  // 0.04 m/s
  EXPECT_EQ(ClassifyMotion(Pose2(0.1, 0, 0.05), 0.1, config), MotionDirection::kLeft);     // 0.5 rad/s
  EXPECT_EQ(ClassifyMotion(Pose2(0.1, 0, -0.05), 0.1, config), MotionDirection::kRight);
  EXPECT_EQ(ClassifyMotion(Pose2(0.1, 0, 0.02), 0.1, config), MotionDirection::kForward);  // 0.2 rad/s
  EXPECT_EQ(ClassifyMotion(Pose2(0.1, 0, 0), 0.0, config), MotionDirection::kStop);
}

TEST(VacfEq6Test, FlowCorrectionIsVOverLTimesLdt) {
  VacfConfig config;
  config.max_linear_velocity_mps = 1.5;
  auto c = FlowCorrectionMotion(MotionDirection::kForward, 1.2, 0.0, 0.1, config);
  ASSERT_TRUE(c.has_value());
  EXPECT_NEAR(c->x(), 0.12, 1e-12);  // (1.2 / 1.5) * 1.5 m/s * 0.1 s
  EXPECT_NEAR(c->y(), 0.0, 1e-12);
  EXPECT_NEAR(c->yaw(), 0.0, 1e-12);
  c = FlowCorrectionMotion(MotionDirection::kForward, 2.4, 0.0, 0.1, config);  // v/L clamped to 1
  EXPECT_NEAR(c->x(), 0.15, 1e-12);
  c = FlowCorrectionMotion(MotionDirection::kBack, 0.8, 0.0, 0.1, config);  // direction gives the sign
  EXPECT_NEAR(c->x(), -0.08, 1e-12);
  c = FlowCorrectionMotion(MotionDirection::kBack, -0.8, 0.0, 0.1, config);
  EXPECT_NEAR(c->x(), -0.08, 1e-12);
  EXPECT_FALSE(FlowCorrectionMotion(MotionDirection::kLeft, 0.3, 0.5, 0.1, config).has_value());  // default
  config.correct_turns = true;
  c = FlowCorrectionMotion(MotionDirection::kLeft, 0.3, 0.5, 0.1, config);  // a turn: the flow's yaw rate
  EXPECT_NEAR(c->x(), 0.0, 1e-12);
  EXPECT_NEAR(c->yaw(), 0.05, 1e-12);
  c = FlowCorrectionMotion(MotionDirection::kRight, 0.3, -0.4, 0.1, config);
  EXPECT_NEAR(c->yaw(), -0.04, 1e-12);
  config.correction_gain = 0.5;
  c = FlowCorrectionMotion(MotionDirection::kForward, 1.2, 0.0, 0.1, config);
  EXPECT_NEAR(c->x(), 0.06, 1e-12);
  EXPECT_FALSE(FlowCorrectionMotion(MotionDirection::kStop, 1.2, 0.0, 0.1, config).has_value());
  EXPECT_FALSE(FlowCorrectionMotion(MotionDirection::kForward, std::nan(""), 0.0, 0.1, config).has_value());
  EXPECT_FALSE(FlowCorrectionMotion(MotionDirection::kForward, 1.2, 0.0, 0.0, config).has_value());
  config.correction_gain = 0.0;
  EXPECT_FALSE(FlowCorrectionMotion(MotionDirection::kForward, 1.2, 0.0, 0.1, config).has_value());
}

VacfStepInput Stuck(Timestamp stamp, const Pose2& at, MotionDirection flow, double v) {
  VacfStepInput in;
  in.stamp = stamp;
  in.poses = {at, at, std::nullopt};
  in.people = 0;
  in.flow_valid = true;
  in.flow_direction = flow;
  in.flow_velocity_mps = v;
  return in;
}

TEST(VacfFilterTest, StuckEstimateIsMovedOnByTheFlowAlongItsHeading) {
  VacfConfig config;  // direction from the estimate, add
  VacfFilter filter(config);
  const Timestamp dt = SecondsToStamp(0.1);
  filter.Reset(Pose2(2.0, 1.0, kPi / 2), 0);
  // LOE and PL stuck at the previous output while the camera sees the
  // robot go forward at 1 m/s: C = stop != forward, Eq. 6 adds v dt along
  // the heading (+y here).
  VacfStepResult r = filter.Step(Stuck(dt, Pose2(2.0, 1.0, kPi / 2), MotionDirection::kForward, 1.0));
  ASSERT_TRUE(r.valid);
  EXPECT_EQ(r.mode, ConsensusMode::kLidar);
  EXPECT_EQ(r.participants, 2);
  EXPECT_EQ(r.robot_direction, MotionDirection::kStop);
  EXPECT_TRUE(r.flow_corrected);
  EXPECT_NEAR(r.T_map_base.x(), 2.0, 1e-12);
  EXPECT_NEAR(r.T_map_base.y(), 1.1, 1e-12);
  EXPECT_NEAR(r.correction.x(), 0.1, 1e-12);

  // The estimate moves forward with the flow: no correction.
  r = filter.Step(Stuck(2 * dt, Pose2(2.0, 1.2, kPi / 2), MotionDirection::kForward, 1.0));
  EXPECT_EQ(r.robot_direction, MotionDirection::kForward);
  EXPECT_FALSE(r.flow_corrected);
  EXPECT_NEAR(r.T_map_base.y(), 1.2, 1e-12);

  // The flow says stop while the estimate moves: v/L ~ 0, nothing applied.
  r = filter.Step(Stuck(3 * dt, Pose2(2.0, 1.3, kPi / 2), MotionDirection::kStop, 0.0));
  EXPECT_EQ(r.robot_direction, MotionDirection::kForward);
  EXPECT_FALSE(r.flow_corrected);
  EXPECT_NEAR(r.T_map_base.y(), 1.3, 1e-12);
}

TEST(VacfFilterTest, EstimateGoingBackIsCorrectedByAddingOrReplacing) {
  const Timestamp dt = SecondsToStamp(0.1);
  VacfConfig config;
  VacfFilter add(config);
  add.Reset(Pose2(0, 0, 0), 0);
  // The consensus went back 0.1 m while the flow says forward at 0.8 m/s.
  VacfStepResult r = add.Step(Stuck(dt, Pose2(-0.1, 0, 0), MotionDirection::kForward, 0.8));
  EXPECT_EQ(r.robot_direction, MotionDirection::kBack);
  EXPECT_TRUE(r.flow_corrected);
  EXPECT_NEAR(r.T_map_base.x(), -0.1 + 0.08, 1e-12);  // Eq. 6: average + v dt

  config.correction = FlowCorrection::kReplace;
  VacfFilter replace(config);
  replace.Reset(Pose2(0, 0, 0), 0);
  r = replace.Step(Stuck(dt, Pose2(-0.1, 0, 0), MotionDirection::kForward, 0.8));
  EXPECT_TRUE(r.flow_corrected);
  EXPECT_NEAR(r.T_map_base.x(), 0.08, 1e-12);  // previous output + v dt
}

TEST(VacfFilterTest, OdometryDirectionSourceTrustsTheWheels) {
  const Timestamp dt = SecondsToStamp(0.1);
  VacfConfig config;
  config.direction_source = DirectionSource::kOdometry;
  VacfFilter filter(config);
  filter.Reset(Pose2(0, 0, 0), 0);
  VacfStepInput in = Stuck(dt, Pose2(0, 0, 0), MotionDirection::kForward, 1.0);
  in.odometry_motion = Pose2(0.1, 0, 0);  // the wheels agree with the flow: C = forward
  VacfStepResult r = filter.Step(in);
  EXPECT_EQ(r.robot_direction, MotionDirection::kForward);
  EXPECT_FALSE(r.flow_corrected);
  in.stamp = 2 * dt;
  in.odometry_motion = Pose2(0.0, 0, 0);  // wheels stalled, the flow sees motion
  r = filter.Step(in);
  EXPECT_EQ(r.robot_direction, MotionDirection::kStop);
  EXPECT_TRUE(r.flow_corrected);
  EXPECT_NEAR(r.T_map_base.x(), 0.1, 1e-12);
}

TEST(VacfFilterTest, VisualModeUsesOnlyTheVisualOdometry) {
  VacfConfig config;
  VacfFilter filter(config);
  filter.Reset(Pose2(0, 0, 0), 0);
  VacfStepInput in;
  in.stamp = SecondsToStamp(0.1);
  in.poses = {Pose2(1, 0, 0), Pose2(2, 0, 0), Pose2(0.5, 0.5, 0.2)};
  in.people = 6;
  VacfStepResult r = filter.Step(in);
  EXPECT_EQ(r.mode, ConsensusMode::kVisual);
  EXPECT_EQ(r.participants, 1);
  EXPECT_NEAR(r.T_map_base.x(), 0.5, 1e-12);
  EXPECT_NEAR(r.T_map_base.yaw(), 0.2, 1e-12);
  in.people = 2;  // all three
  r = filter.Step(in);
  EXPECT_EQ(r.mode, ConsensusMode::kAll);
  EXPECT_NEAR(r.T_map_base.x(), 3.5 / 3.0, 1e-12);
  in.poses = {std::nullopt, std::nullopt, std::nullopt};
  EXPECT_FALSE(filter.Step(in).valid);
}

}  // namespace
}  // namespace locstudio
