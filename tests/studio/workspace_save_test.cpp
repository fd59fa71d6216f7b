// The studio's Save (PlanSave + SaveProject, as StudioWindow::saveProject
// calls them when the user agrees to update project.yaml) of
// an edited project over an older one, SIGKILLed in a forked child right
// after each of its renames in turn. After every kill the project opens in
// the studio (OpenWorkspace + LoadStudioFiles, no warning) as the old
// version, complete, or the new one, complete: map cells, mask, GT points
// and the pipeline's parameters. Map and mask keep their geometry, so a mix
// (the new map beside the old mask) would open without complaint unless
// the project file refuses it.

#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <functional>

#include "engine/core/file_util.h"
#include "engine/core/published_output.h"
#include "engine/io/gt_points_io.h"
#include "engine/pipeline/default_registry.h"
#include "engine/project/mask.h"
#include "tests/testing/kill.h"
#include "tests/testing/test_data.h"
#include "widgets/studio/workspace.h"

namespace locstudio {
namespace {

namespace fs = std::filesystem;

std::shared_ptr<const LocalizerRegistry> Registry() {
  static const auto registry = std::make_shared<const LocalizerRegistry>(MakeDefaultRegistry());
  return registry;
}

struct Version {
  OccupancyGrid map, mask;
  std::vector<GroundTruthPoint> gt;
  std::string particles;
};

Version MakeVersion(int seed) {
  Version v;
  v.map = OccupancyGrid(40, 30, 0.1, Pose2(-1.0, -1.5, 0.0), OccupancyGrid::kFree);
  for (int x = 0; x < 40; ++x) v.map.Set(x, (x * seed) % 30, OccupancyGrid::kOccupied);
  v.mask = EmptyMask(v.map);
  for (int x = 0; x < seed; ++x) v.mask.Set(x, 2, OccupancyGrid::kOccupied);
  for (int i = 0; i < seed % 4 + 1; ++i) {
    v.gt.push_back({"P" + std::to_string(i), SecondsToStamp(1.0), 0.5 * seed + i, 0.25, 0.0, false});
  }
  v.particles = std::to_string(100 * seed);
  return v;
}

// The project as the studio's earlier Save left it: separate files, no hashes.
void WriteLegacyProject(const fs::path& dir, const Version& v) {
  fs::create_directories(dir);
  testing::WriteText((dir / "run.log").string(),
                     "ODOM 0 0 0 0 0 0 1.0 h 1.0\nFLASER 3 1.5 2.5 60 0 0 0 0 0 0 1.1 h 1.1\n"
                     "ODOM 0.1 0 0 0 0 0 1.2 h 1.2\n");
  ASSERT_TRUE(WriteMapServerMap((dir / "map.yaml").string(), v.map).ok());
  ASSERT_TRUE(WriteMask((dir / kMaskFile).string(), v.mask).ok());
  ASSERT_TRUE(WriteGtPointsCsv((dir / "gt_points.csv").string(), v.gt).ok());
  testing::WriteText((dir / "project.yaml").string(),
                     "schema_version: 1\nname: box\ninput: {log: run.log}\nmap: {file: map.yaml}\n"
                     "ground_truth_points: {file: gt_points.csv}\npipelines:\n"
                     "  - {name: amcl, pipeline: amcl, params: {amcl: {max_particles: " +
                         v.particles + "}}}\n");
}

// "old", "new", or what opening in the studio gave otherwise.
std::string Open(const fs::path& dir, const Version& old_v, const Version& new_v) {
  auto ws = OpenWorkspace(dir.string(), Registry());
  if (!ws.ok()) return "refused: " + ws.status().message();
  std::vector<std::string> warnings;
  LoadStudioFiles(&*ws, &warnings);
  if (!warnings.empty()) return "opened with a warning: " + warnings[0];
  const auto is = [&](const Version& v) {
    const auto& params = ws->pipelines()[0].params;
    return ws->map.cells() == v.map.cells() && ws->mask.cells() == v.mask.cells() &&
           ws->gt_points.size() == v.gt.size() && ws->gt_points.back().x_m == v.gt.back().x_m &&
           std::any_of(params.begin(), params.end(), [&](const ParamSetting& p) { return p.value == v.particles; });
  };
  return is(old_v) ? "old" : is(new_v) ? "new" : "mixed";
}

// The studio's Save of `v` as edits of the open project.
Status EditAndSave(const fs::path& dir, const Version& v) {
  LS_ASSIGN_OR_RETURN(Workspace ws, OpenWorkspace(dir.string(), Registry()));
  std::vector<std::string> warnings;
  LoadStudioFiles(&ws, &warnings);
  ws.map = v.map;
  ws.mask = v.mask;
  ws.gt_points = v.gt;
  std::vector<PipelineSpec> pipelines = ws.project->pipelines;
  pipelines[0].Set("amcl", "max_particles", v.particles);
  LS_ASSIGN_OR_RETURN(const SavePlan plan, PlanSave(ws, /*update_project=*/true, pipelines));
  return SaveProject(ws, plan);
}

TEST(WorkspaceSave, AnEditedProjectIsTheOldOrTheNewAfterAKillAfterEveryRename) {
  testing::TempDir tmp;
  const fs::path dir = fs::path(tmp.path()) / "box";
  const Version old_v = MakeVersion(3), new_v = MakeVersion(6);
  WriteLegacyProject(dir, old_v);
  ASSERT_EQ(Open(dir, old_v, new_v), "old");
  int trials = 0, olds = 0, news = 0;
  const Version mid_v = MakeVersion(4);
  for (const bool hashed : {false, true}) {
    for (long n = 1; n < 60; ++n) {
      fs::remove_all(dir);
      WriteLegacyProject(dir, old_v);
      if (hashed) {  // over a project saved with hashes, its parts in the files of earlier Saves
        ASSERT_TRUE(EditAndSave(dir, mid_v).ok());
        ASSERT_TRUE(EditAndSave(dir, old_v).ok());
        ASSERT_EQ(Open(dir, old_v, new_v), "old");
      }
      if (!testing::KilledAfter(n, [&] { return EditAndSave(dir, new_v); })) break;
      ++trials;
      const std::string opened = Open(dir, old_v, new_v);
      olds += opened == "old";
      news += opened == "new";
      EXPECT_TRUE(opened == "old" || opened == "new")
          << (hashed ? "hashed, " : "legacy, ") << "kill after rename " << n << ": " << opened;
      // Saving again from what opened completes the save.
      RemoveStaleStaging(dir.string());
      ASSERT_TRUE(EditAndSave(dir, new_v).ok()) << "after kill " << n;
      EXPECT_EQ(Open(dir, old_v, new_v), "new") << "after kill " << n;
    }
  }
  EXPECT_GE(trials, 16);
  EXPECT_GT(olds, 0);
  EXPECT_GT(news, 0);
  RecordProperty("kills", trials);
  RecordProperty("old", olds);
  RecordProperty("new", news);
  std::printf("%d kills: %d old, %d new\n", trials, olds, news);
}

}  // namespace
}  // namespace locstudio
