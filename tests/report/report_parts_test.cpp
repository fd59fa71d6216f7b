// The report's building blocks: hashes, base64, stored runs, plots.

#include <gtest/gtest.h>

#include <algorithm>
#include <set>
#include <string>
#include <vector>

#include "engine/core/file_util.h"
#include "engine/io/csv_row.h"
#include "engine/pipeline/runner.h"
#include "engine/report/metrics.h"
#include "engine/report/report_html.h"
#include "engine/report/run_store.h"
#include "engine/core/sha256.h"
#include "tests/testing/test_data.h"
#include "engine/plot/palette.h"
#include "engine/plot/plot_spec.h"
#include "engine/report/report_plots.h"
#include "tests/report/plot_pixels.h"
#include "tests/testing/qt_plots.h"

namespace locstudio {
namespace {

TEST(Sha256Test, FipsTestVectors) {
  EXPECT_EQ(Sha256Hex(""), "e3b0c44298fc1c149afbf4c8996fb92427ae41e4649b934ca495991b7852b855");
  EXPECT_EQ(Sha256Hex("abc"), "ba7816bf8f01cfea414140de5dae2223b00361a396177a9cb410ff61f20015ad");
  EXPECT_EQ(Sha256Hex("abcdbcdecdefdefgefghfghighijhijkijkljklmklmnlmnomnopnopq"),
            "248d6a61d20638b8e5c026930c3e6039a33ce45964ff2167f6ecedd419db06c1");
  EXPECT_EQ(Sha256Hex(std::string(1000000, 'a')), "cdc76e5c9914fb9281a1c7e284d73e67f1809a48a497200e046d39ccc7112cd0");
}

TEST(Sha256Test, FilesAreHashedInPiecesAndFoldersByTheirFiles) {
  testing::TempDir dir;
  std::string bytes;
  for (int i = 0; i < 300000; ++i) bytes += static_cast<char>((i * 131) % 251);  // several read buffers
  testing::WriteText(dir.File("a.bin"), bytes);
  EXPECT_EQ(Sha256OfPath(dir.File("a.bin")).value(), Sha256Hex(bytes));
  testing::WriteText(dir.File("b.txt"), "abc");
  const std::string folder = "a.bin" + std::string(1, '\0') + Sha256Hex(bytes) + "\n" + "b.txt" + std::string(1, '\0') +
                             Sha256Hex("abc") + "\n";
  EXPECT_EQ(Sha256OfPath(dir.path().string()).value(), Sha256Hex(folder));
  EXPECT_FALSE(Sha256OfPath(dir.File("none")).ok());
}

TEST(MetricsCsvTest, APipelineNameWithACommaAndAQuoteIsOneQuotedField) {
  PipelineRun run;
  run.spec.name = "amcl, \"tuned\"";
  run.evaluation = EvaluationResult{};
  PipelineRun plain;
  plain.spec.name = "odom";
  plain.evaluation = EvaluationResult{};
  const std::string csv = MetricsCsv({&run, nullptr, &plain});
  std::size_t start = 0;
  long line = 0, named = 0, header_fields = 0;
  while (start < csv.size()) {
    const std::size_t end = csv.find('\n', start);
    auto row = CsvRow::Parse(std::string_view(csv).substr(start, end - start), "metrics.csv", ++line);
    ASSERT_TRUE(row.ok()) << row.status().message();
    if (line == 1) header_fields = static_cast<long>(row->size());
    EXPECT_EQ(static_cast<long>(row->size()), header_fields) << "line " << line;
    if (line > 1) {
      EXPECT_TRUE(row->field(0) == run.spec.name || row->field(0) == "odom") << row->field(0);
      named += row->field(0) == run.spec.name;
    }
    start = end + 1;
  }
  EXPECT_GT(named, 0);
  EXPECT_NE(csv.find("\n\"amcl, \"\"tuned\"\"\","), std::string::npos) << csv;
}

TEST(MetricsCsvTest, QuotingFollowsRfc4180) {
  EXPECT_EQ(QuoteCsvField("plain"), "plain");
  EXPECT_EQ(QuoteCsvField("a,b"), "\"a,b\"");
  EXPECT_EQ(QuoteCsvField("say \"hi\""), "\"say \"\"hi\"\"\"");
  EXPECT_EQ(QuoteCsvField("two\nlines"), "\"two\nlines\"");
  EXPECT_EQ(QuoteCsvField("cr\r"), "\"cr\r\"");
}

TEST(Base64Test, PadsTheLastGroup) {
  EXPECT_EQ(Base64("Man"), "TWFu");
  EXPECT_EQ(Base64("Ma"), "TWE=");
  EXPECT_EQ(Base64("M"), "TQ==");
  EXPECT_EQ(Base64(""), "");
  EXPECT_EQ(HtmlEscape("a<b & \"c\">"), "a&lt;b &amp; &quot;c&quot;&gt;");
}

TEST(RunStoreTest, DiagnosticsCsvReadsBack) {
  StepDiagnostics a;
  a.stamp = SecondsToStamp(1.5);
  a.updated = true;
  a.update_time_ms = 2.25;
  a.particles = 500;
  a.weighed = 2000;
  a.ess = 321.5;
  a.spread_rad = 0.1;
  a.reset = true;
  StepDiagnostics b;
  b.stamp = SecondsToStamp(1.6);
  b.scan_match_score = 0.75;
  b.degenerate = true;
  b.features = 310;
  b.matches = 140;
  b.inliers = 97;
  b.ransac_iterations = 23;
  b.nis = 11.5;
  b.tracking_failed = true;
  b.map_agreement = 0.5;
  auto back = ParseDiagnosticsCsv(DiagnosticsCsv({a, b}), "d.csv");
  ASSERT_TRUE(back.ok()) << back.status().ToString();
  ASSERT_EQ(back->size(), 2u);
  EXPECT_EQ((*back)[0].stamp, a.stamp);
  EXPECT_TRUE((*back)[0].updated);
  EXPECT_DOUBLE_EQ((*back)[0].ess, 321.5);
  EXPECT_EQ((*back)[0].particles, 500);
  EXPECT_EQ((*back)[0].weighed, 2000);
  EXPECT_NEAR((*back)[0].spread_rad, 0.1, 1e-6);
  EXPECT_TRUE((*back)[0].reset);
  EXPECT_EQ((*back)[1].particles, -1);
  EXPECT_EQ((*back)[1].weighed, -1);
  EXPECT_TRUE(std::isnan((*back)[1].ess));
  EXPECT_DOUBLE_EQ((*back)[1].scan_match_score, 0.75);
  EXPECT_TRUE((*back)[1].degenerate);
  EXPECT_EQ((*back)[0].features, -1);
  EXPECT_TRUE(std::isnan((*back)[0].nis));
  EXPECT_FALSE((*back)[0].tracking_failed);
  EXPECT_EQ((*back)[1].features, 310);
  EXPECT_EQ((*back)[1].matches, 140);
  EXPECT_EQ((*back)[1].inliers, 97);
  EXPECT_EQ((*back)[1].ransac_iterations, 23);
  EXPECT_DOUBLE_EQ((*back)[1].nis, 11.5);
  EXPECT_TRUE((*back)[1].tracking_failed);
  EXPECT_DOUBLE_EQ((*back)[1].map_agreement, 0.5);
  // A file of the 15-column layout (before the visual columns) still reads.
  const std::string old = "h\n1.5,1,2.25,500,321.5,,5.7,,,,1,0,0.25,1,2000\n";
  auto older = ParseDiagnosticsCsv(old, "old.csv");
  ASSERT_TRUE(older.ok()) << older.status().ToString();
  EXPECT_EQ((*older)[0].weighed, 2000);
  EXPECT_DOUBLE_EQ((*older)[0].map_agreement, 0.25);
  EXPECT_EQ((*older)[0].features, -1);
  auto bad = ParseDiagnosticsCsv("header\n1.0,1,2\n", "d.csv");
  ASSERT_FALSE(bad.ok());
  EXPECT_NE(bad.status().message().find("d.csv:2"), std::string::npos);
}

TEST(RunStoreTest, DiagnosticsCsvCarriesTheConsensusColumns) {
  StepDiagnostics a;
  a.stamp = SecondsToStamp(2.0);
  a.people = 3;
  a.consensus_mode = 2;
  a.flow_direction = 1;
  a.flow_velocity = 0.42;
  a.flow_corrected = true;
  a.inputs[0] = {1.25, -2.5, 0.5};
  a.inputs[2] = {1.5, -2.25, -0.25};
  StepDiagnostics b;  // a LiDAR pipeline's step: none of them
  b.stamp = SecondsToStamp(2.1);
  const std::string csv = DiagnosticsCsv({a, b});
  const std::string header = csv.substr(0, csv.find('\n'));
  EXPECT_EQ(std::count(header.begin(), header.end(), ','), 34) << header;
  EXPECT_NE(header.find("people,consensus_mode,flow_direction,flow_velocity,flow_corrected,loe_x"), std::string::npos);
  auto back = ParseDiagnosticsCsv(csv, "d.csv");
  ASSERT_TRUE(back.ok()) << back.status().ToString();
  ASSERT_EQ(back->size(), 2u);
  const StepDiagnostics& r = (*back)[0];
  EXPECT_EQ(r.people, 3);
  EXPECT_EQ(r.consensus_mode, 2);
  EXPECT_EQ(r.flow_direction, 1);
  EXPECT_DOUBLE_EQ(r.flow_velocity, 0.42);
  EXPECT_TRUE(r.flow_corrected);
  EXPECT_DOUBLE_EQ(r.inputs[0].x, 1.25);
  EXPECT_DOUBLE_EQ(r.inputs[0].y, -2.5);
  EXPECT_NEAR(r.inputs[0].yaw, 0.5, 1e-6);
  EXPECT_TRUE(std::isnan(r.inputs[1].x));
  EXPECT_TRUE(std::isnan(r.inputs[1].yaw));
  EXPECT_NEAR(r.inputs[2].yaw, -0.25, 1e-6);
  const StepDiagnostics& n = (*back)[1];
  EXPECT_EQ(n.people, -1);
  EXPECT_EQ(n.consensus_mode, -1);
  EXPECT_EQ(n.flow_direction, -1);
  EXPECT_TRUE(std::isnan(n.flow_velocity));
  EXPECT_FALSE(n.flow_corrected);
  EXPECT_TRUE(std::isnan(n.inputs[0].x));
  // A file of the 21-column layout (before the consensus columns) still reads.
  auto older = ParseDiagnosticsCsv("h\n1.5,1,2.25,500,321.5,,5.7,,,,1,0,0.25,1,2000,310,140,97,23,11.5,1\n", "old.csv");
  ASSERT_TRUE(older.ok()) << older.status().ToString();
  EXPECT_EQ((*older)[0].inliers, 97);
  EXPECT_TRUE((*older)[0].tracking_failed);
  EXPECT_EQ((*older)[0].people, -1);
  EXPECT_TRUE(std::isnan((*older)[0].inputs[2].y));
  auto bad = ParseDiagnosticsCsv("h\n1.5,1,2.25,500,321.5,,5.7,,,,1,0,0.25,1,2000,310,140,97,23,11.5,1,3\n", "d.csv");
  ASSERT_FALSE(bad.ok());
  EXPECT_NE(bad.status().message().find("expected 35 fields, got 22"), std::string::npos) << bad.status().message();
}

// Frames at 10 Hz: tracked, two failed, tracked, three failed (the last
// stretch ends with the log), with NIS on the tracked ones.
TEST(VisualHealthTest, CountsFailuresStretchesAndMedians) {
  std::vector<StepDiagnostics> steps;
  const bool failed[] = {false, true, true, false, false, true, true, true};
  for (int i = 0; i < 8; ++i) {
    StepDiagnostics d;
    d.stamp = SecondsToStamp(0.1 * i);
    d.features = 100 + i;
    d.matches = 50;
    d.inliers = failed[i] ? 3 : 40 + i;
    d.ransac_iterations = 10;
    d.tracking_failed = failed[i];
    if (!failed[i]) d.nis = 2.0 * i;
    steps.push_back(d);
  }
  StepDiagnostics scan;  // a LiDAR step without visual diagnostics
  scan.stamp = SecondsToStamp(0.05);
  steps.insert(steps.begin() + 1, scan);
  const auto v = VisualHealthOf(steps);
  ASSERT_TRUE(v.has_value());
  EXPECT_EQ(v->steps, 8u);
  EXPECT_EQ(v->failed, 5u);
  EXPECT_EQ(v->failure_stretches, 2u);
  EXPECT_DOUBLE_EQ(v->failed_pct, 62.5);
  EXPECT_NEAR(v->longest_failure_s, 0.2, 1e-9);  // 0.1 -> 0.3 and 0.5 -> 0.7 (the last frame)
  EXPECT_DOUBLE_EQ(v->features_median, 104.0);
  EXPECT_DOUBLE_EQ(v->inliers_median, 3.0);  // the upper middle of 3 3 3 3 3 40 43 44
  EXPECT_EQ(v->nis_updates, 3u);
  EXPECT_DOUBLE_EQ(v->nis_mean, (0.0 + 6.0 + 8.0) / 3.0);
  EXPECT_FALSE(VisualHealthOf({scan}).has_value());
}

TEST(PlotsTest, RendersPngOfEveryKindWithoutADisplay) {
  plots::PlotSpec line;
  line.title = "line";
  line.series.push_back({"a", {0, 1, 2, 3}, {0, 1, std::nan(""), 2}, std::nullopt});
  plots::PlotSpec step = line;
  step.kind = plots::PlotKind::kStep;
  step.series = {plots::CdfSeries("cdf", {3, 1, 2})};
  plots::PlotSpec bars;
  bars.kind = plots::PlotKind::kBars;
  bars.categories = {"P1", "P2"};
  bars.series.push_back({"a", {}, {0.1, 0.2}, plots::Color::Hex(0xff0000)});
  for (const auto* spec : {&line, &step, &bars}) {
    auto png = testing::PlotRenderer().RenderPng(*spec, 320, 200);
    ASSERT_TRUE(png.ok()) << png.status().ToString();
    EXPECT_EQ(png->substr(1, 3), "PNG");
    EXPECT_GT(png->size(), 1000u);
  }
  EXPECT_EQ(step.series[0].x, (std::vector<double>{1, 2, 3}));
  EXPECT_DOUBLE_EQ(step.series[0].y[2], 1.0);
}

// The PNG decoded: each line's colour runs across the plot along its data
// (y = x rises left to right, y = 10 - x falls), without gaps.
TEST(PlotsTest, LinesAreDrawnAlongTheirData) {
  plots::PlotSpec spec;
  spec.title = "two lines";
  spec.legend = false;  // only the lines carry the series colours
  const plots::Color up_colour = plots::Color::Hex(0xd62728), down_colour = plots::Color::Hex(0x1f77b4);
  plots::Series up{"up", {}, {}, up_colour}, down{"down", {}, {}, down_colour};
  for (int i = 0; i <= 100; ++i) {
    up.x.push_back(0.1 * i);
    up.y.push_back(0.1 * i);
    down.x.push_back(0.1 * i);
    down.y.push_back(10.0 - 0.1 * i);
  }
  spec.series = {up, down};
  auto png = testing::PlotRenderer().RenderPng(spec, 480, 320);
  ASSERT_TRUE(png.ok()) << png.status().ToString();
  for (const auto& [colour, rises] : {std::pair{up_colour, true}, std::pair{down_colour, false}}) {
    const testing::ColourPixels px = testing::FindColour(*png, colour);
    ASSERT_EQ(px.width, 480);
    ASSERT_GT(px.at.size(), 300u) << colour.HexText();
    EXPECT_GT(px.max_x() - px.min_x(), 480 / 2) << colour.HexText();  // across the plot area
    EXPECT_GT(px.ColumnCoverage(), 0.97) << colour.HexText();         // one unbroken line
    if (rises) {
      EXPECT_LT(px.Slope(), -0.3) << colour.HexText();
    } else {
      EXPECT_GT(px.Slope(), 0.3) << colour.HexText();
    }
  }
  // A series left out is not drawn: its colour is absent.
  spec.series = {up};
  auto one = testing::PlotRenderer().RenderPng(spec, 480, 320);
  ASSERT_TRUE(one.ok());
  EXPECT_LT(testing::FindColour(*one, down_colour).at.size(), 10u);
}

// Bars of 1 and 3: the second bar's top is three times as far above the
// shared base as the first one's.
TEST(PlotsTest, BarHeightsFollowTheirValues) {
  plots::PlotSpec bars;
  bars.kind = plots::PlotKind::kBars;
  bars.legend = false;
  bars.categories = {"P1", "P2"};
  const plots::Color colour = plots::Color::Hex(0xd62728);
  bars.series.push_back({"a", {}, {1.0, 3.0}, colour});
  auto png = testing::PlotRenderer().RenderPng(bars, 400, 300);
  ASSERT_TRUE(png.ok()) << png.status().ToString();
  const testing::ColourPixels px = testing::FindColour(*png, colour, 20);
  ASSERT_GT(px.at.size(), 500u);
  const int mid = (px.min_x() + px.max_x()) / 2;
  int base = 0;
  for (const auto& p : px.at) base = std::max(base, p.y);
  const int first = base - px.TopIn(px.min_x(), mid - 1), second = base - px.TopIn(mid + 1, px.max_x());
  ASSERT_GT(first, 10);
  EXPECT_NEAR(static_cast<double>(second) / first, 3.0, 0.15) << first << " px vs " << second << " px";
}

TEST(PlotsTest, BadSpecsAndSizesAreErrors) {
  plots::PlotSpec bars;
  bars.kind = plots::PlotKind::kBars;
  bars.categories = {"P1", "P2"};
  bars.series.push_back({"a", {}, {0.1}, std::nullopt});
  EXPECT_FALSE(testing::PlotRenderer().RenderPng(bars, 320, 200).ok());
  plots::PlotSpec line;
  line.series.push_back({"a", {0, 1}, {0}, std::nullopt});
  EXPECT_FALSE(plots::ValidatePlotSpec(line).ok());
  line.series.clear();
  EXPECT_FALSE(testing::PlotRenderer().RenderPng(line, 8, 200).ok());
  EXPECT_EQ(plots::AxisTitle("error", "m"), "error [m]");
  EXPECT_EQ(plots::PaletteColor(0).HexText(), "#1f77b4");
}

// The run palette (engine/plot/palette.h): the report's run i (the
// project's i-th pipeline) never takes the ground truth's green or the
// errors' red, and no two of the first eight runs share a colour.
TEST(ReportParts, RunColoursAreDistinctAndNeverTheGroundTruthsOrTheErrors) {
  std::set<std::string> seen;
  for (std::size_t i = 0; i < kRunRgb.size(); ++i) {
    const std::string c = RunColor(i).HexText();
    EXPECT_NE(c, plots::Color::Hex(kGroundTruthRgb).HexText()) << "run " << i;
    EXPECT_NE(c, plots::Color::Hex(kErrorRgb).HexText()) << "run " << i;
    EXPECT_TRUE(seen.insert(c).second) << "run " << i << " repeats " << c;
  }
  // A pipeline's slot is its place in the project, whatever else is shown.
  const std::vector<std::string> project = {"mcl", "amcl", "emcl2", "lidar_odom"};
  EXPECT_EQ(PipelineSlot(project, "emcl2"), 2u);
  EXPECT_GE(PipelineSlot(project, "not-in-the-project"), project.size());
  // Two runs of amcl shown together: the second takes a slot no shown run prefers.
  EXPECT_EQ(AssignRunSlots({1, 3, 1}), (std::vector<std::size_t>{1, 3, 0}));
  EXPECT_EQ(AssignRunSlots({0, 0, 0, 1}), (std::vector<std::size_t>{0, 2, 3, 1}));
}

}  // namespace
}  // namespace locstudio
