# The CARMEN "*-corrected" logs (../shared/data/carmen) with each filter
# moved by LiDAR odometry instead of the raw wheel odometry
# (motion_source: lidar_odom; the wheel odometry only seeds the matcher).
# The matched increments between scans are better than the raw odometry
# (intel's turns by 3 degrees per step, median), so the motion noise is
# smaller than in params.yaml; and freiburg-079, whose odometry reports its
# reversing as forward motion, is tracked all along. Costs the matcher's
# ~0.8 ms per scan.
# The LiDAR odometry is tuned under each filter's own lidar_odom mapping
# (the keys of the lidar_odom pipeline: submap, match, search, refine;
# `locstudio-batch defaults` lists them). The tracking bounds were measured
# with a per-scan heading prior of 0.2 rad, which is pinned here: 0.05 rad
# (PoseRefineParams' old default) gives ATE 0.0434 / 0.0773 / 0.0897 m for
# AMCL on intel / aces / freiburg-079 against 0.0425 / 0.0760 / 0.0881 m,
# and EMCL2 0.075 / 0.263 / 0.094 m against 0.090 / 0.253 / 0.091 m.
#   locstudio-batch localize LOG --map-from-gt --pipeline amcl \
#     --params projects/carmen/params_lidar_odom.yaml --out DIR
#   ... --set amcl.lidar_odom.search.linear_window=0.3
mcl:
  motion_source: lidar_odom
  lidar_odom:
    refine: {prior_rotation_sigma: 0.2}
  laser_model_type: likelihood_field_prob
  alpha1: 0.02
  alpha2: 0.02
  alpha3: 0.02
  alpha4: 0.02
amcl:
  motion_source: lidar_odom
  lidar_odom:
    refine: {prior_rotation_sigma: 0.2}
  laser_model_type: likelihood_field_prob
  alpha1: 0.02
  alpha2: 0.02
  alpha3: 0.02
  alpha4: 0.02
emcl2:
  motion_source: lidar_odom
  lidar_odom:
    refine: {prior_rotation_sigma: 0.2}
  odom_fw_dev_per_fw: 0.05
  odom_fw_dev_per_rot: 0.02
  odom_rot_dev_per_fw: 0.02
  odom_rot_dev_per_rot: 0.05
