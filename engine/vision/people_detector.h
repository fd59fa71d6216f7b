#pragma once
// People counting, the object-detection node of Kang & Lee, "Robust robot
// localization with visually adaptive consensus filters in dynamic corridor
// environments", Sec. 3.3, Algorithm 2 (NumofPerson = ObjectDetection(Image)).
//
// Two detectors give the count:
//  - HogPeopleDetector: OpenCV's HOG + linear SVM people detector (Dalal &
//    Triggs, cv::HOGDescriptor::getDefaultPeopleDetector, 64x128 window),
//    multi-scale, then non-maximum suppression of overlapping boxes
//    (NonMaxSuppression: greedy by score, IoU above nms_overlap dropped).
//    The paper uses a CNN detector; Debian's OpenCV ships HOG, the choice
//    written here.
//  - SimulatedPeopleDetector: on simulated logs, the ground truth's count of
//    people in the camera's view and range (the simulator's
//    sim.camera.visible_people, one per frame) with each person missed with
//    miss_rate and Poisson false positives of mean false_positive_rate per
//    detection, so the consensus can be tried with a detector of known
//    quality.
//
// PeopleCounter runs either at `rate_hz` (below the camera's rate: HOG takes
// tens of ms per frame) on a worker thread, pipelined so that runs stay
// deterministic: the frame due at detection k is handed to the worker, and
// the count the pipeline uses from then on is detection k-1's, collected
// (waiting, if the worker is still busy) when detection k is due. The count
// is one detector period late, never late by a varying amount. Which frame
// is due: people_counter.cpp (a fixed grid of stamps from the first frame).

#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "engine/core/config.h"
#include "engine/core/status.h"
#include "engine/core/time.h"
#include "engine/sensors/image.h"

namespace locstudio {

struct PersonBox {
  float x = 0.0f, y = 0.0f, w = 0.0f, h = 0.0f;  // pixels in the image given to Detect
  double score = 0.0;                            // SVM margin
};

// Greedy non-maximum suppression: boxes by falling score, each dropped when
// its intersection over union with a kept box exceeds `overlap`.
std::vector<PersonBox> NonMaxSuppression(std::vector<PersonBox> boxes, double overlap);

struct HogPeopleConfig {
  double hit_threshold = 0.0;  // SVM margin a window needs
  double scale = 1.05;         // pyramid step
  int win_stride_px = 8;
  int padding_px = 8;
  double upscale = 1.0;  // image resized by this before detection (people smaller than 128 px need > 1)
  double nms_overlap = 0.4;
  double min_score = 0.3;  // boxes below this margin dropped after NMS

  static const FieldTable<HogPeopleConfig>& Fields();
  Status Validate() const;
};

class HogPeopleDetector {
 public:
  explicit HogPeopleDetector(const HogPeopleConfig& config);
  ~HogPeopleDetector();
  HogPeopleDetector(HogPeopleDetector&&) noexcept;
  HogPeopleDetector& operator=(HogPeopleDetector&&) noexcept;

  // 3-channel RGB or 1-channel U8; boxes in `image`'s pixels.
  Expected<std::vector<PersonBox>> Detect(const Image& image) const;

 private:
  struct State;
  HogPeopleConfig config_;
  std::unique_ptr<State> state_;
};

struct SimulatedDetectorConfig {
  double miss_rate = 0.1;            // each visible person missed with this probability
  double false_positive_rate = 0.1;  // mean false positives per detection (Poisson)

  static const FieldTable<SimulatedDetectorConfig>& Fields();
  Status Validate() const;
};

// One simulated count from the true number of visible people.
class SimulatedPeopleDetector {
 public:
  SimulatedPeopleDetector(const SimulatedDetectorConfig& config, std::uint64_t seed);
  int Count(int visible);

 private:
  struct State;
  SimulatedDetectorConfig config_;
  std::shared_ptr<State> state_;
};

enum class PeopleDetectorKind { kHog, kSimulated };

struct PeopleCounterConfig {
  PeopleDetectorKind detector = PeopleDetectorKind::kHog;
  double rate_hz = 5.0;  // detections per second (<= the camera's rate)
  bool worker = true;    // detect on a worker thread (same counts, less wall time)
  HogPeopleConfig hog;
  SimulatedDetectorConfig simulated;

  static const FieldTable<PeopleCounterConfig>& Fields();
  Status Validate() const;
};

struct PeopleCount {
  Timestamp stamp = 0;  // of the frame the count is from
  bool valid = false;   // false until the first detection is collected
  int count = 0;
  std::vector<PersonBox> boxes;  // HOG only
};

class PeopleCounter {
 public:
  // `truth`: the simulated visible-people count per frame, in frame order
  // (empty for a real log; the simulated detector then is an error at Reset).
  PeopleCounter(const PeopleCounterConfig& config, std::vector<int> truth, std::uint64_t seed);
  ~PeopleCounter();
  PeopleCounter(const PeopleCounter&) = delete;
  PeopleCounter& operator=(const PeopleCounter&) = delete;

  Status Reset();
  // Every colour frame, in order (frame_index counts from 0 in the log).
  // Returns the count in force after this frame.
  Expected<PeopleCount> Process(Timestamp stamp, std::size_t frame_index, const Image& rgb);
  // Seconds of detector time spent so far (worker and caller).
  double DetectorSeconds() const;

 private:
  struct State;
  PeopleCounterConfig config_;
  std::vector<int> truth_;
  std::uint64_t seed_;
  std::unique_ptr<State> state_;
};

}  // namespace locstudio
