#pragma once
// ROS map_server maps: a YAML file plus an image (http://wiki.ros.org/map_server;
// nav2_map_server reads the same files).
//
//   image: map.pgm            # relative to the YAML file, or absolute
//   resolution: 0.05          # m / pixel
//   origin: [x, y, yaw]       # pose of the lower-left pixel's corner
//   negate: 0
//   occupied_thresh: 0.65
//   free_thresh: 0.196
//   mode: trinary             # trinary | scale | raw (optional)
//
// Pixel -> cell, as map_server's image_loader.cpp / nav2 map_io.cpp do it:
// shade = mean of the colour channels / maxval; p = 1 - shade (negate: p =
// shade); trinary: p > occupied_thresh -> 100, p < free_thresh -> 0, else -1
// (in trinary mode an alpha channel is averaged in with the colours, as both
// ROS implementations do). scale: a fully transparent pixel -> -1, else as
// trinary outside the thresholds and rint(100 (p - free) / (occ - free))
// between them (nav2; ROS 1 used 1 + 98 ratio). raw: round(255 shade) when
// in 0..100, else -1. Image row 0 is the top: cell iy = height - 1 - row.

#include <string>

#include "engine/core/pose.h"
#include "engine/core/status.h"
#include "maps/occupancy_grid.h"

namespace locstudio {

struct MapServerMetadata {
  std::string image;           // as written in the YAML (relative to it)
  double resolution_m = 0.05;  // m per pixel, > 0
  Pose2 origin;                // x, y, yaw of the lower-left corner
  bool negate = false;
  double occupied_thresh = 0.65;  // in [0, 1], > free_thresh
  double free_thresh = 0.196;     // in [0, 1]
  std::string mode = "trinary";   // trinary | scale | raw
};

// Reads the YAML and its image (PGM P2/P5 with 8- or 16-bit maxval, or PNG
// and the other formats OpenCV reads, with or without alpha). The YAML is
// strict: unknown or duplicate keys are errors naming the file and line;
// image, resolution and origin are required.
Expected<OccupancyGrid> ReadMapServerMap(const std::string& yaml_path, MapServerMetadata* metadata_out = nullptr);

// A bare image without YAML (e.g. the willow_garage maps): `metadata`
// supplies resolution, origin, thresholds and mode (its `image` is ignored).
Expected<OccupancyGrid> ReadMapImage(const std::string& image_path, const MapServerMetadata& metadata);

// Writes the YAML and a P5 PGM beside it named after the YAML's stem, each
// atomically (image first). Trinary as map_saver does (occupied 0, free 254,
// unknown 205; other greys only when the thresholds would misread those);
// scale writes the grey whose p maps back to the cell value (unknown cells
// cannot be stored without alpha and become 205); raw writes the value.
// Read(Write(g)) == g for trinary grids (and scale/raw grids without
// unknown cells, when free..occupied spans enough grey levels).
Status WriteMapServerMap(const std::string& yaml_path, const OccupancyGrid& grid,
                         const MapServerMetadata& metadata = {});

}  // namespace locstudio
