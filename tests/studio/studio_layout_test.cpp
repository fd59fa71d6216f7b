// The main window's layout under Xvfb, on a copy of the dynamic-corridor
// project: the bottom docks' height across a window resize and a separator
// drag, View > Reset layout, the Help menu (shortcuts read from the menus,
// the README's studio section, About with the batch tool's version), the
// empty-state hint, and the parameter panel's ranges and reset buttons in
// view at the default dock width.

#include <gtest/gtest.h>

#include <filesystem>
#include <utility>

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
#include "tests/studio/corridor_project.h"
#include "tests/studio/event_loop_watch.h"
#include "tests/studio/open_project.h"
#include "tests/testing/test_data.h"
#include "widgets/studio/map_view.h"
#include "widgets/studio/parameter_panel.h"
#include "widgets/studio/plots_panel.h"
#include "widgets/studio/run_manager.h"
#include "widgets/studio/workspace.h"

namespace locstudio {
namespace {

namespace fs = std::filesystem;

// The texts QtCharts elided ("..." or "…") in the plots dock's current chart.
int ElidedChartTexts(PlotsPanel* plots) {
  auto* view = plots->tabs()->currentWidget()->findChild<QChartView*>();
  if (!view) view = qobject_cast<QChartView*>(plots->tabs()->currentWidget());
  if (!view || !view->scene()) return -1;
  int elided = 0;
  for (QGraphicsItem* item : view->scene()->items()) {
    auto* t = dynamic_cast<QGraphicsTextItem*>(item);
    if (!t || !t->isVisible()) continue;
    const QString text = t->toPlainText();
    if (text.contains(QChar(0x2026)) || text.contains("...")) ++elided;
  }
  return elided;
}

bool Opened(StudioWindow* w, const std::function<void()>& open) {
  const bool ok =
      testing::OpenAndWait(w, open, 60000).finished && w->hasProject() && testing::WaitForRuns(w, 0, 120000);
  QTest::qWait(100);
  return ok;
}

QAction* Action(StudioWindow* w, const char* name) { return w->findChild<QAction*>(name); }

class StudioLayoutTest : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    tmp_ = new testing::TempDir;
    ASSERT_TRUE(testing::CopyCorridorProject(tmp_->path() / "dynamic-corridor", 30));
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
  // Resizes and waits until the window has the size and the docks have
  // settled (the bottom share is set back from a zero-time timer after the
  // resize event, which a loaded machine delivers late).
  static void ResizeTo(int w, int h) {
    window_->resize(w, h);
    (void)QTest::qWaitFor([&] { return window_->width() == w && window_->height() == h; }, 5000);
    QTest::qWait(300);
    const auto docks = [] { return std::make_pair(Dock("Plots")->size(), Dock("Runs")->size()); };
    auto last = docks();
    for (int i = 0; i < 40; ++i) {
      QTest::qWait(100);
      const auto now = docks();
      if (now == last) break;
      last = now;
    }
  }
  static QDockWidget* Dock(const char* name) { return window_->dock(name); }
  static int RunsHeight() { return Dock("Runs")->height(); }

  static testing::TempDir* tmp_;
  static StudioWindow* window_;
};

testing::TempDir* StudioLayoutTest::tmp_ = nullptr;
StudioWindow* StudioLayoutTest::window_ = nullptr;

TEST_F(StudioLayoutTest, BottomDocksGetTheirHeightBackAfterTheWindowShrinksAndGrows) {
  Open();
  ResizeTo(1280, 800);
  window_->plots()->tabs()->setCurrentIndex(0);  // error over time
  QTest::qWait(200);
  const int runs_h = RunsHeight(), plots_h = Dock("Plots")->height(), plots_w = Dock("Plots")->width();
  EXPECT_GT(plots_h, 800 / 4) << "a quarter of the window or more at the default size";
  EXPECT_EQ(ElidedChartTexts(window_->plots()), 0);
  EXPECT_LE(Dock("Parameters")->width(), 420) << "the right dock at its default width: no panel in it is wider";
  ResizeTo(1024, 700);
  EXPECT_EQ(window_->width(), 1024) << "no dock's minimum width holds the window wider";
  EXPECT_GT(Dock("Plots")->height(), 700 / 4) << "the bottom docks keep their share when the window shrinks";
  EXPECT_EQ(ElidedChartTexts(window_->plots()), 0) << "plot axis labels readable at 1024 x 700";
  ResizeTo(1280, 800);
  EXPECT_NEAR(RunsHeight(), runs_h, 0.05 * runs_h) << "back to about the original height, not the shrunk one";
  EXPECT_NEAR(Dock("Plots")->height(), plots_h, 0.05 * plots_h);
  EXPECT_NEAR(Dock("Plots")->width(), plots_w, 0.05 * plots_w);
  EXPECT_EQ(ElidedChartTexts(window_->plots()), 0);
}

TEST_F(StudioLayoutTest, ASeparatorDragSetsTheShareTheBottomDocksKeep) {
  Open();
  ResizeTo(1280, 800);
  const auto share = [] { return static_cast<double>(Dock("Plots")->height()) / window_->height(); };
  // A drag of the separator above the bottom docks ends with a release on
  // the window: the new height is then the bottom docks' share.
  window_->resizeDocks({Dock("Plots")}, {350}, Qt::Vertical);
  QTest::qWait(100);
  const double dragged = share();
  ASSERT_GT(dragged, 0.4);
  QMouseEvent release(QEvent::MouseButtonRelease, QPointF(600, 480), QPointF(600, 480), Qt::LeftButton, Qt::NoButton,
                      Qt::NoModifier);
  QApplication::sendEvent(window_, &release);
  ResizeTo(1100, 720);
  EXPECT_NEAR(share(), dragged, 0.02);
  ResizeTo(1280, 800);
  EXPECT_NEAR(share(), dragged, 0.02);
  window_->resetLayout();
  QTest::qWait(200);
  EXPECT_NEAR(share(), 0.3, 0.02) << "Reset layout: the default share";
}

TEST_F(StudioLayoutTest, ResetLayoutBringsBackClosedFloatingAndResizedDocks) {
  Open();
  ResizeTo(1280, 800);
  window_->resetLayout();
  QTest::qWait(200);
  const int runs_h = RunsHeight(), params_w = Dock("Parameters")->width(), plots_w = Dock("Plots")->width();
  Dock("Plots")->close();
  Dock("Runs")->setFloating(true);
  Dock("Camera")->close();
  window_->resizeDocks({Dock("Parameters")}, {700}, Qt::Horizontal);
  QTest::qWait(200);
  ASSERT_NE(Action(window_, "reset_layout"), nullptr) << "View > Reset layout";
  Action(window_, "reset_layout")->trigger();
  QTest::qWait(300);
  for (const char* name : {"Layers", "Camera", "Parameters", "Timeline", "Runs", "Plots"}) {
    EXPECT_TRUE(Dock(name)->isVisible()) << name;
    EXPECT_FALSE(Dock(name)->isFloating()) << name;
  }
  EXPECT_EQ(window_->dockWidgetArea(Dock("Runs")), Qt::BottomDockWidgetArea);
  EXPECT_EQ(window_->dockWidgetArea(Dock("Parameters")), Qt::RightDockWidgetArea);
  EXPECT_EQ(window_->dockWidgetArea(Dock("Layers")), Qt::LeftDockWidgetArea);
  EXPECT_NEAR(RunsHeight(), runs_h, 0.05 * runs_h);
  EXPECT_NEAR(Dock("Parameters")->width(), params_w, 0.05 * params_w);
  EXPECT_NEAR(Dock("Plots")->width(), plots_w, 0.05 * plots_w);
}

TEST_F(StudioLayoutTest, KeyboardShortcutsListsTheMenusActionsAsTheyAre) {
  Open();
  const auto shown = [] {
    Action(window_, "help_shortcuts")->trigger();
    QTest::qWait(50);
    QStringList rows;
    for (auto* dialog : window_->findChildren<QDialog*>("shortcuts_dialog")) {
      if (!dialog->isVisible()) continue;
      auto* table = dialog->findChild<QTableWidget*>("shortcuts");
      for (int r = 0; table && r < table->rowCount(); ++r)
        rows << table->item(r, 0)->text() + " | " + table->item(r, 1)->text() + " | " + table->item(r, 2)->text();
      dialog->close();
    }
    QTest::qWait(50);
    return rows.join("\n");
  };
  ASSERT_NE(Action(window_, "help_shortcuts"), nullptr) << "Help > Keyboard shortcuts";
  const QString text = shown();
  for (const char* row : {"File | Open project… | Ctrl+O", "File | Save map, GT points and parameters… | Ctrl+S",
                          "Edit | Undo | Ctrl+Z", "Edit | Redo | Ctrl+Shift+Z, Ctrl+Y",
                          "Run | Re-run selected pipelines | F5", "Run | Cancel | Esc", "View | Fit map | Home"})
    EXPECT_TRUE(text.contains(row)) << row << "\nnot in:\n" << text.toStdString();
  // An action added later is listed too: the dialog reads the menus when shown.
  QMenu* view = nullptr;
  for (QAction* a : window_->menuBar()->actions()) {
    if (a->menu() && a->text().remove('&') == "View") view = a->menu();
  }
  ASSERT_NE(view, nullptr);
  QAction* added = view->addAction("Test action", QKeySequence(Qt::CTRL | Qt::ALT | Qt::Key_K), [] {});
  EXPECT_TRUE(shown().contains("View | Test action | Ctrl+Alt+K"));
  delete added;
  EXPECT_FALSE(shown().contains("Test action"));
}

TEST_F(StudioLayoutTest, StudioGuideShowsTheReadmesStudioSection) {
  ASSERT_NE(Action(window_, "help_guide"), nullptr) << "Help > Studio guide";
  Action(window_, "help_guide")->trigger();
  QTest::qWait(50);
  auto* text = window_->findChild<QTextBrowser*>("studio_guide");
  ASSERT_NE(text, nullptr);
  const QString plain = text->toPlainText();
  EXPECT_TRUE(plain.startsWith("The studio")) << plain.left(200).toStdString();
  EXPECT_TRUE(plain.contains("Save never overwrites silently")) << "a paragraph of README.md's studio section";
  EXPECT_FALSE(plain.contains("Real logs")) << "the next section is not shown";
  text->window()->close();
  QTest::qWait(50);
}

TEST_F(StudioLayoutTest, AboutShowsTheBatchToolsVersionAndTheBuild) {
  QProcess batch;
  batch.start(LOCSTUDIO_BATCH, {"--version"});
  ASSERT_TRUE(batch.waitForFinished(30000));
  const QString version = QString::fromUtf8(batch.readAllStandardOutput()).trimmed().section(' ', -1);
  ASSERT_FALSE(version.isEmpty());
  ASSERT_NE(Action(window_, "help_about"), nullptr) << "Help > About locstudio";
  Action(window_, "help_about")->trigger();
  QTest::qWait(50);
  auto* box = window_->findChild<QMessageBox*>("about_dialog");
  ASSERT_NE(box, nullptr);
  const QString text = box->text();
  EXPECT_TRUE(text.contains("locstudio " + version)) << text.toStdString();
  EXPECT_TRUE(text.contains(LOCSTUDIO_TEST_BUILD_TYPE)) << text.toStdString();
  EXPECT_TRUE(text.contains("GCC") || text.contains("Clang")) << text.toStdString();
  EXPECT_TRUE(text.contains(QStringLiteral(__DATE__).section(' ', -1))) << "the build year";
  box->close();
  QTest::qWait(50);
}

TEST_F(StudioLayoutTest, EmptyStateOffersOpenNewAndTheRecentProjectsUntilOneOpens) {
  QSettings().setValue("recentProjects", QStringList{ProjectPath(), "/nowhere/else/project.yaml"});
  StudioWindow w(QString::fromStdString(tmp_->File("recovery-empty")));
  w.resize(1280, 800);
  w.show();
  (void)QTest::qWaitForWindowExposed(&w);
  QTest::qWait(200);
  QWidget* hint = w.emptyStateHint();
  ASSERT_NE(hint, nullptr);
  EXPECT_TRUE(hint->isVisible());
  QStringList texts;
  for (auto* b : hint->findChildren<QPushButton*>()) texts << b->text();
  EXPECT_TRUE(texts.contains("Open a project… (Ctrl+O)")) << texts.join(" / ").toStdString();
  EXPECT_TRUE(texts.contains("New project from log + map… (Ctrl+N)"));
  // The hint names the keys the File menu really has.
  EXPECT_EQ(w.findChild<QAction*>("open_project")->shortcut().toString(), "Ctrl+O");
  EXPECT_EQ(w.findChild<QAction*>("new_project")->shortcut().toString(), "Ctrl+N");
  QList<QPushButton*> recent = hint->findChildren<QPushButton*>("recent");
  ASSERT_EQ(recent.size(), 2);
  EXPECT_TRUE(recent[0]->text().contains(ProjectPath()));
  EXPECT_TRUE(recent[1]->text().contains("/nowhere/else/project.yaml"));
  // Within the map view, centred.
  const QRect in_map(hint->mapTo(&w, QPoint(0, 0)), hint->size());
  EXPECT_TRUE(QRect(w.mapView()->mapTo(&w, QPoint(0, 0)), w.mapView()->size()).contains(in_map));
  ASSERT_TRUE(Opened(&w, [&] { QTest::mouseClick(recent[0], Qt::LeftButton); })) << w.lastError().toStdString();
  EXPECT_FALSE(hint->isVisible()) << "gone once a project is open";
}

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
  window_->resetLayout();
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
