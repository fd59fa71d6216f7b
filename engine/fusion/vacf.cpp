#include "engine/fusion/vacf.h"

#include <algorithm>
#include <cmath>
#include <string>

#include "engine/core/check.h"

namespace locstudio {

namespace {

bool IsTurn(MotionDirection d) { return d == MotionDirection::kLeft || d == MotionDirection::kRight; }

// One node's consensus state: x, y and the heading as config.heading says.
Eigen::MatrixXd NodeStates(const std::vector<Pose2>& poses, HeadingAveraging heading, double yaw_ref) {
  const int columns = heading == HeadingAveraging::kCircular ? 4 : 3;
  Eigen::MatrixXd a(static_cast<Eigen::Index>(poses.size()), columns);
  for (std::size_t i = 0; i < poses.size(); ++i) {
    const auto r = static_cast<Eigen::Index>(i);
    a(r, 0) = poses[i].x();
    a(r, 1) = poses[i].y();
    if (heading == HeadingAveraging::kCircular) {
      a(r, 2) = std::cos(poses[i].yaw());
      a(r, 3) = std::sin(poses[i].yaw());
    } else {
      a(r, 2) = AngleDiff(poses[i].yaw(), yaw_ref);
    }
  }
  return a;
}

double HeadingOf(const Eigen::VectorXd& state, HeadingAveraging heading, double yaw_ref) {
  if (heading == HeadingAveraging::kCircular) return std::atan2(state(3), state(2));
  return NormalizeAngle(yaw_ref + state(2));
}

}  // namespace

const char* VacfInputName(int input) {
  static const char* const kNames[kVacfInputs] = {"LOE", "PL", "VOE"};
  LS_CHECK(input >= 0 && input < kVacfInputs) << "VACF input " << input;
  return kNames[input];
}

const FieldTable<VacfConfig>& VacfConfig::Fields() {
  using C = VacfConfig;
  static const auto table =
      FieldTable<C>()
          .Int("human_min", &C::human_min, "people", 0, 1000,
               "T_human^min of Algorithm 3: at most this many people counted, the consensus is of the LiDAR inputs "
               "(LOE, PL)")
          .Int("human_max", &C::human_max, "people", 1, 1000,
               "T_human^max of Algorithm 3: at least this many people counted, the visual odometry (VOE) alone")
          .Enum("graph", &C::graph, {{"complete", ConsensusGraphKind::kComplete}, {"path", ConsensusGraphKind::kPath}},
                "graph of Eq. 5's consensus: every input hears every other (complete), or LOE - PL - VOE (path)")
          .Double("epsilon", &C::epsilon, "", 1e-9, 1.0,
                  "step eps of Eq. 5; converges for eps < 1 / largest degree (0.5 on three inputs)")
          .Int("iterations", &C::iterations, "", 0, 10000, "rounds of Eq. 5 per step")
          .Enum("heading", &C::heading,
                {{"circular", HeadingAveraging::kCircular}, {"reference", HeadingAveraging::kReference}},
                "heading consensus on (cos, sin) (circular) or on differences to the first input's heading "
                "(reference)")
          .Enum("direction_source", &C::direction_source,
                {{"estimate", DirectionSource::kEstimate}, {"odometry", DirectionSource::kOdometry}},
                "the robot direction C that the optical flow's is checked against: how the consensus estimate moved "
                "since the last step (estimate) or the wheel odometry's motion (odometry)")
          .Double("speed_min", &C::speed_min_mps, "m/s", 0, 10, "C: a slower forward speed is 'stop'")
          .Double("turn_rate_min", &C::turn_rate_min_rps, "rad/s", 0, 100,
                  "C: a faster yaw rate is a turn ('left' / 'right')")
          .Double("max_linear_velocity", &C::max_linear_velocity_mps, "m/s", 1e-3, 100,
                  "L of Eq. 6, the robot's top speed: v/L is clamped to [-1, 1]")
          .Double("correction_gain", &C::correction_gain, "", 0, 10,
                  "scale of Eq. 6's v/L term (a displacement of gain * (v/L) * L * dt; 0: no correction)")
          .Bool("correct_turns", &C::correct_turns,
                "a left/right flow that C disagrees with corrects the heading by the flow's yaw rate * dt (off: "
                "Eq. 6 corrects forward/back only)")
          .Enum("correction", &C::correction, {{"add", FlowCorrection::kAdd}, {"replace", FlowCorrection::kReplace}},
                "Eq. 6 when the flow disagrees with C: the flow's motion added to the consensus (add, the paper) "
                "or to the previous output instead of the consensus's motion (replace)");
  return table;
}

Status VacfConfig::Validate() const {
  if (human_min >= human_max) {
    return InvalidArgument("human_min: " + std::to_string(human_min) + " must be below human_max (" +
                           std::to_string(human_max) + "), or the all-inputs branch of Algorithm 3 never runs");
  }
  return CheckConsensusStep(ConsensusGraph::Of(graph, kVacfInputs), epsilon);
}

ConsensusGraph ConsensusGraph::Complete(int n) {
  ConsensusGraph g;
  g.neighbours.resize(static_cast<std::size_t>(std::max(n, 0)));
  for (int i = 0; i < n; ++i) {
    for (int j = 0; j < n; ++j) {
      if (i != j) g.neighbours[static_cast<std::size_t>(i)].push_back(j);
    }
  }
  return g;
}

ConsensusGraph ConsensusGraph::Path(int n) {
  ConsensusGraph g;
  g.neighbours.resize(static_cast<std::size_t>(std::max(n, 0)));
  for (int i = 0; i + 1 < n; ++i) {
    g.neighbours[static_cast<std::size_t>(i)].push_back(i + 1);
    g.neighbours[static_cast<std::size_t>(i + 1)].push_back(i);
  }
  return g;
}

ConsensusGraph ConsensusGraph::Ring(int n) {
  LS_CHECK(n >= 3) << "a ring needs 3 nodes, got " << n;
  ConsensusGraph g = Path(n);
  g.neighbours.front().push_back(n - 1);
  g.neighbours.back().push_back(0);
  return g;
}

ConsensusGraph ConsensusGraph::Of(ConsensusGraphKind kind, int n) {
  return kind == ConsensusGraphKind::kComplete ? Complete(n) : Path(n);
}

int ConsensusGraph::MaxDegree() const {
  std::size_t d = 0;
  for (const auto& n : neighbours) d = std::max(d, n.size());
  return static_cast<int>(d);
}

Status CheckConsensusStep(const ConsensusGraph& graph, double epsilon) {
  const int delta = graph.MaxDegree();
  if (!(epsilon > 0.0) || (delta > 0 && !(epsilon < 1.0 / delta))) {
    return InvalidArgument("epsilon: " + std::to_string(epsilon) + " must be in (0, 1/" + std::to_string(delta) +
                           ") for Eq. 5 to converge on a graph whose largest degree is " + std::to_string(delta));
  }
  return Status::Ok();
}

ConsensusResult AverageConsensus(const Eigen::MatrixXd& initial, const ConsensusGraph& graph, double epsilon,
                                 int iterations) {
  LS_CHECK(graph.size() == initial.rows())
      << "consensus graph of " << graph.size() << " nodes on " << initial.rows() << " states";
  LS_CHECK(initial.rows() > 0) << "consensus of no nodes";
  ConsensusResult r;
  r.states = initial;
  Eigen::MatrixXd next(initial.rows(), initial.cols());
  for (int k = 0; k < iterations; ++k) {
    // Eq. 5: a_i(K) = a_i(K-1) + eps * sum_{j in N_i} (a_j(K-1) - a_i(K-1)).
    for (Eigen::Index i = 0; i < r.states.rows(); ++i) {
      Eigen::RowVectorXd sum = Eigen::RowVectorXd::Zero(r.states.cols());
      for (int j : graph.neighbours[static_cast<std::size_t>(i)]) sum += r.states.row(j) - r.states.row(i);
      next.row(i) = r.states.row(i) + epsilon * sum;
    }
    r.states.swap(next);
  }
  r.iterations = iterations;
  // Eq. 6 without the v/L term: 1/N sum_i a_i.
  r.average = r.states.colwise().mean().transpose();
  return r;
}

ConsensusMode SelectMode(int people, const VacfConfig& config) {
  const int n = std::max(people, 0);
  if (n <= config.human_min) return ConsensusMode::kLidar;   // line 1
  if (n >= config.human_max) return ConsensusMode::kVisual;  // line 3
  return ConsensusMode::kAll;                                // line 5
}

std::array<bool, kVacfInputs> Participants(ConsensusMode mode, const std::array<bool, kVacfInputs>& available) {
  std::array<bool, kVacfInputs> in_mode{};
  switch (mode) {
    case ConsensusMode::kLidar: in_mode = {true, true, false}; break;
    case ConsensusMode::kAll: in_mode = {true, true, true}; break;
    case ConsensusMode::kVisual: in_mode = {false, false, true}; break;
  }
  std::array<bool, kVacfInputs> used{};
  bool any = false;
  for (int i = 0; i < kVacfInputs; ++i) {
    used[static_cast<std::size_t>(i)] = in_mode[static_cast<std::size_t>(i)] && available[static_cast<std::size_t>(i)];
    any = any || used[static_cast<std::size_t>(i)];
  }
  return any ? used : available;
}

ConsensusPose ConsensusOfPoses(const std::vector<Pose2>& poses, const VacfConfig& config) {
  LS_CHECK(!poses.empty()) << "consensus of no poses";
  const double yaw_ref = poses.front().yaw();
  const ConsensusGraph graph = ConsensusGraph::Of(config.graph, static_cast<int>(poses.size()));
  const ConsensusResult r =
      AverageConsensus(NodeStates(poses, config.heading, yaw_ref), graph, config.epsilon, config.iterations);
  ConsensusPose out;
  const double yaw = HeadingOf(r.average, config.heading, yaw_ref);
  out.T_map_base = Pose2(r.average(0), r.average(1), yaw);
  for (Eigen::Index i = 0; i < r.states.rows(); ++i) {
    const Eigen::VectorXd s = r.states.row(i).transpose();
    out.disagreement_m = std::max(out.disagreement_m, (s.head<2>() - r.average.head<2>()).norm());
    out.disagreement_rad =
        std::max(out.disagreement_rad, std::abs(AngleDiff(HeadingOf(s, config.heading, yaw_ref), yaw)));
  }
  return out;
}

MotionDirection ClassifyMotion(const Pose2& motion_base, double dt_s, const VacfConfig& config) {
  if (!(dt_s > 0.0)) return MotionDirection::kStop;
  const double yaw_rate = motion_base.yaw() / dt_s;
  const double speed = motion_base.x() / dt_s;
  if (std::abs(yaw_rate) >= config.turn_rate_min_rps && config.turn_rate_min_rps > 0.0) {
    return yaw_rate > 0.0 ? MotionDirection::kLeft : MotionDirection::kRight;
  }
  if (speed >= config.speed_min_mps && speed > 0.0) return MotionDirection::kForward;
  if (speed <= -config.speed_min_mps && speed < 0.0) return MotionDirection::kBack;
  return MotionDirection::kStop;
}

std::optional<Pose2> FlowCorrectionMotion(MotionDirection direction, double velocity_mps, double yaw_rate_rps,
                                          double dt_s, const VacfConfig& config) {
  if (!(dt_s > 0.0) || config.correction_gain == 0.0 || direction == MotionDirection::kStop) return std::nullopt;
  if (IsTurn(direction)) {
    if (!config.correct_turns || !std::isfinite(yaw_rate_rps)) return std::nullopt;
    return Pose2(0.0, 0.0, config.correction_gain * yaw_rate_rps * dt_s);
  }
  if (!std::isfinite(velocity_mps)) return std::nullopt;
  // Eq. 6's v/L, clamped to the robot's top speed, as the displacement
  // (v/L) * L * dt along the flow's direction.
  const double L = config.max_linear_velocity_mps;
  const double ratio = std::min(std::abs(velocity_mps) / L, 1.0);
  const double sign = direction == MotionDirection::kForward ? 1.0 : -1.0;
  return Pose2(sign * config.correction_gain * ratio * L * dt_s, 0.0, 0.0);
}

VacfFilter::VacfFilter(const VacfConfig& config) : config_(config) {
  const Status s = ValidateConfig(config, "vacf");
  LS_CHECK(s.ok()) << "VacfFilter with an invalid config: " << s.ToString();
}

void VacfFilter::Reset(std::optional<Pose2> T_map_base, std::optional<Timestamp> stamp) {
  pose_ = T_map_base;
  stamp_ = stamp;
}

VacfStepResult VacfFilter::Step(const VacfStepInput& input) {
  VacfStepResult out;
  // Algorithm 3, lines 1-7: which inputs by the people count.
  out.mode = SelectMode(input.people, config_);
  std::array<bool, kVacfInputs> available{};
  for (int i = 0; i < kVacfInputs; ++i)
    available[static_cast<std::size_t>(i)] = input.poses[static_cast<std::size_t>(i)].has_value();
  out.used = Participants(out.mode, available);
  std::vector<Pose2> poses;
  for (int i = 0; i < kVacfInputs; ++i) {
    if (out.used[static_cast<std::size_t>(i)]) poses.push_back(*input.poses[static_cast<std::size_t>(i)]);
  }
  out.participants = static_cast<int>(poses.size());
  if (poses.empty()) return out;
  out.valid = true;

  // Eq. 5 and Eq. 6's 1/N sum a_i.
  const ConsensusPose consensus = ConsensusOfPoses(poses, config_);
  out.T_map_base = consensus.T_map_base;
  out.disagreement_m = consensus.disagreement_m;
  out.disagreement_rad = consensus.disagreement_rad;

  // Line 8: the robot's direction C over the step.
  const double dt_s = stamp_ && input.stamp > *stamp_ ? StampToSeconds(input.stamp - *stamp_) : 0.0;
  if (config_.direction_source == DirectionSource::kOdometry) {
    if (input.odometry_motion) out.robot_direction = ClassifyMotion(*input.odometry_motion, dt_s, config_);
  } else if (pose_) {
    out.robot_direction = ClassifyMotion(pose_->Inverse() * consensus.T_map_base, dt_s, config_);
  }

  // Lines 8-12, Eq. 6: the flow's v/L term where the flow disagrees with C.
  if (input.flow_valid && input.flow_direction != out.robot_direction) {
    const auto motion =
        FlowCorrectionMotion(input.flow_direction, input.flow_velocity_mps, input.flow_yaw_rate_rps, dt_s, config_);
    const bool can_replace = config_.correction == FlowCorrection::kAdd || pose_.has_value();
    if (motion && can_replace) {
      const Pose2& base = config_.correction == FlowCorrection::kAdd ? consensus.T_map_base : *pose_;
      out.T_map_base = base * *motion;
      out.correction = *motion;
      out.flow_corrected = true;
    }
  }
  pose_ = out.T_map_base;
  stamp_ = input.stamp;
  return out;
}

}  // namespace locstudio
