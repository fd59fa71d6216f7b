#pragma once
// CARMEN log files (the text format of the CARMEN robot navigation toolkit,
// carmen.sourceforge.net "logger" docs; readlog.c is the reference reader).
//
// Read:
//  * FLASER / RLASER (old format)
//      FLASER n r1..rn x y theta odom_x odom_y odom_theta ipc_ts host logger_ts
//    -> a LaserScan ("front" / "rear"). Beam geometry follows readlog.c's
//    carmen_laser_guess_*: start angle -pi/2; increment 1 deg for 180/181
//    beams, 0.5 deg for 360/361, 0.25 deg for 400/401, else pi/(n-1). (So a
//    180-beam scan covers -90..+89 deg, the SICK's last beam dropped.)
//    range_max: PARAM robot_front_laser_max / robot_rear_laser_max, else
//    80 m (readlog.c's default); readings >= range_max are no-returns.
//    odom_* -> LaserScan::T_odom_base. The pose `x y theta` is also
//    emitted as a GroundTruthPose (of the base) at the scan stamp: in the
//    "-corrected" logs it is the SLAM-corrected pose (in raw logs it is just
//    odometry). See "ground truth" below for the laser-to-base step.
//  * ROBOTLASER1 / ROBOTLASER2 (new format, front / rear): type start_angle
//    fov angular_res max_range accuracy remission_mode n [ranges] m
//    [remissions] laser_x laser_y laser_theta robot_x robot_y robot_theta tv
//    rv forward_safety_dist side_safety_dist turn_axis ipc_ts host logger_ts.
//  * ODOM x y theta tv rv accel ipc_ts host logger_ts -> Odometry.
//  * PARAM name value [...] -> SensorLog::params[name] (last one wins; the
//    values are applied to every scan of the log).
//  Everything else (NEFF, SYNC, TRUEPOS, RAWLASER*, '#' comments, blank
//  lines) is skipped and counted in params["locstudio.skipped.<WORD>"].
//
// The laser mount T_base_laser: PARAM robot_frontlaser_offset (x, 0, 0) /
// robot_rearlaser_offset (-offset, 0, pi) as CARMEN's robot module applies
// them; PARAM locstudio.frontlaser_pose / locstudio.rearlaser_pose
// ("x,y,yaw", written by WriteCarmenLog for mounts the offsets cannot
// express) take precedence. Without any, the mount is recovered from the
// lines themselves when laser pose = odom pose (+) a constant transform on
// every line (MRPT's exports, raw CARMEN logs); else identity (rear: yaw pi).
//
// Ground truth: CARMEN defines `x y theta` as the laser's pose. When on
// every line of a laser it equals odom (+) one constant transform D (all
// "-corrected" logs: D = identity, both fields hold the corrected pose;
// MRPT exports: D = the mount), the base's pose is x y theta * D^-1, else
// (and always for files we wrote) x y theta * T_base_laser^-1.
// Whether those poses are ground truth (CarmenReadOptions::scan_poses,
// default kAuto): yes in a log the correction tool re-anchored (it has
// anchor ODOM lines), in a log where the two fields differ by more than a
// constant mount (the pose field holds something other than odometry), and
// in files we wrote; no when the pose field is only the odometry plus the
// mount (raw CARMEN logs, MRPT's exports): such a log has no ground truth
// (params["locstudio.ground_truth"] says which case applied).
//
// Timestamps (logger_ts, the last field) are made non-decreasing in file
// order, because real logs break them (see /work/shared/data/README.md):
//  * the ODOM line that the correction tool writes before each NEFF line
//    re-anchors odometry at the scan; its stamp is 0 or garbage, so it gets
//    the stamp of the line before it (params["locstudio.odom_anchors"]);
//  * a stamp that is negative, printed too coarsely (quantum > 1 s, e.g.
//    "1.01893e+09"), or earlier than the previous one becomes the previous
//    stamp + 1 ms (params["locstudio.timestamps_repaired"] = count);
//  * when fewer than half of the lines carry a usable stamp (all-zero,
//    rounded or wrapped logs), every stamp is synthesized at a nominal
//    100 ms per line from 0 (params["locstudio.timestamps"] = "synthesized";
//    otherwise "as_logged" or "repaired").

#include <cstddef>
#include <string>

#include "engine/core/progress.h"
#include "engine/core/status.h"
#include "engine/sensors/sensor_log.h"

namespace locstudio {

// See "Ground truth" above.
enum class CarmenScanPoses { kAuto, kGroundTruth, kOdometry };

struct CarmenReadOptions {
  bool keep_rear_laser = true;  // false: RLASER / ROBOTLASER2 lines are skipped
  CarmenScanPoses scan_poses = CarmenScanPoses::kAuto;
  // Rebuild raw wheel odometry in logs whose odometry was re-anchored by the
  // correction tool (an ODOM line before each NEFF line): the anchor lines
  // are dropped and the increments between consecutive ODOM lines are
  // chained across them, so Odometry events and LaserScan::T_odom_base carry
  // raw odometry only, not the corrected poses (which stay the ground
  // truth). Logs without anchor lines are left as they are.
  bool raw_odometry = true;
};

// readlog.c's beam spacing for an old-format scan of n readings (1 deg for
// 180/181, 0.5 deg for 360/361, 0.25 deg for 400/401, else pi/(n-1)).
double CarmenFlaserAngleIncrement(std::size_t num_readings);

// Reads a CARMEN log, plain or gzip. Errors name the file and line.
Expected<SensorLog> ReadCarmenLog(const std::string& path, const CarmenReadOptions& options = {},
                                  const ProgressFn& progress = {});

// Writes the log's laser scans, odometry and params (except "locstudio.*"
// bookkeeping) as CARMEN text, gzip-compressed if `path` ends in ".gz",
// atomically. A scan's pose fields: laser pose = (the GroundTruthPose at the
// scan's stamp, else its odometry pose) * T_base_laser, odom = T_odom_base.
// Scans whose beam geometry matches CARMEN's FLASER convention are written as
// FLASER / RLASER, others as ROBOTLASER1 / ROBOTLASER2. Not stored:
// range_min_m (CARMEN has none; read back as 0), ground-truth poses not at a
// scan stamp, IMU and camera events; a scan without odometry gets its base
// pose as odometry. Every laser must keep one T_base_laser.
Status WriteCarmenLog(const std::string& path, const SensorLog& log);

}  // namespace locstudio
