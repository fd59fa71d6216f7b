# Parameters for the CARMEN "*-corrected" logs (../shared/data/carmen): their
# scans are subsampled to roughly 0.3-1 m and 0.2-0.5 rad apart, so the
# odometry error per filter update is a few centimetres and degrees, far
# below what nav2's defaults (alpha 0.2, made for 0.25 m updates) assume.
# alpha 0.05 covers freiburg-079 too, whose raw odometry between scans is
# off by 2.7 cm (median; 8 cm at the 95th percentile) on ~10 cm steps:
# with 0.02 AMCL loses it there, at a cost of 0.005-0.015 m on intel/aces.
# freiburg-079's odometry also never reports reversing (`locstudio-batch
# info` shows 0 backward steps against 249 in the corrected poses); no
# motion noise covers its 3.3 m reverse at 302-308 s, where every filter
# loses the pose for about 40 s.
# The product likelihood (likelihood_field_prob) keeps the estimate on the
# scan's best fit instead of the prediction's mean.
#   locstudio-batch localize LOG --map-from-gt --pipeline amcl \
#     --params projects/carmen/params.yaml --out DIR
mcl:
  laser_model_type: likelihood_field_prob
  alpha1: 0.05
  alpha2: 0.05
  alpha3: 0.05
  alpha4: 0.05
amcl:
  laser_model_type: likelihood_field_prob
  alpha1: 0.05
  alpha2: 0.05
  alpha3: 0.05
  alpha4: 0.05
emcl2:
  odom_fw_dev_per_fw: 0.05
  odom_fw_dev_per_rot: 0.02
  odom_rot_dev_per_fw: 0.02
  odom_rot_dev_per_rot: 0.05
