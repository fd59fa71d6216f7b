#include "engine/sensors/sensor_log.h"

#include <algorithm>

#include "engine/core/check.h"

namespace locstudio {

Expected<Pose3> SensorLogInfo::ExtrinsicsOf(const std::string& sensor, const std::string& setting) const {
  std::string known;
  for (const Extrinsics& e : extrinsics) {
    if (e.sensor == sensor) return e.T_base_sensor;
    known += (known.empty() ? "" : ", ") + e.sensor;
  }
  return NotFound("the log has no extrinsics for '" + sensor + "' (it has: " + (known.empty() ? "none" : known) +
                  "); set " + setting);
}

const char* SensorKindName(SensorKind kind) {
  switch (kind) {
    case SensorKind::kLaserScan: return "laser_scan";
    case SensorKind::kOdometry: return "odometry";
    case SensorKind::kImu: return "imu";
    case SensorKind::kRgbd: return "rgbd";
    case SensorKind::kGroundTruth: return "ground_truth";
  }
  return "unknown";
}

SensorKind KindOf(const SensorEvent& event) { return static_cast<SensorKind>(event.index()); }

Timestamp StampOf(const SensorEvent& event) {
  return std::visit([](const auto& e) { return e.stamp; }, event);
}

void SensorLog::Add(SensorEvent event) {
  const Timestamp t = StampOf(event);
  if (events_.empty() || StampOf(events_.back()) <= t) {
    events_.push_back(std::move(event));
    return;
  }
  auto it = std::upper_bound(events_.begin(), events_.end(), t,
                             [](Timestamp stamp, const SensorEvent& e) { return stamp < StampOf(e); });
  events_.insert(it, std::move(event));
}

std::size_t SensorLog::Seek(Timestamp stamp) const {
  auto it = std::lower_bound(events_.begin(), events_.end(), stamp,
                             [](const SensorEvent& e, Timestamp s) { return StampOf(e) < s; });
  return static_cast<std::size_t>(it - events_.begin());
}

Timestamp SensorLog::StartStamp() const {
  LS_CHECK(!events_.empty());
  return StampOf(events_.front());
}

Timestamp SensorLog::EndStamp() const {
  LS_CHECK(!events_.empty());
  return StampOf(events_.back());
}

std::size_t SensorLog::Count(SensorKind kind) const {
  return static_cast<std::size_t>(
      std::count_if(events_.begin(), events_.end(), [&](const SensorEvent& e) { return KindOf(e) == kind; }));
}

}  // namespace locstudio
