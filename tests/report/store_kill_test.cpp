// The engine's stores SIGKILLed (in a forked child) right after each of
// their renames, over an older version: the stored run (SaveRun, a folder
// of files) and the parameter sets (param_sets.yaml). After every kill the
// store holds the previous version, intact, or the new one, complete; and
// the next save leaves no staging folder or temporary behind.

#include <gtest/gtest.h>
#include <sys/wait.h>
#include <signal.h>
#include <unistd.h>

#include <filesystem>
#include <functional>
#include <map>
#include <random>
#include <thread>

#include "engine/core/file_util.h"
#include "engine/core/published_output.h"
#include "engine/project/parameter_sets.h"
#include "engine/report/run_store.h"
#include "tests/testing/kill.h"
#include "tests/testing/test_data.h"

namespace locstudio {
namespace {

namespace fs = std::filesystem;

std::map<std::string, std::string> Tree(const fs::path& dir) {
  std::map<std::string, std::string> out;
  std::error_code ec;
  if (!fs::exists(dir, ec)) return out;
  for (auto it = fs::recursive_directory_iterator(dir, ec); it != fs::recursive_directory_iterator(); ++it) {
    if (it->is_regular_file()) out[fs::relative(it->path(), dir).string()] = *ReadFileToString(it->path().string());
  }
  return out;
}

std::vector<std::string> Leftovers(const fs::path& dir) {
  std::vector<std::string> out;
  std::error_code ec;
  for (const auto& e : fs::directory_iterator(dir, ec)) {
    const std::string name = e.path().filename().string();
    if (name.rfind(".locstudio-", 0) == 0 || name.find(".tmp.") != std::string::npos) out.push_back(name);
  }
  return out;
}

PipelineRun MakeRun(const std::string& name, int poses, bool lost_track) {
  PipelineRun run;
  run.spec.name = name;
  run.spec.pipeline = "amcl";
  for (int i = 0; i < poses; ++i) run.run.trajectory.Add(i * 100'000'000LL, Pose2(0.1 * i, 0.0, 0.0));
  run.params_yaml = "amcl: {max_particles: " + std::to_string(100 * poses) + "}\n";
  run.run.timings.updates = static_cast<std::size_t>(poses);
  if (lost_track) run.lost_track = LostTrackResult{};
  return run;
}

TEST(StoreKill, StoredRunIsTheOldOrTheNewAfterEveryKill) {
  testing::TempDir tmp;
  const fs::path root(tmp.path());
  // The old run has a lost_track.csv the new one has not: a mix would show.
  const PipelineRun old_run = MakeRun("amcl", 5, true), new_run = MakeRun("amcl", 9, false);
  ASSERT_TRUE(SaveRun((root / "old").string(), old_run, "key-old").ok());
  ASSERT_TRUE(SaveRun((root / "new").string(), new_run, "key-new").ok());
  const auto old_tree = Tree(root / "old"), new_tree = Tree(root / "new");
  int trials = 0, olds = 0, news = 0;
  const fs::path work = root / "runs/amcl";
  for (long n = 1; n < 50; ++n) {
    fs::remove_all(root / "runs");
    ASSERT_TRUE(SaveRun(work.string(), old_run, "key-old").ok());
    if (!testing::KilledAfter(n, [&] { return SaveRun(work.string(), new_run, "key-new"); })) break;
    ++trials;
    const auto tree = Tree(work);
    olds += tree == old_tree;
    news += tree == new_tree;
    EXPECT_TRUE(tree == old_tree || tree == new_tree) << "kill after rename " << n << ": a mixed run folder";
    EXPECT_EQ(StoredRunKey(work.string()), tree == new_tree ? "key-new" : "key-old");
  }
  EXPECT_EQ(trials, 5);  // trajectory, diagnostics, params, run.json, the publish
  EXPECT_GT(olds, 0);
  EXPECT_GT(news, 0);
  ASSERT_TRUE(SaveRun(work.string(), new_run, "key-new").ok());
  EXPECT_EQ(Leftovers(root / "runs"), std::vector<std::string>{});
}

TEST(StoreKill, ParameterSetsAreTheOldOrTheNewAfterEveryKill) {
  testing::TempDir tmp;
  const fs::path root(tmp.path());
  ParameterSet a, b;
  a.name = "old";
  a.assignments["amcl"] = {"amcl.max_particles=100"};
  b.name = "new";
  b.seed = 9;
  const std::vector<ParameterSet> old_sets{a}, new_sets{a, b};
  const std::string path = (root / kParameterSetsFile).string();
  ASSERT_TRUE(WriteParameterSets(path, old_sets).ok());
  const std::string old_text = *ReadFileToString(path);
  ASSERT_TRUE(WriteParameterSets(path, new_sets).ok());
  const std::string new_text = *ReadFileToString(path);
  // Kills after the one rename, then at random moments of a child that
  // saves the two versions in turn.
  EXPECT_TRUE(testing::KilledAfter(1, [&] { return WriteParameterSets(path, old_sets); }));
  EXPECT_EQ(*ReadFileToString(path), old_text);
  std::mt19937 rng(3);
  int leftovers = 0;
  for (int t = 0; t < 30; ++t) {
    const pid_t pid = fork();
    if (pid == 0) {
      for (;;) {
        (void)WriteParameterSets(path, new_sets);
        (void)WriteParameterSets(path, old_sets);
      }
    }
    std::this_thread::sleep_for(std::chrono::microseconds(std::uniform_int_distribution<int>(0, 20000)(rng)));
    ::kill(pid, SIGKILL);
    ::waitpid(pid, nullptr, 0);
    const std::string text = *ReadFileToString(path);
    EXPECT_TRUE(text == old_text || text == new_text) << "trial " << t << ": " << text;
    leftovers += !Leftovers(root).empty();
    RemoveStaleStaging(root.string());  // what the next process's first write there does
    EXPECT_EQ(Leftovers(root), std::vector<std::string>{});
  }
  RecordProperty("kills_leaving_a_temporary", leftovers);
}

}  // namespace
}  // namespace locstudio
