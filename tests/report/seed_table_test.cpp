// The table over seeds (the VACF paper's Tables 4-7 with a spread): every
// pipeline on the scenario simulated with each seed, mean and std of the
// RMSE at the ground-truth points, in seeds.csv/md, metrics.json and a
// section of index.html.

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <algorithm>
#include <cmath>
#include <set>

#include "engine/core/file_util.h"
#include "engine/report/report.h"
#include "engine/report/seed_table.h"
#include "tests/report/report_fixture.h"
#include "tests/testing/qt_plots.h"
#include "tests/testing/registry.h"

namespace locstudio {
namespace {

TEST(SeedTableTest, SpreadIsTheMeanAndSampleStd) {
  const Spread s = SpreadOf({1.0, 2.0, 3.0, 6.0});
  EXPECT_EQ(s.n, 4);
  EXPECT_DOUBLE_EQ(s.mean, 3.0);
  EXPECT_NEAR(s.std, std::sqrt((4.0 + 1.0 + 0.0 + 9.0) / 3.0), 1e-12);
  EXPECT_DOUBLE_EQ(s.min, 1.0);
  EXPECT_DOUBLE_EQ(s.max, 6.0);
  EXPECT_EQ(SpreadOf({}).n, 0);
  EXPECT_DOUBLE_EQ(SpreadOf({2.5}).std, 0.0);
}

TEST(SeedTableTest, EverySeedDrawsAnotherRunAndTheTableSummarizesThem) {
  testing::TempDir dir;
  const std::string project = dir.File("project.yaml");
  testing::WriteText(project, testing::SmallProjectYaml());
  ReportRequest request;
  request.out_dir = dir.File("report");
  request.seeds = {3, 4, 5};
  auto summary = WriteProjectReport(project, testing::Registry(), testing::PlotRenderer(), request);
  ASSERT_TRUE(summary.ok()) << summary.status().ToString();
  const auto metrics = nlohmann::json::parse(ReadFileToString(request.out_dir + "/metrics.json").value());
  const auto& table = metrics.at("seed_table");
  EXPECT_EQ(table.at("seeds"), nlohmann::json({3, 4, 5}));
  ASSERT_EQ(table.at("pipelines").size(), 2u);
  for (const auto& p : table.at("pipelines")) {
    ASSERT_EQ(p.at("samples").size(), 3u) << p.at("name");
    std::set<double> xs;
    double sum = 0.0;
    for (const auto& s : p.at("samples")) {
      ASSERT_TRUE(s.at("ok").get<bool>()) << s.dump();
      xs.insert(s.at("gt_rmse_xy_m").get<double>());
      sum += s.at("gt_rmse_x_m").get<double>();
    }
    EXPECT_EQ(xs.size(), 3u) << "three seeds, three different runs: " << p.at("name");
    EXPECT_NEAR(p.at("gt_rmse_x_m").at("mean").get<double>(), sum / 3.0, 1e-9);
    EXPECT_GT(p.at("gt_rmse_xy_m").at("std").get<double>(), 0.0);
    EXPECT_EQ(p.at("gt_rmse_x_m").at("n").get<int>(), 3);
  }
  const std::string csv = ReadFileToString(request.out_dir + "/seeds.csv").value();
  EXPECT_EQ(std::count(csv.begin(), csv.end(), '\n'), 1 + 2 * 3);
  const std::string md = ReadFileToString(request.out_dir + "/seeds.md").value();
  EXPECT_NE(md.find("| amcl | "), std::string::npos) << md;
  EXPECT_NE(md.find(" ± "), std::string::npos) << md;
  const std::string html = ReadFileToString(summary->index_html).value();
  EXPECT_NE(html.find("<section id=seeds><h2>Over 3 seeds</h2>"), std::string::npos);
  EXPECT_NE(html.find("<b>"), std::string::npos);  // the best mean of a column
}

TEST(SeedTableTest, ARecordedLogHasNoSeedsToDraw) {
  Project project;
  project.input.log = "intel.log";
  auto table = RunSeedTable(project, testing::Registry(), {1, 2});
  ASSERT_FALSE(table.ok());
  EXPECT_NE(table.status().message().find("input.simulate"), std::string::npos) << table.status().ToString();
}

}  // namespace
}  // namespace locstudio
