# The CARMEN "*-corrected" logs (../shared/data/carmen) with each filter
# moved by LiDAR odometry instead of the raw wheel odometry
# (motion_source: lidar_odom; the wheel odometry only seeds the matcher).
# The matched increments between scans are better than the raw odometry
# (intel's turns by 3 degrees per step, median), so the motion noise is
# smaller than in params.yaml; and freiburg-079, whose odometry reports its
# reversing as forward motion, is tracked all along. Costs the matcher's
# ~0.8 ms per scan.
#   locstudio-batch localize LOG --map-from-gt --pipeline amcl \
#     --params projects/carmen/params_lidar_odom.yaml --out DIR
mcl:
  motion_source: lidar_odom
  laser_model_type: likelihood_field_prob
  alpha1: 0.02
  alpha2: 0.02
  alpha3: 0.02
  alpha4: 0.02
amcl:
  motion_source: lidar_odom
  laser_model_type: likelihood_field_prob
  alpha1: 0.02
  alpha2: 0.02
  alpha3: 0.02
  alpha4: 0.02
emcl2:
  motion_source: lidar_odom
  odom_fw_dev_per_fw: 0.05
  odom_fw_dev_per_rot: 0.02
  odom_rot_dev_per_fw: 0.02
  odom_rot_dev_per_rot: 0.05
