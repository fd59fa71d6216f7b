#pragma once
// WorldMesh: a 2-D world extruded to 3-D for the pinhole camera renderer
// (camera_renderer.h): walls as upright quads from z = 0 to wall_height, a
// floor and a ceiling over the world's bounds, and one RGB texture atlas
// that holds the procedural wall textures. Built on the CPU, uploaded once.
//
// Wall looks (the scenario's `appearance`):
//   kTextured  posters (checkerboards, random rectangles, text-like rows of
//              blobs) on a painted wall: plenty of corners for ORB / FAST.
//   kPlain     one flat colour; the shader adds only a very faint,
//              low-frequency shading, so feature detectors find almost
//              nothing (the low-texture case of the VACF paper, Kang & Lee,
//              Sec. 4, and of the RGB-TOF paper, Sec. V).
// Textures are generated from `seed` and the wall's index in the merged
// list: the same walls and seed give the same atlas byte for byte.
//
// Collinear wall pieces that touch end to end (a polyline's straight runs,
// grid boundaries) are merged first, so a 60 m corridor wall is one quad
// (split only where it does not fit one atlas row).

#include <Eigen/Core>
#include <cstdint>
#include <vector>

#include "engine/core/status.h"
#include "engine/sensors/image.h"
#include "maps/occupancy_grid.h"

namespace locstudio {

enum class WallLook : std::uint8_t { kTextured = 0, kPlain = 1 };

struct MeshWall {
  Eigen::Vector2d a = Eigen::Vector2d::Zero();
  Eigen::Vector2d b = Eigen::Vector2d::Zero();
  WallLook look = WallLook::kTextured;
};

struct WorldMeshOptions {
  double wall_height_m = 2.5;
  double texels_per_m = 100.0;  // atlas resolution; lowered automatically for very long walls
  std::uint64_t seed = 1;       // procedural textures
};

// One vertex of the triangle list. material: 0 = atlas texture at (u, v),
// 1 = plain surface of colour (r, g, b) with faint shading.
struct MeshVertex {
  float x, y, z;
  float u, v;
  float r, g, b;
  float material;
};

class WorldMesh {
 public:
  WorldMesh() = default;

  // Merges the walls, lays out the atlas and builds the triangles. Fails on
  // no walls, non-finite coordinates or more than 1e6 wall pieces.
  static Expected<WorldMesh> FromWalls(std::vector<MeshWall> walls, const WorldMeshOptions& options);
  // Walls along the boundaries between occupied (>= occupied_min) and other
  // cells of `grid`, merged into long runs.
  static Expected<WorldMesh> FromGrid(const OccupancyGrid& grid, WallLook look, const WorldMeshOptions& options,
                                      int occupied_min = 65);

  const std::vector<MeshWall>& walls() const { return walls_; }  // merged
  const std::vector<MeshVertex>& vertices() const { return vertices_; }
  const Image& atlas() const { return atlas_; }  // RGB8
  double wall_height_m() const { return wall_height_m_; }
  int quad_count() const { return static_cast<int>(vertices_.size() / 6); }

 private:
  std::vector<MeshWall> walls_;
  std::vector<MeshVertex> vertices_;
  Image atlas_;
  double wall_height_m_ = 2.5;
};

// Joins pieces that share an end point, lie on one line, continue in the
// same direction and have the same look (in input order, chains of any
// length). Zero-length pieces are dropped.
std::vector<MeshWall> MergeCollinearWalls(const std::vector<MeshWall>& walls);

// The cell-edge segments between occupied and non-occupied cells of a grid,
// merged into maximal straight runs (world coordinates).
std::vector<MeshWall> GridWallSegments(const OccupancyGrid& grid, WallLook look, int occupied_min = 65);

}  // namespace locstudio
