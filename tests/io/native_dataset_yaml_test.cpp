// dataset.yaml on its own: the writer's text reads back to the same header,
// whatever the strings in it; the reader is strict with file:line errors.

#include <gtest/gtest.h>

#include "engine/io/native_dataset_yaml.h"
#include "tests/testing/yaml_values.h"

namespace locstudio {
namespace {

NativeDatasetHeader Header() {
  NativeDatasetHeader h;
  h.name = "corridor";
  h.lasers.push_back({"front", Pose2(0.2, -0.05, 0.1), 0});
  h.has_camera = true;
  h.camera.width = 640;
  h.camera.height = 480;
  h.camera.fx = h.camera.fy = 525.0;
  h.camera.cx = 319.5;
  h.camera.cy = 239.5;
  h.camera.distortion = {0.1, -0.2, 0.0, 0.0, 0.01};
  h.camera.depth_scale = 5000.0;
  h.extrinsics.push_back({"camera", Pose3(Eigen::Quaterniond(0.5, -0.5, 0.5, -0.5), Eigen::Vector3d(0.1, 0, 0.3))});
  return h;
}

TEST(NativeDatasetYaml, AwkwardStringsRoundTrip) {
  NativeDatasetHeader h = Header();
  int i = 0;
  for (const std::string& v : testing::AwkwardYamlStrings()) {
    h.params["key " + std::to_string(i++)] = v;
    h.params[v] = "as a key";
  }
  for (const std::string& v : testing::AwkwardYamlStrings()) {
    h.name = v;
    h.extrinsics[0].sensor = v;
    const std::string yaml = NativeDatasetYaml(h);
    auto back = ParseNativeDatasetYaml(yaml, "dataset.yaml");
    ASSERT_TRUE(back.ok()) << "'" << v << "': " << back.status().message() << "\n" << yaml;
    EXPECT_EQ(back->name, v) << yaml;
    EXPECT_EQ(back->params, h.params) << yaml;
    ASSERT_EQ(back->extrinsics.size(), 1u);
    EXPECT_EQ(back->extrinsics[0].sensor, v) << yaml;
  }
}

TEST(NativeDatasetYaml, NumbersAndSensorsReadBackExactly) {
  const NativeDatasetHeader h = Header();
  auto back = ParseNativeDatasetYaml(NativeDatasetYaml(h), "dataset.yaml");
  ASSERT_TRUE(back.ok()) << back.status().message();
  ASSERT_EQ(back->lasers.size(), 1u);
  EXPECT_EQ(back->lasers[0].sensor, "front");
  EXPECT_EQ(back->lasers[0].T_base_laser.x(), 0.2);
  EXPECT_EQ(back->lasers[0].T_base_laser.yaw(), 0.1);
  EXPECT_TRUE(back->has_camera);
  EXPECT_EQ(back->camera.cx, 319.5);
  EXPECT_EQ(back->camera.distortion, h.camera.distortion);
  EXPECT_EQ(back->camera.depth_scale, 5000.0);
  EXPECT_TRUE(back->extrinsics[0].T_base_sensor.rotation().isApprox(h.extrinsics[0].T_base_sensor.rotation()));
}

TEST(NativeDatasetYaml, RepeatedKeysAreErrorsAtTheirLine) {
  const std::string head = "format: locstudio-dataset\nschema_version: 1\n";
  auto dup_top = ParseNativeDatasetYaml(head + "name: a\nname: b\n", "d/dataset.yaml");
  ASSERT_FALSE(dup_top.ok());
  EXPECT_EQ(dup_top.status().message(), "d/dataset.yaml:4: duplicate key 'name'");
  auto dup_camera = ParseNativeDatasetYaml(head + "sensors:\n  camera:\n    fx: 1\n    fy: 1\n    fx: 2\n", "d.yaml");
  ASSERT_FALSE(dup_camera.ok());
  EXPECT_EQ(dup_camera.status().message(), "d.yaml:7: duplicate key 'sensors.camera.fx'");
}

}  // namespace
}  // namespace locstudio
