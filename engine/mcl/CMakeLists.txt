locstudio_add_library(mcl
  SOURCES
    amcl.cpp
    beam_model.cpp
    emcl2.cpp
    emcl2_scan_model.cpp
    free_space_sampler.cpp
    kld_histogram.cpp
    laser_model.cpp
    likelihood_field_model.cpp
    mcl.cpp
    motion_model.cpp
    particle_filter.cpp
    particle_set.cpp
    scan_beams.cpp
  DEPS locstudio::core locstudio::sensors locstudio::maps)
