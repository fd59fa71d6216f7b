// Reading the OctoMap binary tree (.bt) bytes of a hybrid map into occupied
// voxels: the same leaves as OctoMap's own iterator, and garbled or
// truncated bytes give an error, never a crash.

#include <gtest/gtest.h>

#include <octomap/OcTree.h>

#include <algorithm>
#include <cstdint>
#include <random>
#include <sstream>
#include <tuple>

#include "maps/octomap_voxels.h"
#include "tests/testing/mutations.h"

namespace locstudio {
namespace {

// A tree with occupied and free leaves at several depths (a pruned solid
// block gives a large leaf), written as .bt bytes.
std::string SampleTree(double res, octomap::OcTree* keep = nullptr) {
  octomap::OcTree tree(res);
  const auto cell = [res](int ix, int iy, int iz) {
    return octomap::point3d(static_cast<float>((ix + 0.5) * res), static_cast<float>((iy + 0.5) * res),
                            static_cast<float>((iz + 0.5) * res));
  };
  // A one-cell-thick wall of occupied cells and a free slab in front of it.
  for (int iy = -10; iy < 10; ++iy) {
    for (int iz = 0; iz < 10; ++iz) {
      tree.updateNode(cell(40, iy, iz), true);
      tree.updateNode(cell(20, iy, iz), false);
    }
  }
  // A solid block of 8 x 8 x 8 cells on a multiple of 8: prunes to one leaf of 8 res.
  for (int x = 0; x < 8; ++x)
    for (int y = 0; y < 8; ++y)
      for (int z = 0; z < 8; ++z) tree.updateNode(cell(-64 + x, y, z), true);
  tree.updateNode(cell(-146, 82, -24), true);  // negative coordinates
  tree.prune();
  std::ostringstream out;
  tree.writeBinary(out);
  if (keep != nullptr) {
    std::istringstream in(out.str());
    keep->clear();
    keep->readBinary(in);
  }
  return out.str();
}

using Leaf = std::tuple<double, double, double, double>;

std::vector<Leaf> Sorted(std::vector<Leaf> v) {
  std::sort(v.begin(), v.end());
  return v;
}

TEST(OctomapVoxelsTest, SameOccupiedLeavesAsOctomapsIterator) {
  for (const double res : {0.05, 0.1, 0.25}) {
    octomap::OcTree tree(res);
    const std::string bt = SampleTree(res, &tree);
    auto voxels = ReadOctomapVoxels(bt);
    ASSERT_TRUE(voxels.ok()) << voxels.status().ToString();
    EXPECT_DOUBLE_EQ(voxels->resolution_m, res);
    EXPECT_EQ(voxels->nodes, tree.size());
    std::vector<Leaf> expected, got;
    std::size_t free_leaves = 0;
    for (auto it = tree.begin_leafs(); it != tree.end_leafs(); ++it) {
      if (tree.isNodeOccupied(*it)) {
        expected.emplace_back(it.getX(), it.getY(), it.getZ(), it.getSize());
      } else {
        ++free_leaves;
      }
    }
    for (const OctomapVoxel& v : voxels->occupied) got.emplace_back(v.center.x(), v.center.y(), v.center.z(), v.size_m);
    ASSERT_EQ(got.size(), expected.size()) << "res " << res;
    EXPECT_EQ(voxels->free_leaves, free_leaves);
    expected = Sorted(expected);
    got = Sorted(got);
    for (std::size_t i = 0; i < got.size(); ++i) {
      EXPECT_NEAR(std::get<0>(got[i]), std::get<0>(expected[i]), 1e-4) << "leaf " << i << " res " << res;
      EXPECT_NEAR(std::get<1>(got[i]), std::get<1>(expected[i]), 1e-4) << "leaf " << i;
      EXPECT_NEAR(std::get<2>(got[i]), std::get<2>(expected[i]), 1e-4) << "leaf " << i;
      EXPECT_NEAR(std::get<3>(got[i]), std::get<3>(expected[i]), 1e-9) << "leaf " << i;
    }
    // The solid block was pruned into one leaf of 8 res.
    const auto hist = VoxelSizeHistogram(*voxels);
    ASSERT_GE(hist.size(), 4u);
    EXPECT_EQ(hist[3], 1u);
    EXPECT_EQ(hist[0], 20u * 10u + 1u);  // the wall and the single cell
  }
}

TEST(OctomapVoxelsTest, EmptyTreeReadsAsNoVoxels) {
  octomap::OcTree tree(0.1);
  std::ostringstream out;
  tree.writeBinary(out);
  auto voxels = ReadOctomapVoxels(out.str());
  ASSERT_TRUE(voxels.ok()) << voxels.status().ToString();
  EXPECT_TRUE(voxels->occupied.empty());
  EXPECT_DOUBLE_EQ(voxels->resolution_m, 0.1);
}

TEST(OctomapVoxelsTest, HeaderErrorsSayWhatIsWrong) {
  const std::string bt = SampleTree(0.1);
  const auto message = [](const std::string& bytes) {
    auto r = ReadOctomapVoxels(bytes, "m.lsmap: octomap");
    EXPECT_FALSE(r.ok());
    return r.ok() ? std::string() : r.status().message();
  };
  EXPECT_NE(message("").find("not an OctoMap binary tree"), std::string::npos);
  EXPECT_NE(message("# Octomap OcTree text file\n").find("not an OctoMap binary tree"), std::string::npos);
  std::string other = bt;
  other.replace(other.find("id OcTree"), 9, "id ColorOcTree");
  EXPECT_NE(message(other).find("'ColorOcTree' is not supported"), std::string::npos);
  std::string bad_res = bt;
  bad_res.replace(bad_res.find("res 0.1"), 7, "res -1.");
  EXPECT_NE(message(bad_res).find("res '-1.'"), std::string::npos);
  std::string bad_size = bt;
  bad_size.replace(bad_size.find("size "), 5, "size x");
  EXPECT_NE(message(bad_size).find("not a node count"), std::string::npos);
  EXPECT_NE(message(bt.substr(0, bt.size() - 1)).find("ends early"), std::string::npos);
  EXPECT_NE(message(bt + "x").find("after the tree's last node"), std::string::npos);
  EXPECT_TRUE(ReadOctomapVoxels(bt).ok());
  EXPECT_EQ(message(bt.substr(0, bt.find("data"))).find("m.lsmap: octomap"), 0u);
}

// Every truncation and thousands of garbled variants: a value or a
// DataError, never a crash, a hang or a leaf outside the root cube.
TEST(OctomapVoxelsTest, GarbledBytesNeverCrash) {
  const std::string bt = SampleTree(0.05);
  std::size_t errors = 0, values = 0;
  const auto check = [&](const std::string& bytes) {
    auto r = ReadOctomapVoxels(bytes);
    if (!r.ok()) {
      EXPECT_EQ(r.status().code(), StatusCode::kDataError);
      ++errors;
      return;
    }
    ++values;
    for (const OctomapVoxel& v : r->occupied) {
      ASSERT_LE(v.center.cwiseAbs().maxCoeff(), r->resolution_m * 32768.0 + 1e-9);
      ASSERT_GT(v.size_m, 0.0);
    }
  };
  for (std::size_t n = 0; n < bt.size(); ++n) check(bt.substr(0, n));
  std::mt19937_64 rng(20261224);
  std::uniform_int_distribution<std::size_t> where(0, bt.size() - 1);
  std::uniform_int_distribution<int> byte(0, 255);
  for (int i = 0; i < 3000; ++i) {
    std::string g = bt;
    const int flips = 1 + i % 4;
    for (int f = 0; f < flips; ++f) g[where(rng)] = static_cast<char>(byte(rng));
    check(g);
  }
  // Text-level mutations of the header (numbers replaced, lines deleted, ...).
  for (const auto& m : testing::Mutate(bt, 7, 200)) check(m.text);
  // A stream of "inner node" bits deeper than the tree can be.
  check(bt.substr(0, bt.find("data\n") + 5) + std::string(64, '\xff'));
  EXPECT_GT(errors, 1000u);
  EXPECT_GT(values, 0u);
}

}  // namespace
}  // namespace locstudio
