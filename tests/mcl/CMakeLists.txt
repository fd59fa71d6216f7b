locstudio_add_test(mcl
  SOURCES
    synthetic_world.cpp
    particle_set_test.cpp
    motion_model_test.cpp
    laser_model_test.cpp
    amcl_test.cpp
    emcl2_test.cpp
    localization_test.cpp
  DEPS locstudio::mcl locstudio::pipeline)
