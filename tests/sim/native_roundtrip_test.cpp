// The simulator's log written as a native dataset folder (as the batch tool
// does) and read back: every stream and the params survive.

#include <gtest/gtest.h>

#include "engine/io/native_dataset.h"
#include "engine/sim/scenario.h"
#include "engine/sim/simulator.h"
#include "tests/sim/sim_test_util.h"
#include "tests/testing/test_data.h"

namespace locstudio {
namespace {

TEST(NativeRoundTripTest, SimulatedLogSurvivesTheNativeDatasetRoundTrip) {
  // Everything the simulator produces fits the native dataset folder (the
  // batch tool writes simulated runs with it).
  auto sc = LoadScenarioFile((sim_testing::PresetDir("dynamic-corridor") / "scenario.yaml").string());
  ASSERT_TRUE(sc.ok());
  sc->settings.duration_s = 3.0;
  auto r = Simulate(*sc);
  ASSERT_TRUE(r.ok());
  testing::TempDir dir;
  const Status w = WriteNativeDataset(dir.File("run"), r->log);
  ASSERT_TRUE(w.ok()) << w.ToString();
  auto back = ReadNativeDataset(dir.File("run"));
  ASSERT_TRUE(back.ok()) << back.status().ToString();
  ASSERT_EQ(back->size(), r->log.size());
  EXPECT_EQ(back->params, r->log.params);
  for (std::size_t i = 0; i < back->size(); ++i) {
    ASSERT_EQ((*back)[i].index(), r->log[i].index()) << i;
    ASSERT_EQ(StampOf((*back)[i]), StampOf(r->log[i])) << i;
  }
  const auto a = r->log.All<LaserScan>(), b = back->All<LaserScan>();
  for (std::size_t i = 0; i < a.size(); ++i) ASSERT_EQ(a[i]->ranges_m, b[i]->ranges_m);
  const auto oa = r->log.All<Odometry>(), ob = back->All<Odometry>();
  for (std::size_t i = 0; i < oa.size(); ++i)
    ASSERT_TRUE(sim_testing::SamePose2(oa[i]->T_odom_base, ob[i]->T_odom_base));
  const auto ia = r->log.All<Imu>(), ib = back->All<Imu>();
  for (std::size_t i = 0; i < ia.size(); ++i) ASSERT_EQ(ia[i]->accel_mps2, ib[i]->accel_mps2);
}

}  // namespace
}  // namespace locstudio
