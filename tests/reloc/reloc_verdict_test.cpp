// Step 4's verdict (engine/reloc/relocalizer.h DecideRelocalization) on
// hand-made numbers, one rule at a time (the recognized-view rule with its
// PnP inliers among them), and the view ratio of the ambiguous-jump rule on
// a hand-made observation.

#include <gtest/gtest.h>

#include <optional>
#include <string>

#include "engine/reloc/relocalizer.h"

namespace locstudio {
namespace {

PoseJudgement Judged(double d_pose, double t_pose) {
  PoseJudgement j;
  j.judged = true;
  j.d_pose_m = d_pose;
  j.t_pose_m = t_pose;
  j.accepted = d_pose < t_pose;
  return j;
}

bool Says(const RelocVerdict& v, const std::string& words) { return v.reason.find(words) != std::string::npos; }

RelocVerdict Decide(const RelocalizerConfig& c, double best_fit, double d_nrs, std::optional<double> current_fit,
                    const PoseJudgement& judgement, double view_ratio, int pnp_inliers = 0,
                    std::optional<double> rival_fit = std::nullopt, double place_range_m = 0.0,
                    std::optional<int> slide_lost_beams = std::nullopt) {
  return DecideRelocalization(c, {best_fit, d_nrs, current_fit, judgement, view_ratio, pnp_inliers, rival_fit,
                                  place_range_m, slide_lost_beams});
}

TEST(RelocVerdictTest, EachRuleInItsOrder) {
  const RelocalizerConfig c;  // min_scan_score 0.5, tolerance 0.05, clear 0.08 at 0.95, jump 1 m, ratio 0.6
  // Lost tracker: nothing to judge (JudgePoseUpdate accepts unjudged).
  PoseJudgement unjudged;
  unjudged.accepted = true;
  RelocVerdict v = Decide(c, 0.9, 0.8, std::nullopt, unjudged, 0.9);
  EXPECT_TRUE(v.accepted);
  EXPECT_TRUE(Says(v, "tracker lost")) << v.reason;
  EXPECT_FALSE(Decide(c, 0.45, 0.8, std::nullopt, unjudged, 0.1).accepted);  // min_scan_score
  // The current pose fits better than the candidate less the tolerance.
  v = Decide(c, 0.80, 0.9, 0.90, Judged(0.5, 10), 0.1);
  EXPECT_FALSE(v.accepted);
  EXPECT_TRUE(Says(v, "fits the current pose better")) << v.reason;
  // Clearly better (0.99 >= 0.90 + 0.08): accepted however far and however ambiguous.
  v = Decide(c, 0.99, 0.9, 0.90, Judged(30, 5), 0.99);
  EXPECT_TRUE(v.accepted);
  EXPECT_TRUE(Says(v, "clearly better")) << v.reason;
  // The ambiguous jump: both fit at 1.00, 20 m apart, ratio 0.9 > 0.6; Eq. 5 alone would accept (T_pose 30 m).
  v = Decide(c, 1.0, 0.95, 1.0, Judged(20, 30), 0.9);
  EXPECT_FALSE(v.accepted);
  EXPECT_TRUE(Says(v, "not distinct (d_rs ratio 0.90 > 0.60)")) << v.reason;
  // A distinct view (ratio 0.3) goes on to Eq. 5: accepted below T_pose, refused above.
  EXPECT_TRUE(Decide(c, 1.0, 0.95, 1.0, Judged(20, 30), 0.3).accepted);
  v = Decide(c, 1.0, 0.95, 1.0, Judged(20, 10), 0.3);
  EXPECT_FALSE(v.accepted);
  EXPECT_TRUE(Says(v, "d_pose 20.00 m >= T_pose 10.00 m")) << v.reason;
  // A short move (0.8 m <= 1 m) is the LiDAR's own refinement: not a jump.
  EXPECT_TRUE(Decide(c, 1.0, 0.95, 1.0, Judged(0.8, 30), 0.9).accepted);
  // The rule needs the current pose to fit at min_scan_score; below it the tracker is as good as lost and
  // Eq. 5 judges.
  RelocalizerConfig low = c;
  low.min_scan_score = 0.3;
  EXPECT_FALSE(Decide(low, 0.42, 0.95, 0.40, Judged(20, 30), 0.9).accepted);  // 0.40 >= 0.3: rule
  low.min_scan_score = 0.41;
  EXPECT_TRUE(Decide(low, 0.42, 0.95, 0.40, Judged(20, 30), 0.9).accepted);  // 0.40 < 0.41: Eq. 5
  // distinct_ratio 10 turns the rule off.
  RelocalizerConfig off = c;
  off.distinct_ratio = 10;
  EXPECT_TRUE(Decide(off, 1.0, 0.95, 1.0, Judged(20, 30), 0.9).accepted);
  // d_nrs at or below l_nrs is refused before any distance test.
  PoseJudgement below = Judged(0.1, 0);
  below.below_least = true;
  v = Decide(c, 1.0, 0.6, 1.0, below, 0.1);
  EXPECT_FALSE(v.accepted);
  EXPECT_TRUE(Says(v, "not above l_nrs")) << v.reason;
}

// The recognized-view rule: 40 PnP inliers or more make the view the
// keyframe's place; accepted when the scan fits it as well as the current
// pose, before l_nrs and Eq. 5, however far; never against a scan that fits
// the current pose better; 39 inliers or recognize_inliers 0: the rules
// after it decide as before.
TEST(RelocVerdictTest, RecognizedViewIsAcceptedWhereTheScanAgrees) {
  const RelocalizerConfig c;            // recognize_inliers 40
  PoseJudgement below = Judged(25, 0);  // a 25 m jump with d_nrs 0.55 <= l_nrs 0.70: T_pose 0
  below.below_least = true;
  RelocVerdict v = Decide(c, 0.92, 0.55, 0.90, below, 0.95, 166);
  EXPECT_TRUE(v.accepted);
  EXPECT_TRUE(Says(v, "recognized (166 PnP inliers)")) << v.reason;
  EXPECT_TRUE(Says(v, "0.92 over 0.90")) << v.reason;
  EXPECT_TRUE(Decide(c, 0.92, 0.55, 0.92, below, 0.95, 40).accepted);  // as well: enough
  // The scan fits the current pose better (0.93 > 0.92), within score_tolerance: not this rule; then l_nrs.
  v = Decide(c, 0.92, 0.55, 0.93, below, 0.95, 166);
  EXPECT_FALSE(v.accepted);
  EXPECT_TRUE(Says(v, "not above l_nrs")) << v.reason;
  // 39 inliers: not recognized; l_nrs refuses.
  EXPECT_FALSE(Decide(c, 0.92, 0.55, 0.90, below, 0.95, 39).accepted);
  // Off.
  RelocalizerConfig off = c;
  off.recognize_inliers = 0;
  EXPECT_FALSE(RelocRecognized(off, 500));
  EXPECT_FALSE(Decide(off, 0.92, 0.55, 0.90, below, 0.95, 500).accepted);
  // The scan floor still comes first.
  EXPECT_FALSE(Decide(c, 0.45, 0.55, 0.40, below, 0.95, 300).accepted);
  // A lost tracker: recognized, nothing to compare with.
  v = Decide(c, 0.9, 0.55, std::nullopt, below, 0.95, 60);
  EXPECT_TRUE(v.accepted);
  EXPECT_TRUE(Says(v, "recognized (60 PnP inliers); scan fit 0.90")) << v.reason;
  // An ambiguous jump Eq. 5 would refuse (T_pose 10 < 20 m) with a recognized view: accepted.
  EXPECT_TRUE(Decide(c, 1.0, 0.95, 1.0, Judged(20, 10), 0.9, 45).accepted);
}

// The rival-place rule: another place fits the scan within tie_margin (0.02)
// and the view is not distinct: refused, before the clear margin and when
// the tracker is lost too; a distinct view, a rival that fits worse, or a
// recognized view lets the rules after it decide.
TEST(RelocVerdictTest, RivalPlaceTheScanFitsAsWellIsRefusedWithoutADistinctView) {
  const RelocalizerConfig c;
  const PoseJudgement far = Judged(64, 25);
  // The featureless corridor: 1.00 against 0.88 at a lost filter, a rival 20 m on fits 1.00 too, ratio 0.95.
  RelocVerdict v = Decide(c, 1.0, 0.95, 0.88, far, 0.95, 0, 0.99);
  EXPECT_FALSE(v.accepted);
  EXPECT_TRUE(Says(v, "fits another place more than 1.00 m away as well (0.99 there, 1.00 here)")) << v.reason;
  EXPECT_TRUE(Decide(c, 1.0, 0.95, 0.88, far, 0.95, 0, 0.97).accepted);   // 0.97 < 1.00 - 0.02: clear margin
  EXPECT_TRUE(Decide(c, 1.0, 0.95, 0.88, far, 0.5, 0, 0.99).accepted);    // a distinct view: clear margin
  EXPECT_TRUE(Decide(c, 1.0, 0.95, 0.88, far, 0.95, 50, 0.99).accepted);  // recognized
  EXPECT_TRUE(Decide(c, 1.0, 0.95, 0.88, far, 0.95).accepted);            // no rival
  PoseJudgement unjudged;
  unjudged.accepted = true;
  EXPECT_FALSE(Decide(c, 1.0, 0.95, std::nullopt, unjudged, 0.95, 0, 1.0).accepted);  // lost tracker
  EXPECT_TRUE(Decide(c, 1.0, 0.95, std::nullopt, unjudged, 0.4, 0, 1.0).accepted);
}

// The same-place rule: the current pose within the candidate's cluster
// range and fitting as well: refused; farther, fitting worse, or a
// recognized view: the rules after it decide.
TEST(RelocVerdictTest, SamePlaceWithinTheClusterRangeIsNotMoved) {
  const RelocalizerConfig c;
  const PoseJudgement near = Judged(1.15, 35.8);  // Eq. 5 alone accepts
  RelocVerdict v = Decide(c, 1.0, 0.96, 1.0, near, 0.596, 0, std::nullopt, 2.0);
  EXPECT_FALSE(v.accepted);
  EXPECT_TRUE(Says(v, "within the place's range (1.15 m <= 2.00 m, Eq. 2)")) << v.reason;
  EXPECT_TRUE(Decide(c, 1.0, 0.96, 1.0, near, 0.596, 0, std::nullopt, 1.0).accepted);     // outside the range
  EXPECT_TRUE(Decide(c, 1.0, 0.96, 0.97, near, 0.596, 0, std::nullopt, 2.0).accepted);    // fits worse by 0.03
  EXPECT_TRUE(Decide(c, 1.0, 0.96, 0.985, near, 0.596, 60, std::nullopt, 2.0).accepted);  // recognized
}

// The pinned-pose rule: the pose slid along the walls explains fewer than
// pin_min_beams (5) beams less and the view is not recognized: refused,
// whatever would have accepted it after (Eq. 5, the clear margin, a lost
// tracker); a slide that loses enough beams, a recognized view, or the rule
// off let them decide.
TEST(RelocVerdictTest, UnpinnedPoseIsRefusedUnlessTheViewIsRecognized) {
  const RelocalizerConfig c;  // pin_shift 0.3 m, pin_min_beams 5
  // The featureless corridor (seed 4): a distinct view, Eq. 5 accepts the 29 m jump; the slide loses no beam.
  const PoseJudgement jump = Judged(29.19, 30.55);
  RelocVerdict v = Decide(c, 1.0, 0.957, 1.0, jump, 0.51, 0, std::nullopt, 2.0, 0);
  EXPECT_FALSE(v.accepted);
  EXPECT_TRUE(Says(v, "slid 0.30 m along the walls explains 0 beams less (pin_min_beams 5)")) << v.reason;
  EXPECT_TRUE(Says(v, "not recognized (0 PnP inliers)")) << v.reason;
  EXPECT_TRUE(Decide(c, 1.0, 0.957, 1.0, jump, 0.51).accepted);  // not tested: Eq. 5 decides
  // 4 beams: still unpinned; 5 pin it and Eq. 5 accepts; a slid pose that explains more is no pin either.
  EXPECT_FALSE(Decide(c, 1.0, 0.957, 1.0, jump, 0.51, 0, std::nullopt, 2.0, 4).accepted);
  EXPECT_TRUE(Decide(c, 1.0, 0.957, 1.0, jump, 0.51, 0, std::nullopt, 2.0, 5).accepted);
  EXPECT_FALSE(Decide(c, 1.0, 0.957, 1.0, jump, 0.51, 0, std::nullopt, 2.0, -3).accepted);
  // The clear margin (1.00 over 0.88) and a lost tracker are refused too.
  EXPECT_FALSE(Decide(c, 1.0, 0.95, 0.88, Judged(7.3, 30), 0.57, 0, std::nullopt, 2.0, 0).accepted);
  EXPECT_TRUE(Decide(c, 1.0, 0.95, 0.88, Judged(7.3, 30), 0.57, 0, std::nullopt, 2.0, 12).accepted);
  PoseJudgement unjudged;
  unjudged.accepted = true;
  EXPECT_FALSE(Decide(c, 1.0, 0.95, std::nullopt, unjudged, 0.4, 0, std::nullopt, 2.0, 0).accepted);
  // A recognized view's PnP pose is pinned by the camera.
  v = Decide(c, 1.0, 0.95, 1.0, jump, 0.51, 45, std::nullopt, 2.0, 0);
  EXPECT_TRUE(v.accepted);
  EXPECT_TRUE(Says(v, "recognized (45 PnP inliers)")) << v.reason;
  // Off.
  RelocalizerConfig off = c;
  off.pin_shift_m = 0.0;
  EXPECT_TRUE(Decide(off, 1.0, 0.957, 1.0, jump, 0.51, 0, std::nullopt, 2.0, 0).accepted);
  // The floors come first.
  v = Decide(c, 0.45, 0.957, std::nullopt, unjudged, 0.4, 0, std::nullopt, 2.0, 0);
  EXPECT_TRUE(Says(v, "below min_scan_score")) << v.reason;
}

// Five counted attempts in a row at 5 Hz, each candidate near the one
// before, accept; a gap, a far candidate or one that does not count starts
// over; 0 attempts turns the rule off.
TEST(RelocVerdictTest, PersistenceCountsAttemptsInARowAtOnePlace) {
  RelocalizerConfig c;  // persist_attempts 5, radius 0.5 m
  RelocPersistence p;
  const auto at = [](double t) { return SecondsToStamp(t); };
  for (int i = 0; i < 4; ++i) EXPECT_FALSE(p.Step(true, Pose2(20 + 0.2 * i, 1.2, 0), at(70.4 + 0.2 * i), c)) << i;
  EXPECT_EQ(p.count(), 4);
  EXPECT_TRUE(p.Step(true, Pose2(20.8, 1.2, 0), at(71.2), c));  // the fifth
  EXPECT_EQ(p.count(), 0);                                      // and the count starts again
  // A candidate 0.6 m from the one before starts a new run.
  for (int i = 0; i < 3; ++i) p.Step(true, Pose2(20 + 0.2 * i, 1.2, 0), at(80 + 0.2 * i), c);
  p.Step(true, Pose2(21.0, 1.2, 0), at(80.6), c);
  EXPECT_EQ(p.count(), 1);
  // More than 1 s since the last counted attempt: a new run too.
  p.Step(true, Pose2(21.1, 1.2, 0), at(81.7), c);
  EXPECT_EQ(p.count(), 1);
  // An attempt that does not count (the scan fits the current pose as well).
  p.Step(true, Pose2(21.2, 1.2, 0), at(81.9), c);
  EXPECT_EQ(p.count(), 2);
  EXPECT_FALSE(p.Step(false, Pose2(21.3, 1.2, 0), at(82.1), c));
  EXPECT_EQ(p.count(), 0);
  RelocalizerConfig off = c;
  off.persist_attempts = 0;
  for (int i = 0; i < 10; ++i) EXPECT_FALSE(p.Step(true, Pose2(20, 1.2, 0), at(90 + 0.2 * i), off));
}

TEST(RelocVerdictTest, ViewRatioIsTheKeyframesDistanceOverTheNextPlaces) {
  RelocObservation obs;
  for (double d : {2.0, 2.2, 4.0, 5.0}) obs.top.push_back({obs.top.size(), 0, d, 0.0, Pose2()});
  KeyframeCluster near, far;
  near.members = {0, 1};
  near.centre = 0;
  far.members = {2, 3};
  far.centre = 2;
  obs.clusters = {near, far};
  RelocCandidate c;
  c.cluster = 0;
  c.keyframe = obs.top[0];
  EXPECT_DOUBLE_EQ(RelocViewRatio(obs, c), 2.0 / 4.0);  // the next place's best is keyframe 2
  c.cluster = 1;
  c.keyframe = obs.top[2];
  EXPECT_DOUBLE_EQ(RelocViewRatio(obs, c), 4.0 / 2.0);  // the scan chose the place the camera likes less
  obs.clusters = {KeyframeCluster{}};
  obs.clusters[0].members = {0, 1, 2, 3};
  c.cluster = 0;
  c.keyframe = obs.top[0];
  EXPECT_DOUBLE_EQ(RelocViewRatio(obs, c), 0.0);  // every retrieved view agrees on one place
}

}  // namespace
}  // namespace locstudio
