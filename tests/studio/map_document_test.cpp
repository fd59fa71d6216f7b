// MapDocument + map tools: edits store only changed cells, undo/redo restore
// them exactly, strokes are one command, save round-trips through the
// map_server files.

#include <gtest/gtest.h>

#include <QUndoStack>

#include "engine/io/map_server.h"
#include "tests/testing/test_data.h"
#include "widgets/studio/map_document.h"
#include "widgets/studio/map_tools.h"

namespace locstudio {
namespace {

OccupancyGrid FreeGrid() { return OccupancyGrid(20, 10, 0.1, Pose2(1.0, -2.0, 0.0), OccupancyGrid::kFree); }

TEST(MapTools, BrushOfRadiusOneIsAPlusShape) {
  const OccupancyGrid g = FreeGrid();
  const auto cells = BrushCells(g, {5, 5}, 1);
  EXPECT_EQ(cells, (std::vector<int>{4 * 20 + 5, 5 * 20 + 4, 5 * 20 + 5, 5 * 20 + 6, 6 * 20 + 5}));
}

TEST(MapTools, LineCoversBothEndsAndClipsAtTheBorder) {
  const OccupancyGrid g = FreeGrid();
  const auto cells = LineCells(g, {0, 0}, {19, 0}, 0);
  ASSERT_EQ(cells.size(), 20u);
  EXPECT_EQ(cells.front(), 0);
  EXPECT_EQ(cells.back(), 19);
  EXPECT_EQ(BrushCells(g, {0, 0}, 1).size(), 3u);  // the plus clipped to the corner
}

TEST(MapTools, RectIsFilledAndOrderIndependent) {
  const OccupancyGrid g = FreeGrid();
  EXPECT_EQ(RectCells(g, {2, 1}, {4, 3}).size(), 9u);
  EXPECT_EQ(RectCells(g, {4, 3}, {2, 1}), RectCells(g, {2, 1}, {4, 3}));
}

TEST(MapTools, ClampedCellUsesTheOrigin) {
  const OccupancyGrid g = FreeGrid();
  EXPECT_EQ(ClampedCell(g, {1.05, -1.95}), Eigen::Vector2i(0, 0));
  EXPECT_EQ(ClampedCell(g, {1.25, -1.85}), Eigen::Vector2i(2, 1));
  EXPECT_EQ(ClampedCell(g, {100.0, -100.0}), Eigen::Vector2i(19, 0));
}

TEST(MapDocument, PaintStoresOnlyChangedCellsAndUndoRedoRestoresThem) {
  OccupancyGrid map = FreeGrid(), mask = FreeGrid();
  map.Set(3, 3, OccupancyGrid::kOccupied);
  const OccupancyGrid before = map;
  MapDocument doc;
  doc.reset(&map, &mask, "", {});
  const auto v0 = doc.version();
  doc.paint(MapLayer::kMap, RectCells(map, {2, 2}, {4, 4}), OccupancyGrid::kOccupied, "rect");
  EXPECT_GT(doc.version(), v0);
  EXPECT_EQ(doc.undoStack()->count(), 1);
  EXPECT_EQ(map.At(2, 2), OccupancyGrid::kOccupied);
  EXPECT_TRUE(doc.isModified());
  doc.paint(MapLayer::kMap, RectCells(map, {2, 2}, {4, 4}), OccupancyGrid::kOccupied, "same again");
  EXPECT_EQ(doc.undoStack()->count(), 1) << "an edit that changes nothing is not pushed";
  const OccupancyGrid after = map;
  doc.undoStack()->undo();
  EXPECT_EQ(map, before);
  EXPECT_FALSE(doc.isModified());
  doc.undoStack()->redo();
  EXPECT_EQ(map, after);
  EXPECT_EQ(map.origin().x(), 1.0);
  EXPECT_EQ(map.resolution(), 0.1);
}

TEST(MapDocument, StrokeIsOneCommandAndMaskEditsLeaveTheMap) {
  OccupancyGrid map = FreeGrid(), mask = FreeGrid();
  MapDocument doc;
  doc.reset(&map, &mask, "", {});
  doc.beginStroke(MapLayer::kMask);
  doc.strokeCells(BrushCells(mask, {5, 5}, 1), OccupancyGrid::kOccupied);
  doc.strokeCells(LineCells(mask, {5, 5}, {10, 5}, 1), OccupancyGrid::kOccupied);
  doc.endStroke("mask");
  EXPECT_EQ(doc.undoStack()->count(), 1);
  EXPECT_EQ(mask.At(10, 5), OccupancyGrid::kOccupied);
  EXPECT_EQ(map, FreeGrid());
  doc.undoStack()->undo();
  EXPECT_EQ(mask, FreeGrid());
}

TEST(MapDocument, SaveWritesMapServerFilesThatReadBackEqual) {
  OccupancyGrid map = FreeGrid(), mask = FreeGrid();
  MapDocument doc;
  const testing::TempDir tmp;
  const std::string path = tmp.File("map.yaml");
  doc.reset(&map, &mask, path, {});
  doc.paint(MapLayer::kMap, LineCells(map, {1, 1}, {15, 8}, 0), OccupancyGrid::kOccupied, "wall");
  doc.paint(MapLayer::kMap, BrushCells(map, {10, 2}, 2), OccupancyGrid::kUnknown, "erase");
  ASSERT_TRUE(doc.save().ok());
  EXPECT_FALSE(doc.isModified());
  auto back = ReadMapServerMap(path);
  ASSERT_TRUE(back.ok()) << back.status().message();
  EXPECT_EQ(*back, map);
}

TEST(MapDocument, SaveWithoutAPathIsAClearError) {
  OccupancyGrid map = FreeGrid(), mask = FreeGrid();
  MapDocument doc;
  doc.reset(&map, &mask, "", {});
  const Status s = doc.save();
  EXPECT_FALSE(s.ok());
  EXPECT_NE(s.message().find("Save Map As"), std::string::npos);
}

TEST(MapDocument, EachEditGetsANewRevisionNumberAndUndoGoesBackToTheOneBefore) {
  OccupancyGrid map = FreeGrid();
  OccupancyGrid mask(20, 10, 0.1, Pose2(1.0, -2.0, 0.0), OccupancyGrid::kFree);
  MapDocument doc;
  doc.reset(&map, &mask, "", {});
  EXPECT_EQ(doc.revisionLabel(), "original");
  doc.paint(MapLayer::kMap, {3, 4}, OccupancyGrid::kOccupied, "wall");
  EXPECT_EQ(doc.revisionLabel(), "edit 1");
  EXPECT_EQ(doc.revisionText(), "wall");
  doc.paint(MapLayer::kMask, {7}, OccupancyGrid::kOccupied, "mask");
  EXPECT_EQ(doc.revisionLabel(), "edit 2 + mask");
  doc.undoStack()->undo();
  EXPECT_EQ(doc.revisionLabel(), "edit 1") << "the mask edit undone: the map of edit 1, no mask";
  // A stroke made after the undo is another map than edit 2 was: a new number.
  doc.beginStroke(MapLayer::kMap);
  doc.strokeCells({9}, OccupancyGrid::kOccupied);
  EXPECT_EQ(doc.revisionLabel(), "edit 1") << "mid-stroke: no edit yet";
  doc.endStroke("stroke");
  EXPECT_EQ(doc.revisionLabel(), "edit 3");
  doc.undoStack()->undo();
  doc.undoStack()->undo();
  EXPECT_EQ(doc.revisionLabel(), "original");
  doc.undoStack()->redo();
  EXPECT_EQ(doc.revisionLabel(), "edit 1");
}

}  // namespace
}  // namespace locstudio
