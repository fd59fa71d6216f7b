locstudio_add_library(io
  SOURCES
    text_reader.cpp
    # logs and maps
    carmen_log.cpp
    carmen_log_records.cpp
    carmen_log_writer.cpp
    map_server.cpp
    map_publish.cpp
    # parameter files of other tools
    nav2_params.cpp
    # trajectories
    trajectory_io.cpp
    # datasets
    csv_row.cpp
    image_io.cpp
    tum_rgbd.cpp
    native_dataset.cpp
    native_dataset_writer.cpp
    native_dataset_frame_writer.cpp
    native_dataset_image_queue.cpp
    native_dataset_rows.cpp
    native_dataset_stream_writer.cpp
    native_dataset_yaml.cpp
    native_dataset_png.cpp
    deflate_huffman.cpp
    gt_points_io.cpp
    # any of the above, by content
    format.cpp
  DEPS locstudio::core locstudio::sensors locstudio::maps
  PRIVATE_DEPS ZLIB::ZLIB PkgConfig::LIBDEFLATE yaml-cpp opencv_core opencv_imgcodecs)
