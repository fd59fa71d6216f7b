#pragma once
// SensorLog: the time-ordered stream of everything a robot recorded (or the
// simulator produced). Events are kept sorted by stamp; events with equal
// stamps keep their insertion order, so a log replays deterministically.

#include <map>
#include <string>
#include <variant>
#include <vector>

#include "engine/sensors/sensor_types.h"

namespace locstudio {

using SensorEvent = std::variant<LaserScan, Odometry, Imu, RgbdFrame, GroundTruthPose>;

enum class SensorKind { kLaserScan = 0, kOdometry, kImu, kRgbd, kGroundTruth };
constexpr int kSensorKindCount = 5;
const char* SensorKindName(SensorKind kind);  // "laser_scan", ...

SensorKind KindOf(const SensorEvent& event);
Timestamp StampOf(const SensorEvent& event);

// What a log says about itself besides its events: shared by the in-memory
// SensorLog and the streams that read a log from disk (sensor_stream.h).
struct SensorLogInfo {
  std::string name;                           // "intel-corrected"
  std::string source;                         // path it was read from
  std::map<std::string, std::string> params;  // CARMEN PARAM lines, dataset.yaml extras
  std::vector<Extrinsics> extrinsics;
  bool has_camera = false;
  CameraInfo camera;

  // T_base_sensor of the extrinsics entry named `sensor`; kNotFound naming
  // the entries the log has and `setting`, the parameter that names it
  // ("keyframes.camera_sensor").
  Expected<Pose3> ExtrinsicsOf(const std::string& sensor, const std::string& setting) const;
};

class SensorLog : public SensorLogInfo {
 public:
  // Appends; if the stamp is older than the last event, the event is inserted
  // in order (after events with the same stamp).
  void Add(SensorEvent event);

  std::size_t size() const { return events_.size(); }
  bool empty() const { return events_.empty(); }
  const SensorEvent& operator[](std::size_t i) const { return events_[i]; }
  std::vector<SensorEvent>::const_iterator begin() const { return events_.begin(); }
  std::vector<SensorEvent>::const_iterator end() const { return events_.end(); }

  // Index of the first event with stamp >= `stamp` (size() if none).
  std::size_t Seek(Timestamp stamp) const;

  Timestamp StartStamp() const;  // requires !empty()
  Timestamp EndStamp() const;
  Duration DurationNs() const { return empty() ? 0 : EndStamp() - StartStamp(); }

  std::size_t Count(SensorKind kind) const;

  // All events of one type, in time order: for (const LaserScan* s : log.All<LaserScan>()).
  template <typename T>
  std::vector<const T*> All() const {
    std::vector<const T*> out;
    for (const auto& e : events_) {
      if (const T* p = std::get_if<T>(&e)) out.push_back(p);
    }
    return out;
  }

  // Calls fn(const T&) for every event of type T in time order.
  template <typename T, typename Fn>
  void ForEach(Fn&& fn) const {
    for (const auto& e : events_) {
      if (const T* p = std::get_if<T>(&e)) fn(*p);
    }
  }

 private:
  std::vector<SensorEvent> events_;
};

}  // namespace locstudio
