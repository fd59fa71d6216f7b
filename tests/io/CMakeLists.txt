locstudio_add_test(io_logs_maps
  SOURCES
    text_reader_test.cpp
    carmen_log_test.cpp
    map_server_test.cpp
    nav2_params_test.cpp
  DEPS locstudio::io locstudio::mcl)

locstudio_add_test(io_trajectories
  SOURCES
    trajectory_io_test.cpp
  DEPS locstudio::io)

locstudio_add_test(io_datasets
  SOURCES
    image_io_test.cpp
    tum_rgbd_test.cpp
    native_dataset_test.cpp
    native_dataset_yaml_test.cpp
    native_dataset_png_test.cpp
    native_dataset_stream_writer_test.cpp
    gt_points_io_test.cpp
  DEPS locstudio::io)
