#pragma once
// MapDocument: the editable map of the open workspace and its mask (both
// borrowed from the Workspace), with undo/redo on a QUndoStack. Edits store
// only the cells they changed; origin and resolution are never edited.
// Every change bumps version() (RenderScene::grid_version) and emits
// changed(). Saving writes the map_server YAML + PGM atomically.
// Each map or mask edit gets the next number when it is made ("edit 3");
// revision() is the number of the latest edit in effect (0: the map and
// mask as opened), so undo goes back to the number before and an edit made
// after an undo gets a new number, never one already shown.

#include <cstdint>
#include <string>
#include <vector>

#include <QObject>

#include "engine/core/status.h"
#include "engine/io/map_server.h"
#include "maps/occupancy_grid.h"

class QUndoStack;

namespace locstudio {

struct CellChange {
  int index = 0;
  std::int8_t before = 0;
  std::int8_t after = 0;
};

enum class MapLayer { kMap, kMask };

class MapDocument : public QObject {
  Q_OBJECT

 public:
  explicit MapDocument(QObject* parent = nullptr);
  ~MapDocument() override;

  void reset(OccupancyGrid* map, OccupancyGrid* mask, std::string yaml_path, MapServerMetadata metadata);
  bool isOpen() const { return map_ != nullptr; }
  const OccupancyGrid* map() const { return map_; }
  const OccupancyGrid* mask() const { return mask_; }
  OccupancyGrid* grid(MapLayer layer) const { return layer == MapLayer::kMap ? map_ : mask_; }
  QUndoStack* undoStack() const { return undo_; }
  std::uint64_t version() const { return version_; }
  bool isModified() const;
  const std::string& path() const { return path_; }
  int revision() const { return revision_; }
  // "original", "edit 3", "edit 3 + mask" (the mask masks some cells).
  std::string revisionLabel() const;
  // The edit's text ("paint wall"), or "as opened" for revision 0.
  std::string revisionText() const { return revision_text_; }

  // One undoable edit: sets `cells` of `layer` to `value` (unchanged cells
  // are not stored; nothing is pushed when no cell changes).
  void paint(MapLayer layer, const std::vector<int>& cells, std::int8_t value, const QString& text);
  // One undoable edit that makes `layer` equal to `values` (same size).
  bool replaceAll(MapLayer layer, const OccupancyGrid& values, const QString& text);
  // A stroke (brush drag): cells change at once, one command on endStroke.
  void beginStroke(MapLayer layer);
  void strokeCells(const std::vector<int>& cells, std::int8_t value);
  void endStroke(const QString& text);

  // Used by the undo command.
  void apply(MapLayer layer, const std::vector<CellChange>& changes, bool forward);
  int takeRevisionNumber() { return ++last_revision_; }
  void setRevision(int revision, std::string text);

  // Writes to path() (or `yaml_path` when given, which becomes path()).
  Status save(const std::string& yaml_path = {});
  // The map was saved to `yaml_path` by someone else (a project save): it
  // becomes path() and the document is clean.
  void markSaved(const std::string& yaml_path);

 signals:
  void changed();

 private:
  void touched();
  OccupancyGrid* map_ = nullptr;
  OccupancyGrid* mask_ = nullptr;
  std::string path_;
  MapServerMetadata metadata_;
  QUndoStack* undo_;
  std::uint64_t version_ = 1;
  int revision_ = 0;
  int last_revision_ = 0;
  std::string revision_text_ = "as opened";
  bool stroking_ = false;
  MapLayer stroke_layer_ = MapLayer::kMap;
  std::vector<CellChange> stroke_;
  std::vector<int> stroke_slot_;  // index into stroke_ per cell, -1 = untouched
};

}  // namespace locstudio
