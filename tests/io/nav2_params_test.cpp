#include "engine/io/nav2_params.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cstdlib>
#include <string>
#include <vector>

#include "engine/mcl/amcl.h"
#include "tests/testing/test_data.h"

namespace locstudio {
namespace {

// The layout of nav2_bringup's params/nav2_params.yaml (Humble), with a few
// amcl values changed from nav2's defaults so the test sees them applied.
const char* const kNav2Params = R"(amcl:
  ros__parameters:
    use_sim_time: True
    alpha1: 0.15
    alpha2: 0.2
    alpha3: 0.25
    alpha4: 0.2
    alpha5: 0.1
    base_frame_id: "base_footprint"
    beam_skip_distance: 0.5
    beam_skip_error_threshold: 0.9
    beam_skip_threshold: 0.3
    do_beamskip: false
    global_frame_id: "map"
    lambda_short: 0.12
    laser_likelihood_max_dist: 2.5
    laser_max_range: 30.0
    laser_min_range: -1.0
    laser_model_type: "likelihood_field"
    max_beams: 90
    max_particles: 3000
    min_particles: 400
    odom_frame_id: "odom"
    pf_err: 0.04
    pf_z: 0.99
    recovery_alpha_fast: 0.1
    recovery_alpha_slow: 0.001
    resample_interval: 2
    robot_model_type: "nav2_amcl::OmniMotionModel"
    save_pose_rate: 0.5
    sigma_hit: 0.15
    tf_broadcast: true
    transform_tolerance: 1.0
    update_min_a: 0.1
    update_min_d: 0.2
    z_hit: 0.6
    z_max: 0.04
    z_rand: 0.4
    z_short: 0.06
    scan_topic: scan
    set_initial_pose: false
    initial_pose:
      x: 0.0
      y: 0.0
      z: 0.0
      yaw: 0.0

bt_navigator:
  ros__parameters:
    use_sim_time: True
    global_frame: map
    robot_base_frame: base_link
    odom_topic: /odom
    bt_loop_duration: 10
    default_server_timeout: 20
    plugin_lib_names:
      - nav2_compute_path_to_pose_action_bt_node
      - nav2_follow_path_action_bt_node

controller_server:
  ros__parameters:
    use_sim_time: True
    controller_frequency: 20.0
    min_x_velocity_threshold: 0.001
    progress_checker_plugin: "progress_checker"
    controller_plugins: ["FollowPath"]
    FollowPath:
      plugin: "dwb_core::DWBLocalPlanner"
      max_vel_x: 0.26

map_server:
  ros__parameters:
    use_sim_time: True
    yaml_filename: "turtlebot3_world.yaml"
)";

TEST(Nav2ParamsTest, LoadsTheAmclBlockOfARealParamsFile) {
  ::locstudio::testing::TempDir dir;
  const std::string path = dir.File("nav2_params.yaml");
  ::locstudio::testing::WriteText(path, kNav2Params);
  AmclConfig c;
  ConfigView view = Bind("amcl", c);
  std::vector<std::string> ignored;
  const Status s = LoadNav2AmclParams(path, view, &ignored);
  ASSERT_TRUE(s.ok()) << s.ToString();
  EXPECT_DOUBLE_EQ(c.alpha1, 0.15);
  EXPECT_DOUBLE_EQ(c.alpha3, 0.25);
  EXPECT_DOUBLE_EQ(c.alpha5, 0.1);
  EXPECT_EQ(c.robot_model_type, RobotModelType::kOmnidirectional);
  EXPECT_DOUBLE_EQ(c.laser_lambda_short, 0.12);
  EXPECT_DOUBLE_EQ(c.laser_likelihood_max_dist, 2.5);
  EXPECT_DOUBLE_EQ(c.laser_max_range, 30.0);
  EXPECT_EQ(c.max_beams, 90);
  EXPECT_EQ(c.max_particles, 3000);
  EXPECT_EQ(c.min_particles, 400);
  EXPECT_DOUBLE_EQ(c.pf_err, 0.04);
  EXPECT_DOUBLE_EQ(c.recovery_alpha_fast, 0.1);
  EXPECT_DOUBLE_EQ(c.recovery_alpha_slow, 0.001);
  EXPECT_EQ(c.resample_interval, 2);
  EXPECT_DOUBLE_EQ(c.laser_sigma_hit, 0.15);
  EXPECT_DOUBLE_EQ(c.update_min_a, 0.1);
  EXPECT_DOUBLE_EQ(c.update_min_d, 0.2);
  EXPECT_DOUBLE_EQ(c.laser_z_hit, 0.6);
  EXPECT_DOUBLE_EQ(c.laser_z_max, 0.04);
  EXPECT_DOUBLE_EQ(c.laser_z_rand, 0.4);
  EXPECT_DOUBLE_EQ(c.laser_z_short, 0.06);
  EXPECT_FALSE(c.do_beamskip);
  EXPECT_DOUBLE_EQ(c.beam_skip_distance, 0.5);
  EXPECT_DOUBLE_EQ(c.beam_skip_threshold, 0.3);
  EXPECT_DOUBLE_EQ(c.beam_skip_error_threshold, 0.9);
  EXPECT_TRUE(ValidateConfig(c, "amcl").ok());
  const std::vector<std::string> want = {"use_sim_time",     "base_frame_id", "global_frame_id",     "odom_frame_id",
                                         "save_pose_rate",   "tf_broadcast",  "transform_tolerance", "scan_topic",
                                         "set_initial_pose", "initial_pose"};
  EXPECT_EQ(ignored, want);
}

TEST(Nav2ParamsTest, UnknownKeyIsAnErrorNamingKeyFileAndLine) {
  std::string text = kNav2Params;
  const std::string anchor = "    alpha5: 0.1\n";
  text.insert(text.find(anchor) + anchor.size(), "    alpha6: 0.1\n");  // becomes line 9
  AmclConfig c;
  ConfigView view = Bind("amcl", c);
  const Status s = LoadNav2AmclParamsText(text, "robot/nav2_params.yaml", view);
  ASSERT_FALSE(s.ok());
  EXPECT_NE(s.message().find("robot/nav2_params.yaml:9"), std::string::npos) << s.message();
  EXPECT_NE(s.message().find("alpha6"), std::string::npos) << s.message();
  EXPECT_DOUBLE_EQ(c.alpha1, AmclConfig{}.alpha1);  // nothing applied
}

TEST(Nav2ParamsTest, ARepeatedParameterIsAnErrorAtItsLine) {
  AmclConfig c;
  ConfigView view = Bind("amcl", c);
  Status s = LoadNav2AmclParamsText("amcl:\n  ros__parameters:\n    alpha1: 0.3\n    alpha1: 0.4\n", "p.yaml", view);
  EXPECT_EQ(s.message(), "p.yaml:4: duplicate key 'amcl.ros__parameters.alpha1'");
  // Two spellings of one field (nav2's and ROS 1's) are a repeat too.
  s = LoadNav2AmclParamsText("amcl:\n  ros__parameters:\n    z_hit: 0.5\n    laser_z_hit: 0.6\n", "p.yaml", view);
  EXPECT_NE(s.message().find("p.yaml:4: amcl.laser_z_hit sets laser_z_hit, which 'z_hit' already set"),
            std::string::npos)
      << s.message();
  s = LoadNav2AmclParamsText("amcl:\n  ros__parameters: {}\n/amcl:\n  ros__parameters: {}\n", "p.yaml", view);
  EXPECT_NE(s.message().find("p.yaml:3: both 'amcl' and '/amcl'"), std::string::npos) << s.message();
  s = LoadNav2AmclParamsText("amcl:\n  ros__parameters: {}\namcl: {}\n", "p.yaml", view);
  EXPECT_EQ(s.message(), "p.yaml:3: duplicate key 'amcl'");
  EXPECT_DOUBLE_EQ(c.alpha1, AmclConfig().alpha1);  // nothing applied
}

TEST(Nav2ParamsTest, BadValuesAndMissingNodesAreErrors) {
  AmclConfig c;
  ConfigView view = Bind("amcl", c);
  Status s = LoadNav2AmclParamsText("amcl:\n  ros__parameters:\n    max_particles: lots\n", "p.yaml", view);
  EXPECT_NE(s.message().find("p.yaml:3"), std::string::npos) << s.message();
  EXPECT_NE(s.message().find("max_particles"), std::string::npos) << s.message();
  s = LoadNav2AmclParamsText("amcl:\n  ros__parameters:\n    laser_model_type: likelihood_field_probe\n", "p.yaml",
                             view);
  EXPECT_NE(s.message().find("laser_model_type"), std::string::npos) << s.message();
  s = LoadNav2AmclParamsText(
      "amcl:\n  ros__parameters:\n    laser_model_type: likelihood_field_prob\n    do_beamskip: True\n", "p.yaml",
      view);
  EXPECT_TRUE(s.ok()) << s.ToString();
  EXPECT_EQ(c.laser_model_type, LaserModelType::kLikelihoodFieldProb);
  EXPECT_TRUE(c.do_beamskip);
  s = LoadNav2AmclParamsText("amcl:\n  ros__parameters:\n    robot_model_type: tracked\n", "p.yaml", view);
  EXPECT_NE(s.message().find("robot_model_type"), std::string::npos) << s.message();
  s = LoadNav2AmclParamsText("amcl:\n  ros__parameters:\n    alpha1: [1, 2]\n", "p.yaml", view);
  EXPECT_NE(s.message().find("p.yaml:3"), std::string::npos) << s.message();
  s = LoadNav2AmclParamsText("bt_navigator:\n  ros__parameters: {}\n", "p.yaml", view);
  EXPECT_NE(s.message().find("no 'amcl:' node"), std::string::npos) << s.message();
  s = LoadNav2AmclParamsText("amcl:\n  alpha1: 0.1\n", "p.yaml", view);
  EXPECT_NE(s.message().find("ros__parameters"), std::string::npos) << s.message();
  s = LoadNav2AmclParamsText("amcl: [\n", "p.yaml", view);
  EXPECT_NE(s.message().find("p.yaml"), std::string::npos) << s.message();
  EXPECT_FALSE(LoadNav2AmclParams("/nonexistent/nav2_params.yaml", view).ok());
}

TEST(Nav2ParamsTest, AnErrorLeavesEveryValueAsItWas) {
  AmclConfig c;
  const AmclConfig before = c;
  ConfigView view = Bind("amcl", c);
  const Status s = LoadNav2AmclParamsText(
      "amcl:\n  ros__parameters:\n    alpha1: 0.31\n    z_hit: 0.7\n"
      "    max_particles: lots\n",
      "p.yaml", view);
  ASSERT_FALSE(s.ok());
  EXPECT_NE(s.message().find("p.yaml:5"), std::string::npos) << s.message();
  EXPECT_EQ(c.alpha1, before.alpha1) << "applied before the bad value, and put back";
  EXPECT_EQ(c.laser_z_hit, before.laser_z_hit);
}

TEST(Nav2ParamsTest, AcceptsRos1NamesAndRos2Booleans) {
  AmclConfig c;
  ConfigView view = Bind("amcl", c);
  const Status s = LoadNav2AmclParamsText(
      "amcl:\n  ros__parameters:\n    odom_model_type: omni-corrected\n    laser_max_beams: 30\n"
      "    kld_err: 0.02\n    odom_alpha2: 0.3\n    use_sim_time: True\n",
      "p.yaml", view);
  ASSERT_TRUE(s.ok()) << s.ToString();
  EXPECT_EQ(c.robot_model_type, RobotModelType::kOmnidirectional);
  EXPECT_EQ(c.max_beams, 30);
  EXPECT_DOUBLE_EQ(c.pf_err, 0.02);
  EXPECT_DOUBLE_EQ(c.alpha2, 0.3);
}

// projects/nav2/amcl_defaults.yaml is nav2's defaults: it is recognized as a
// nav2 file, and it puts back the two values where ours differ (the
// odometry noise and the laser model) and leaves every other field at our
// default, which is nav2's.
TEST(Nav2ParamsTest, ShippedNav2DefaultsRestoreNav2sValues) {
  const char* source_dir = std::getenv("LOCSTUDIO_SOURCE_DIR");  // set by locstudio_add_test
  ASSERT_NE(source_dir, nullptr);
  const std::string path = std::string(source_dir) + "/projects/nav2/amcl_defaults.yaml";
  EXPECT_TRUE(IsNav2ParamsFile(path));
  EXPECT_FALSE(IsNav2ParamsFile(std::string(source_dir) + "/projects/carmen/params.yaml"));
  AmclConfig c;
  ConfigView view = Bind("amcl", c);
  const Status s = LoadNav2AmclParams(path, view);
  ASSERT_TRUE(s.ok()) << s.ToString();
  EXPECT_EQ(c.laser_model_type, LaserModelType::kLikelihoodField);
  for (double a : {c.alpha1, c.alpha2, c.alpha3, c.alpha4, c.alpha5}) EXPECT_DOUBLE_EQ(a, 0.2);
  AmclConfig ours;
  ConfigView base = Bind("amcl", ours);
  std::vector<std::string> differ;
  for (std::size_t i = 0; i < view.fields().size(); ++i) {
    if (view.GetText(view.fields()[i]) != base.GetText(base.fields()[i])) differ.push_back(view.fields()[i].info->key);
  }
  const std::vector<std::string> want = {"alpha1", "alpha2", "alpha3", "alpha4", "laser_model_type"};
  std::sort(differ.begin(), differ.end());
  EXPECT_EQ(differ, want);
}

TEST(Nav2ParamsTest, WhatTheWriterWritesReadsBackToTheSameValues) {
  AmclConfig c;
  c.max_particles = 1234;
  c.pf_err = 0.037;
  c.laser_z_hit = 0.61;
  c.laser_sigma_hit = 0.17;
  c.alpha5 = 0.03;
  c.robot_model_type = RobotModelType::kOmnidirectional;
  c.laser_model_type = LaserModelType::kBeam;
  c.recovery_reset_averages = !AmclConfig().recovery_reset_averages;
  ConfigView view = Bind("amcl", c);
  const std::string text = Nav2AmclParamsText(view, {"exported by a test"});
  EXPECT_EQ(text.rfind("# exported by a test\namcl:\n  ros__parameters:\n", 0), 0u) << text;
  EXPECT_NE(text.find("    z_hit: 0.61\n"), std::string::npos) << "nav2's spelling: " << text;
  EXPECT_NE(text.find("    robot_model_type: nav2_amcl::OmniMotionModel\n"), std::string::npos) << text;
  testing::TempDir tmp;
  const std::string path = tmp.File("amcl.yaml");
  ASSERT_TRUE(WriteNav2AmclParams(path, view, {"exported by a test"}).ok());
  EXPECT_TRUE(IsNav2ParamsFile(path));
  AmclConfig back;
  ConfigView back_view = Bind("amcl", back);
  std::vector<std::string> ignored;
  const Status s = LoadNav2AmclParams(path, back_view, &ignored);
  ASSERT_TRUE(s.ok()) << s.ToString() << "\n" << text;
  EXPECT_TRUE(ignored.empty());
  for (std::size_t i = 0; i < view.fields().size(); ++i) {
    EXPECT_EQ(back_view.GetText(back_view.fields()[i]), view.GetText(view.fields()[i])) << view.fields()[i].info->key;
  }
  // nav2's own defaults file goes through the writer unchanged in value.
  AmclConfig nav2;
  ConfigView nav2_view = Bind("amcl", nav2);
  const char* source_dir = std::getenv("LOCSTUDIO_SOURCE_DIR");
  ASSERT_NE(source_dir, nullptr);
  ASSERT_TRUE(LoadNav2AmclParams(std::string(source_dir) + "/projects/nav2/amcl_defaults.yaml", nav2_view).ok());
  AmclConfig again;
  ConfigView again_view = Bind("amcl", again);
  ASSERT_TRUE(LoadNav2AmclParamsText(Nav2AmclParamsText(nav2_view), "written", again_view).ok());
  for (std::size_t i = 0; i < nav2_view.fields().size(); ++i) {
    EXPECT_EQ(again_view.GetText(again_view.fields()[i]), nav2_view.GetText(nav2_view.fields()[i]));
  }
}

}  // namespace
}  // namespace locstudio
