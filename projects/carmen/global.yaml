# Global localization on the CARMEN "*-corrected" logs: the filter starts
# uniformly over the map's free space. Load it after params.yaml:
#   locstudio-batch localize LOG --map-from-gt --pipeline amcl --init global \
#     --params projects/carmen/global.yaml --out DIR
# A flatter, wider likelihood (sigma 0.5 m, z_rand 0.8) and many particles
# keep several hypotheses alive while the robot is in one of intel's
# look-alike offices; random-particle injection recovers from a wrong
# choice. KLD sampling brings the count down once the cloud is compact.
mcl:
  laser_model_type: likelihood_field_prob
  alpha1: 0.02
  alpha2: 0.02
  alpha3: 0.02
  alpha4: 0.02
  particles: 20000
  laser_sigma_hit: 0.5
  laser_z_hit: 0.2
  laser_z_rand: 0.8
amcl:
  laser_model_type: likelihood_field_prob
  alpha1: 0.02
  alpha2: 0.02
  alpha3: 0.02
  alpha4: 0.02
  min_particles: 500
  max_particles: 50000
  laser_sigma_hit: 0.5
  laser_z_hit: 0.2
  laser_z_rand: 0.8
  recovery_alpha_slow: 0.001
  recovery_alpha_fast: 0.1
emcl2:
  num_particles: 5000
  odom_fw_dev_per_fw: 0.05
  odom_fw_dev_per_rot: 0.02
  odom_rot_dev_per_fw: 0.02
  odom_rot_dev_per_rot: 0.05
