// A report on real data (the aces CARMEN log, its map built from the
// corrected poses) and the page opened by a real browser (headless
// Chromium, installed by scripts/install-deps.sh).

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>
#include <sys/wait.h>

#include <array>
#include <cmath>
#include <cstdio>
#include <filesystem>

#include "engine/core/file_util.h"
#include "engine/report/report.h"
#include "tests/report/report_fixture.h"
#include "tests/testing/qt_plots.h"
#include "tests/testing/registry.h"

namespace locstudio {
namespace {

namespace fs = std::filesystem;

std::string Capture(const std::string& cmd, int* exit_code) {
  std::string out;
  FILE* pipe = popen((cmd + " 2>/dev/null").c_str(), "r");
  if (pipe == nullptr) return out;
  std::array<char, 4096> buf;
  std::size_t n;
  while ((n = std::fread(buf.data(), 1, buf.size(), pipe)) > 0) out.append(buf.data(), n);
  const int status = pclose(pipe);
  *exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  return out;
}

// The DOM Chromium builds from the page (no network, no sandbox, no GPU).
std::string ChromiumDom(const std::string& html_path) {
  int code = -1;
  Capture("command -v chromium", &code);
  if (code != 0) {
    ADD_FAILURE() << "chromium not found (scripts/install-deps.sh installs it)";
    return "";
  }
  const std::string dom = Capture("timeout 120 chromium --headless --no-sandbox --disable-gpu --dump-dom file://" +
                                      fs::absolute(html_path).string(),
                                  &code);
  EXPECT_EQ(code, 0) << "chromium failed on " << html_path;
  return dom;
}

std::size_t Count(const std::string& text, const std::string& what) {
  std::size_t n = 0;
  for (auto pos = text.find(what); pos != std::string::npos; pos = text.find(what, pos + 1)) ++n;
  return n;
}

TEST(ReportRealDataTest, AcesReportWithAMapFromTheCorrectedPoses) {
  LS_REQUIRE_DATA("carmen/aces-corrected.log.gz");
  testing::TempDir dir;
  const std::string project = dir.File("project.yaml");
  // projects/carmen/params.yaml's AMCL settings for these logs' sparse scans.
  testing::WriteText(project, "schema_version: 1\nname: aces\ninput:\n  log: " +
                                  testing::DataPath("carmen/aces-corrected.log.gz").string() +
                                  "\nmap: {build: ground_truth}\n"
                                  "ground_truth_points: {every: 60}\n"
                                  "report: {title: ACES building (CARMEN), map_width: 900, map_height: 900}\n"
                                  "pipelines:\n"
                                  "  - name: amcl\n    pipeline: amcl\n    params:\n      amcl: {laser_model_type: "
                                  "likelihood_field_prob, alpha1: 0.02, alpha2: 0.02, alpha3: 0.02, alpha4: 0.02}\n"
                                  "  - {name: lidar_odom, pipeline: lidar_odom}\n");
  ReportRequest request;
  request.out_dir = dir.File("report");
  auto summary = WriteProjectReport(project, testing::Registry(), testing::PlotRenderer(), request);
  ASSERT_TRUE(summary.ok()) << summary.status().ToString();
  const auto j = nlohmann::json::parse(ReadFileToString(request.out_dir + "/metrics.json").value());
  ASSERT_EQ(j["pipelines"].size(), 2u);
  // AMCL on a map built from the same corrected poses tracks within decimetres.
  const double amcl_ate = j["pipelines"][0]["metrics"]["ate_rmse_m"].get<double>();
  EXPECT_GT(amcl_ate, 0.0);
  EXPECT_LT(amcl_ate, 0.5);
  EXPECT_GT(j["pipelines"][0]["metrics"]["poses"].get<int>(), 400);  // aces: 440 scans
  EXPECT_TRUE(std::isfinite(j["pipelines"][1]["metrics"]["ate_rmse_m"].get<double>()));
  const std::string dom = ChromiumDom(summary->index_html);
  EXPECT_NE(dom.find("ACES building (CARMEN)"), std::string::npos);
  EXPECT_NE(dom.find("id=\"gt_points\""), std::string::npos);
}

TEST(ReportBrowserTest, ChromiumLoadsTheSimulatedReportWithEveryImage) {
  testing::TempDir dir;
  const std::string project = dir.File("project.yaml");
  testing::WriteText(project, testing::SmallProjectYaml());
  ReportRequest request;
  request.out_dir = dir.File("report");
  auto summary = WriteProjectReport(project, testing::Registry(), testing::PlotRenderer(), request);
  ASSERT_TRUE(summary.ok()) << summary.status().ToString();
  const std::string html = ReadFileToString(summary->index_html).value();
  const std::string dom = ChromiumDom(summary->index_html);
  ASSERT_FALSE(dom.empty());
  for (const char* id :
       {"summary", "map", "errors", "tables", "gt_points", "timing", "health", "parameters", "manifest"}) {
    EXPECT_NE(dom.find(std::string("<section id=\"") + id + "\">"), std::string::npos) << id;
  }
  EXPECT_EQ(Count(dom, "<img "), Count(html, "<img "));
  EXPECT_GE(Count(dom, "<img "), 8u);
  // A screenshot renders (the page lays out without errors).
  int code = -1;
  const std::string shot = dir.File("shot.png");
  Capture("timeout 120 chromium --headless --no-sandbox --disable-gpu --window-size=1280,2000 --screenshot=" + shot +
              " file://" + summary->index_html,
          &code);
  EXPECT_EQ(code, 0);
  EXPECT_GT(fs::exists(shot) ? fs::file_size(shot) : 0u, 50000u);
}

}  // namespace
}  // namespace locstudio
