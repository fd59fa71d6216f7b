#pragma once
// Synthetic scenes shared by the render tests and the benchmark: a 20 x 15 m
// room map with inner walls, trajectories, GT points, particles, a scan,
// keyframes, people and (3-D) wall voxels. Deterministic.

#include <cmath>
#include <string>
#include <vector>

#include "engine/render/render_scene.h"
#include "maps/raycast.h"

namespace locstudio::testing {

// 400 x 300 cells of 0.05 m, origin (-2, -1): outside the rooms is unknown.
inline OccupancyGrid DemoRoomGrid() {
  OccupancyGrid g(400, 300, 0.05, Pose2(-2.0, -1.0, 0.0), OccupancyGrid::kUnknown);
  auto fill = [&g](int x0, int y0, int x1, int y1, std::int8_t v) {
    for (int y = y0; y < y1; ++y) {
      for (int x = x0; x < x1; ++x) g.Set(x, y, v);
    }
  };
  fill(20, 20, 380, 280, OccupancyGrid::kFree);
  fill(20, 20, 380, 24, OccupancyGrid::kOccupied);  // walls
  fill(20, 276, 380, 280, OccupancyGrid::kOccupied);
  fill(20, 20, 24, 280, OccupancyGrid::kOccupied);
  fill(376, 20, 380, 280, OccupancyGrid::kOccupied);
  fill(200, 20, 203, 200, OccupancyGrid::kOccupied);  // inner wall with a door gap above
  fill(203, 140, 300, 143, OccupancyGrid::kOccupied);
  fill(80, 180, 130, 220, OccupancyGrid::kOccupied);  // a cabinet
  fill(300, 60, 330, 90, 60);                         // an uncertain patch
  fill(120, 60, 150, 80, OccupancyGrid::kUnknown);    // an unseen spot
  return g;
}

inline std::vector<Eigen::Vector2d> DemoLoop(double phase, double wobble, int n) {
  std::vector<Eigen::Vector2d> pts;
  pts.reserve(static_cast<std::size_t>(n));
  for (int i = 0; i < n; ++i) {
    const double t = 2.0 * M_PI * i / (n - 1);
    pts.emplace_back(8.0 + 6.5 * std::cos(t) + wobble * std::sin(7 * t + phase),
                     5.5 + 4.5 * std::sin(t) + wobble * std::cos(5 * t + phase));
  }
  return pts;
}

inline RenderScene DemoScene2D(const OccupancyGrid* grid) {
  RenderScene s;
  s.grid = grid;
  s.title = "Demo run — MCL vs AMCL";
  s.trajectories.push_back({"ground truth", DemoLoop(0.0, 0.0, 400), Rgba::Hex(0x202020), 2.0f});
  s.trajectories.push_back({"MCL", DemoLoop(0.3, 0.12, 400), PaletteColor(0), 2.0f});
  s.trajectories.push_back({"AMCL", DemoLoop(1.7, 0.2, 400), PaletteColor(1), 2.0f});
  const std::vector<Eigen::Vector2d> gt = DemoLoop(0.0, 0.0, 5);
  for (int i = 0; i < 4; ++i) {
    RenderScene::GtPointLayer p;
    p.label = "P" + std::to_string(i + 1) + "  " + std::to_string(10 + 7 * i) + " cm";
    p.gt = gt[static_cast<std::size_t>(i)];
    p.yaw = M_PI / 2 + i * M_PI / 2;
    p.estimate = p.gt + Eigen::Vector2d(0.1 + 0.07 * i, -0.15 + 0.1 * i) * 3.0;
    s.gt_points.push_back(p);
  }
  const Pose2 robot(12.0, 8.0, 2.5);
  for (int i = 0; i < 60; ++i) {
    const double a = 0.7 * i;
    s.particles.push_back({Pose2(robot.x() + 0.4 * std::cos(a) * (i % 7) / 7.0,
                                 robot.y() + 0.3 * std::sin(1.3 * a) * (i % 5) / 5.0, robot.yaw() + 0.05 * std::sin(a)),
                           static_cast<float>(1 + i % 10)});
  }
  RenderScene::Scan scan;
  scan.T_map_laser = robot;
  for (int i = 0; i < 180; ++i) {
    const double a = -M_PI / 2 + M_PI * i / 179.0;
    const double r = CastRay(*grid, robot.translation(), robot.yaw() + a, 8.0);
    if (r < 8.0)
      scan.points_laser.emplace_back(static_cast<float>(r * std::cos(a)), static_cast<float>(r * std::sin(a)));
  }
  s.scan = scan;
  for (int i = 0; i < 6; ++i) {
    const double t = 2.0 * M_PI * i / 6.0 + 0.3;
    s.keyframes.emplace_back(8.0 + 6.5 * std::cos(t), 5.5 + 4.5 * std::sin(t), t + M_PI / 2);
  }
  s.people.push_back({Eigen::Vector2d(4.0, 9.0), 0.3});
  s.people.push_back({Eigen::Vector2d(14.5, 3.0), 0.3});
  return s;
}

// Wall voxels: columns of 0.2 m cubes over every 4th occupied cell, up to 2 m.
inline std::vector<RenderScene::Voxel> DemoWallVoxels(const OccupancyGrid& grid) {
  std::vector<RenderScene::Voxel> v;
  for (int iy = 0; iy < grid.height(); iy += 4) {
    for (int ix = 0; ix < grid.width(); ix += 4) {
      if (grid.At(ix, iy) < 100) continue;
      const Eigen::Vector2d c = grid.CellCenter(ix, iy);
      for (int k = 0; k < 10; ++k) {
        v.push_back(
            {Eigen::Vector3f(static_cast<float>(c.x()), static_cast<float>(c.y()), 0.1f + 0.2f * static_cast<float>(k)),
             0.2f});
      }
    }
  }
  return v;
}

inline RenderScene DemoScene3D(const OccupancyGrid* grid) {
  RenderScene s;
  s.grid = grid;
  s.view = RenderScene::ViewMode::k3D;
  s.title = "OctoMap view";
  s.trajectories.push_back({"MCL", DemoLoop(0.3, 0.12, 400), PaletteColor(0), 3.0f});
  s.voxels = DemoWallVoxels(*grid);
  RenderScene::GtPointLayer p;
  p.label = "P1";
  p.gt = {14.5, 5.5};
  s.gt_points.push_back(p);
  return s;
}

}  // namespace locstudio::testing
