// PeopleCounter of people_detector.h: detections at rate_hz, pipelined one
// detector period deep so that a worker thread changes the wall time only.
//
// When detection k is due (our choice of schedule): detections sit on a
// fixed grid t0 + k / rate_hz from the first frame's stamp t0, and the
// first frame whose stamp reaches a grid point (less a tolerance of a tenth
// of the period, so a 30 Hz camera's 199.99 ms frame serves the 200 ms
// point) runs it; the next grid point is the first one after that frame.
// Grid points that fall between frames are skipped, never caught up, so at
// a detection rate above the camera's every frame is a detection.

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <condition_variable>
#include <functional>
#include <mutex>
#include <optional>
#include <string>
#include <thread>
#include <utility>

#include "engine/vision/people_detector.h"

namespace locstudio {

namespace {

// One job at a time on one thread; Wait() returns when it is done.
class Worker {
 public:
  Worker() : thread_([this] { Loop(); }) {}
  ~Worker() {
    {
      std::lock_guard<std::mutex> lock(mutex_);
      quit_ = true;
    }
    cv_.notify_all();
    thread_.join();
  }
  Worker(const Worker&) = delete;
  Worker& operator=(const Worker&) = delete;

  void Start(std::function<void()> job) {
    std::lock_guard<std::mutex> lock(mutex_);
    job_ = std::move(job);
    busy_ = true;
    cv_.notify_all();
  }
  void Wait() {
    std::unique_lock<std::mutex> lock(mutex_);
    cv_.wait(lock, [this] { return !busy_; });
  }

 private:
  void Loop() {
    std::unique_lock<std::mutex> lock(mutex_);
    for (;;) {
      cv_.wait(lock, [this] { return quit_ || job_ != nullptr; });
      if (job_ == nullptr) return;  // quit with nothing left to do
      std::function<void()> job = std::move(job_);
      job_ = nullptr;
      lock.unlock();
      job();
      lock.lock();
      busy_ = false;
      cv_.notify_all();
    }
  }

  std::mutex mutex_;
  std::condition_variable cv_;
  std::function<void()> job_;
  bool busy_ = false;
  bool quit_ = false;
  std::thread thread_;  // last: starts after the members it uses exist
};

}  // namespace

const FieldTable<PeopleCounterConfig>& PeopleCounterConfig::Fields() {
  using C = PeopleCounterConfig;
  static const auto table =
      FieldTable<C>()
          .Enum("detector", &C::detector,
                {{"hog", PeopleDetectorKind::kHog}, {"simulated", PeopleDetectorKind::kSimulated}},
                "hog (OpenCV's HOG people detector on the colour image) or simulated (the simulator's visible "
                "count with misses and false positives)")
          .Double("rate", &C::rate_hz, "Hz", 0.01, 1000.0,
                  "detections per second; the count in force is one detection period old")
          .Bool("worker", &C::worker, "detect on a worker thread (the same counts, less wall time)")
          .Nested("hog", &C::hog)
          .Nested("simulated", &C::simulated);
  return table;
}

Status PeopleCounterConfig::Validate() const { return Status::Ok(); }

struct PeopleCounter::State {
  std::optional<HogPeopleDetector> hog;
  std::optional<SimulatedPeopleDetector> simulated;
  Duration period_ns = 0;
  bool started = false;
  Timestamp t0 = 0, next_due = 0;
  // The detection in flight (handed over at the last due frame).
  bool pending = false;
  Image frame;
  std::size_t frame_index = 0;
  Expected<PeopleCount> result = PeopleCount{};
  PeopleCount in_force;
  std::atomic<std::int64_t> detector_ns{0};  // added to by the job, read any time
  std::unique_ptr<Worker> worker;

  // The detection of the pending frame; on the worker or the caller.
  void Detect(const std::vector<int>& truth) {
    const auto start = std::chrono::steady_clock::now();
    PeopleCount out;
    out.valid = true;
    if (simulated) {
      out.count = simulated->Count(truth[frame_index]);
      result = out;
    } else {
      Expected<std::vector<PersonBox>> boxes = hog->Detect(frame);
      if (boxes.ok()) {
        out.count = static_cast<int>(boxes->size());
        out.boxes = std::move(*boxes);
        result = std::move(out);
      } else {
        result = boxes.status();
      }
    }
    detector_ns +=
        std::chrono::duration_cast<std::chrono::nanoseconds>(std::chrono::steady_clock::now() - start).count();
  }
};

PeopleCounter::PeopleCounter(const PeopleCounterConfig& config, std::vector<int> truth, std::uint64_t seed)
    : config_(config), truth_(std::move(truth)), seed_(seed) {}

PeopleCounter::~PeopleCounter() {
  if (state_ != nullptr && state_->worker != nullptr) state_->worker->Wait();
}

Status PeopleCounter::Reset() {
  LS_RETURN_IF_ERROR(ValidateConfig(config_, "people"));
  if (config_.detector == PeopleDetectorKind::kSimulated && truth_.empty()) {
    return InvalidArgument("people.detector: simulated needs the simulator's visible-people counts; this log has none");
  }
  if (state_ != nullptr && state_->worker != nullptr) state_->worker->Wait();
  auto state = std::make_unique<State>();
  if (config_.detector == PeopleDetectorKind::kHog) {
    state->hog.emplace(config_.hog);
  } else {
    state->simulated.emplace(config_.simulated, seed_);
  }
  state->period_ns = std::max<Duration>(1, static_cast<Duration>(std::llround(1e9 / config_.rate_hz)));
  if (config_.worker) state->worker = std::make_unique<Worker>();
  state_ = std::move(state);
  return Status::Ok();
}

Expected<PeopleCount> PeopleCounter::Process(Timestamp stamp, std::size_t frame_index, const Image& rgb) {
  if (state_ == nullptr) LS_RETURN_IF_ERROR(Reset());
  State& s = *state_;
  if (s.simulated && frame_index >= truth_.size()) {
    return InvalidArgument("people: frame " + std::to_string(frame_index) +
                           " has no visible-people count (the log has " + std::to_string(truth_.size()) + ")");
  }
  if (!s.started) {
    s.started = true;
    s.t0 = stamp;
    s.next_due = stamp;
  }
  const Duration tolerance = s.period_ns / 10;
  if (stamp < s.next_due - tolerance) return s.in_force;
  // Detection k is due: detection k-1's count comes into force...
  if (s.pending) {
    if (s.worker != nullptr) s.worker->Wait();
    if (!s.result.ok()) return s.result.status();
    s.in_force = *s.result;
  }
  // ... and this frame goes to the detector.
  s.pending = true;
  s.frame_index = frame_index;
  if (s.hog) s.frame = rgb;
  const std::int64_t k = (stamp - s.t0 + tolerance) / s.period_ns + 1;
  s.next_due = s.t0 + k * s.period_ns;
  // The job records its frame's stamp in its result.
  State* state = &s;
  const std::vector<int>* truth = &truth_;
  auto job = [state, truth, stamp] {
    state->Detect(*truth);
    if (state->result.ok()) state->result->stamp = stamp;
  };
  if (s.worker != nullptr) {
    s.worker->Start(job);
  } else {
    job();
  }
  return s.in_force;
}

double PeopleCounter::DetectorSeconds() const {
  if (state_ == nullptr) return 0.0;
  return static_cast<double>(state_->detector_ns.load()) * 1e-9;
}

}  // namespace locstudio
