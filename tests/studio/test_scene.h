#pragma once
// A small scene for the studio's rendering tests: a walled 10 x 5 m grid
// with an unknown patch, an estimate, a GT point with its estimate,
// particles and a person; no legend (text is compared elsewhere).

#include "engine/render/render_scene.h"
#include "maps/occupancy_grid.h"

namespace locstudio {

inline RenderScene TestScene(const OccupancyGrid* grid) {
  RenderScene s;
  s.grid = grid;
  s.trajectories.push_back({"estimate", {{1.0, 1.0}, {4.0, 1.5}, {7.0, 3.0}, {9.0, 4.0}}, Rgba::Hex(0x1f77b4), 3.0f});
  RenderScene::GtPointLayer gt;
  gt.label = "A";
  gt.gt = {5.0, 2.5};
  gt.yaw = 0.5;
  gt.estimate = Eigen::Vector2d(5.4, 2.2);
  s.gt_points.push_back(gt);
  for (int i = 0; i < 40; ++i) s.particles.push_back({Pose2(3.0 + 0.05 * i, 3.0, 0.1 * i), 1.0f});
  s.people.push_back({{8.0, 1.0}, 0.3});
  s.legend = false;  // text: same font, but keep the comparison on geometry
  return s;
}

inline OccupancyGrid TestGrid() {
  OccupancyGrid g(200, 100, 0.05, Pose2(0.0, 0.0, 0.0), OccupancyGrid::kFree);
  for (int x = 0; x < 200; ++x) {
    g.Set(x, 0, OccupancyGrid::kOccupied);
    g.Set(x, 99, OccupancyGrid::kOccupied);
  }
  for (int y = 0; y < 100; ++y) {
    g.Set(0, y, OccupancyGrid::kOccupied);
    g.Set(199, y, OccupancyGrid::kOccupied);
  }
  for (int y = 60; y < 100; ++y) {
    for (int x = 120; x < 160; ++x) g.Set(x, y, OccupancyGrid::kUnknown);
  }
  return g;
}

}  // namespace locstudio
