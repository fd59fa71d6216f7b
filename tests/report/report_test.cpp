// The report folder: every section and file, metrics that match the run,
// reuse of unchanged runs, and the comparison with an older report.

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <QtGui/QImage>

#include <cstdlib>
#include <filesystem>

#include "engine/core/file_util.h"
#include "engine/report/metrics.h"
#include "engine/report/report.h"
#include "engine/report/report_plots.h"
#include "tests/report/plot_pixels.h"
#include "tests/report/report_fixture.h"
#include "tests/testing/qt_plots.h"
#include "tests/testing/registry.h"

namespace locstudio {
namespace {

namespace fs = std::filesystem;

std::string WriteProject(const testing::TempDir& dir, const std::string& name, int particles = 300) {
  const std::string path = dir.File(name);
  testing::WriteText(path, testing::SmallProjectYaml(particles));
  return path;
}

nlohmann::json Json(const std::string& path) { return nlohmann::json::parse(ReadFileToString(path).value()); }

TEST(ReportTest, WritesEverySectionFileAndTable) {
  testing::TempDir dir;
  const std::string project = WriteProject(dir, "project.yaml");
  ReportRequest request;
  request.out_dir = dir.File("report");
  auto summary = WriteProjectReport(project, testing::Registry(), testing::PlotRenderer(), request);
  ASSERT_TRUE(summary.ok()) << summary.status().ToString();
  EXPECT_EQ(summary->runs_executed, 2u);
  EXPECT_EQ(summary->runs_reused, 0u);
  const std::string html = ReadFileToString(summary->index_html).value();
  for (const char* id :
       {"summary", "map", "layers", "errors", "tables", "gt_points", "timing", "health", "parameters", "manifest"}) {
    EXPECT_NE(html.find(std::string("<section id=") + id + ">"), std::string::npos) << id;
  }
  EXPECT_EQ(html.find("<section id=compare>"), std::string::npos);
  EXPECT_EQ(html.find("<script"), std::string::npos);                            // static page
  EXPECT_EQ(html.find("http"), std::string::npos);                               // nothing from the network
  EXPECT_NE(html.find("data:image/png;base64,iVBORw0KGgo"), std::string::npos);  // embedded PNGs
  EXPECT_NE(html.find("max_particles: 300"), std::string::npos);                 // parameters as run
  for (const char* f :
       {"index.html", "map.png", "metrics.json", "metrics.csv", "metrics.md", "metrics.tex", "manifest.json",
        "plots/ate_over_time.png", "plots/ate_cdf.png", "plots/gt_points_x.png", "plots/gt_points_y.png",
        "plots/gt_points_yaw.png", "plots/health_ess.png", "plots/health_particles.png", "plots/health_scan_match.png",
        "runs/amcl/trajectory.tum", "runs/odom/diagnostics.csv", "runs/odom/run.json"}) {
    EXPECT_TRUE(fs::exists(request.out_dir + "/" + f)) << f;
  }
  for (const auto& f : summary->files) EXPECT_TRUE(fs::exists(request.out_dir + "/" + f)) << f;
  // Every image the page shows is also a file beside it.
  EXPECT_NE(html.find("href=\"plots/ate_cdf.png\""), std::string::npos);
  // The error plot shows both runs' lines in their colours, across the time axis.
  const std::string ate_png = ReadFileToString(request.out_dir + "/plots/ate_over_time.png").value();
  for (std::size_t run = 0; run < 2; ++run) {
    const testing::ColourPixels px = testing::FindColour(ate_png, RunColor(run));
    ASSERT_EQ(px.width, 480);  // report.plot_width
    EXPECT_GT(px.at.size(), 150u) << run;
    EXPECT_GT(px.max_x() - px.min_x(), 480 / 2) << run;
  }
  const std::string tex = ReadFileToString(request.out_dir + "/metrics.tex").value();
  EXPECT_NE(tex.find("\\begin{tabular}"), std::string::npos);
  const std::string csv = ReadFileToString(request.out_dir + "/metrics.csv").value();
  EXPECT_EQ(csv.rfind("pipeline,metric,unit,", 0), 0u);
  EXPECT_NE(csv.find("\namcl,"), std::string::npos);
  EXPECT_NE(csv.find("\nodom,"), std::string::npos);
}

// Warm pixels: the heat ramp's yellows, oranges and reds (blended over the map).
std::size_t WarmPixels(const std::string& png) {
  const QImage image = QImage::fromData(reinterpret_cast<const uchar*>(png.data()), static_cast<int>(png.size()), "PNG")
                           .convertToFormat(QImage::Format_RGB32);
  std::size_t n = 0;
  for (int y = 0; y < image.height(); ++y) {
    for (int x = 0; x < image.width(); ++x) {
      const QRgb p = image.pixel(x, y);
      n += qRed(p) > 180 && qBlue(p) < 140 && qRed(p) - qBlue(p) > 90 ? 1 : 0;
    }
  }
  return n;
}

TEST(ReportTest, DrawsTheErrorHeatMapAndTheMapChangesInTheirSection) {
  testing::TempDir dir;
  const std::string project = WriteProject(dir, "project.yaml");
  ReportRequest request;
  request.out_dir = dir.File("report");
  auto summary = WriteProjectReport(project, testing::Registry(), testing::PlotRenderer(), request);
  ASSERT_TRUE(summary.ok()) << summary.status().ToString();
  const std::string html = ReadFileToString(summary->index_html).value();
  const std::size_t section = html.find("<section id=layers>");
  ASSERT_NE(section, std::string::npos);
  const std::size_t end = html.find("</section>", section);
  const std::string layers = html.substr(section, end - section);
  EXPECT_NE(layers.find("href=\"error_map.png\""), std::string::npos);
  EXPECT_NE(layers.find("href=\"map_change.png\""), std::string::npos);
  EXPECT_NE(layers.find("Error heat map of "), std::string::npos);
  EXPECT_NE(layers.find(" vanished ("), std::string::npos);
  const std::string heat = ReadFileToString(request.out_dir + "/error_map.png").value();
  const std::string change = ReadFileToString(request.out_dir + "/map_change.png").value();
  if (const char* shots = std::getenv("LOCSTUDIO_SCREENSHOT_DIR")) {  // to look at them
    for (const char* f : {"error_map.png", "map_change.png"}) {
      fs::copy_file(request.out_dir + "/" + f, fs::path(shots) / (std::string("report_") + f),
                    fs::copy_options::overwrite_existing);
    }
  }
  // The 8 s corridor run covers some 16 bins of 0.5 m, each tens of pixels
  // wide at this size: thousands of pixels on the heat ramp (the legend's
  // ramp alone is a few hundred).
  EXPECT_GT(WarmPixels(heat), 3000u);
  const QImage change_image =
      QImage::fromData(reinterpret_cast<const uchar*>(change.data()), static_cast<int>(change.size()), "PNG");
  ASSERT_FALSE(change_image.isNull());
  EXPECT_EQ(change_image.width(), 640);
  EXPECT_EQ(change_image.height(), 320);
  // The map (its dark walls) is drawn, not an empty frame.
  const testing::ColourPixels walls = testing::FindColour(change, plots::Color{0x20, 0x20, 0x20}, 40);
  EXPECT_GT(walls.at.size(), 500u);
  EXPECT_FALSE(fs::exists(request.out_dir + "/error_map_odom.png")) << "one heat map by default: the best run's";
  EXPECT_FALSE(fs::exists(request.out_dir + "/error_map_amcl.png"));
  // report.error_map.runs: all adds the other run's, named and captioned.
  std::string yaml = ReadFileToString(project).value();
  const std::string all = yaml.replace(yaml.find("report: {"), 9, "report: {error_map.runs: all, ");
  testing::WriteText(project, all);
  request.out_dir = dir.File("report_all");
  auto every = WriteProjectReport(project, testing::Registry(), testing::PlotRenderer(), request);
  ASSERT_TRUE(every.ok()) << every.status().ToString();
  EXPECT_TRUE(fs::exists(request.out_dir + "/error_map.png"));
  const bool odom = fs::exists(request.out_dir + "/error_map_odom.png");
  const bool amcl = fs::exists(request.out_dir + "/error_map_amcl.png");
  EXPECT_TRUE(odom != amcl) << "the run that is not the best one gets error_map_<name>.png";
  const std::string every_html = ReadFileToString(every->index_html).value();
  EXPECT_NE(every_html.find(odom ? "Error heat map of odom:" : "Error heat map of amcl:"), std::string::npos);
  // report.layers: false leaves both out.
  yaml = ReadFileToString(project).value();
  yaml.replace(yaml.find("report: {"), 9, "report: {layers: false, ");
  testing::WriteText(project, yaml);
  request.out_dir = dir.File("report_without");
  auto without = WriteProjectReport(project, testing::Registry(), testing::PlotRenderer(), request);
  ASSERT_TRUE(without.ok()) << without.status().ToString();
  EXPECT_FALSE(fs::exists(request.out_dir + "/error_map.png"));
  EXPECT_FALSE(fs::exists(request.out_dir + "/map_change.png"));
}

TEST(ReportTest, MetricsJsonMatchesADirectRunOfTheSession) {
  testing::TempDir dir;
  const std::string project = WriteProject(dir, "project.yaml");
  ReportRequest request;
  request.out_dir = dir.File("report");
  ASSERT_TRUE(WriteProjectReport(project, testing::Registry(), testing::PlotRenderer(), request).ok());
  const nlohmann::json j = Json(request.out_dir + "/metrics.json");
  ASSERT_EQ(j["pipelines"].size(), 2u);
  EXPECT_EQ(j["pipelines"][0]["name"], "amcl");
  EXPECT_EQ(j["gt_points"].get<int>(), 5);

  // The same project, opened and run directly: the same numbers (runs are deterministic).
  auto p = Project::Load(project, *testing::Registry());
  ASSERT_TRUE(p.ok());
  auto session = Session::Open(*p, testing::Registry());
  ASSERT_TRUE(session.ok());
  for (std::size_t i = 0; i < 2; ++i) {
    auto run = (*session)->RunPipeline(i);
    ASSERT_TRUE(run.ok());
    ASSERT_TRUE((*run)->evaluation.has_value());
    const auto& m = j["pipelines"][i]["metrics"];
    EXPECT_DOUBLE_EQ(m["ate_rmse_m"].get<double>(), (*run)->evaluation->ate.translation_m.rmse);
    EXPECT_DOUBLE_EQ(m["gt_rmse_x_m"].get<double>(), (*run)->evaluation->gt_points->rmse_x_m);
    EXPECT_EQ(m["poses"].get<std::size_t>(), (*run)->run.trajectory.size());
    EXPECT_DOUBLE_EQ(j["pipelines"][i]["evaluation"]["ate"]["rmse_m"].get<double>(), m["ate_rmse_m"].get<double>());
  }
  const nlohmann::json manifest = Json(request.out_dir + "/manifest.json");
  ASSERT_GE(manifest["inputs"].size(), 2u);  // project, scenario
  EXPECT_EQ(manifest["inputs"][0]["role"], "project");
  EXPECT_EQ(manifest["inputs"][0]["sha256"].get<std::string>().size(), 64u);
  EXPECT_EQ(manifest["pipelines"][0]["params_set"]["amcl.max_particles"], "300");
  EXPECT_EQ(manifest["pipelines"][0]["run_key"].get<std::string>().size(), 64u);
}

TEST(ReportTest, ReuseSkipsUnchangedRunsAndRerunsChangedOnes) {
  testing::TempDir dir;
  ReportRequest request;
  request.out_dir = dir.File("report");
  request.reuse = true;
  ASSERT_TRUE(
      WriteProjectReport(WriteProject(dir, "a.yaml"), testing::Registry(), testing::PlotRenderer(), request).ok());
  const nlohmann::json first = Json(request.out_dir + "/metrics.json");
  auto again = WriteProjectReport(WriteProject(dir, "a.yaml"), testing::Registry(), testing::PlotRenderer(), request);
  ASSERT_TRUE(again.ok()) << again.status().ToString();
  EXPECT_EQ(again->runs_reused, 2u);
  EXPECT_EQ(again->runs_executed, 0u);
  const nlohmann::json second = Json(request.out_dir + "/metrics.json");
  EXPECT_NEAR(second["pipelines"][0]["metrics"]["ate_rmse_m"].get<double>(),
              first["pipelines"][0]["metrics"]["ate_rmse_m"].get<double>(), 1e-6);
  // Another particle count: AMCL runs again, the odometry is reused.
  auto changed =
      WriteProjectReport(WriteProject(dir, "b.yaml", 200), testing::Registry(), testing::PlotRenderer(), request);
  ASSERT_TRUE(changed.ok());
  EXPECT_EQ(changed->runs_executed, 1u);
  EXPECT_EQ(changed->runs_reused, 1u);
}

TEST(ReportTest, CompareFindsTheChangedMetricAndWritesCompareJson) {
  testing::TempDir dir;
  ReportRequest old_request;
  old_request.out_dir = dir.File("old");
  ASSERT_TRUE(
      WriteProjectReport(WriteProject(dir, "a.yaml", 300), testing::Registry(), testing::PlotRenderer(), old_request)
          .ok());
  ReportRequest request;
  request.out_dir = dir.File("new");
  request.compare_dir = old_request.out_dir;
  request.regression_pct = 0.0;
  auto summary =
      WriteProjectReport(WriteProject(dir, "b.yaml", 120), testing::Registry(), testing::PlotRenderer(), request);
  ASSERT_TRUE(summary.ok()) << summary.status().ToString();
  EXPECT_TRUE(summary->compared);
  const nlohmann::json c = Json(request.out_dir + "/compare.json");
  bool amcl_changed = false, odom_same = true;
  for (const auto& d : c["diffs"]) {
    if (d["accuracy"].get<bool>() && d["pipeline"] == "amcl" && d["metric"] == "ate_rmse_m") {
      amcl_changed = d["delta"].get<double>() != 0.0 && d["verdict"] != "same";
    }
    if (d["accuracy"].get<bool>() && d["pipeline"] == "odom") odom_same = odom_same && d["verdict"] == "same";
  }
  EXPECT_TRUE(amcl_changed);
  EXPECT_TRUE(odom_same);
  const std::string html = ReadFileToString(summary->index_html).value();
  EXPECT_NE(html.find("<section id=compare>"), std::string::npos);
  // A missing old report is an error naming its metrics.json.
  request.compare_dir = dir.File("nowhere");
  auto bad =
      WriteProjectReport(WriteProject(dir, "b.yaml", 120), testing::Registry(), testing::PlotRenderer(), request);
  ASSERT_FALSE(bad.ok());
  EXPECT_NE(bad.status().message().find("nowhere/metrics.json"), std::string::npos);
}

TEST(ReportTest, CompareMetricsHandComputed) {
  std::vector<PipelineMetrics> old_m{{"amcl",
                                      {{"ate_rmse_m", "", "m", 0.10, true, true},
                                       {"cpu_s", "", "s", 1.0, true, false},
                                       {"real_time_factor", "", "x", 10.0, false, false}}},
                                     {"gone", {}}};
  std::vector<PipelineMetrics> new_m{{"amcl",
                                      {{"ate_rmse_m", "", "m", 0.12, true, true},
                                       {"cpu_s", "", "s", 3.0, true, false},
                                       {"real_time_factor", "", "x", 20.0, false, false}}},
                                     {"fresh", {}}};
  const Comparison c = CompareMetrics(old_m, new_m, "old");
  ASSERT_EQ(c.diffs.size(), 3u);
  EXPECT_NEAR(c.diffs[0].delta, 0.02, 1e-12);
  EXPECT_NEAR(c.diffs[0].delta_pct, 20.0, 1e-9);
  EXPECT_TRUE(c.diffs[0].worse);
  EXPECT_TRUE(c.diffs[1].worse);   // more CPU
  EXPECT_TRUE(c.diffs[2].better);  // higher real-time factor
  EXPECT_EQ(c.only_old, std::vector<std::string>{"gone"});
  EXPECT_EQ(c.only_new, std::vector<std::string>{"fresh"});
  EXPECT_EQ(Regressions(c, 10.0).size(), 1u);  // timing never counts
  EXPECT_TRUE(Regressions(c, 25.0).empty());
}

}  // namespace
}  // namespace locstudio
