// A project whose map is an .lsmap: Session reads its localization grid,
// takes its mask and GT points where the project gives none (and not where
// it does), exposes the hybrid map; SaveProjectWithParts writes edits back
// into it in one atomic write, whenever it is killed; map.build: slam
// builds the map over our SLAM's poses.

#include <gtest/gtest.h>

#include <cstdio>
#include <filesystem>

#include "engine/core/file_util.h"
#include "engine/core/sha256.h"
#include "engine/project/mask.h"
#include "engine/project/project_save.h"
#include "engine/project/session.h"
#include "maps/lsmap_file.h"
#include "tests/maps/lsmap_test_maps.h"
#include "tests/testing/kill.h"
#include "tests/testing/registry.h"
#include "tests/testing/test_data.h"

namespace locstudio {
namespace {

namespace fs = std::filesystem;

std::string Scenario() {
  return (fs::path(LOCSTUDIO_PROJECT_TEST_SOURCE_DIR) / "projects/static-corridor/scenario.yaml").string();
}

// The static corridor cut to 4 s; `map` and `extra` are YAML lines.
std::string ProjectText(const std::string& map, const std::string& extra = "") {
  return "name: lsmap\ninput:\n  simulate: " + Scenario() + "\n  set: [scenario.duration=4, lidar.beams=120]\nmap:\n" +
         map + extra +
         "pipelines:\n  - {name: amcl, pipeline: amcl, params: {amcl: {max_particles: 300, min_particles: 100}}}\n";
}

// A hybrid map whose localization grid is the corridor's map built from the
// ground truth, with 3 synthetic keyframes, a mask of 40 cells and 2 GT points.
HybridMap CorridorHybridMap() {
  auto p = Project::Parse(ProjectText("  build: ground_truth\n"), "built/project.yaml", *testing::Registry());
  EXPECT_TRUE(p.ok()) << p.status().ToString();
  auto s = Session::Open(*p, testing::Registry());
  EXPECT_TRUE(s.ok()) << s.status().ToString();
  HybridMap map = testing::SyntheticHybridMap(7, 3);
  map.grids.clear();
  map.grids.emplace(kLocalizationGrid, *(*s)->map());
  OccupancyGrid mask = EmptyMask(*(*s)->map());
  // 40 cells the map knows to be free (masking them changes the run map).
  int masked = 0;
  const OccupancyGrid& grid = *(*s)->map();
  for (int y = 0; y < grid.height() && masked < 40; ++y) {
    for (int x = 0; x < grid.width() && masked < 40; ++x) {
      if (grid.At(x, y) == OccupancyGrid::kFree) {
        mask.Set(x, y, OccupancyGrid::kOccupied);
        ++masked;
      }
    }
  }
  map.annotations.mask = mask;
  map.annotations.gt_points.resize(2);
  map.annotations.gt_points[0] = {.name = "A", .stamp = SecondsToStamp(1.0), .x_m = 1.0, .y_m = 1.5};
  map.annotations.gt_points[1] = {.name = "B", .stamp = SecondsToStamp(3.0), .x_m = 2.0, .y_m = 1.5};
  EXPECT_TRUE(map.Validate().ok()) << map.Validate().message();
  return map;
}

const HybridMap& SharedMap() {
  static const HybridMap map = CorridorHybridMap();
  return map;
}

// dir/project.yaml naming dir/map.lsmap.
std::string WriteProject(const testing::TempDir& dir, const std::string& extra = "") {
  EXPECT_TRUE(WriteLsmap(dir.File("map.lsmap"), SharedMap()).ok());
  const std::string file = dir.File("project.yaml");
  EXPECT_TRUE(WriteFileAtomic(file, ProjectText("  file: map.lsmap\n", extra)).ok());
  return file;
}

Expected<std::unique_ptr<Session>> OpenFile(const std::string& file, SessionOptions options = {}) {
  LS_ASSIGN_OR_RETURN(Project p, Project::Load(file, *testing::Registry()));
  return Session::Open(std::move(p), testing::Registry(), options);
}

TEST(SessionLsmap, TheLocalizationGridIsTheMapAndTheAnnotationsFillIn) {
  testing::TempDir dir;
  auto s = OpenFile(WriteProject(dir));
  ASSERT_TRUE(s.ok()) << s.status().ToString();
  const Session& session = **s;
  ASSERT_NE(session.hybrid_map(), nullptr);
  EXPECT_EQ(session.hybrid_map()->keyframes.size(), 3u);
  EXPECT_TRUE(*session.map() == *SharedMap().Grid(kLocalizationGrid));
  EXPECT_TRUE(session.info().mask_from_map);
  EXPECT_EQ(session.info().masked_cells, 40u);
  EXPECT_TRUE(*session.run_map() == MaskedMap(*session.map(), *SharedMap().annotations.mask));
  EXPECT_FALSE(*session.run_map() == *session.map());
  ASSERT_TRUE(session.info().gt_points_from_map);
  ASSERT_EQ(session.gt_points().size(), 2u);
  EXPECT_EQ(session.gt_points()[1].name, "B");
  auto run = (*s)->RunPipeline(0);
  ASSERT_TRUE(run.ok()) << run.status().ToString();
  ASSERT_TRUE((*run)->evaluation.has_value()) << (*run)->evaluation_error;
  EXPECT_LT((*run)->evaluation->ate.translation_m.rmse, 0.3);
  ASSERT_TRUE((*run)->evaluation->gt_points.has_value());
  EXPECT_EQ((*run)->evaluation->gt_points->points.size(), 2u);
}

TEST(SessionLsmap, TheProjectsOwnMaskAndPointsWin) {
  testing::TempDir dir;
  const std::string file = WriteProject(dir, "ground_truth_points: {every: 2}\n");
  OccupancyGrid mask = EmptyMask(*SharedMap().Grid(kLocalizationGrid));
  mask.Set(3, 3, OccupancyGrid::kOccupied);
  ASSERT_TRUE(WriteMask(dir.File(kMaskFile), mask).ok());
  auto s = OpenFile(file);
  ASSERT_TRUE(s.ok()) << s.status().ToString();
  EXPECT_FALSE((*s)->info().mask_from_map);
  EXPECT_EQ((*s)->info().masked_cells, 1u);
  EXPECT_FALSE((*s)->info().gt_points_from_map);
  EXPECT_EQ((*s)->gt_points().size(), 3u);  // 0, 2, 4 s
  EXPECT_EQ((*s)->gt_points()[0].name, "P1");
}

TEST(SessionLsmap, AMapServerMapHasNoHybridMap) {
  auto p = Project::Parse(ProjectText("  build: ground_truth\n"), "b/project.yaml", *testing::Registry());
  ASSERT_TRUE(p.ok());
  auto s = Session::Open(*p, testing::Registry());
  ASSERT_TRUE(s.ok());
  EXPECT_EQ((*s)->hybrid_map(), nullptr);
}

TEST(SessionLsmap, AMissingOrDamagedLsmapIsAnErrorNamingIt) {
  testing::TempDir dir;
  const std::string file = WriteProject(dir);
  ASSERT_TRUE(WriteFileAtomic(dir.File("map.lsmap"), "image: map.pgm\n").ok());
  auto s = OpenFile(file);
  ASSERT_FALSE(s.ok());
  EXPECT_NE(s.status().message().find("map.lsmap"), std::string::npos) << s.status().message();
  fs::remove(dir.File("map.lsmap"));
  s = OpenFile(file);
  ASSERT_FALSE(s.ok());
  EXPECT_EQ(s.status().code(), StatusCode::kNotFound);
}

// map.build: slam runs our LiDAR SLAM over the log's scans and odometry
// and builds the run map over its poses; the project's `slam` section is
// its parameters, checked like any section.
TEST(SessionLsmap, BuildSlamBuildsTheMapFromTheSlamPoses) {
  auto p = Project::Parse(ProjectText("  build: slam\n", "slam: {loop.min_score: 0.6}\n"), "s/project.yaml",
                          *testing::Registry());
  ASSERT_TRUE(p.ok()) << p.status().ToString();
  EXPECT_DOUBLE_EQ(p->slam.loop.min_score, 0.6);
  auto s = Session::Open(*p, testing::Registry());
  ASSERT_TRUE(s.ok()) << s.status().ToString();
  EXPECT_EQ((*s)->info().map_source, "built by SLAM");
  ASSERT_NE((*s)->map(), nullptr);
  // The corridor's walls are in the map: about as many occupied cells as
  // the map from the true poses has.
  auto gt = Project::Parse(ProjectText("  build: ground_truth\n"), "g/project.yaml", *testing::Registry());
  ASSERT_TRUE(gt.ok());
  auto g = Session::Open(*gt, testing::Registry());
  ASSERT_TRUE(g.ok());
  const auto occupied = [](const OccupancyGrid& m) {
    std::size_t n = 0;
    for (int y = 0; y < m.height(); ++y) {
      for (int x = 0; x < m.width(); ++x) n += m.At(x, y) == OccupancyGrid::kOccupied;
    }
    return n;
  };
  const double ratio = static_cast<double>(occupied(*(*s)->map())) / static_cast<double>(occupied(*(*g)->map()));
  EXPECT_GT(ratio, 0.7);
  EXPECT_LT(ratio, 1.4);

  auto bad_key =
      Project::Parse(ProjectText("  build: slam\n", "slam: {loops: 3}\n"), "s/project.yaml", *testing::Registry());
  ASSERT_FALSE(bad_key.ok());
  EXPECT_NE(bad_key.status().message().find("loops"), std::string::npos) << bad_key.status().message();
  auto bad = Project::Parse(ProjectText("  build: slammer\n"), "s/project.yaml", *testing::Registry());
  ASSERT_FALSE(bad.ok());
  EXPECT_NE(bad.status().message().find("ground_truth, slam or world"), std::string::npos) << bad.status().message();
}

// The edits a save writes into the .lsmap.
struct Edits {
  OccupancyGrid grid, mask;
  std::vector<GroundTruthPoint> gt;
};

Edits MakeEdits() {
  Edits e;
  e.grid = *SharedMap().Grid(kLocalizationGrid);
  for (int y = 20; y < 30; ++y) e.grid.Set(30, y, OccupancyGrid::kOccupied);
  e.mask = EmptyMask(e.grid);
  e.mask.Set(7, 7, OccupancyGrid::kOccupied);
  e.gt = SharedMap().annotations.gt_points;
  e.gt.pop_back();
  e.gt[0].name = "A2";
  return e;
}

Status SaveEdits(const std::string& file, const Edits& e) {
  LS_ASSIGN_OR_RETURN(Project p, Project::Load(file, *testing::Registry()));
  LS_ASSIGN_OR_RETURN(const HybridMap base, ReadLsmap(p.Resolve(p.map.file)));
  ProjectParts parts;
  parts.lsmap = {.path = p.Resolve(p.map.file), .base = &base, .grid = &e.grid, .mask = &e.mask, .gt_points = &e.gt};
  return SaveProjectWithParts(&p, file, parts);
}

TEST(SessionLsmap, ASaveWritesTheEditsIntoTheLsmapAndNoSideFiles) {
  testing::TempDir dir;
  const std::string file = WriteProject(dir);
  const auto project_text = ReadFileToString(file);
  const Edits e = MakeEdits();
  const Status saved = SaveEdits(file, e);
  ASSERT_TRUE(saved.ok()) << saved.ToString();
  EXPECT_EQ(*ReadFileToString(file), *project_text);  // no hash to update: the project file stays
  std::vector<std::string> names;
  for (const auto& entry : fs::directory_iterator(dir.path())) names.push_back(entry.path().filename().string());
  std::sort(names.begin(), names.end());
  EXPECT_EQ(names, (std::vector<std::string>{"map.lsmap", "project.yaml"}));
  auto s = OpenFile(file);
  ASSERT_TRUE(s.ok()) << s.status().ToString();
  EXPECT_TRUE(*(*s)->map() == e.grid);
  EXPECT_EQ((*s)->info().masked_cells, 1u);
  ASSERT_EQ((*s)->gt_points().size(), 1u);
  EXPECT_EQ((*s)->gt_points()[0].name, "A2");
  // The rest of the hybrid map is as it was.
  HybridMap expected = SharedMap();
  expected.grids[kLocalizationGrid] = e.grid;
  expected.annotations.mask = e.mask;
  expected.annotations.gt_points = e.gt;
  EXPECT_TRUE(testing::SameMap(*(*s)->hybrid_map(), expected));
  // A mask with no cell masked removes the map's mask.
  Edits cleared = e;
  cleared.mask = EmptyMask(e.grid);
  ASSERT_TRUE(SaveEdits(file, cleared).ok());
  auto read = ReadLsmap(dir.File("map.lsmap"));
  ASSERT_TRUE(read.ok());
  EXPECT_FALSE(read->annotations.mask.has_value());
}

// With map.file_sha256 in the project, every kill leaves a project that
// opens, on the old map or the new one (never the hash of one beside the other).
TEST(SessionLsmap, AKilledSaveOfAHashedLsmapLeavesAProjectThatOpens) {
  testing::TempDir dir;
  WriteProject(dir);
  const std::string file = dir.File("project.yaml");
  const auto sha = Sha256OfPath(dir.File("map.lsmap"));
  ASSERT_TRUE(sha.ok());
  ASSERT_TRUE(WriteFileAtomic(file, ProjectText("  file: map.lsmap\n  file_sha256: " + *sha + "\n")).ok());
  const auto original = ReadFileToString(dir.File("map.lsmap"));  // WriteLsmap stamps the time: keep the bytes
  ASSERT_TRUE(original.ok());
  const Edits e = MakeEdits();
  const OccupancyGrid& old_grid = *SharedMap().Grid(kLocalizationGrid);
  int killed = 0;
  for (long n = 1; n <= 6; ++n) {
    const bool was_killed = testing::KilledAfter(n, [&] {
      const Status st = SaveEdits(file, e);
      if (!st.ok()) std::fprintf(stderr, "save: %s\n", st.ToString().c_str());
      return st;
    });
    killed += was_killed ? 1 : 0;
    // Load checks the hash (VerifyParts), as Session::Open does.
    auto p = Project::Load(file, *testing::Registry());
    ASSERT_TRUE(p.ok()) << "killed after rename " << n << ": " << p.status().ToString();
    auto map = ReadLsmap(dir.File("map.lsmap"));
    ASSERT_TRUE(map.ok()) << map.status().ToString();
    const OccupancyGrid& grid = *map->Grid(kLocalizationGrid);
    EXPECT_TRUE(grid == old_grid || grid == e.grid) << "after rename " << n;
    // Back to the old version for the next kill.
    ASSERT_TRUE(WriteFileAtomic(dir.File("map.lsmap"), *original).ok());
    ASSERT_TRUE(WriteFileAtomic(file, ProjectText("  file: map.lsmap\n  file_sha256: " + *sha + "\n")).ok());
    if (!was_killed) break;
  }
  EXPECT_GE(killed, 3);  // unhash, map, hash
  ASSERT_TRUE(SaveEdits(file, e).ok());
  auto p = Project::Load(file, *testing::Registry());
  ASSERT_TRUE(p.ok()) << p.status().ToString();
  EXPECT_EQ(p->map.file_sha256, *Sha256OfPath(dir.File("map.lsmap")));
  EXPECT_NE(p->map.file_sha256, *sha);
}

}  // namespace
}  // namespace locstudio
