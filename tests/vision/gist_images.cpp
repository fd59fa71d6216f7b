#include "tests/vision/gist_images.h"

#include <cmath>
#include <cstring>

#include <opencv2/core.hpp>
#include <opencv2/imgproc.hpp>

#include "engine/core/rng.h"

namespace locstudio::testing {

namespace {

Image FromMat(const cv::Mat& rgb) {
  Image image;
  image.width = rgb.cols;
  image.height = rgb.rows;
  image.channels = 3;
  image.type = PixelType::kU8;
  image.data.resize(rgb.total() * 3);
  const cv::Mat continuous = rgb.isContinuous() ? rgb : rgb.clone();
  std::memcpy(image.data.data(), continuous.data, image.data.size());
  return image;
}

cv::Scalar RandomColour(Rng& rng) { return {rng.Uniform(0, 255), rng.Uniform(0, 255), rng.Uniform(0, 255)}; }

}  // namespace

Image SceneImage(int width, int height, std::uint64_t seed) {
  Rng rng(seed);
  cv::Mat rgb(height, width, CV_8UC3);
  const cv::Scalar top = RandomColour(rng), bottom = RandomColour(rng);
  for (int y = 0; y < height; ++y) {
    const double t = static_cast<double>(y) / (height - 1);
    rgb.row(y).setTo(top * (1 - t) + bottom * t);
  }
  for (int i = 0; i < 12; ++i) {
    const cv::Point a(static_cast<int>(rng.Uniform(0, width)), static_cast<int>(rng.Uniform(0, height)));
    const cv::Size size(static_cast<int>(rng.Uniform(0.05, 0.4) * width),
                        static_cast<int>(rng.Uniform(0.05, 0.4) * height));
    cv::rectangle(rgb, cv::Rect(a, size), RandomColour(rng), cv::FILLED);
  }
  for (int i = 0; i < 10; ++i) {
    const cv::Point a(static_cast<int>(rng.Uniform(0, width)), static_cast<int>(rng.Uniform(0, height)));
    const cv::Point b(static_cast<int>(rng.Uniform(0, width)), static_cast<int>(rng.Uniform(0, height)));
    cv::line(rgb, a, b, RandomColour(rng), static_cast<int>(rng.Uniform(1, 6)));
  }
  for (int i = 0; i < 5; ++i) {
    const cv::Point c(static_cast<int>(rng.Uniform(0, width)), static_cast<int>(rng.Uniform(0, height)));
    cv::circle(rgb, c, static_cast<int>(rng.Uniform(0.02, 0.1) * width), RandomColour(rng), cv::FILLED);
  }
  return FromMat(rgb);
}

Image Warped(const Image& image, double angle_rad, double dx_px, double dy_px) {
  const cv::Mat source(image.height, image.width, CV_8UC3, const_cast<std::uint8_t*>(image.data.data()));
  cv::Mat transform =
      cv::getRotationMatrix2D(cv::Point2f(image.width / 2.0f, image.height / 2.0f), angle_rad * 180.0 / M_PI, 1.0);
  transform.at<double>(0, 2) += dx_px;
  transform.at<double>(1, 2) += dy_px;
  cv::Mat out;
  cv::warpAffine(source, out, transform, source.size(), cv::INTER_LINEAR, cv::BORDER_REPLICATE);
  return FromMat(out);
}

Image GratingInTile(int size_px, int tile_row, int tile_col, double frequency_cpp, double theta_rad) {
  cv::Mat rgb(size_px, size_px, CV_8UC3, cv::Scalar::all(128));
  const int tile = size_px / 4;
  const double u = frequency_cpp * std::cos(theta_rad);
  const double v = -frequency_cpp * std::sin(theta_rad);  // rows grow downwards
  for (int y = tile_row * tile; y < (tile_row + 1) * tile; ++y) {
    for (int x = tile_col * tile; x < (tile_col + 1) * tile; ++x) {
      const double value = 128.0 + 100.0 * std::cos(2.0 * M_PI * (u * x + v * y));
      rgb.at<cv::Vec3b>(y, x) = cv::Vec3b::all(static_cast<std::uint8_t>(std::lround(value)));
    }
  }
  return FromMat(rgb);
}

}  // namespace locstudio::testing
