#pragma once
// The occupied voxels of the hybrid map's OctoMap (maps/hybrid_map.h
// HybridMap::octomap_bt): the bytes of an OctoMap binary tree (.bt, as
// octomap::OcTree::writeBinary writes it) read into a list of occupied leaf
// centres and sizes, for the 3-D voxel layer (engine/render/octomap_scene.h)
// and for checks against a world's geometry.
//
// The .bt format (OctoMap 1.x): a text header
//   # Octomap OcTree binary file
//   # ... further comment lines ...
//   id OcTree
//   size <number of nodes>
//   res <leaf size in metres>
//   data
// then the tree, depth first from the root: per node two bytes, children
// 0-3 then 4-7, two bits per child from the least significant bit up; of a
// child's pair (lower bit, higher bit): (1, 0) free leaf, (0, 1) occupied
// leaf, (1, 1) inner node (its own two bytes follow, after its parent's, in
// child order), (0, 0) unknown. Child i lies in the upper half of its parent along x
// when bit 0 of i is set, along y for bit 1, along z for bit 2. The root
// cube spans [-2^15 res, 2^15 res) on each axis and the tree is at most 16
// levels deep, so a leaf at depth d has the size res * 2^(16 - d).
//
// The reader is ours, not octomap::OcTree::readBinary, because OctoMap's
// reader trusts its input (a truncated or garbled file makes it read
// uninitialized bytes and recurse without bound); this one checks every
// byte and the depth, and says what is wrong. Free leaves are not kept.

#include <cstddef>
#include <string_view>
#include <vector>

#include <Eigen/Core>

#include "engine/core/status.h"

namespace locstudio {

struct OctomapVoxel {
  Eigen::Vector3d center = Eigen::Vector3d::Zero();  // map frame, metres
  double size_m = 0.0;                               // edge length (a pruned leaf is larger than res)
};

struct OctomapVoxels {
  double resolution_m = 0.0;  // the tree's finest leaf size
  std::size_t nodes = 0;      // nodes in the tree (the header's size)
  std::size_t free_leaves = 0;
  std::vector<OctomapVoxel> occupied;  // depth-first order of the file
};

// Errors (kDataError): not an OctoMap binary tree (the header line), an
// unsupported tree type (only "OcTree"), a missing or bad size/res line,
// data that ends early, a tree deeper than 16 levels, a node count that
// disagrees with the header, or bytes left over after the tree. `what`
// names the input in the messages ("map.lsmap: octomap").
Expected<OctomapVoxels> ReadOctomapVoxels(std::string_view bt_bytes, std::string_view what = "octomap");

// Count of voxels of `voxels.occupied` with size res, 2 res, 4 res, ...
// (index k: size res * 2^k), for summaries.
std::vector<std::size_t> VoxelSizeHistogram(const OctomapVoxels& voxels);

}  // namespace locstudio
