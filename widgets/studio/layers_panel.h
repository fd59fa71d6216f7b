#pragma once
// LayersPanel: which layers the map view draws, and the editing tools
// (pan, brush, line, rectangle, place GT point) with the value they paint
// (occupied, free, unknown = erase, or the ignore-for-localization mask)
// and the brush size. Undo/redo buttons act on the map's QUndoStack.

#include <QWidget>

#include "widgets/studio/map_view.h"
#include "widgets/studio/scene_composer.h"

class QButtonGroup;
class QComboBox;
class QSpinBox;
class QUndoStack;

namespace locstudio {

class LayersPanel : public QWidget {
  Q_OBJECT

 public:
  explicit LayersPanel(QWidget* parent = nullptr);

  LayerFlags layers() const { return layers_; }
  MapView::Tool tool() const;
  void setTool(MapView::Tool tool);
  MapLayer paintLayer() const;
  std::int8_t paintValue() const;
  int brushRadius() const;
  void setUndoStack(QUndoStack* stack);

 signals:
  void layersChanged();
  void toolChanged();

 private:
  LayerFlags layers_;
  QButtonGroup* tools_;
  QComboBox* value_;
  QSpinBox* size_;
  QWidget* undo_box_;
};

}  // namespace locstudio
