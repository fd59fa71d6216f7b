// Outputs that survive a kill: locstudio-batch's writers (build-map,
// simulate, convert to a dataset, report) SIGKILLed right after each of their
// renames (LOCSTUDIO_KILL_AFTER_RENAME=N, engine/core/file_util.h) and at
// random moments, over an output of an earlier run made with other settings.
// After every kill the output is the previous one, intact, or the new one,
// complete; `info` accepts it; and the next run leaves no staging folder or
// temporary behind. Also: SIGTERM removes the staging folder and exits 143,
// and a torn map pair (a YAML beside another write's image) is refused.

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>
#include <fcntl.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cstdio>
#include <filesystem>
#include <map>
#include <random>
#include <thread>

#include "engine/core/file_util.h"
#include "tests/testing/test_data.h"

namespace locstudio {
namespace {

namespace fs = std::filesystem;

const std::string kCorridor = std::string(LOCSTUDIO_SOURCE_ROOT) + "/projects/static-corridor";

// Runs locstudio-batch with `args`, killed after its `kill_after`th rename
// (0: not), or with SIGKILL after `kill_at_ms` (< 0: not). The exit code,
// or 128 + the signal.
int Batch(const std::vector<std::string>& args, long kill_after = 0, int kill_at_ms = -1) {
  const pid_t pid = fork();
  if (pid == 0) {
    const int null = ::open("/dev/null", O_WRONLY);
    ::dup2(null, 1);
    ::dup2(null, 2);
    if (kill_after > 0) ::setenv("LOCSTUDIO_KILL_AFTER_RENAME", std::to_string(kill_after).c_str(), 1);
    ::setenv("QT_QPA_PLATFORM", "offscreen", 1);
    std::vector<char*> argv{const_cast<char*>(LOCSTUDIO_BATCH)};
    for (const auto& a : args) argv.push_back(const_cast<char*>(a.c_str()));
    argv.push_back(nullptr);
    ::execv(LOCSTUDIO_BATCH, argv.data());
    ::_exit(127);
  }
  if (kill_at_ms >= 0) {
    std::this_thread::sleep_for(std::chrono::milliseconds(kill_at_ms));
    ::kill(pid, SIGKILL);
  }
  int status = 0;
  ::waitpid(pid, &status, 0);
  return WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
}

// Every regular file below `dir` (relative path -> bytes).
std::map<std::string, std::string> Tree(const fs::path& dir) {
  std::map<std::string, std::string> out;
  std::error_code ec;
  if (!fs::exists(dir, ec)) return out;
  for (auto it = fs::recursive_directory_iterator(dir, ec); it != fs::recursive_directory_iterator(); ++it) {
    if (it->is_regular_file()) out[fs::relative(it->path(), dir).string()] = *ReadFileToString(it->path().string());
  }
  return out;
}

// Staging folders, locks, "previous" folders and temporaries in `dir`.
std::vector<std::string> Leftovers(const fs::path& dir) {
  std::vector<std::string> out;
  std::error_code ec;
  for (const auto& e : fs::directory_iterator(dir, ec)) {
    const std::string name = e.path().filename().string();
    if (name.rfind(".locstudio-", 0) == 0 || name.find(".tmp.") != std::string::npos) out.push_back(name);
  }
  return out;
}

void CopyTree(const fs::path& from, const fs::path& to) {
  fs::remove_all(to);
  fs::create_directories(to);
  fs::copy(from, to, fs::copy_options::recursive);
}

struct KillCounts {
  int trials = 0, old_kept = 0, new_complete = 0;
};

// The kill loop shared by the writers. `work` is a folder holding the
// output (`out`, relative to work) of the old run, copied from `old_work`
// before each trial; `matches(tree)` says "old", "new" or why it is
// neither.
template <typename Check>
KillCounts KillAtEachRename(const fs::path& old_work, const fs::path& work, const std::vector<std::string>& args,
                            const Check& check, int random_trials, int max_ms) {
  KillCounts counts;
  std::mt19937 rng(7);
  for (long n = 1; n < 400; ++n) {
    CopyTree(old_work, work);
    const int rc = Batch(args, n);
    if (rc == 0) break;  // fewer than n renames: the run completed
    EXPECT_EQ(rc, 128 + SIGKILL) << "kill after rename " << n;
    ++counts.trials;
    const std::string what = check(n);
    if (what == "old") ++counts.old_kept;
    if (what == "new") ++counts.new_complete;
    EXPECT_TRUE(what == "old" || what == "new") << "kill after rename " << n << ": " << what;
  }
  for (int t = 0; t < random_trials; ++t) {
    CopyTree(old_work, work);
    const int ms = std::uniform_int_distribution<int>(0, max_ms)(rng);
    Batch(args, 0, ms);
    ++counts.trials;
    const std::string what = check(-ms);
    if (what == "old") ++counts.old_kept;
    if (what == "new") ++counts.new_complete;
    EXPECT_TRUE(what == "old" || what == "new") << "kill at " << ms << " ms: " << what;
  }
  std::printf("[ counts   ] %s: %d kills, %d left the old output, %d the new one\n", args[0].c_str(), counts.trials,
              counts.old_kept, counts.new_complete);
  // The next run removes what the killed ones left.
  EXPECT_EQ(Batch(args), 0);
  EXPECT_EQ(Leftovers(work), std::vector<std::string>{});
  return counts;
}

std::string InfoSays(const fs::path& path) { return Batch({"info", path.string()}) == 0 ? "ok" : "refused"; }

TEST(PublishKill, BuildMapLeavesTheOldPairOrTheNewOneAfterEveryKill) {
  testing::TempDir tmp;
  const fs::path root(tmp.path());
  LS_REQUIRE_DATA("carmen/orebro-corrected.log.gz");
  const std::string log = testing::DataPath("carmen/orebro-corrected.log.gz").string();
  // Old: 0.2 m cells; new: 0.1 m; references built whole.
  const auto build = [&](const fs::path& dir, const std::string& res) {
    return Batch({"build-map", log, "--poses", "log", "--out", (dir / "m/map.yaml").string(), "--set",
                  "mapping.resolution=" + res});
  };
  ASSERT_EQ(build(root / "old", "0.2"), 0);
  ASSERT_EQ(build(root / "new", "0.1"), 0);
  const auto old_tree = Tree(root / "old/m"), new_tree = Tree(root / "new/m");
  ASSERT_NE(old_tree.at("map.pgm"), new_tree.at("map.pgm"));
  const fs::path work = root / "work";
  const auto check = [&](long) -> std::string {
    auto tree = Tree(work / "m");
    if (InfoSays(work / "m/map.yaml") != "ok") return "info refuses the map";
    const std::string yaml = tree["map.yaml"];
    const std::string image = yaml.find("image: map.next.pgm") != std::string::npos ? "map.next.pgm" : "map.pgm";
    if (yaml == old_tree.at("map.yaml") && tree[image] == old_tree.at("map.pgm")) return "old";
    if (tree[image] == new_tree.at("map.pgm") && yaml.find("resolution: 0.1") != std::string::npos) return "new";
    return "a mixed pair";
  };
  const KillCounts c = KillAtEachRename(
      root / "old", work,
      {"build-map", log, "--poses", "log", "--out", (work / "m/map.yaml").string(), "--set", "mapping.resolution=0.1"},
      check, 4, 1500);
  EXPECT_GE(c.trials, 4);
  EXPECT_GT(c.old_kept, 0);
  EXPECT_GT(c.new_complete, 0);
  EXPECT_EQ(Leftovers(work / "m"), std::vector<std::string>{});
}

// simulate (seed 5 over seed 6) and convert (the seed-5 dataset into a
// seed-6 one): the folder is one run or the other, every file.
TEST(PublishKill, SimulateAndConvertLeaveOneDatasetAfterEveryKill) {
  testing::TempDir tmp;
  const fs::path root(tmp.path());
  const std::string scenario = kCorridor + "/scenario.yaml";
  const auto sim = [&](const fs::path& out, const std::string& seed) {
    return std::vector<std::string>{"simulate", scenario,
                                    "--out",    out.string(),
                                    "--seed",   seed,
                                    "--set",    "scenario.duration=4",
                                    "--set",    "camera.enabled=false"};
  };
  ASSERT_EQ(Batch(sim(root / "old/ds", "5")), 0);
  ASSERT_EQ(Batch(sim(root / "new/ds", "6")), 0);
  const auto old_tree = Tree(root / "old/ds"), new_tree = Tree(root / "new/ds");
  ASSERT_NE(old_tree, new_tree);
  const fs::path work = root / "work";
  const auto check = [&](long) -> std::string {
    if (InfoSays(work / "ds") != "ok") return "info refuses the dataset";
    const auto tree = Tree(work / "ds");
    return tree == old_tree ? "old" : tree == new_tree ? "new" : "a mix of two runs";
  };
  const KillCounts s = KillAtEachRename(root / "old", work, sim(work / "ds", "6"), check, 4, 1200);
  EXPECT_GT(s.old_kept, 0);
  EXPECT_GT(s.new_complete, 0);

  // convert: the new dataset as a CARMEN log, converted over the old one.
  ASSERT_EQ(Batch({"convert", (root / "new/ds").string(), (root / "new.log").string(), "--to", "carmen"}), 0);
  ASSERT_EQ(Batch({"convert", (root / "new.log").string(), (root / "conv/ds").string(), "--to", "native"}), 0);
  const auto conv_tree = Tree(root / "conv/ds");
  const auto check_convert = [&](long) -> std::string {
    if (InfoSays(work / "ds") != "ok") return "info refuses the dataset";
    const auto tree = Tree(work / "ds");
    return tree == old_tree ? "old" : tree == conv_tree ? "new" : "a mix of two datasets";
  };
  const KillCounts c = KillAtEachRename(
      root / "old", work, {"convert", (root / "new.log").string(), (work / "ds").string(), "--to", "native"},
      check_convert, 2, 300);
  EXPECT_GT(c.old_kept, 0);
  EXPECT_GT(c.new_complete, 0);
}

// report over an older report: index.html, manifest.json and every
// runs/*/run.json come from the same report.
TEST(PublishKill, ReportLeavesOneReportAfterEveryKill) {
  testing::TempDir tmp;
  const fs::path root(tmp.path());
  const auto project = [&](const std::string& name, int particles) {
    const std::string path = (root / (name + ".yaml")).string();
    testing::WriteText(path, "name: " + name + "\ninput:\n  simulate: " + kCorridor +
                                 "/scenario.yaml\n  set: [scenario.duration=4, lidar.beams=60, camera.enabled=false]\n"
                                 "map: {build: ground_truth}\nground_truth_points: {every: 2}\n"
                                 "report: {title: " +
                                 name +
                                 ", map_width: 200, map_height: 120, plot_width: 160, plot_height: 100}\n"
                                 "pipelines:\n  - {name: amcl, pipeline: amcl, params: {amcl: {max_particles: " +
                                 std::to_string(particles) + ", min_particles: 50}}}\n");
    return path;
  };
  const std::string old_project = project("old", 60), new_project = project("new", 80);
  ASSERT_EQ(Batch({"report", old_project, "--out", (root / "old/r").string()}), 0);
  const fs::path work = root / "work";
  const auto check = [&](long) -> std::string {
    const auto tree = Tree(work / "r");
    const auto manifest = nlohmann::json::parse(tree.count("manifest.json") ? tree.at("manifest.json") : "null");
    const auto run = nlohmann::json::parse(tree.count("runs/amcl/run.json") ? tree.at("runs/amcl/run.json") : "null");
    if (!manifest.is_object() || !run.is_object()) return "no manifest.json or run.json";
    const std::string key = run.value("key", "");
    const std::string manifest_key = manifest.dump().find(key) != std::string::npos ? key : "";
    const std::string index = tree.count("index.html") ? tree.at("index.html") : "";
    const bool old_title = index.find("<title>old") != std::string::npos;
    const bool new_title = index.find("<title>new") != std::string::npos;
    if (key.empty() || manifest_key != key) return "run.json of one report beside manifest.json of another";
    if (old_title == new_title) return "index.html of neither report";
    return old_title ? "old" : "new";
  };
  const KillCounts c =
      KillAtEachRename(root / "old", work, {"report", new_project, "--out", (work / "r").string()}, check, 0, 0);
  EXPECT_GT(c.old_kept, 0);
  EXPECT_GT(c.new_complete, 0);
}

TEST(PublishKill, SigtermRemovesTheStagingFolderAndExits143) {
  testing::TempDir tmp;
  const fs::path root(tmp.path());
  const pid_t pid = fork();
  if (pid == 0) {
    const int null = ::open("/dev/null", O_WRONLY);
    ::dup2(null, 1);
    ::dup2(null, 2);
    const std::string out = (root / "ds").string();
    const std::string scenario = kCorridor + "/scenario.yaml";
    ::execl(LOCSTUDIO_BATCH, LOCSTUDIO_BATCH, "simulate", scenario.c_str(), "--out", out.c_str(), "--set",
            "scenario.duration=30", nullptr);
    ::_exit(127);
  }
  // Wait until the frames are being staged (a loaded machine may take many
  // seconds to start the camera), then terminate.
  bool staging = false;
  for (int i = 0; i < 2400 && !staging; ++i) {
    std::this_thread::sleep_for(std::chrono::milliseconds(25));
    staging = !Leftovers(root).empty();
  }
  ASSERT_TRUE(staging) << "simulate never made its staging folder";
  ::kill(pid, SIGTERM);
  int status = 0;
  ::waitpid(pid, &status, 0);
  ASSERT_TRUE(WIFEXITED(status));
  EXPECT_EQ(WEXITSTATUS(status), 143);
  EXPECT_EQ(Leftovers(root), std::vector<std::string>{});
  EXPECT_FALSE(fs::exists(root / "ds"));
}

TEST(PublishKill, InfoRefusesATornMapPairNamingTheYaml) {
  testing::TempDir tmp;
  const fs::path root(tmp.path());
  ASSERT_EQ(Batch({"convert", kCorridor + "/map.yaml", (root / "a/map.yaml").string(), "--to", "map"}), 0);
  ASSERT_EQ(Batch({"info", (root / "a/map.yaml").string()}), 0);
  // Another map's PGM beside the YAML: what an interrupted write of an
  // older version left, or a file replaced by hand.
  testing::WriteText((root / "a/map.pgm").string(), std::string("P5\n2 2\n255\n\xfe\xfe\x00\x00", 15));
  const std::string cmd = std::string(LOCSTUDIO_BATCH) + " info " + (root / "a/map.yaml").string() + " 2>&1";
  FILE* pipe = popen(cmd.c_str(), "r");
  ASSERT_NE(pipe, nullptr);
  std::string out;
  char buf[512];
  while (std::fgets(buf, sizeof buf, pipe) != nullptr) out += buf;
  const int status = pclose(pipe);
  EXPECT_EQ(WEXITSTATUS(status), 1) << out;
  EXPECT_NE(out.find((root / "a/map.yaml").string() + ":8"), std::string::npos) << out;
  EXPECT_NE(out.find("torn map"), std::string::npos) << out;
}

}  // namespace
}  // namespace locstudio
