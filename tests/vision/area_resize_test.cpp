// The area-averaging resize of GIST's step 1 against OpenCV's INTER_AREA,
// which computes the same thing (slowly, for non-integer ratios).
#include "engine/vision/area_resize.h"

#include <numeric>

#include <gtest/gtest.h>
#include <opencv2/core.hpp>
#include <opencv2/imgproc.hpp>

#include "tests/vision/gist_images.h"

namespace locstudio {
namespace {

TEST(AreaResizeTest, TapsCoverEachOutputPixelWithWeightsSummingToOne) {
  for (auto [inputs, outputs] : {std::pair{480, 64}, {640, 64}, {250, 64}, {64, 64}, {7, 3}}) {
    const std::vector<std::vector<AreaTap>> taps = AreaTaps(inputs, outputs);
    ASSERT_EQ(taps.size(), static_cast<std::size_t>(outputs));
    for (const std::vector<AreaTap>& pixel : taps) {
      const float sum =
          std::accumulate(pixel.begin(), pixel.end(), 0.0f, [](float s, const AreaTap& tap) { return s + tap.weight; });
      EXPECT_NEAR(sum, 1.0f, 1e-6f) << inputs << " -> " << outputs;
    }
  }
  // 480 -> 64: 7.5 source rows per output row; row 0 takes rows 0..6 and half of 7.
  const std::vector<AreaTap> first = AreaTaps(480, 64)[0];
  ASSERT_EQ(first.size(), 8u);
  EXPECT_FLOAT_EQ(first[0].weight, 1.0f / 7.5f);
  EXPECT_EQ(first[7].source, 7);
  EXPECT_FLOAT_EQ(first[7].weight, 0.5f / 7.5f);
}

TEST(AreaResizeTest, EqualsOpenCvInterArea) {
  for (auto [width, height] : {std::pair{640, 480}, {333, 250}, {100, 64}, {64, 64}}) {
    const Image image = testing::SceneImage(width, height, 9);
    const std::vector<float> ours = AreaResizeRgb(image, 64);
    const cv::Mat source(height, width, CV_8UC3, const_cast<std::uint8_t*>(image.data.data()));
    cv::Mat source_float, expected;
    source.convertTo(source_float, CV_32F);
    cv::resize(source_float, expected, cv::Size(64, 64), 0, 0, cv::INTER_AREA);
    const cv::Mat got(64, 64, CV_32FC3, const_cast<float*>(ours.data()));
    EXPECT_LT(cv::norm(got, expected, cv::NORM_INF), 1e-3) << width << " x " << height;
  }
}

}  // namespace
}  // namespace locstudio
