// A save killed at any point leaves the previous map readable and intact
// and no partial file under its name; its temporary is removed by the next
// save into the folder.

#include <gtest/gtest.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <filesystem>

#include "maps/lsmap_file.h"
#include "tests/maps/lsmap_test_maps.h"
#include "tests/testing/kill.h"
#include "tests/testing/test_data.h"

namespace locstudio {
namespace {

struct KillPoint {
  std::string stage;  // the ProgressFn stage to stop at
  double fraction;    // the first report of that stage at or past this fraction
};

// Forks a child that saves `map` to `path` and SIGKILLs itself at `at`;
// true when it was killed there.
bool KilledAt(const std::string& path, const HybridMap& map, const KillPoint& at) {
  const pid_t pid = fork();
  if (pid == 0) {
    const Status s = WriteLsmap(path, map, [&](double fraction, std::string_view stage) {
      if (stage == at.stage && fraction >= at.fraction) ::kill(::getpid(), SIGKILL);
    });
    ::_exit(s.ok() ? 0 : 1);
  }
  int status = 0;
  ::waitpid(pid, &status, 0);
  return WIFSIGNALED(status) && WTERMSIG(status) == SIGKILL;
}

std::vector<std::string> Names(const std::filesystem::path& dir) {
  std::vector<std::string> names;
  for (const auto& e : std::filesystem::directory_iterator(dir)) names.push_back(e.path().filename());
  std::sort(names.begin(), names.end());
  return names;
}

TEST(LsmapKill, ASaveKilledBeforeItsRenameLeavesTheOldMapIntact) {
  testing::TempDir dir;
  const std::string path = dir.File("map.lsmap");
  const HybridMap old_map = testing::SyntheticHybridMap(1, 4);
  const HybridMap big = testing::SyntheticHybridMap(2, 200, 48);
  ASSERT_TRUE(WriteLsmap(path, old_map).ok());
  const KillPoint points[] = {{"keyframes", 0.0},  {"keyframes", 0.5}, {"keyframes", 1.0},
                              {"committing", 1.0}, {"syncing", 1.0},   {"publishing", 1.0}};
  for (const KillPoint& at : points) {
    SCOPED_TRACE(at.stage + " at " + std::to_string(at.fraction));
    ASSERT_TRUE(KilledAt(path, big, at));
    const Expected<HybridMap> read = ReadLsmap(path);
    ASSERT_TRUE(read.ok()) << read.status().ToString();
    EXPECT_TRUE(testing::SameMap(old_map, *read));
    // What the kill left is a temporary of the save, never under `path`.
    for (const std::string& name : Names(dir.path())) {
      EXPECT_TRUE(name == "map.lsmap" || name.rfind("map.lsmap.tmp.", 0) == 0) << name;
    }
  }
  // The next save removes the killed saves' temporaries.
  ASSERT_TRUE(WriteLsmap(path, old_map).ok());
  EXPECT_EQ(Names(dir.path()), std::vector<std::string>{"map.lsmap"});
}

TEST(LsmapKill, ASaveKilledRightAfterItsRenameHasPublishedTheNewMap) {
  testing::TempDir dir;
  const std::string path = dir.File("map.lsmap");
  const HybridMap old_map = testing::SyntheticHybridMap(1, 4);
  const HybridMap new_map = testing::SyntheticHybridMap(3, 30);
  ASSERT_TRUE(WriteLsmap(path, old_map).ok());
  EXPECT_TRUE(testing::KilledAfter(1, [&] { return WriteLsmap(path, new_map); }));
  const Expected<HybridMap> read = ReadLsmap(path);
  ASSERT_TRUE(read.ok()) << read.status().ToString();
  EXPECT_TRUE(testing::SameMap(new_map, *read));
  EXPECT_EQ(Names(dir.path()), std::vector<std::string>{"map.lsmap"});
}

}  // namespace
}  // namespace locstudio
