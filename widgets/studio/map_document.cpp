#include "widgets/studio/map_document.h"

#include <QUndoCommand>
#include <QUndoStack>

#include "engine/project/mask.h"

namespace locstudio {

namespace {

// Stores only the changed cells: (index, before, after), and the document
// revision it makes and the one it leaves.
class MapEditCommand : public QUndoCommand {
 public:
  MapEditCommand(MapDocument* doc, MapLayer layer, std::vector<CellChange> changes, bool applied, const QString& text)
      : QUndoCommand(text),
        doc_(doc),
        layer_(layer),
        changes_(std::move(changes)),
        skip_redo_(applied),
        revision_(doc->takeRevisionNumber()),
        before_(doc->revision()),
        before_text_(doc->revisionText()) {}
  void redo() override {
    doc_->setRevision(revision_, text().toStdString());
    if (skip_redo_) {
      skip_redo_ = false;
      return;
    }
    doc_->apply(layer_, changes_, true);
  }
  void undo() override {
    doc_->setRevision(before_, before_text_);
    doc_->apply(layer_, changes_, false);
  }

 private:
  MapDocument* doc_;
  MapLayer layer_;
  std::vector<CellChange> changes_;
  bool skip_redo_;
  int revision_;
  int before_;
  std::string before_text_;
};

}  // namespace

MapDocument::MapDocument(QObject* parent) : QObject(parent), undo_(new QUndoStack(this)) {}
MapDocument::~MapDocument() = default;

void MapDocument::reset(OccupancyGrid* map, OccupancyGrid* mask, std::string yaml_path, MapServerMetadata metadata) {
  undo_->clear();
  map_ = map;
  mask_ = mask;
  path_ = std::move(yaml_path);
  metadata_ = std::move(metadata);
  stroking_ = false;
  stroke_.clear();
  undo_->setClean();
  revision_ = last_revision_ = 0;
  revision_text_ = "as opened";
  touched();
}

bool MapDocument::isModified() const { return !undo_->isClean(); }

std::string MapDocument::revisionLabel() const {
  std::string label = revision_ == 0 ? "original" : "edit " + std::to_string(revision_);
  if (mask_ != nullptr && MaskedCellCount(*mask_) > 0) label += " + mask";
  return label;
}

void MapDocument::setRevision(int revision, std::string text) {
  revision_ = revision;
  revision_text_ = std::move(text);
}

void MapDocument::touched() {
  ++version_;
  emit changed();
}

void MapDocument::paint(MapLayer layer, const std::vector<int>& cells, std::int8_t value, const QString& text) {
  OccupancyGrid* g = grid(layer);
  if (g == nullptr) return;
  std::vector<CellChange> changes;
  auto& c = g->mutable_cells();
  for (int i : cells) {
    if (i < 0 || static_cast<std::size_t>(i) >= c.size() || c[static_cast<std::size_t>(i)] == value) continue;
    changes.push_back({i, c[static_cast<std::size_t>(i)], value});
  }
  if (changes.empty()) return;
  undo_->push(new MapEditCommand(this, layer, std::move(changes), false, text));
}

bool MapDocument::replaceAll(MapLayer layer, const OccupancyGrid& values, const QString& text) {
  OccupancyGrid* g = grid(layer);
  if (g == nullptr || g->width() != values.width() || g->height() != values.height()) return false;
  std::vector<CellChange> changes;
  const auto& c = g->cells();
  const auto& v = values.cells();
  for (std::size_t i = 0; i < c.size(); ++i) {
    if (c[i] != v[i]) changes.push_back({static_cast<int>(i), c[i], v[i]});
  }
  if (!changes.empty()) undo_->push(new MapEditCommand(this, layer, std::move(changes), false, text));
  return true;
}

void MapDocument::beginStroke(MapLayer layer) {
  OccupancyGrid* g = grid(layer);
  if (g == nullptr) return;
  stroking_ = true;
  stroke_layer_ = layer;
  stroke_.clear();
  stroke_slot_.assign(g->cells().size(), -1);
}

void MapDocument::strokeCells(const std::vector<int>& cells, std::int8_t value) {
  if (!stroking_) return;
  auto& c = grid(stroke_layer_)->mutable_cells();
  bool any = false;
  for (int i : cells) {
    const auto u = static_cast<std::size_t>(i);
    if (i < 0 || u >= c.size() || c[u] == value) continue;
    if (stroke_slot_[u] < 0) {
      stroke_slot_[u] = static_cast<int>(stroke_.size());
      stroke_.push_back({i, c[u], value});
    } else {
      stroke_[static_cast<std::size_t>(stroke_slot_[u])].after = value;
    }
    c[u] = value;
    any = true;
  }
  if (any) touched();
}

void MapDocument::endStroke(const QString& text) {
  if (!stroking_) return;
  stroking_ = false;
  stroke_slot_.clear();
  stroke_slot_.shrink_to_fit();
  std::erase_if(stroke_, [](const CellChange& ch) { return ch.before == ch.after; });
  if (stroke_.empty()) return;
  undo_->push(new MapEditCommand(this, stroke_layer_, std::move(stroke_), true, text));
  stroke_ = {};
}

void MapDocument::apply(MapLayer layer, const std::vector<CellChange>& changes, bool forward) {
  OccupancyGrid* g = grid(layer);
  if (g == nullptr) return;
  auto& c = g->mutable_cells();
  for (const CellChange& ch : changes) c[static_cast<std::size_t>(ch.index)] = forward ? ch.after : ch.before;
  touched();
}

Status MapDocument::save(const std::string& yaml_path) {
  if (map_ == nullptr) return InvalidArgument("no map is open");
  const std::string target = yaml_path.empty() ? path_ : yaml_path;
  if (target.empty()) return InvalidArgument("the map has no file name; use Save Map As");
  LS_RETURN_IF_ERROR(WriteMapServerMap(target, *map_, metadata_));
  markSaved(target);
  return Status::Ok();
}

void MapDocument::markSaved(const std::string& yaml_path) {
  path_ = yaml_path;
  undo_->setClean();
}

}  // namespace locstudio
