#pragma once
// Ground-truth points CSV: pre-surveyed places where the robot truly was at
// a given time (the VACF paper's "X" marks), as a spreadsheet can edit them:
//
//   name,stamp_s,x_m,y_m,yaw_deg
//   door,1305031102.175304,3.25,-1.5,90
//   corner,1305031110.5,7.0,2.0,
//
// stamp_s is decimal seconds, read exactly (ParseSeconds); an empty yaw_deg
// means the point has no heading. Names may be quoted ("a, b"). Blank lines
// and '#' comment lines are skipped. Layout: docs/formats.md.

#include <string>
#include <vector>

#include "engine/core/status.h"
#include "engine/sensors/sensor_types.h"

namespace locstudio {

Expected<std::vector<GroundTruthPoint>> ReadGtPointsCsv(const std::string& path);

// Writes atomically. Stamps with all 9 decimals needed (trailing zeros
// dropped), x/y in shortest round-trip form, yaw converted to degrees.
Status WriteGtPointsCsv(const std::string& path, const std::vector<GroundTruthPoint>& points);

}  // namespace locstudio
