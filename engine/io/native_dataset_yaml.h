#pragma once
// dataset.yaml of the native dataset folder (docs/formats.md): the metadata
// part of a SensorLog. Used by native_dataset.cpp; yaml-cpp stays in the .cpp.

#include <map>
#include <string>
#include <vector>

#include "engine/core/pose.h"
#include "engine/core/status.h"
#include "engine/sensors/sensor_types.h"

namespace locstudio {

struct NativeDatasetHeader {
  static constexpr int kSchemaVersion = 1;

  struct Laser {
    std::string sensor;  // scans are in laser_<sensor>.csv
    Pose2 T_base_laser;
    long line = 0;  // of its entry in dataset.yaml, for messages
  };

  std::string name;
  std::vector<Laser> lasers;  // in file order: ties of equal stamps merge in this order
  bool has_camera = false;
  CameraInfo camera;
  std::vector<Extrinsics> extrinsics;
  std::map<std::string, std::string> params;
};

// A sensor name that can be part of a file name: [A-Za-z0-9_.-]+, not
// starting with '.'.
bool IsValidSensorName(const std::string& name);

// The YAML text (yaml_emit.h); numbers in shortest round-trip form, strings
// quoted where plain YAML would read them as something else.
std::string NativeDatasetYaml(const NativeDatasetHeader& header);

// Strict: unknown keys, wrong types and missing required keys are errors
// naming `file` and the line. Never throws.
Expected<NativeDatasetHeader> ParseNativeDatasetYaml(const std::string& text, const std::string& file);

}  // namespace locstudio
