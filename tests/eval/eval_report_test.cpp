#include "engine/eval/eval_report.h"

#include <gtest/gtest.h>

#include <cmath>
#include <nlohmann/json.hpp>
#include <sstream>

namespace locstudio {
namespace {

// Ground truth along x at 10 Hz; the estimate 0.1 m to the side with a
// slowly growing lag, and two surveyed points.
struct Fixture {
  Trajectory gt, est;
  std::vector<GroundTruthPoint> points;
  Fixture() {
    gt.name = "ground_truth";
    est.name = "amcl_run";
    for (int i = 0; i <= 50; ++i) {
      const double t = 0.1 * i;
      gt.Add(SecondsToStamp(t), Pose2(t, 0.0, 0.0));
      est.Add(SecondsToStamp(t + 0.005), Pose2(t * 0.98, 0.1, 0.01 * i));
    }
    GroundTruthPoint a;
    a.name = "X1";
    a.stamp = SecondsToStamp(1.0);
    a.x_m = 1.0;
    GroundTruthPoint b = a;
    b.name = "X2";
    b.stamp = SecondsToStamp(4.0);
    b.x_m = 4.0;
    b.yaw_rad = 0.3;
    points = {a, b};
  }
};

EvaluationResult Evaluated() {
  const Fixture f;
  EvaluationConfig c;
  c.align = "none";
  auto r = Evaluate(f.gt, f.est, c, &f.points);
  EXPECT_TRUE(r.ok()) << r.status().ToString();
  return *r;
}

TEST(EvalReportTest, JsonParsesBackWithNamedFields) {
  const EvaluationResult r = Evaluated();
  const auto j = nlohmann::json::parse(ToJson(r));
  EXPECT_EQ(j["gt"], "ground_truth");
  EXPECT_EQ(j["estimate"], "amcl_run");
  EXPECT_EQ(j["config"]["align"], "none");
  EXPECT_EQ(j["config"]["max_difference_s"].get<double>(), 0.02);
  EXPECT_EQ(j["ate"]["pairs"].get<std::size_t>(), r.ate.pairs);
  EXPECT_EQ(j["ate"]["pairs"].get<std::size_t>(), 51u);
  EXPECT_EQ(j["ate"]["rmse_m"].get<double>(), r.ate.translation_m.rmse);  // doubles round-trip exactly
  EXPECT_EQ(j["ate"]["median_m"].get<double>(), r.ate.translation_m.median);
  EXPECT_EQ(j["ate"]["sse_m2"].get<double>(), r.ate.translation_m.sse);
  EXPECT_EQ(j["ate"]["rotation_deg"]["max"].get<double>(), r.ate.rotation_deg.max);
  EXPECT_EQ(j["ate"]["alignment"]["mode"], "none");
  EXPECT_EQ(j["ate"]["alignment"]["scale"].get<double>(), 1.0);
  EXPECT_EQ(j["rpe"]["pairs"].get<std::size_t>(), r.rpe.pairs);
  EXPECT_EQ(j["rpe"]["std_m"].get<double>(), r.rpe.translation_m.std);
  EXPECT_EQ(j["rpe"]["rotation_deg"]["rmse"].get<double>(), r.rpe.rotation_deg.rmse);
  EXPECT_EQ(j["rpe"]["delta_unit"], "s");
  EXPECT_EQ(j["rpe_table"]["rms"].get<double>(), r.rpe_table.rms);
  EXPECT_EQ(j["rpe_table"]["count"].get<std::size_t>(), r.rpe.pairs);
  EXPECT_EQ(j["ate_table"]["sse"].get<double>(), r.ate_table.sse);
  EXPECT_EQ(j["gt_points"]["matched"].get<std::size_t>(), 2u);
  EXPECT_EQ(j["gt_points"]["rmse_y_m"].get<double>(), r.gt_points->rmse_y_m);
  EXPECT_NEAR(j["gt_points"]["points"][0]["dy_m"].get<double>(), 0.1, 1e-12);
  EXPECT_EQ(j["gt_points"]["points"][1]["name"], "X2");
  EXPECT_NEAR(j["gt_points"]["points"][1]["stamp_s"].get<double>(), 4.0, 1e-9);
  EXPECT_FALSE(j["ate"].contains("errors_m"));
}

TEST(EvalReportTest, JsonCarriesPerPairErrorsOnRequest) {
  const EvaluationResult r = Evaluated();
  const auto j = nlohmann::json::parse(ToJson(r, /*include_per_pair=*/true));
  ASSERT_EQ(j["ate"]["errors_m"].size(), r.ate.pairs);
  ASSERT_EQ(j["ate"]["stamps_s"].size(), r.ate.pairs);
  EXPECT_EQ(j["ate"]["errors_m"][3].get<double>(), r.ate.errors_m[3]);
  ASSERT_EQ(j["rpe"]["translation_errors_m"].size(), r.rpe.pairs);
  EXPECT_EQ(j["rpe"]["rotation_errors_deg"][0].get<double>(), r.rpe.rotation_errors_deg[0]);
  EXPECT_NEAR(j["rpe"]["stamps_s"][0].get<double>(), 0.005, 1e-9);
  // Without GT points there is no "gt_points" key.
  EvaluationResult no_points = r;
  no_points.gt_points.reset();
  EXPECT_FALSE(nlohmann::json::parse(ToJson(no_points)).contains("gt_points"));
}

std::vector<std::string> Lines(const std::string& text) {
  std::vector<std::string> lines;
  std::istringstream in(text);
  for (std::string line; std::getline(in, line);) lines.push_back(line);
  return lines;
}

TEST(EvalReportTest, MarkdownHasTheMetricTheMaxMeanRmsSseAndTheGtPointTables) {
  const EvaluationResult r = Evaluated();
  const std::string md = ToMarkdownTable(r);
  EXPECT_NE(md.find("| metric | pairs | rmse | mean | median | std | min | max |"), std::string::npos) << md;
  char ate_row[160];
  std::snprintf(ate_row, sizeof(ate_row), "| ATE [m] | %zu | %.6f | %.6f |", r.ate.pairs, r.ate.translation_m.rmse,
                r.ate.translation_m.mean);
  EXPECT_NE(md.find(ate_row), std::string::npos) << md;
  EXPECT_NE(md.find("| RPE rot [deg] | " + std::to_string(r.rpe.pairs) + " |"), std::string::npos);
  EXPECT_NE(md.find("| errors | count | MAX | MEAN | RMS | SSE |"), std::string::npos);
  char table_row[160];
  std::snprintf(table_row, sizeof(table_row), "| RPE trans [m] | %zu | %.6f | %.6f | %.6f | %.6f |", r.rpe_table.count,
                r.rpe_table.max, r.rpe_table.mean, r.rpe_table.rms, r.rpe_table.sse);
  EXPECT_NE(md.find(table_row), std::string::npos) << md;
  EXPECT_NE(md.find("| GT point | stamp [s] | dx [m] | dy [m] | dyaw [deg] |"), std::string::npos);
  EXPECT_NE(md.find("| X2 | 4.000 |"), std::string::npos) << md;
  EXPECT_NE(md.find("**RMSE** (2 of 2)"), std::string::npos);
}

TEST(EvalReportTest, CsvIsOneRectangularTable) {
  const EvaluationResult r = Evaluated();
  const auto lines = Lines(ToCsvTable(r));
  ASSERT_EQ(lines.size(), 1u + 4u + 4u);
  EXPECT_EQ(lines[0], "metric,unit,count,rmse,mean,median,std,min,max,sse");
  for (const std::string& line : lines) EXPECT_EQ(std::count(line.begin(), line.end(), ','), 9) << line;
  EXPECT_EQ(lines[1].rfind("ate_translation,m," + std::to_string(r.ate.pairs) + ",", 0), 0u) << lines[1];
  EXPECT_EQ(lines[4].rfind("rpe_rotation,deg,", 0), 0u);
  EXPECT_EQ(lines[8].rfind("gt_point_xy,m,2,", 0), 0u);
  // Values carry 9 decimals.
  char rmse[64];
  std::snprintf(rmse, sizeof(rmse), ",%.9f,", r.ate.translation_m.rmse);
  EXPECT_NE(lines[1].find(rmse), std::string::npos);
}

TEST(EvalReportTest, LatexTablesEscapeNamesAndEndRowsWithBackslashes) {
  const EvaluationResult r = Evaluated();
  const std::string tex = ToLatexTable(r);
  EXPECT_EQ(std::count(tex.begin(), tex.end(), '\n') > 10, true);
  EXPECT_NE(tex.find("\\begin{tabular}{lrrrrrrr}"), std::string::npos) << tex;
  EXPECT_NE(tex.find("amcl\\_run vs ground\\_truth"), std::string::npos) << tex;
  EXPECT_NE(tex.find("errors & count & MAX & MEAN & RMS & SSE \\\\"), std::string::npos);
  EXPECT_NE(tex.find("X2 & "), std::string::npos);
  EXPECT_EQ(tex.find("amcl_run"), std::string::npos);  // never unescaped
}

}  // namespace
}  // namespace locstudio
