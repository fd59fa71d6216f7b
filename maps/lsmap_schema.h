#pragma once
// Internal to maps/lsmap_*.cpp: the tables of schema version 1 (docs/formats.md,
// ".lsmap"). Column order is the order the writer binds and the reader
// reads; each row's last column is its CRC (maps/lsmap_sqlite.h).

namespace locstudio::lsmap {

inline constexpr char kFormatName[] = "locstudio-map";
// Optional meta row (MapProvenance::slam_trajectory_tum); readers that do not
// know it ignore it, files without it read as an empty trajectory.
inline constexpr char kSlamTrajectoryKey[] = "slam_trajectory_tum";

inline constexpr const char* kTables[] = {"meta",      "provenance", "grids",   "mask",
                                          "keyframes", "gt_points",  "regions", "octomap"};

inline constexpr char kCreateSchema[] = R"sql(
CREATE TABLE meta (key TEXT PRIMARY KEY NOT NULL, value TEXT NOT NULL, crc INTEGER NOT NULL);
CREATE TABLE provenance (source_log_path TEXT NOT NULL, source_log_sha256 TEXT NOT NULL, parameters TEXT NOT NULL,
  seed INTEGER NOT NULL, program_version TEXT NOT NULL, crc INTEGER NOT NULL);
CREATE TABLE grids (name TEXT PRIMARY KEY NOT NULL, width INTEGER NOT NULL, height INTEGER NOT NULL,
  resolution_m REAL NOT NULL, origin_x_m REAL NOT NULL, origin_y_m REAL NOT NULL, origin_yaw_rad REAL NOT NULL,
  cells BLOB NOT NULL, crc INTEGER NOT NULL);
CREATE TABLE mask (name TEXT PRIMARY KEY NOT NULL, width INTEGER NOT NULL, height INTEGER NOT NULL,
  resolution_m REAL NOT NULL, origin_x_m REAL NOT NULL, origin_y_m REAL NOT NULL, origin_yaw_rad REAL NOT NULL,
  cells BLOB NOT NULL, crc INTEGER NOT NULL);
CREATE TABLE keyframes (seq INTEGER PRIMARY KEY, id INTEGER NOT NULL UNIQUE, stamp_ns INTEGER NOT NULL,
  width INTEGER NOT NULL, height INTEGER NOT NULL, fx REAL NOT NULL, fy REAL NOT NULL, cx REAL NOT NULL,
  cy REAL NOT NULL, depth_scale REAL NOT NULL, distortion BLOB NOT NULL,
  map_base_tx REAL NOT NULL, map_base_ty REAL NOT NULL, map_base_tz REAL NOT NULL,
  map_base_qx REAL NOT NULL, map_base_qy REAL NOT NULL, map_base_qz REAL NOT NULL, map_base_qw REAL NOT NULL,
  base_camera_tx REAL NOT NULL, base_camera_ty REAL NOT NULL, base_camera_tz REAL NOT NULL,
  base_camera_qx REAL NOT NULL, base_camera_qy REAL NOT NULL, base_camera_qz REAL NOT NULL,
  base_camera_qw REAL NOT NULL, keypoint_count INTEGER NOT NULL, point_count INTEGER NOT NULL,
  gist BLOB NOT NULL, keypoints BLOB NOT NULL, descriptors BLOB NOT NULL, points BLOB NOT NULL,
  rgb_png BLOB NOT NULL, depth_png BLOB NOT NULL, crc INTEGER NOT NULL);
CREATE TABLE gt_points (seq INTEGER PRIMARY KEY, name TEXT NOT NULL, stamp_ns INTEGER NOT NULL, x_m REAL NOT NULL,
  y_m REAL NOT NULL, yaw_rad REAL NOT NULL, has_yaw INTEGER NOT NULL, crc INTEGER NOT NULL);
CREATE TABLE regions (seq INTEGER PRIMARY KEY, name TEXT NOT NULL, polygon BLOB NOT NULL, crc INTEGER NOT NULL);
CREATE TABLE octomap (bt BLOB NOT NULL, crc INTEGER NOT NULL);
)sql";

inline constexpr char kGridColumns[] =
    "name, width, height, resolution_m, origin_x_m, origin_y_m, origin_yaw_rad, cells, crc";

// The images last: a value after them would sit in their overflow pages,
// and ReadLsmapInfo's sums would read every image.
inline constexpr char kKeyframeColumns[] =
    "id, stamp_ns, width, height, fx, fy, cx, cy, depth_scale, distortion, "
    "map_base_tx, map_base_ty, map_base_tz, map_base_qx, map_base_qy, map_base_qz, map_base_qw, "
    "base_camera_tx, base_camera_ty, base_camera_tz, base_camera_qx, base_camera_qy, base_camera_qz, "
    "base_camera_qw, keypoint_count, point_count, gist, keypoints, descriptors, points, rgb_png, depth_png, crc";
inline constexpr int kKeyframeColumnCount = 33;

}  // namespace locstudio::lsmap
