#pragma once
// Synthetic hybrid maps for the .lsmap tests and benchmark: deterministic
// for a seed, with every part of a HybridMap filled.

#include <cstdint>
#include <string>

#include <gtest/gtest.h>

#include "engine/core/rng.h"
#include "maps/hybrid_map.h"

namespace locstudio::testing {

// Two grids ("localization", "cost"), `keyframes` keyframes with random
// small PNG images (rgb_side x rgb_side), GIST, keypoints with and without
// 3-D points, GT points, a mask, regions, provenance and an OctoMap blob.
HybridMap SyntheticHybridMap(std::uint64_t seed, int keyframes, int image_side = 16);

// One keyframe of that map, with the given id and images.
Keyframe SyntheticKeyframe(Rng& rng, std::int64_t id, const std::string& rgb_png, const std::string& depth_png);

// Every field equal, with a message naming the first difference.
::testing::AssertionResult SameMap(const HybridMap& a, const HybridMap& b);

}  // namespace locstudio::testing
