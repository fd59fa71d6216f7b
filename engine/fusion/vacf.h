#pragma once
// The visually adaptive consensus filter (VACF) of Kang & Lee, "Robust robot
// localization with visually adaptive consensus filters in dynamic corridor
// environments", Sec. 3.3: Algorithm 3 with the average consensus of Eq. 5
// and the optical-flow correction of Eq. 6. Eigen and our pose types only;
// the optical flow (Algorithm 1) and the people count (Algorithm 2) come in
// as numbers (engine/vision computes them, engine/pipeline/vacf_localizer.h
// wires them).
//
// One step (VacfFilter::Step), in the order of Algorithm 3:
//  1. Mode by the people count, lines 1-7 (SelectMode): NumofPerson <=
//     T_human^min (`human_min`): the LiDAR inputs LOE and PL; NumofPerson >=
//     T_human^max (`human_max`): VOE only; otherwise all three. A count < 0
//     (no detection yet) counts as 0. Inputs of the mode without a pose are
//     left out; when none of the mode's inputs has one, every input that has
//     one takes part (our choice, so a step always has an output once any
//     input has).
//  2. Average consensus, Eq. 5 (AverageConsensus), over the N participating
//     inputs for `iterations` rounds with step `epsilon`:
//       a_i(K) = a_i(K-1) + eps * sum_{j in N_i} (a_j(K-1) - a_i(K-1)),
//     i.e. a(K) = (I - eps Lap) a(K-1) with the graph Laplacian Lap. The
//     paper does not give the graph: `graph` = complete (default: each
//     estimate hears every other, as three nodes in one process do) or path
//     (LOE - PL - VOE). It converges to the average for 0 < eps < 1/Delta,
//     Delta the largest degree (Olfati-Saber & Murray, "Consensus problems
//     in networks of agents", 2004, Sec. 7): Validate() checks eps against
//     the 3-node graph (Delta = 2 for both: eps < 0.5).
//     Node state: x, y and the heading, on the circle as `heading` says:
//      - circular (default): consensus on (cos yaw, sin yaw), heading =
//        atan2 of the averaged vector;
//      - reference: consensus on AngleDiff(yaw_i, yaw_ref), yaw_ref the
//        first participating input's yaw (order LOE, PL, VOE), heading =
//        yaw_ref + the averaged difference.
//     Both are continuous across +-pi.
//     Eq. 6 averages the nodes' states, 1/N sum a_i(K). On an undirected
//     graph Eq. 5 keeps the sum of the states (Lap is symmetric with zero
//     row sums), so that average is the plain average of the inputs for any
//     eps and number of rounds: eps and iterations shape the nodes' states
//     (reported as their spread, `disagreement_*`), not the output.
//  3. The robot's direction C, line 8. The paper is silent on where C comes
//     from; `direction_source`:
//      - estimate (default; Sec. 3.2's example: "the robot is currently
//        moving forward and the localization result is increasing backward
//        or stuck"): the motion from the previous output to this step's
//        consensus, in the previous output's base frame;
//      - odometry: the wheel odometry's motion over the step.
//     ClassifyMotion names a base-frame motion over dt like Algorithm 1
//     names the flow, turns first: |yaw rate| >= turn_rate_min: left (> 0)
//     or right; else forward speed >= speed_min: forward; <= -speed_min:
//     back; else stop.
//  4. Eq. 6, lines 8-12: when the flow's direction (Algorithm 1) differs
//     from C, Avg_final = 1/N sum (a_i + v/L). The paper adds v/L, a ratio
//     without unit, to positions; our reading, dimensionally sound: v/L is
//     the share of the robot's top speed L (`max_linear_velocity`) the flow
//     says the robot moves at, clamped to [-1, 1]; over the step dt that is
//     the displacement (v/L) * L * dt = v dt, scaled by `correction_gain`,
//     along the flow's direction in the consensus pose's base frame: +x for
//     forward, -x for back (the sign from the direction, the size |v|). For
//     left/right, which are turns, a position step would mean nothing: with
//     `correct_turns` the correction is the heading change gain * yaw_rate
//     * dt of the flow's yaw rate; without (default), none. Measured on the
//     simulated dynamic corridor (40 s, seed 1): people crossing the view
//     make Algorithm 1 say left/right on a straight drive, and those heading
//     steps doubled the heading RMSE at the ground-truth points (0.44 vs
//     0.22 deg), positions unchanged. For stop the flow says the robot did not move:
//     v/L ~ 0, no correction (the paper's formula with v = 0). Without a
//     usable v (NaN: no depth) or dt, no correction. `correction`:
//      - add (default, the paper): Avg_final = average (+) correction;
//      - replace: Avg_final = previous output (+) correction, the step's
//        motion taken from the flow instead of the disagreeing estimates
//        (measured far worse on the dynamic corridor's 40 s: 0.88 m against
//        0.05 m RMSE at the ground-truth points; the flow's v from a single
//        frame pair is too noisy to carry the pose alone).
//     Applied once to the average: 1/N sum (a_i + v/L) = average + v/L.
//
// Pose composition (+) is Pose2's: the correction is a base-frame motion.

#include <array>
#include <cstdint>
#include <optional>
#include <vector>

#include <Eigen/Core>

#include "engine/core/config.h"
#include "engine/core/pose.h"
#include "engine/core/status.h"
#include "engine/core/time.h"

namespace locstudio {

// The three inputs of Algorithm 3, in this order everywhere.
inline constexpr int kVacfInputs = 3;
enum class VacfInput : int { kLoe = 0, kPl = 1, kVoe = 2 };
const char* VacfInputName(int input);  // "LOE", "PL", "VOE"

// Algorithm 3's branch (StepDiagnostics::consensus_mode).
enum class ConsensusMode : int { kLidar = 0, kAll = 1, kVisual = 2 };

// A direction of motion, with the values of FlowDirection
// (engine/vision/optical_flow.h, Algorithm 1): 0 stop, 1 forward, 2 back,
// 3 left, 4 right.
enum class MotionDirection : int { kStop = 0, kForward = 1, kBack = 2, kLeft = 3, kRight = 4 };

enum class ConsensusGraphKind { kComplete, kPath };
enum class HeadingAveraging { kCircular, kReference };
enum class DirectionSource { kEstimate, kOdometry };
enum class FlowCorrection { kAdd, kReplace };

struct VacfConfig {
  int human_min = 1;  // T_human^min: NumofPerson <= this: LOE + PL ("no or single person")
  int human_max = 4;  // T_human^max: NumofPerson >= this: VOE only
  ConsensusGraphKind graph = ConsensusGraphKind::kComplete;
  double epsilon = 0.3;  // eps of Eq. 5, < 1 / largest degree
  int iterations = 10;   // rounds of Eq. 5
  HeadingAveraging heading = HeadingAveraging::kCircular;
  DirectionSource direction_source = DirectionSource::kEstimate;
  double speed_min_mps = 0.05;           // C: slower along x is stop
  double turn_rate_min_rps = 0.3;        // C: a faster yaw rate is a turn (left/right)
  double max_linear_velocity_mps = 1.5;  // L of Eq. 6
  double correction_gain = 1.0;          // scale of Eq. 6's v/L term (0: off)
  bool correct_turns = false;            // left/right flows correct the heading by the flow's yaw rate
  FlowCorrection correction = FlowCorrection::kAdd;

  static const FieldTable<VacfConfig>& Fields();
  Status Validate() const;  // human_min < human_max; eps < 1/Delta of the 3-node graph
};

// An undirected graph on n nodes by neighbour lists.
struct ConsensusGraph {
  std::vector<std::vector<int>> neighbours;

  static ConsensusGraph Complete(int n);
  static ConsensusGraph Path(int n);  // 0 - 1 - ... - n-1
  static ConsensusGraph Ring(int n);  // a path closed into a cycle (n >= 3)
  static ConsensusGraph Of(ConsensusGraphKind kind, int n);
  int size() const { return static_cast<int>(neighbours.size()); }
  int MaxDegree() const;
};

// 0 < eps < 1/Delta (Delta = graph.MaxDegree()); an error naming "epsilon"
// otherwise. A graph without edges takes any eps > 0.
Status CheckConsensusStep(const ConsensusGraph& graph, double epsilon);

struct ConsensusResult {
  Eigen::MatrixXd states;   // a_i(K), one row per node
  Eigen::VectorXd average;  // 1/N sum_i a_i(K) (Eq. 6 without v/L)
  int iterations = 0;
};

// Eq. 5 run `iterations` times from a_i(0) = row i of `initial` (one
// column per state dimension). `graph` must have initial.rows() nodes.
ConsensusResult AverageConsensus(const Eigen::MatrixXd& initial, const ConsensusGraph& graph, double epsilon,
                                 int iterations);

// Algorithm 3, lines 1-7.
ConsensusMode SelectMode(int people, const VacfConfig& config);
// Which inputs take part in `mode`, of those `available` (step 1 above).
std::array<bool, kVacfInputs> Participants(ConsensusMode mode, const std::array<bool, kVacfInputs>& available);

struct ConsensusPose {
  Pose2 T_map_base;               // the average (Eq. 6 without v/L)
  double disagreement_m = 0.0;    // largest distance of a node's (x, y) from the average after Eq. 5
  double disagreement_rad = 0.0;  // largest heading difference of a node from the average after Eq. 5
};

// Eq. 5 on x, y and heading (as config.heading says) of `poses` (at least
// one), on config.graph over poses.size() nodes.
ConsensusPose ConsensusOfPoses(const std::vector<Pose2>& poses, const VacfConfig& config);

// C from a base-frame motion over dt_s (> 0; stop otherwise).
MotionDirection ClassifyMotion(const Pose2& motion_base, double dt_s, const VacfConfig& config);

// Eq. 6's v/L term as a base-frame motion over dt_s (step 4 above), for a
// flow `direction` with velocity v (m/s) and yaw rate (rad/s); nullopt when
// there is none to apply (stop, a turn without correct_turns, NaN v or yaw
// rate, dt_s <= 0, gain 0).
std::optional<Pose2> FlowCorrectionMotion(MotionDirection direction, double velocity_mps, double yaw_rate_rps,
                                          double dt_s, const VacfConfig& config);

// What one step of Algorithm 3 gets.
struct VacfStepInput {
  Timestamp stamp = 0;
  std::array<std::optional<Pose2>, kVacfInputs> poses;  // LOE, PL, VOE in the map frame
  int people = -1;                                      // NumofPerson; < 0: no detection yet
  bool flow_valid = false;                              // an optical-flow value exists
  MotionDirection flow_direction = MotionDirection::kStop;
  double flow_velocity_mps = 0.0;  // v, forward positive
  double flow_yaw_rate_rps = 0.0;
  std::optional<Pose2> odometry_motion;  // base-frame wheel odometry motion since the previous step
};

struct VacfStepResult {
  bool valid = false;  // some input had a pose
  Pose2 T_map_base;    // Avg_final
  ConsensusMode mode = ConsensusMode::kLidar;
  std::array<bool, kVacfInputs> used{};
  int participants = 0;                                      // N
  MotionDirection robot_direction = MotionDirection::kStop;  // C
  bool flow_corrected = false;
  Pose2 correction;  // the applied base-frame v/L motion (identity if none)
  double disagreement_m = 0.0;
  double disagreement_rad = 0.0;
};

// Algorithm 3 with its memory: the previous output and stamp (for C and dt).
class VacfFilter {
 public:
  explicit VacfFilter(const VacfConfig& config);  // validated

  // Starts afresh; `T_map_base` (if given) is the output before the first step.
  void Reset(std::optional<Pose2> T_map_base = std::nullopt, std::optional<Timestamp> stamp = std::nullopt);
  VacfStepResult Step(const VacfStepInput& input);

  const std::optional<Pose2>& pose() const { return pose_; }
  const VacfConfig& config() const { return config_; }

 private:
  VacfConfig config_;
  std::optional<Pose2> pose_;
  std::optional<Timestamp> stamp_;
};

}  // namespace locstudio
