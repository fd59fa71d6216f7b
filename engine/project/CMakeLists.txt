locstudio_add_library(project
  SOURCES
    project.cpp
    project_yaml.cpp
    project_save.cpp
    project_edit.cpp
    pipeline_run.cpp
    mask.cpp
    parameter_sets.cpp
    session.cpp
    session_map.cpp
    session_tour.cpp
  DEPS locstudio::core locstudio::sensors locstudio::maps locstudio::io locstudio::eval locstudio::sim
       locstudio::mapping locstudio::slam locstudio::pipeline
  PRIVATE_DEPS yaml-cpp)
