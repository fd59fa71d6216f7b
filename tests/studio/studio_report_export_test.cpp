// File > Export report… in the main window, on a copy of the
// dynamic-corridor project shortened to 10 s (under Xvfb): the report is
// the batch tool's report of the runs the studio shows, as they stand —
// not run again — with the GT points and the map as edited; project.yaml
// is not touched. With LOCSTUDIO_SCREENSHOT_DIR set, the first report is
// copied there (studio-report/) to look at.

#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <string>

#include <nlohmann/json.hpp>

#include <QTest>

#include "app/gui/studio_window.h"
#include "engine/core/file_util.h"
#include "tests/studio/event_loop_watch.h"
#include "tests/studio/open_project.h"
#include "tests/studio/corridor_project.h"
#include "tests/testing/test_data.h"
#include "widgets/studio/gt_points_model.h"
#include "widgets/studio/report_export.h"
#include "widgets/studio/run_manager.h"
#include "widgets/studio/runs_model.h"
#include "widgets/studio/workspace.h"

namespace locstudio {
namespace {

namespace fs = std::filesystem;

class StudioReportExportTest : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    tmp_ = new testing::TempDir;
    dir_ = tmp_->path() / "corridor";
    ASSERT_TRUE(testing::CopyCorridorProject(dir_, 10));
    window_ = new StudioWindow(QString::fromStdString(tmp_->File("recovery")));
    window_->show();
    (void)QTest::qWaitForWindowExposed(window_);
    ASSERT_TRUE(testing::OpenProject(window_, dir_.string()).finished);
    ASSERT_TRUE(window_->hasProject()) << window_->lastError().toStdString();
    ASSERT_TRUE(testing::WaitForRuns(window_));
  }
  static void TearDownTestSuite() {
    delete window_;
    delete tmp_;
  }

  // Exports into `name` and returns its metrics.json.
  static nlohmann::json Export(const std::string& name) {
    bool done = false, ok = false;
    QString message;
    auto c = QObject::connect(window_, &StudioWindow::reportExported, [&](bool success, const QString& m) {
      done = true;
      ok = success;
      message = m;
    });
    const fs::path out = tmp_->path() / name;
    EXPECT_TRUE(window_->exportReport(QString::fromStdString(out.string())));
    EXPECT_TRUE(testing::WaitUntil([&] { return done; }, 180000));
    QObject::disconnect(c);
    EXPECT_TRUE(ok) << message.toStdString();
    EXPECT_EQ(message.toStdString(), (out / "index.html").string());
    auto text = ReadFileToString((out / "metrics.json").string());
    if (!text.ok()) return {};
    return nlohmann::json::parse(*text);
  }

  static const nlohmann::json* Pipeline(const nlohmann::json& metrics, const std::string& name) {
    for (const auto& p : metrics["pipelines"]) {
      if (p["name"] == name) return &p;
    }
    return nullptr;
  }

  static testing::TempDir* tmp_;
  static fs::path dir_;
  static StudioWindow* window_;
};

testing::TempDir* StudioReportExportTest::tmp_ = nullptr;
fs::path StudioReportExportTest::dir_;
StudioWindow* StudioReportExportTest::window_ = nullptr;

TEST_F(StudioReportExportTest, TheReportHoldsTheShownRunsAsTheyStandNotRunAgain) {
  const std::string project_before = *ReadFileToString((dir_ / "project.yaml").string());
  const auto shown = window_->displayedRuns();
  ASSERT_FALSE(shown.empty());
  const int rows = window_->runsModel()->rowCount();
  const nlohmann::json metrics = Export("report");
  EXPECT_EQ(window_->runsModel()->rowCount(), rows) << "exporting started no runs";
  EXPECT_FALSE(window_->runManager()->isBusy());
  ASSERT_EQ(metrics["pipelines"].size(), shown.size());
  for (const RunRecord* r : shown) {
    const nlohmann::json* p = Pipeline(metrics, ReportRunName(*r));
    ASSERT_NE(p, nullptr) << ReportRunName(*r) << " missing from " << metrics.dump();
    EXPECT_EQ((*p)["pipeline"], r->run->spec.pipeline);
    EXPECT_EQ((*p)["seed"], r->seed);
    // The same figures the runs table shows, to the last bit: the run's own result.
    EXPECT_DOUBLE_EQ((*p)["metrics"]["ate_rmse_m"].get<double>(), r->metrics.ate_rmse_m);
    EXPECT_DOUBLE_EQ((*p)["metrics"]["gt_rmse_xy_m"].get<double>(), r->metrics.gt_rmse_xy_m);
    EXPECT_TRUE(fs::exists(tmp_->path() / "report/runs" / ReportRunName(*r) / "trajectory.tum"));
  }
  for (const char* f : {"index.html", "map.png", "manifest.json", "metrics.csv"}) {
    EXPECT_TRUE(fs::exists(tmp_->path() / "report" / f)) << f;
  }
  EXPECT_FALSE(fs::is_empty(tmp_->path() / "report/plots"));
  EXPECT_EQ(*ReadFileToString((dir_ / "project.yaml").string()), project_before) << "export changes no project file";
  if (const char* keep = std::getenv("LOCSTUDIO_SCREENSHOT_DIR")) {  // to look at
    std::error_code ec;
    fs::copy(tmp_->path() / "report", fs::path(keep) / "studio-report",
             fs::copy_options::recursive | fs::copy_options::overwrite_existing, ec);
  }
}

TEST_F(StudioReportExportTest, TheReportHasTheGtPointsAsEditedNow) {
  GtPointsModel* points = window_->gtModel();
  ASSERT_GT(points->rowCount(), 1);
  const auto shown = window_->displayedRuns();
  ASSERT_FALSE(shown.empty());
  const double before = shown.front()->metrics.gt_rmse_xy_m;
  points->removeRows({0});  // the studio re-evaluates the finished runs at the points left
  const double after = shown.front()->metrics.gt_rmse_xy_m;
  ASSERT_NE(before, after);
  const nlohmann::json metrics = Export("report-edited");
  const nlohmann::json* p = Pipeline(metrics, ReportRunName(*shown.front()));
  ASSERT_NE(p, nullptr);
  EXPECT_DOUBLE_EQ((*p)["metrics"]["gt_rmse_xy_m"].get<double>(), after);
  EXPECT_EQ(metrics["gt_points"].get<std::size_t>(), window_->workspace()->gt_points.size());
}

TEST_F(StudioReportExportTest, NoFinishedRunIsAClearErrorNotAnEmptyReport) {
  ReportExport request;
  request.out_dir = tmp_->File("empty");
  auto session = ReportSessionOf(*window_->workspace(), request);
  ASSERT_FALSE(session.ok());
  EXPECT_NE(session.status().message().find("no finished run"), std::string::npos) << session.status().message();
  EXPECT_FALSE(fs::exists(request.out_dir));
}

}  // namespace
}  // namespace locstudio
