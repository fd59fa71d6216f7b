// SaveProjectWithParts: a project saved with its map, mask and ground-truth
// points as one commit. A save over an older project is SIGKILLed (in a
// forked child) after each of its renames in turn; after every kill the
// project opens (Project::Load + Session::Open) as the old version,
// complete, or the new one, complete. A hand-made mixed project is refused,
// naming the project file and the line of the hash.

#include <gtest/gtest.h>

#include <filesystem>
#include <algorithm>
#include <functional>

#include "engine/core/file_util.h"
#include "engine/core/published_output.h"
#include "engine/io/gt_points_io.h"
#include "engine/project/mask.h"
#include "engine/project/project_save.h"
#include "engine/project/session.h"
#include "tests/testing/registry.h"
#include "tests/testing/kill.h"
#include "tests/testing/test_data.h"

namespace locstudio {
namespace {

namespace fs = std::filesystem;

// One version of the project: what the studio would save.
struct Version {
  OccupancyGrid map, mask;
  std::vector<GroundTruthPoint> gt;
  std::string particles;
};

Version MakeVersion(int width, int seed) {
  Version v;
  v.map = OccupancyGrid(width, 30, 0.1, Pose2(-1.0, -1.5, 0.0), OccupancyGrid::kFree);
  for (int x = 0; x < width; ++x) v.map.Set(x, (x * seed) % 30, OccupancyGrid::kOccupied);
  v.mask = EmptyMask(v.map);
  for (int x = 0; x < seed; ++x) v.mask.Set(x, 2, OccupancyGrid::kOccupied);
  v.gt = {{"P" + std::to_string(seed), SecondsToStamp(1.0), 0.5 * seed, 0.25, 0.0, false}};
  v.particles = std::to_string(100 * seed);
  return v;
}

// A tiny CARMEN log (odometry and scans, no ground truth) keeps opening fast.
std::string ProjectText() {
  return "name: saved\ninput:\n  log: run.log\nmap:\n  file: map.yaml\n"
         "ground_truth_points: {file: gt_points.csv}\n"
         "pipelines:\n  - {name: amcl, pipeline: amcl, params: {amcl: {max_particles: 300}}}\n";
}

// The project as the writer before this change left it: separate files,
// no hashes.
void WriteLegacyProject(const fs::path& dir, const Version& v) {
  fs::create_directories(dir);
  ASSERT_TRUE(WriteFileAtomic((dir / "run.log").string(),
                              "ODOM 0 0 0 0 0 0 1.0 h 1.0\n"
                              "FLASER 3 1.5 2.5 60 0 0 0 0 0 0 1.1 h 1.1\n"
                              "ODOM 0.1 0 0 0 0 0 1.2 h 1.2\n")
                  .ok());
  ASSERT_TRUE(WriteMapServerMap((dir / "map.yaml").string(), v.map).ok());
  ASSERT_TRUE(WriteMask((dir / kMaskFile).string(), v.mask).ok());
  ASSERT_TRUE(WriteGtPointsCsv((dir / "gt_points.csv").string(), v.gt).ok());
  auto p = Project::Parse(ProjectText(), (dir / "project.yaml").string(), *testing::Registry());
  ASSERT_TRUE(p.ok()) << p.status().ToString();
  p->pipelines[0].Set("amcl", "max_particles", v.particles);
  ASSERT_TRUE(p->Save((dir / "project.yaml").string()).ok());
}

Status SaveVersion(const fs::path& dir, const Version& v) {
  const std::string file = (dir / "project.yaml").string();
  LS_ASSIGN_OR_RETURN(Project p, Project::Load(file, *testing::Registry()));
  p.pipelines[0].Set("amcl", "max_particles", v.particles);
  ProjectParts parts;
  parts.map_yaml = (dir / "map.yaml").string();
  parts.map = &v.map;
  parts.mask_yaml = (dir / kMaskFile).string();
  parts.mask = &v.mask;
  parts.gt_csv = (dir / "gt_points.csv").string();
  parts.gt_points = &v.gt;
  return SaveProjectWithParts(&p, file, parts);
}

bool Same(const Version& v, const Session& s) {
  const auto& params = s.project().pipelines[0].params;
  const bool particles = std::any_of(params.begin(), params.end(), [&](const ParamSetting& p) {
    return p.key == "max_particles" && p.value == v.particles;
  });
  return s.map() && s.map()->width() == v.map.width() && s.map()->cells() == v.map.cells() && s.mask() &&
         s.mask()->cells() == v.mask.cells() && s.gt_points().size() == v.gt.size() &&
         s.gt_points()[0].name == v.gt[0].name && s.gt_points()[0].x_m == v.gt[0].x_m && particles;
}

// "old", "new", or what opening gave otherwise.
std::string Open(const fs::path& dir, const Version& old_v, const Version& new_v) {
  auto p = Project::Load((dir / "project.yaml").string(), *testing::Registry());
  if (!p.ok()) return "refused: " + p.status().ToString();
  auto s = Session::Open(std::move(*p), testing::Registry());
  if (!s.ok()) return "refused by Session::Open: " + s.status().ToString();
  if (Same(old_v, **s)) return "old";
  if (Same(new_v, **s)) return "new";
  return "mixed";
}

std::vector<std::string> Staged(const fs::path& dir) {
  std::vector<std::string> out;
  for (const auto& e : fs::directory_iterator(dir)) {
    const std::string name = e.path().filename().string();
    if (name.find(".saving") != std::string::npos || name.find(".next.") != std::string::npos ||
        name.find(".tmp.") != std::string::npos) {
      out.push_back(name);
    }
  }
  return out;
}

TEST(ProjectSave, SavedProjectReadsBackWithHashesAndLeavesNoStagedFiles) {
  testing::TempDir tmp;
  const fs::path dir = fs::path(tmp.path()) / "p";
  const Version old_v = MakeVersion(40, 3), new_v = MakeVersion(50, 7);
  WriteLegacyProject(dir, old_v);
  fs::path user_file = dir / "notes.txt";
  ASSERT_TRUE(WriteFileAtomic(user_file.string(), "mine").ok());
  EXPECT_EQ(Open(dir, old_v, new_v), "old");  // a project without hashes loads as before
  ASSERT_TRUE(SaveVersion(dir, new_v).ok());
  EXPECT_EQ(Open(dir, old_v, new_v), "new");
  const std::string text = *ReadFileToString((dir / "project.yaml").string());
  EXPECT_NE(text.find("file_sha256:"), std::string::npos) << text;
  EXPECT_NE(text.find("mask: mask.yaml"), std::string::npos) << text;
  EXPECT_NE(text.find("mask_sha256:"), std::string::npos) << text;
  EXPECT_EQ(Staged(dir), std::vector<std::string>{});
  EXPECT_EQ(*ReadFileToString(user_file.string()), "mine");
  ASSERT_TRUE(SaveVersion(dir, old_v).ok());  // over a project with hashes
  EXPECT_EQ(Open(dir, old_v, new_v), "old");
}

TEST(ProjectSave, ProjectIsTheOldOrTheNewAfterAKillAfterEveryRename) {
  testing::TempDir tmp;
  const fs::path dir = fs::path(tmp.path()) / "p";
  const Version old_v = MakeVersion(40, 3), new_v = MakeVersion(50, 7);
  int trials = 0, olds = 0, news = 0;
  for (long n = 1; n < 60; ++n) {
    fs::remove_all(dir);
    WriteLegacyProject(dir, old_v);
    if (!testing::KilledAfter(n, [&] { return SaveVersion(dir, new_v); })) break;
    ++trials;
    const std::string opened = Open(dir, old_v, new_v);
    olds += opened == "old";
    news += opened == "new";
    EXPECT_TRUE(opened == "old" || opened == "new") << "kill after rename " << n << ": " << opened;
    // The next save completes and cleans up after the killed one.
    RemoveStaleStaging(dir.string());
    ASSERT_TRUE(SaveVersion(dir, new_v).ok()) << "after kill " << n;
    EXPECT_EQ(Open(dir, old_v, new_v), "new") << "after kill " << n;
    EXPECT_EQ(Staged(dir), std::vector<std::string>{}) << "after kill " << n;
  }
  // Staged: map pgm + yaml, mask pgm + yaml, points, project file; final:
  // map and mask 4 each (engine/io/map_publish.h), points, project file.
  EXPECT_EQ(trials, 16);
  EXPECT_EQ(olds, 5);
  EXPECT_EQ(news, 11);
  RecordProperty("kills", trials);
}

TEST(ProjectSave, AHandMadeMixedProjectIsRefusedNamingTheFileAndLine) {
  testing::TempDir tmp;
  const fs::path root(tmp.path());
  const Version old_v = MakeVersion(40, 3), new_v = MakeVersion(50, 7);
  for (const auto& [name, v] : {std::pair{"old", &old_v}, std::pair{"new", &new_v}}) {
    WriteLegacyProject(root / name, old_v);
    ASSERT_TRUE(SaveVersion(root / name, *v).ok());
  }
  // The new map pair beside the old project file.
  fs::copy(root / "old", root / "map_mixed", fs::copy_options::recursive);
  for (const char* f : {"map.yaml", "map.pgm"}) {
    fs::copy_file(root / "new" / f, root / "map_mixed" / f, fs::copy_options::overwrite_existing);
  }
  const std::string file = (root / "map_mixed/project.yaml").string();
  auto p = Project::Load(file, *testing::Registry());
  ASSERT_FALSE(p.ok());
  const std::string text = *ReadFileToString(file);
  const auto at = text.find("file_sha256");
  ASSERT_NE(at, std::string::npos);
  const long line = 1 + std::count(text.begin(), text.begin() + static_cast<long>(at), '\n');
  EXPECT_NE(p.status().message().find(file + ":" + std::to_string(line) +
                                      ": map.file 'map.yaml' is not the file "
                                      "this project was saved with"),
            std::string::npos)
      << p.status().ToString();
  // The new mask beside the old project: Session::Open checks a parsed
  // project too.
  fs::copy(root / "old", root / "mask_mixed", fs::copy_options::recursive);
  for (const char* f : {"mask.yaml", "mask.pgm"}) {
    fs::copy_file(root / "new" / f, root / "mask_mixed" / f, fs::copy_options::overwrite_existing);
  }
  const std::string mask_file = (root / "mask_mixed/project.yaml").string();
  auto parsed = Project::Parse(*ReadFileToString(mask_file), mask_file, *testing::Registry());
  ASSERT_TRUE(parsed.ok()) << parsed.status().ToString();
  auto s = Session::Open(std::move(*parsed), testing::Registry());
  ASSERT_FALSE(s.ok());
  EXPECT_NE(s.status().message().find(mask_file + ":"), std::string::npos) << s.status().ToString();
  EXPECT_NE(s.status().message().find("map.mask 'mask.yaml' is not the file"), std::string::npos)
      << s.status().ToString();
  // A missing part is refused as well.
  fs::remove(root / "old/gt_points.csv");
  auto missing = Project::Load((root / "old/project.yaml").string(), *testing::Registry());
  ASSERT_FALSE(missing.ok());
  EXPECT_NE(missing.status().message().find("ground_truth_points.file 'gt_points.csv' is missing"), std::string::npos)
      << missing.status().ToString();
}

TEST(ProjectSave, TheProjectFileKeepsItsCommentsAndWithoutAnUpdateStaysByteForByte) {
  testing::TempDir tmp;
  const fs::path dir = fs::path(tmp.path()) / "p";
  const Version old_v = MakeVersion(40, 3), new_v = MakeVersion(50, 7);
  WriteLegacyProject(dir, old_v);
  const std::string file = (dir / "project.yaml").string();
  const std::string commented = "# my notes\n" + ProjectText() + "# the end\n";
  ASSERT_TRUE(WriteFileAtomic(file, commented).ok());
  // Declined: the parts go to files the project does not name; the project file stays.
  auto p = Project::Load(file, *testing::Registry());
  ASSERT_TRUE(p.ok()) << p.status().ToString();
  ProjectParts parts;
  parts.map_yaml = (dir / "map_edited.yaml").string();
  parts.map = &new_v.map;
  parts.update_project_file = false;
  ASSERT_TRUE(SaveProjectWithParts(&*p, file, parts).ok());
  EXPECT_EQ(*ReadFileToString(file), commented);
  EXPECT_TRUE(fs::exists(dir / "map_edited.pgm"));
  EXPECT_EQ(p->map.file, "map.yaml");
  parts.map_yaml = (dir / "map.yaml").string();  // a file the project names is not replaced without it
  EXPECT_FALSE(SaveProjectWithParts(&*p, file, parts).ok());
  EXPECT_EQ(*ReadFileToString(file), commented);
  // Updated: the comments stay, the keys change in place.
  parts.map_yaml = (dir / "map_edited.yaml").string();
  parts.update_project_file = true;
  ASSERT_TRUE(SaveProjectWithParts(&*p, file, parts).ok());
  const std::string text = *ReadFileToString(file);
  EXPECT_EQ(
      text.rfind("# my notes\nname: saved\ninput:\n  log: run.log\nmap:\n  file: map_edited.yaml\n  file_sha256: ", 0),
      0u)
      << text;
  EXPECT_NE(text.find("\nground_truth_points: {file: gt_points.csv}\n"), std::string::npos) << text;
  EXPECT_NE(text.find("# the end\n"), std::string::npos) << text;
  auto back = Project::Load(file, *testing::Registry());
  ASSERT_TRUE(back.ok()) << back.status().ToString();
  EXPECT_EQ(back->map.file, "map_edited.yaml");
}

}  // namespace
}  // namespace locstudio
