// The detectors of people_detector.h: non-maximum suppression, HOG and the
// simulated detector (PeopleCounter is in people_counter.cpp).

#include "engine/vision/people_detector.h"

#include <algorithm>
#include <cmath>
#include <string>
#include <utility>

#include <opencv2/core.hpp>
#include <opencv2/imgproc.hpp>
#include <opencv2/objdetect.hpp>

#include "engine/core/check.h"
#include "engine/core/rng.h"

namespace locstudio {

namespace {

double Iou(const PersonBox& a, const PersonBox& b) {
  const double ix = std::max(0.0, static_cast<double>(std::min(a.x + a.w, b.x + b.w) - std::max(a.x, b.x)));
  const double iy = std::max(0.0, static_cast<double>(std::min(a.y + a.h, b.y + b.h) - std::max(a.y, b.y)));
  const double inter = ix * iy;
  const double uni = static_cast<double>(a.w * a.h) + static_cast<double>(b.w * b.h) - inter;
  return uni > 0.0 ? inter / uni : 0.0;
}

// Knuth's multiplication method (fine for the small means used here),
// written out so a seed gives the same count with any standard library.
int Poisson(double mean, Rng* rng) {
  if (mean <= 0.0) return 0;
  const double limit = std::exp(-mean);
  int k = 0;
  double p = rng->Uniform();
  while (p > limit) {
    ++k;
    p *= rng->Uniform();
  }
  return k;
}

}  // namespace

std::vector<PersonBox> NonMaxSuppression(std::vector<PersonBox> boxes, double overlap) {
  std::stable_sort(boxes.begin(), boxes.end(),
                   [](const PersonBox& a, const PersonBox& b) { return a.score > b.score; });
  std::vector<PersonBox> kept;
  for (const PersonBox& box : boxes) {
    const bool suppressed =
        std::any_of(kept.begin(), kept.end(), [&](const PersonBox& k) { return Iou(box, k) > overlap; });
    if (!suppressed) kept.push_back(box);
  }
  return kept;
}

// ---------------------------------------------------------------- HOG

const FieldTable<HogPeopleConfig>& HogPeopleConfig::Fields() {
  using C = HogPeopleConfig;
  static const auto table =
      FieldTable<C>()
          .Double("hit_threshold", &C::hit_threshold, "", -10.0, 10.0, "SVM margin a detection window needs")
          .Double("scale", &C::scale, "", 1.01, 2.0, "step between the image pyramid's levels")
          .Int("win_stride", &C::win_stride_px, "px", 1, 64,
               "step of the detection window (a multiple of 8 is fastest)")
          .Int("padding", &C::padding_px, "px", 0, 64, "border added around the image")
          .Double("upscale", &C::upscale, "", 0.25, 4.0,
                  "image resized by this before detection (people shorter than 128 px need > 1)")
          .Double("nms_overlap", &C::nms_overlap, "", 0.0, 1.0,
                  "intersection over union above which the weaker of two boxes is dropped")
          .Double("min_score", &C::min_score, "", -10.0, 10.0, "boxes with a smaller SVM margin are dropped after NMS");
  return table;
}

Status HogPeopleConfig::Validate() const {
  if (win_stride_px % 8 != 0 && win_stride_px > 8) {
    return InvalidArgument("win_stride: above 8 px must be a multiple of the 8-px HOG cell, got " +
                           std::to_string(win_stride_px));
  }
  return Status::Ok();
}

struct HogPeopleDetector::State {
  cv::HOGDescriptor hog;  // 64 x 128 window, 8-px cells, 16-px blocks
};

HogPeopleDetector::HogPeopleDetector(const HogPeopleConfig& config)
    : config_(config), state_(std::make_unique<State>()) {
  const Status s = ValidateConfig(config, "hog");
  LS_CHECK(s.ok()) << s.ToString();
  state_->hog.setSVMDetector(cv::HOGDescriptor::getDefaultPeopleDetector());
}

HogPeopleDetector::~HogPeopleDetector() = default;
HogPeopleDetector::HogPeopleDetector(HogPeopleDetector&&) noexcept = default;
HogPeopleDetector& HogPeopleDetector::operator=(HogPeopleDetector&&) noexcept = default;

Expected<std::vector<PersonBox>> HogPeopleDetector::Detect(const Image& image) const {
  if (image.empty() || image.type != PixelType::kU8 || (image.channels != 1 && image.channels != 3)) {
    return InvalidArgument("hog: the image must be 1- or 3-channel U8");
  }
  const cv::Mat input(image.height, image.width, image.channels == 1 ? CV_8UC1 : CV_8UC3,
                      const_cast<std::uint8_t*>(image.data.data()));
  cv::Mat scaled = input;
  if (config_.upscale != 1.0) cv::resize(input, scaled, cv::Size(), config_.upscale, config_.upscale, cv::INTER_LINEAR);
  std::vector<PersonBox> boxes;
  if (scaled.cols < 64 || scaled.rows < 128) return boxes;  // smaller than one window
  std::vector<cv::Rect> found;
  std::vector<double> weights;
  const cv::Size stride(config_.win_stride_px, config_.win_stride_px);
  const cv::Size padding(config_.padding_px, config_.padding_px);
  // Group threshold 0: every window, grouped by our NMS below.
  state_->hog.detectMultiScale(scaled, found, weights, config_.hit_threshold, stride, padding, config_.scale, 0.0,
                               false);
  const auto inv = static_cast<float>(1.0 / config_.upscale);
  for (std::size_t i = 0; i < found.size(); ++i) {
    const cv::Rect& r = found[i];
    boxes.push_back({static_cast<float>(r.x) * inv, static_cast<float>(r.y) * inv, static_cast<float>(r.width) * inv,
                     static_cast<float>(r.height) * inv, i < weights.size() ? weights[i] : 0.0});
  }
  boxes = NonMaxSuppression(std::move(boxes), config_.nms_overlap);
  std::erase_if(boxes, [&](const PersonBox& b) { return b.score < config_.min_score; });
  return boxes;
}

// ---------------------------------------------------------- simulated

const FieldTable<SimulatedDetectorConfig>& SimulatedDetectorConfig::Fields() {
  using C = SimulatedDetectorConfig;
  static const auto table =
      FieldTable<C>()
          .Double("miss_rate", &C::miss_rate, "", 0.0, 1.0, "each visible person is missed with this probability")
          .Double("false_positive_rate", &C::false_positive_rate, "", 0.0, 100.0,
                  "mean false positives per detection (Poisson)");
  return table;
}

Status SimulatedDetectorConfig::Validate() const { return Status::Ok(); }

struct SimulatedPeopleDetector::State {
  explicit State(std::uint64_t seed) : rng(seed) {}
  Rng rng;
};

SimulatedPeopleDetector::SimulatedPeopleDetector(const SimulatedDetectorConfig& config, std::uint64_t seed)
    : config_(config), state_(std::make_shared<State>(seed)) {}

int SimulatedPeopleDetector::Count(int visible) {
  Rng& rng = state_->rng;
  int count = 0;
  for (int i = 0; i < visible; ++i) {
    if (rng.Uniform() >= config_.miss_rate) ++count;  // binomial(visible, 1 - miss_rate)
  }
  return count + Poisson(config_.false_positive_rate, &rng);
}

}  // namespace locstudio
