// StudioWindow's dock proportions, View > Reset layout and the empty-state
// hint over the map view.

#include <algorithm>
#include <cmath>

#include <QDockWidget>
#include <QEvent>
#include <QAction>
#include <QResizeEvent>
#include <QSettings>
#include <QTimer>
#include <QVBoxLayout>

#include "app/gui/empty_state_hint.h"
#include "app/gui/studio_window.h"
#include "widgets/studio/layers_panel.h"
#include "widgets/studio/map_view.h"

namespace locstudio {
namespace {

// The default arrangement's widths (pixels at 1280 x 800); the bottom
// docks' height is StudioWindow::kDefaultBottomShare of the window's.
constexpr int kParametersWidth = 400;
constexpr int kLayersWidth = 210;
constexpr int kRunsWidth = 760;  // the runs table is wide: its Δ columns in view
constexpr int kPlotsWidth = 520;

bool Docked(const QDockWidget* d) { return d && d->isVisible() && !d->isFloating(); }

}  // namespace

void StudioWindow::applyDockProportions() {
  if (QDockWidget* params = dock(tr("Parameters")); params && !params->isFloating())
    resizeDocks({params}, {kParametersWidth}, Qt::Horizontal);
  if (QDockWidget* layers = dock(tr("Layers")); layers && !layers->isFloating()) {
    resizeDocks({layers}, {kLayersWidth}, Qt::Horizontal);
    // All of it (and the title bar, ~30 px) in view at the default size; it
    // scrolls only in a short window.
    resizeDocks({layers}, {layers_->sizeHint().height() + 30}, Qt::Vertical);
  }
  QDockWidget* runs = dock(tr("Runs"));
  QDockWidget* plots = dock(tr("Plots"));
  if (Docked(runs) && Docked(plots)) resizeDocks({runs, plots}, {kRunsWidth, kPlotsWidth}, Qt::Horizontal);
  applyBottomShare();
}

// The dock whose height is the bottom docks' share: the plots (not tabbed,
// so its height is the height resizeDocks sets), else the runs table.
QDockWidget* StudioWindow::bottomReference() const {
  for (const char* name : {"Plots", "Runs"}) {
    QDockWidget* d = dock(tr(name));
    if (Docked(d) && dockWidgetArea(d) == Qt::BottomDockWidgetArea) return d;
  }
  return nullptr;
}

// QMainWindow gives a window's growth to the central widget alone, so a
// shrink and a grow left the bottom docks at their shrunk height (and the
// plots' axis labels elided): the bottom docks are set back to their share
// of the window's height on every resize.
void StudioWindow::applyBottomShare() {
  QDockWidget* ref = bottomReference();
  if (!ref) return;
  const int h = static_cast<int>(std::lround(bottom_share_ * height()));
  resizeDocks({ref}, {std::max(h, ref->minimumSizeHint().height())}, Qt::Vertical);
}

void StudioWindow::resizeEvent(QResizeEvent* event) {
  QMainWindow::resizeEvent(event);
  // After the layout has taken the new size (it does once this event is done).
  QTimer::singleShot(0, this, &StudioWindow::applyBottomShare);
}

bool StudioWindow::event(QEvent* event) {
  const bool handled = QMainWindow::event(event);
  // The end of a separator drag (QMainWindow handles those mouse events
  // itself): the height the user gave the bottom docks becomes their share.
  if (event->type() == QEvent::MouseButtonRelease && height() > 0) {
    if (QDockWidget* ref = bottomReference()) bottom_share_ = static_cast<double>(ref->height()) / height();
  }
  return handled;
}

void StudioWindow::resetLayout() {
  restoreState(default_layout_);
  for (QDockWidget* d : findChildren<QDockWidget*>()) {
    if (d->isFloating()) d->setFloating(false);
  }
  dock(tr("Parameters"))->raise();
  dock(tr("Runs"))->raise();
  bottom_share_ = kDefaultBottomShare;
  applyDockProportions();
}

void StudioWindow::buildEmptyState() {
  empty_state_ = new EmptyStateHint(map_);
  auto* layout = new QVBoxLayout(map_);
  layout->addWidget(empty_state_, 0, Qt::AlignCenter);
  empty_state_->setRecent(QSettings().value("recentProjects").toStringList());
  // The File menu's own actions (their shortcuts are the ones the hint names).
  QAction* open = findChild<QAction*>("open_project");
  QAction* create = findChild<QAction*>("new_project");
  connect(empty_state_, &EmptyStateHint::openRequested, open, &QAction::trigger);
  connect(empty_state_, &EmptyStateHint::newRequested, create, &QAction::trigger);
  connect(empty_state_, &EmptyStateHint::recentRequested, this, &StudioWindow::openProject);
  connect(this, &StudioWindow::projectOpened, empty_state_, [this] { empty_state_->setVisible(!hasProject()); });
}

QWidget* StudioWindow::emptyStateHint() const { return empty_state_; }

}  // namespace locstudio
