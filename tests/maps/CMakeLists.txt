locstudio_add_test(maps
  SOURCES
    distance_field_test.cpp
    raycast_test.cpp
  DEPS locstudio::maps)

# The .lsmap file: round trip, damaged files, saves killed midway.
locstudio_add_test(maps_lsmap
  SOURCES
    lsmap_test_maps.cpp
    lsmap_file_test.cpp
    lsmap_damage_test.cpp
    lsmap_kill_test.cpp
  DEPS locstudio::maps SQLite::SQLite3 ZLIB::ZLIB)

# The OctoMap's .bt bytes read into occupied voxels (checked against OctoMap itself).
locstudio_add_test(maps_octomap
  SOURCES octomap_voxels_test.cpp
  DEPS locstudio::maps octomap octomath)
