#include "widgets/studio/layers_panel.h"

#include <QAction>
#include <QButtonGroup>
#include <QCheckBox>
#include <QComboBox>
#include <QGridLayout>
#include <QGroupBox>
#include <QHBoxLayout>
#include <QIcon>
#include <QLabel>
#include <QMenu>
#include <QSpinBox>
#include <QToolButton>
#include <QUndoStack>
#include <QVBoxLayout>

namespace locstudio {

LayersPanel::LayersPanel(QWidget* parent)
    : QWidget(parent),
      tools_(new QButtonGroup(this)),
      value_(new QComboBox(this)),
      size_(new QSpinBox(this)),
      undo_box_(new QWidget(this)) {
  auto* layout = new QVBoxLayout(this);
  layout->setContentsMargins(4, 4, 4, 4);
  auto* layers = new QGroupBox(tr("Layers"), this);
  auto* lg = new QGridLayout(layers);
  lg->setVerticalSpacing(1);
  const std::pair<const char*, bool LayerFlags::*> kLayers[] = {{"grid", &LayerFlags::grid},
                                                                {"ground truth", &LayerFlags::ground_truth},
                                                                {"trajectories", &LayerFlags::trajectories},
                                                                {"particles", &LayerFlags::particles},
                                                                {"scan", &LayerFlags::scan},
                                                                {"keyframes", &LayerFlags::keyframes},
                                                                {"GT points", &LayerFlags::gt_points},
                                                                {"people", &LayerFlags::people},
                                                                {"OctoMap (3-D)", &LayerFlags::voxels}};
  int i = 0;
  for (const auto& [name, member] : kLayers) {
    auto* cb = new QCheckBox(tr(name), layers);
    cb->setChecked(layers_.*member);
    connect(cb, &QCheckBox::toggled, this, [this, m = member](bool on) {
      layers_.*m = on;
      emit layersChanged();
    });
    lg->addWidget(cb, i / 2, i % 2);
    ++i;
  }
  // The analysis layers in the free slot beside the last one, as a menu of
  // checkable entries no taller than a tick box (the panel keeps its rows).
  auto* analysis = new QToolButton(layers);
  analysis->setText(tr("analysis"));
  analysis->setToolTip(
      tr("Error heat map of the first shown run; cells the log's scans contradict "
         "(appeared magenta, vanished teal)"));
  analysis->setPopupMode(QToolButton::InstantPopup);
  analysis->setAutoRaise(true);
  analysis->setMaximumHeight(QCheckBox(tr("grid")).sizeHint().height());
  auto* menu = new QMenu(analysis);
  const std::pair<const char*, bool LayerFlags::*> kAnalysis[] = {{"error heat map", &LayerFlags::error_map},
                                                                  {"map changes", &LayerFlags::map_changes}};
  for (const auto& [name, member] : kAnalysis) {
    QAction* a = menu->addAction(tr(name));
    a->setCheckable(true);
    a->setChecked(layers_.*member);
    connect(a, &QAction::toggled, this, [this, analysis, m = member](bool on) {
      layers_.*m = on;
      analysis->setText(layers_.error_map || layers_.map_changes ? tr("analysis ✓") : tr("analysis"));
      emit layersChanged();
    });
  }
  analysis->setMenu(menu);
  lg->addWidget(analysis, i / 2, i % 2, Qt::AlignLeft);
  layout->addWidget(layers);

  auto* tools = new QGroupBox(tr("Tools"), this);
  auto* tg = new QGridLayout(tools);
  // Icons: resources/icons, compiled in as Qt resources (:/icons/...).
  struct ToolEntry {
    const char* name;
    const char* icon;
    MapView::Tool tool;
  };
  const ToolEntry kTools[] = {{"Pan", ":/icons/pan.svg", MapView::Tool::kPan},
                              {"Brush", ":/icons/brush.svg", MapView::Tool::kBrush},
                              {"Line", ":/icons/line.svg", MapView::Tool::kLine},
                              {"Rect", ":/icons/rect.svg", MapView::Tool::kRect},
                              {"GT point", ":/icons/gt_point.svg", MapView::Tool::kPlaceGtPoint}};
  i = 0;
  for (const auto& [name, icon, tool] : kTools) {
    auto* b = new QToolButton(tools);
    b->setText(tr(name));
    b->setIcon(QIcon(QString::fromLatin1(icon)));
    b->setCheckable(true);
    b->setToolButtonStyle(Qt::ToolButtonTextBesideIcon);
    b->setSizePolicy(QSizePolicy::Expanding, QSizePolicy::Fixed);
    tools_->addButton(b, static_cast<int>(tool));
    tg->addWidget(b, i / 3, i % 3);
    ++i;
  }
  tools_->button(static_cast<int>(MapView::Tool::kPan))->setChecked(true);
  value_->addItems({tr("occupied"), tr("free"), tr("unknown (erase)"), tr("mask: ignore"), tr("mask: clear")});
  size_->setRange(0, 50);
  size_->setValue(1);
  size_->setSuffix(tr(" cells"));
  size_->setToolTip(tr("Brush and line radius"));
  tg->addWidget(new QLabel(tr("Paint:"), tools), 2, 0);
  tg->addWidget(value_, 2, 1, 1, 2);
  tg->addWidget(new QLabel(tr("Radius:"), tools), 3, 0);
  tg->addWidget(size_, 3, 1, 1, 2);
  tg->addWidget(undo_box_, 4, 0, 1, 3);
  layout->addWidget(tools);
  layout->addStretch();
  connect(tools_, &QButtonGroup::idClicked, this, &LayersPanel::toolChanged);
  connect(value_, &QComboBox::currentIndexChanged, this, &LayersPanel::toolChanged);
  connect(size_, &QSpinBox::valueChanged, this, &LayersPanel::toolChanged);
}

void LayersPanel::setUndoStack(QUndoStack* stack) {
  auto* h = new QHBoxLayout(undo_box_);
  h->setContentsMargins(0, 0, 0, 0);
  // No shortcuts here: Ctrl+Z / Ctrl+Shift+Z belong to the window's Edit
  // menu (a second action with the same shortcut would make both ambiguous).
  QAction* undo_action = stack->createUndoAction(undo_box_, tr("Undo"));
  QAction* redo_action = stack->createRedoAction(undo_box_, tr("Redo"));
  undo_action->setShortcut({});
  redo_action->setShortcut({});
  auto* undo = new QToolButton(undo_box_);
  undo->setDefaultAction(undo_action);
  auto* redo = new QToolButton(undo_box_);
  redo->setDefaultAction(redo_action);
  for (QToolButton* b : {undo, redo}) {
    b->setToolButtonStyle(Qt::ToolButtonTextOnly);
    b->setSizePolicy(QSizePolicy::Expanding, QSizePolicy::Fixed);
    h->addWidget(b);
  }
}

MapView::Tool LayersPanel::tool() const { return static_cast<MapView::Tool>(tools_->checkedId()); }

void LayersPanel::setTool(MapView::Tool tool) {
  if (auto* b = tools_->button(static_cast<int>(tool))) b->setChecked(true);
  emit toolChanged();
}

MapLayer LayersPanel::paintLayer() const { return value_->currentIndex() >= 3 ? MapLayer::kMask : MapLayer::kMap; }

std::int8_t LayersPanel::paintValue() const {
  switch (value_->currentIndex()) {
    case 0: return OccupancyGrid::kOccupied;
    case 1: return OccupancyGrid::kFree;
    case 2: return OccupancyGrid::kUnknown;
    case 3: return OccupancyGrid::kOccupied;
    default: return OccupancyGrid::kFree;
  }
}

int LayersPanel::brushRadius() const { return size_->value(); }

}  // namespace locstudio
