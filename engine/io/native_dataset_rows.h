#pragma once
// INTERNAL to engine/io: the rows of the native dataset's CSV files
// (native_dataset_layout.h) as both writers make them, the one that writes a
// whole SensorLog (native_dataset_writer.cpp) and the one that appends
// events as they come (native_dataset_stream_writer.cpp), so that the two
// write the same bytes.

#include <map>
#include <set>
#include <string>
#include <vector>

#include "engine/core/status.h"
#include "engine/io/native_dataset_yaml.h"
#include "engine/sensors/sensor_log.h"

namespace locstudio::native_internal {

// What the writers learn from the events in log order: the laser sensors
// (in order of their first scan, which is their merge rank), each one's
// most ranges in a scan, and whether the order of equal stamps needs
// event_order.csv.
class StreamIndex {
 public:
  // Registers `event`, the next in log order; InvalidArgument for a laser
  // the format cannot hold (a sensor name that is not a file-name part,
  // scans of one sensor with different T_base_laser). `*stream` (may be
  // null) is the event's stream name as event_order.csv lists it.
  Status Add(const SensorEvent& event, std::string* stream);

  const std::vector<NativeDatasetHeader::Laser>& lasers() const { return lasers_; }
  std::size_t MaxRanges(const std::string& sensor) const { return max_ranges_.at(sensor); }
  bool HasLaser(const std::string& sensor) const { return laser_rank_.count(sensor) != 0; }
  bool needs_event_order() const { return needs_event_order_; }

 private:
  std::vector<NativeDatasetHeader::Laser> lasers_;
  std::map<std::string, std::size_t> laser_rank_;
  std::map<std::string, std::size_t> max_ranges_;
  bool needs_event_order_ = false;
  bool first_ = true;
  std::size_t last_rank_ = 0;
  Timestamp last_stamp_ = 0;
};

// The header line of laser_<sensor>.csv for scans of up to `ranges` ranges.
std::string LaserHeader(std::size_t ranges);

// Appends the event's row (with its newline) to `*csv`; InvalidArgument for
// a non-finite value the format cannot store. `rgb` and `depth` are an
// RGB-D frame's image files inside the dataset (empty: none).
Status AppendRow(const SensorEvent& event, const std::string& rgb, const std::string& depth, std::string* csv);

// The name a frame's image gets inside the dataset, <folder>/<stamp_ns>.png,
// or <stamp_ns>_1.png, ... when `used` holds that name already; adds it to
// `used`.
std::string UniqueImageName(const char* folder, Timestamp stamp, std::set<std::string>* used);

// The log's extrinsics and camera as the native format can store them.
Status CheckSensors(const SensorLog& log);

}  // namespace locstudio::native_internal
