# nav2_amcl's own defaults (the values amcl_node.cpp declares, as in
# nav2_bringup's params/nav2_params.yaml), in nav2's layout. locstudio's
# AMCL and MCL defaults differ in the odometry noise (alpha1..4 0.05, nav2
# 0.2) and the laser model (likelihood_field_prob, nav2 likelihood_field);
# engine/mcl/motion_model.h and engine/mcl/laser_model.h say why. To run AMCL
# as nav2 would:
#   locstudio-batch localize LOG --map-from-gt --pipeline amcl \
#     --params projects/nav2/amcl_defaults.yaml --out DIR
amcl:
  ros__parameters:
    alpha1: 0.2
    alpha2: 0.2
    alpha3: 0.2
    alpha4: 0.2
    alpha5: 0.2
    base_frame_id: "base_footprint"
    beam_skip_distance: 0.5
    beam_skip_error_threshold: 0.9
    beam_skip_threshold: 0.3
    do_beamskip: false
    global_frame_id: "map"
    lambda_short: 0.1
    laser_likelihood_max_dist: 2.0
    laser_max_range: 100.0
    laser_min_range: -1.0
    laser_model_type: "likelihood_field"
    max_beams: 60
    max_particles: 2000
    min_particles: 500
    odom_frame_id: "odom"
    pf_err: 0.05
    pf_z: 0.99
    recovery_alpha_fast: 0.0
    recovery_alpha_slow: 0.0
    resample_interval: 1
    robot_model_type: "nav2_amcl::DifferentialMotionModel"
    save_pose_rate: 0.5
    sigma_hit: 0.2
    tf_broadcast: true
    transform_tolerance: 1.0
    update_min_a: 0.2
    update_min_d: 0.25
    z_hit: 0.5
    z_max: 0.05
    z_rand: 0.5
    z_short: 0.05
