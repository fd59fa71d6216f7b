// The main window's layout under Xvfb, on a copy of the dynamic-corridor
// project: the parameter panel's ranges and reset buttons in view at the
// default dock width.

#include <gtest/gtest.h>

#include <filesystem>

#include <QAction>
#include <QApplication>
#include <QChartView>
#include <QDockWidget>
#include <QGraphicsTextItem>
#include <QLabel>
#include <QMenu>
#include <QMenuBar>
#include <QMessageBox>
#include <QMouseEvent>
#include <QProcess>
#include <QPushButton>
#include <QScrollArea>
#include <QScrollBar>
#include <QSettings>
#include <QTabWidget>
#include <QTableWidget>
#include <QTest>
#include <QTextBrowser>
#include <QToolButton>

#include "app/gui/studio_window.h"
#include "tests/studio/event_loop_watch.h"
#include "tests/testing/test_data.h"
#include "widgets/studio/map_view.h"
#include "widgets/studio/parameter_panel.h"
#include "widgets/studio/plots_panel.h"
#include "widgets/studio/run_manager.h"
#include "widgets/studio/workspace.h"

namespace locstudio {
namespace {

namespace fs = std::filesystem;

bool Opened(StudioWindow* w, const std::function<void()>& open) {
  bool done = false;
  auto c = QObject::connect(w, &StudioWindow::projectOpened, [&](bool, const QString&) { done = true; });
  open();
  const bool ok = testing::WaitUntil([&] { return done; }) && w->hasProject() &&
                  testing::WaitUntil([&] { return !w->runManager()->isBusy(); }, 120000);
  QObject::disconnect(c);
  QTest::qWait(100);
  return ok;
}

class StudioLayoutTest : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    tmp_ = new testing::TempDir;
    fs::copy(fs::path(LOCSTUDIO_TEST_SOURCE_DIR) / "projects/dynamic-corridor", tmp_->path() / "dynamic-corridor");
    window_ = new StudioWindow(QString::fromStdString(tmp_->File("recovery")));
    window_->show();
    (void)QTest::qWaitForWindowExposed(window_);
    QTest::qWait(300);
  }
  static void TearDownTestSuite() {
    delete window_;
    delete tmp_;
  }
  static QString ProjectPath() { return QString::fromStdString(tmp_->File("dynamic-corridor")); }
  static void Open() {
    if (window_->hasProject()) return;
    ASSERT_TRUE(Opened(window_, [] { window_->openProject(ProjectPath()); })) << window_->lastError().toStdString();
  }
  static void ResizeTo(int w, int h) {
    window_->resize(w, h);
    QTest::qWait(300);
  }
  static QDockWidget* Dock(const char* name) { return window_->dock(name); }

  static testing::TempDir* tmp_;
  static StudioWindow* window_;
};

testing::TempDir* StudioLayoutTest::tmp_ = nullptr;
StudioWindow* StudioLayoutTest::window_ = nullptr;

// Every reset button and range label of the first screen lies inside the
// scroll area's viewport, and no horizontal scroll bar shows.
void ExpectColumnsInView(ParameterPanel* panel) {
  auto* scroll = panel->findChild<QScrollArea*>();
  ASSERT_NE(scroll, nullptr);
  EXPECT_FALSE(scroll->horizontalScrollBar()->isVisible()) << "panel width " << panel->width();
  QWidget* viewport = scroll->viewport();
  int resets = 0;
  for (QToolButton* b : scroll->widget()->findChildren<QToolButton*>()) {
    if (b->text() != QString::fromUtf8("↺") || !b->isVisible()) continue;
    const QRect r(b->mapTo(viewport, QPoint(0, 0)), b->size());
    if (r.top() > viewport->height()) continue;  // below the first screen
    ++resets;
    EXPECT_LE(r.right(), viewport->width()) << "reset button cut off at panel width " << panel->width();
  }
  EXPECT_GT(resets, 5);
  int ranges = 0;
  for (QLabel* l : scroll->widget()->findChildren<QLabel*>()) {
    if (!l->isVisible() || !l->text().startsWith('[')) continue;
    const QRect r(l->mapTo(viewport, QPoint(0, 0)), l->size());
    if (r.top() > viewport->height()) continue;
    ++ranges;
    EXPECT_LE(r.left() + l->fontMetrics().horizontalAdvance(l->text()), viewport->width())
        << l->text().toStdString() << " cut off";
  }
  EXPECT_GT(ranges, 5);
}

TEST_F(StudioLayoutTest, ParameterRangesAndResetButtonsAreInViewAtTheDefaultDockWidth) {
  Open();
  ResizeTo(1280, 800);
  Dock("Parameters")->raise();
  QTest::qWait(200);
  ExpectColumnsInView(window_->parameterPanel());
  // The panel alone at the default dock width, 400 px, on the project's pipelines.
  ParameterPanel panel;
  panel.setPipelines(window_->workspace()->session->shared_registry(), window_->workspace()->pipelines());
  panel.resize(400, 700);
  panel.show();
  (void)QTest::qWaitForWindowExposed(&panel);
  QTest::qWait(200);
  ExpectColumnsInView(&panel);
}

}  // namespace
}  // namespace locstudio
