locstudio_add_library(maps
  SOURCES
    distance_field.cpp
    occupancy_grid.cpp
    raycast.cpp
    octomap_voxels.cpp
    # the hybrid map and its .lsmap file
    image_codec.cpp
    keyframe.cpp
    hybrid_map.cpp
    lsmap_blobs.cpp
    lsmap_open.cpp
    lsmap_read.cpp
    lsmap_sqlite.cpp
    lsmap_write.cpp
  DEPS locstudio::core locstudio::sensors
  PRIVATE_DEPS SQLite::SQLite3 ZLIB::ZLIB opencv_core opencv_imgcodecs)
# The version an .lsmap file's meta table records as its writer.
set_source_files_properties(lsmap_write.cpp PROPERTIES COMPILE_DEFINITIONS "LOCSTUDIO_VERSION=\"${PROJECT_VERSION}\"")
