// The studio's recovery folder on its own: what save() writes, load() reads
// back, whatever the project path holds.

#include <gtest/gtest.h>

#include <QFile>

#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <filesystem>

#include "engine/core/published_output.h"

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

// SIGKILLed (in a forked child) right after each of its renames over an
// older recovery set: load() gives the old set or the new one, never the
// new map beside the old mask, and the next save leaves nothing behind.
TEST(RecoveryStoreTest, KillAtEachRenameLeavesTheOldSetOrTheNewOne) {
  testing::TempDir tmp;
  const RecoveryStore store(QString::fromStdString(tmp.File("recovery")));
  const OccupancyGrid old_map = SmallMap();
  OccupancyGrid new_map = SmallMap(), new_mask = SmallMap();
  new_map.Set(0, 0, 90);
  new_mask.Set(0, 2, OccupancyGrid::kOccupied);
  int trials = 0, olds = 0, news = 0;
  for (long n = 1; n < 60; ++n) {
    ASSERT_TRUE(store.save("/old/project.yaml", old_map, old_map, {}).ok());
    const pid_t pid = fork();
    if (pid == 0) {
      KillAfterRenameForTesting(n);
      ::_exit(store.save("/new/project.yaml", new_map, new_mask, {}).ok() ? 0 : 1);
    }
    int status = 0;
    ::waitpid(pid, &status, 0);
    if (!WIFSIGNALED(status)) break;
    ++trials;
    auto back = store.load();
    ASSERT_TRUE(back.ok()) << "kill after rename " << n << ": " << back.status().message();
    const bool is_old = back->project_path == "/old/project.yaml" && back->map.cells() == old_map.cells() &&
                        back->mask.cells() == old_map.cells();
    const bool is_new = back->project_path == "/new/project.yaml" && back->map.cells() == new_map.cells() &&
                        back->mask.cells() == new_mask.cells();
    EXPECT_TRUE(is_old || is_new) << "kill after rename " << n << ": a mixed recovery set";
    olds += is_old;
    news += is_new;
  }
  EXPECT_GE(trials, 5);
  EXPECT_GT(olds, 0);
  EXPECT_GT(news, 0);
  ASSERT_TRUE(store.save("/new/project.yaml", new_map, new_mask, {}).ok());
  for (const auto& e : std::filesystem::directory_iterator(tmp.path())) {
    EXPECT_EQ(e.path().filename().string().rfind(".locstudio-", 0), std::string::npos) << e.path();
  }
}

}  // namespace
}  // namespace locstudio
