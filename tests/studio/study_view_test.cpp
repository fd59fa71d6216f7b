// The study view in the main window: a study folder opens into the Pareto
// plot and the front's table; a point chosen there (as a click does) loads
// its values into the parameter panel and re-runs its pipeline live, and
// a click on the plot picks the nearest point.

#include <gtest/gtest.h>

#include <QChartView>
#include <QTest>

#include <cstdlib>
#include <filesystem>

#include "app/gui/studio_window.h"
#include "tests/study/study_fixture.h"
#include "tests/studio/open_project.h"
#include "tests/testing/test_data.h"
#include "widgets/studio/parameter_panel.h"
#include "widgets/studio/runs_model.h"
#include "widgets/studio/study_view.h"

namespace locstudio {
namespace {

namespace fs = std::filesystem;

TEST(StudyViewTest, AChosenPointIsLoadedAndRunLive) {
  testing::TempDir dir;
  testing::WriteSyntheticStudyFolder(dir, LOCSTUDIO_TEST_SOURCE_DIR);
  StudioWindow window;
  ASSERT_TRUE(testing::ShowAndOpen(&window, dir.File("project.yaml"), 2));
  const int runs_before = window.runsModel()->rowCount();
  EXPECT_FALSE(window.openStudy(QString::fromStdString(dir.File("nowhere"))).isEmpty());
  ASSERT_EQ(window.openStudy(QString::fromStdString(dir.File("run"))), QString());
  StudyView* view = window.studyView();
  ASSERT_NE(view, nullptr);
  ASSERT_TRUE(QTest::qWaitForWindowExposed(view));
  EXPECT_EQ(view->points().size(), 4u);  // tests/study/study_fixture.h: A, B, C, D
  EXPECT_EQ(view->front(), (std::vector<std::size_t>{3, 0, 1}));
  // The plot's coordinates are (cpu, ate): (9.8, 0.6) is nearest D.
  EXPECT_EQ(view->pointAt(QPointF(9.8, 0.6)), 3);
  EXPECT_EQ(view->pointAt(QPointF(2.1, 2.2)), 1);
  if (const char* shots = std::getenv("LOCSTUDIO_SCREENSHOT_DIR"))
    view->grab().save(QString(shots) + "/study_view.png");
  view->choosePoint(3);
  EXPECT_EQ(window.parameterPanel()->value("amcl", "amcl.laser_z_hit"), "0.9");
  EXPECT_EQ(window.parameterPanel()->value("amcl", "amcl.max_particles"), "400");
  EXPECT_EQ(window.parameterPanel()->selectedPipelines(), (std::vector<std::string>{"amcl"}));
  ASSERT_TRUE(testing::WaitForRuns(&window, runs_before + 1));
  const RunRecord& latest = *window.runsModel()->runs().back();
  EXPECT_EQ(latest.pipeline, "amcl");
  ASSERT_TRUE(latest.result) << latest.error;
  const auto has = [&](const std::string& a) {
    return std::find(latest.assignments.begin(), latest.assignments.end(), a) != latest.assignments.end();
  };
  EXPECT_TRUE(has("amcl.laser_z_hit=0.9"));
  EXPECT_TRUE(has("amcl.max_particles=400"));
  // A point of a pipeline the project does not have is refused.
  PointSummary other = view->points()[0];
  other.pipeline = "emcl2";
  EXPECT_FALSE(window.applyStudyPoint(other));
}

}  // namespace
}  // namespace locstudio
