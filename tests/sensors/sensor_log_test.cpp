#include "engine/sensors/sensor_log.h"

#include <gtest/gtest.h>

#include "maps/occupancy_grid.h"

namespace locstudio {
namespace {

TEST(SensorLogTest, KeepsTimeOrderAndInsertionOrderOnTies) {
  SensorLog log;
  Odometry o1;
  o1.stamp = 20;
  LaserScan s1;
  s1.stamp = 10;
  Odometry o2;
  o2.stamp = 10;
  log.Add(o1);
  log.Add(s1);
  log.Add(o2);
  ASSERT_EQ(log.size(), 3u);
  EXPECT_EQ(KindOf(log[0]), SensorKind::kLaserScan);
  EXPECT_EQ(KindOf(log[1]), SensorKind::kOdometry);
  EXPECT_EQ(StampOf(log[2]), 20);
  EXPECT_EQ(log.Seek(11), 2u);
  EXPECT_EQ(log.Seek(10), 0u);
  EXPECT_EQ(log.Seek(21), 3u);
  EXPECT_EQ(log.Count(SensorKind::kOdometry), 2u);
  EXPECT_EQ(log.All<Odometry>().size(), 2u);
  EXPECT_EQ(log.DurationNs(), 10);
  int n = 0;
  log.ForEach<LaserScan>([&](const LaserScan& s) { n += s.stamp == 10; });
  EXPECT_EQ(n, 1);
}

TEST(RgbdFrameTest, LoadsLazilyOnceAndReportsMissingLoader) {
  RgbdFrame f;
  f.rgb_path = "a.png";
  EXPECT_FALSE(f.Rgb().ok());
  int calls = 0;
  f.SetLoader([&](const std::string& path) -> Expected<Image> {
    ++calls;
    Image im;
    im.width = path.size() == 5 ? 2 : 1;
    im.height = 1;
    im.channels = 1;
    im.data = {1, 2};
    return im;
  });
  ASSERT_TRUE(f.Rgb().ok());
  ASSERT_TRUE(f.Rgb().ok());
  EXPECT_EQ(calls, 1);
  EXPECT_EQ((*f.Rgb())->width, 2);
  EXPECT_FALSE(f.Depth().ok());  // no path
}

TEST(OccupancyGridTest, CellAndWorldConversionsFollowRosConvention) {
  OccupancyGrid g(10, 5, 0.5, Pose2(-1.0, 2.0, 0.0));
  auto c = g.WorldToCell({-0.9, 2.1});
  ASSERT_TRUE(c);
  EXPECT_EQ(*c, Eigen::Vector2i(0, 0));
  c = g.WorldToCell({3.9, 4.4});
  ASSERT_TRUE(c);
  EXPECT_EQ(*c, Eigen::Vector2i(9, 4));
  EXPECT_FALSE(g.WorldToCell({4.1, 3.0}));
  EXPECT_FALSE(g.WorldToCell({0.0, 1.9}));
  EXPECT_TRUE(g.CellCenter(1, 1).isApprox(Eigen::Vector2d(-0.25, 2.75)));
  g.Set(1, 1, OccupancyGrid::kOccupied);
  g.Set(2, 1, OccupancyGrid::kFree);
  g.Set(3, 1, 40);
  const auto counts = g.Count();
  EXPECT_EQ(counts.occupied, 1u);
  EXPECT_EQ(counts.free, 1u);
  EXPECT_EQ(counts.intermediate, 1u);
  EXPECT_EQ(counts.unknown, 47u);
}

}  // namespace
}  // namespace locstudio
