// PoseGraph2D on synthetic loops: noisy odometry around a closed path, a
// loop edge that pulls the end back to the start; and one wrong loop edge
// among right ones, which the robust loss must keep from bending the graph.

#include <cmath>
#include <cstdio>
#include <random>
#include <vector>

#include <gtest/gtest.h>

#include "engine/mapping/slam/pose_graph_2d.h"

namespace locstudio {
namespace {

// A 20 m x 10 m rectangle driven in 60 steps of 1 m with turns at the corners.
std::vector<Pose2> RectanglePath() {
  std::vector<Pose2> path;
  Pose2 p;
  const int legs[4] = {20, 10, 20, 10};
  for (int leg = 0; leg < 4; ++leg) {
    for (int i = 0; i < legs[leg]; ++i) {
      path.push_back(p);
      p = p * Pose2(1.0, 0.0, i + 1 == legs[leg] ? M_PI / 2 : 0.0);
    }
  }
  return path;
}

struct Scenario {
  std::vector<Pose2> truth;
  PoseGraph2D graph;
};

// Odometry edges with noise (sigma 0.02 m, 0.01 rad per step), vertices at
// the dead-reckoned poses.
Scenario NoisyOdometry(unsigned seed) {
  Scenario s;
  s.truth = RectanglePath();
  std::mt19937 rng(seed);
  std::normal_distribution<double> nt(0.0, 0.02), nr(0.0, 0.01);
  Pose2 dead = s.truth[0];
  s.graph.AddVertex(dead, /*fixed=*/true);
  for (std::size_t i = 1; i < s.truth.size(); ++i) {
    const Pose2 z_true = s.truth[i - 1].Inverse() * s.truth[i];
    const Pose2 z(z_true.x() + nt(rng), z_true.y() + nt(rng), z_true.yaw() + nr(rng));
    dead = dead * z;
    s.graph.AddVertex(dead);
    s.graph.AddEdge({i - 1, i, z, SqrtInformationFromSigmas(0.02, 0.01), false});
  }
  return s;
}

void AddTrueLoop(Scenario* s, std::size_t from, std::size_t to) {
  s->graph.AddEdge(
      {from, to, s->truth[from].Inverse() * s->truth[to], SqrtInformationFromSigmas(0.02, 0.005), /*robust=*/true});
}

double MaxPositionError(const Scenario& s) {
  double worst = 0.0;
  for (std::size_t i = 0; i < s.truth.size(); ++i) {
    worst = std::max(worst, (s.graph.pose(i).translation() - s.truth[i].translation()).norm());
  }
  return worst;
}

TEST(PoseGraph2DTest, LoopEdgeRecoversTheRectangleFromNoisyOdometry) {
  Scenario s = NoisyOdometry(7);
  const double before = MaxPositionError(s);
  EXPECT_GT(before, 1.0);  // the dead reckoning is off by more than a metre
  AddTrueLoop(&s, s.truth.size() - 1, 0);
  AddTrueLoop(&s, 30, 0);  // the far side seen from the start across the rectangle
  const PoseGraphSolveSummary summary = s.graph.Optimize({RobustLoss::kHuber, 2.0, 100});
  EXPECT_TRUE(summary.converged) << summary.message;
  EXPECT_LT(summary.final_cost, summary.initial_cost);
  const double after = MaxPositionError(s);
  std::printf("max position error: dead reckoning %.3f m, optimized %.3f m\n", before, after);
  EXPECT_LT(after, 0.3);
  EXPECT_LT(after, before / 5.0);
  // The fixed first vertex did not move; yaw stays normalized.
  EXPECT_DOUBLE_EQ(s.graph.pose(0).x(), 0.0);
  for (std::size_t i = 0; i < s.graph.vertices(); ++i) EXPECT_LE(std::abs(s.graph.pose(i).yaw()), M_PI + 1e-9);
}

TEST(PoseGraph2DTest, RobustLossRejectsOneWrongLoopEdge) {
  auto build = [](bool with_wrong) {
    Scenario s = NoisyOdometry(11);
    for (std::size_t i = 40; i < s.truth.size(); i += 10) AddTrueLoop(&s, i, (i * 7) % 20);
    AddTrueLoop(&s, s.truth.size() - 1, 0);
    if (with_wrong) {
      // Claims vertex 45 (on the far long side) is 3 m and 0.3 rad from where it is.
      const Pose2 z = s.truth[5].Inverse() * s.truth[45] * Pose2(3.0, 0.0, 0.3);
      s.graph.AddEdge({5, 45, z, SqrtInformationFromSigmas(0.02, 0.005), true});
    }
    return s;
  };
  Scenario clean = build(false);
  clean.graph.Optimize({RobustLoss::kHuber, 2.0, 100});
  const double clean_error = MaxPositionError(clean);
  EXPECT_LT(clean_error, 0.2);

  Scenario plain = build(true);
  plain.graph.Optimize({RobustLoss::kNone, 2.0, 100});
  const double plain_error = MaxPositionError(plain);

  for (RobustLoss loss : {RobustLoss::kHuber, RobustLoss::kCauchy}) {
    Scenario robust = build(true);
    robust.graph.Optimize({loss, 2.0, 100});
    const double robust_error = MaxPositionError(robust);
    std::printf("max position error: clean %.3f m, wrong edge plain %.3f m, robust (%d) %.3f m\n", clean_error,
                plain_error, static_cast<int>(loss), robust_error);
    EXPECT_GT(plain_error, clean_error + 0.3) << "without a robust loss the wrong edge bends the graph";
    if (loss == RobustLoss::kCauchy) {
      EXPECT_LT(robust_error, clean_error + 0.05) << "Cauchy: the wrong edge has (almost) no pull";
    } else {
      EXPECT_LT(robust_error, plain_error - 0.25) << "Huber: the wrong edge's pull is bounded";
    }
    // The wrong edge is left with a large error: rejected, not fitted.
    EXPECT_GT(robust.graph.EdgeError(robust.graph.edges().back()), 20.0);
  }
}

}  // namespace
}  // namespace locstudio
