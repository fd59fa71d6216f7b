// The studio's Save (PlanSave + SaveProject) of a project whose map is an
// .lsmap: the workspace opens with the .lsmap's grid, mask and GT points;
// the edits go back into the .lsmap (no map_edited / mask_edited /
// gt_points side files), keyframes and the rest of the hybrid map kept;
// a second Save keeps the first one's edits; keeping the project file
// sends the edits to side files and leaves the .lsmap alone.

#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>

#include "engine/core/file_util.h"
#include "engine/pipeline/default_registry.h"
#include "engine/project/mask.h"
#include "maps/lsmap_file.h"
#include "tests/maps/lsmap_test_maps.h"
#include "tests/testing/test_data.h"
#include "widgets/studio/workspace.h"

namespace locstudio {
namespace {

namespace fs = std::filesystem;

std::shared_ptr<const LocalizerRegistry> Registry() {
  static const auto registry = std::make_shared<const LocalizerRegistry>(MakeDefaultRegistry());
  return registry;
}

HybridMap BoxMap() {
  HybridMap map = testing::SyntheticHybridMap(3, 2);
  OccupancyGrid grid(40, 30, 0.1, Pose2(-1.0, -1.5, 0.0), OccupancyGrid::kFree);
  for (int x = 0; x < 40; ++x) grid.Set(x, 29, OccupancyGrid::kOccupied);
  map.grids.clear();
  map.grids.emplace(kLocalizationGrid, grid);
  OccupancyGrid mask = EmptyMask(grid);
  mask.Set(4, 4, OccupancyGrid::kOccupied);
  map.annotations.mask = mask;
  map.annotations.gt_points = {{"A", SecondsToStamp(1.0), 0.5, 0.25, 0.0, false},
                               {"B", SecondsToStamp(1.0), 1.0, 0.25, 0.0, false}};
  return map;
}

void WriteProject(const fs::path& dir, const HybridMap& map) {
  testing::WriteText((dir / "run.log").string(),
                     "ODOM 0 0 0 0 0 0 1.0 h 1.0\nFLASER 3 1.5 2.5 60 0 0 0 0 0 0 1.1 h 1.1\n"
                     "ODOM 0.1 0 0 0 0 0 1.2 h 1.2\n");
  ASSERT_TRUE(WriteLsmap((dir / "map.lsmap").string(), map).ok());
  testing::WriteText((dir / "project.yaml").string(),
                     "schema_version: 1\nname: box\ninput: {log: run.log}\nmap: {file: map.lsmap}\npipelines:\n"
                     "  - {name: amcl, pipeline: amcl}\n");
}

std::vector<std::string> Names(const fs::path& dir) {
  std::vector<std::string> out;
  for (const auto& e : fs::directory_iterator(dir)) out.push_back(e.path().filename().string());
  std::sort(out.begin(), out.end());
  return out;
}

Expected<Workspace> Open(const fs::path& dir) {
  LS_ASSIGN_OR_RETURN(Workspace ws, OpenWorkspace(dir.string(), Registry()));
  std::vector<std::string> warnings;
  LoadStudioFiles(&ws, &warnings);
  if (!warnings.empty()) return InvalidArgument("warning: " + warnings[0]);
  return ws;
}

TEST(WorkspaceLsmap, OpensWithTheLsmapsPartsAndSavesEditsBackIntoIt) {
  testing::TempDir tmp;
  const HybridMap original = BoxMap();
  WriteProject(tmp.path(), original);
  const std::string project_text = *ReadFileToString(tmp.File("project.yaml"));
  auto ws = Open(tmp.path());
  ASSERT_TRUE(ws.ok()) << ws.status().ToString();
  ASSERT_NE(ws->session->hybrid_map(), nullptr);
  EXPECT_EQ(ws->session->hybrid_map()->keyframes.size(), 2u);
  EXPECT_TRUE(ws->map == *original.Grid(kLocalizationGrid));
  EXPECT_TRUE(ws->mask == *original.annotations.mask);
  ASSERT_EQ(ws->gt_points.size(), 2u);

  // Edit all three, save with the project file updated.
  ws->map.Set(10, 10, OccupancyGrid::kOccupied);
  ws->mask.Set(20, 20, OccupancyGrid::kOccupied);
  ws->gt_points[1].name = "B2";
  auto plan = PlanSave(*ws, true);
  ASSERT_TRUE(plan.ok()) << plan.status().ToString();
  EXPECT_EQ(plan->lsmap, fs::absolute(tmp.File("map.lsmap")).lexically_normal().string());
  EXPECT_TRUE(plan->map_yaml.empty() && plan->mask_yaml.empty() && plan->gt_csv.empty());
  EXPECT_EQ(plan->written, std::vector<std::string>{plan->lsmap});
  EXPECT_EQ(plan->replaced, std::vector<std::string>{plan->lsmap});
  EXPECT_TRUE(plan->changes.empty());  // the project file names the .lsmap already, without a hash
  ASSERT_TRUE(SaveProject(*ws, *plan).ok());
  EXPECT_EQ(Names(tmp.path()), (std::vector<std::string>{"map.lsmap", "project.yaml", "run.log"}));
  EXPECT_EQ(*ReadFileToString(tmp.File("project.yaml")), project_text);

  // A second Save of the points only keeps the first Save's map and mask.
  ws->gt_points.pop_back();
  plan = PlanSave(*ws, true);
  ASSERT_TRUE(plan.ok()) << plan.status().ToString();
  ASSERT_TRUE(SaveProject(*ws, *plan).ok());

  auto reopened = Open(tmp.path());
  ASSERT_TRUE(reopened.ok()) << reopened.status().ToString();
  EXPECT_EQ(reopened->map.At(10, 10), OccupancyGrid::kOccupied);
  EXPECT_EQ(MaskedCellCount(reopened->mask), 2u);
  ASSERT_EQ(reopened->gt_points.size(), 1u);
  EXPECT_EQ(reopened->gt_points[0].name, "A");
  auto read = ReadLsmap(tmp.File("map.lsmap"));
  ASSERT_TRUE(read.ok());
  EXPECT_EQ(read->keyframes.size(), 2u);
  EXPECT_EQ(read->octomap_bt, original.octomap_bt);
  EXPECT_EQ(read->annotations.regions, original.annotations.regions);
  // Nothing changed since: nothing to save.
  plan = PlanSave(*reopened, true);
  ASSERT_TRUE(plan.ok());
  EXPECT_TRUE(plan->empty());
}

TEST(WorkspaceLsmap, KeepingTheProjectFileSendsTheEditsToSideFiles) {
  testing::TempDir tmp;
  WriteProject(tmp.path(), BoxMap());
  const std::string lsmap_bytes = *ReadFileToString(tmp.File("map.lsmap"));
  auto ws = Open(tmp.path());
  ASSERT_TRUE(ws.ok()) << ws.status().ToString();
  ws->map.Set(10, 10, OccupancyGrid::kOccupied);
  auto plan = PlanSave(*ws, false);
  ASSERT_TRUE(plan.ok()) << plan.status().ToString();
  EXPECT_TRUE(plan->lsmap.empty());
  EXPECT_FALSE(plan->map_yaml.empty());
  ASSERT_TRUE(SaveProject(*ws, *plan).ok());
  EXPECT_EQ(*ReadFileToString(tmp.File("map.lsmap")), lsmap_bytes);
  EXPECT_TRUE(fs::exists(tmp.File("map_edited.yaml")));
}

TEST(WorkspaceLsmap, AMaskBesideTheProjectStaysTheProjectsOwn) {
  testing::TempDir tmp;
  const HybridMap original = BoxMap();
  WriteProject(tmp.path(), original);
  OccupancyGrid own = EmptyMask(*original.Grid(kLocalizationGrid));
  own.Set(1, 1, OccupancyGrid::kOccupied);
  ASSERT_TRUE(WriteMask(tmp.File(kMaskFile), own).ok());
  auto ws = Open(tmp.path());
  ASSERT_TRUE(ws.ok()) << ws.status().ToString();
  EXPECT_TRUE(ws->mask == own);
  ws->mask.Set(2, 2, OccupancyGrid::kOccupied);
  ws->map.Set(10, 10, OccupancyGrid::kOccupied);
  auto plan = PlanSave(*ws, true);
  ASSERT_TRUE(plan.ok()) << plan.status().ToString();
  EXPECT_FALSE(plan->lsmap.empty());      // the map goes into the .lsmap
  EXPECT_FALSE(plan->mask_yaml.empty());  // the mask to the project's mask file
  ASSERT_TRUE(SaveProject(*ws, *plan).ok());
  auto read = ReadLsmap(tmp.File("map.lsmap"));
  ASSERT_TRUE(read.ok());
  EXPECT_TRUE(*read->annotations.mask == *original.annotations.mask);
  EXPECT_EQ(read->Grid(kLocalizationGrid)->At(10, 10), OccupancyGrid::kOccupied);
}

}  // namespace
}  // namespace locstudio
