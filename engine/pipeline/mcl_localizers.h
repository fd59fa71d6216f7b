#pragma once
// Registry entries of the MCL family (engine/mcl): "mcl" (plain MCL),
// "amcl" (nav2_amcl's adaptive MCL) and "emcl2" (Ueda's expansion-resetting
// MCL). Each factory exposes its config under the section of its name and
// builds a Localizer that
//  * accumulates the odometry motion between filter updates (Odometry
//    events: prev.T_odom_base^-1 * cur.T_odom_base; a log without Odometry
//    events uses the scans' own odometry poses when they carry one),
//  * on each LaserScan passes the accumulated motion and the scan to the
//    filter, which runs the motion and measurement update when its motion
//    threshold says so (the motion then starts accumulating afresh),
//  * or, with <name>.motion_source = lidar_odom, moves the filter by a
//    LiDAR odometry's increments instead (engine/scanmatch/lidar_odometry.h,
//    seeded with the wheel odometry between scans; its LidarOdometryConfig
//    under <name>.lidar_odom.*, with the lidar_odom pipeline's defaults):
//    for odometry that slips, stalls or reports reversing as forward motion
//    (freiburg-079), at the matcher's cost per scan,
//  * reports the filter's estimate composed with the motion accumulated since
//    its last update, and per-scan health signals (particles, ESS, spread,
//    EMCL2 alpha, resets, the LiDAR odometry's match score, update time
//    measured with steady_clock, the matching included).

#include "engine/pipeline/registry.h"

namespace locstudio {

LocalizerEntry MclEntry();
LocalizerEntry AmclEntry();
LocalizerEntry Emcl2Entry();

}  // namespace locstudio
