locstudio_add_library(core
  SOURCES
    check.cpp
    config.cpp
    config_io.cpp
    file_util.cpp
    published_output.cpp
    sha256.cpp
    parse.cpp
    pose.cpp
    rng.cpp
    status.cpp
    time.cpp
    trajectory.cpp
    yaml_emit.cpp
    yaml_keys.cpp
    yaml_text_edit.cpp
    yaml_text_tree.cpp
  DEPS Eigen3::Eigen
  PRIVATE_DEPS yaml-cpp PkgConfig::NETTLE)
