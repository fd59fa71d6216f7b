// The studio's recovery folder on its own: what save() writes, load() reads
// back, whatever the project path holds.

#include <gtest/gtest.h>

#include <QFile>

#include "app/gui/recovery_store.h"
#include "tests/testing/test_data.h"

namespace locstudio {
namespace {

OccupancyGrid SmallMap() {
  OccupancyGrid g(4, 3, 0.05, Pose2(-1.0, 2.0, 0.0));
  g.Set(1, 1, OccupancyGrid::kOccupied);
  g.Set(2, 1, 37);
  g.Set(3, 2, OccupancyGrid::kFree);
  return g;
}

TEST(RecoveryStoreTest, ProjectPathsWithIniSpecialCharactersReadBack) {
  testing::TempDir tmp;
  const RecoveryStore store(QString::fromStdString(tmp.File("recovery")));
  const OccupancyGrid map = SmallMap();
  for (const QString& path : {QString("/data/runs, 2024/project.yaml"), QString("/data/a;b=c/\"q\" #1/project.yaml"),
                              QString(" /lead/and trail /project.yaml "), QString("/data/ünï/東京/project.yaml")}) {
    ASSERT_TRUE(store.save(path, map, map, {}).ok());
    ASSERT_TRUE(store.exists());
    auto back = store.load();
    ASSERT_TRUE(back.ok()) << back.status().message();
    EXPECT_EQ(back->project_path, path);
    EXPECT_TRUE(back->saved_at.isValid());
    EXPECT_EQ(back->map.cells(), map.cells());
    EXPECT_TRUE(back->has_mask);
  }
  store.clear();
  EXPECT_FALSE(store.exists());
}

}  // namespace
}  // namespace locstudio
