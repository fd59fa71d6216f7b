// The report's relocalization section on a small synthetic case: the
// static corridor cut to 4 s with a low-rate camera, an .lsmap of its grid
// with six keyframes along the path, and an AMCL run given three attempts
// (accepted, refused by Eq. 5's distance, refused below l_nrs): the table,
// relocalizations_<run>.csv, the explainer PNGs (not blank), the attempts
// stored beside the run and read back by a reusing report.

#include <gtest/gtest.h>

#include <QtGui/QImage>

#include <cstdlib>
#include <filesystem>
#include <set>

#include "engine/core/file_util.h"
#include "engine/render/image_canvas.h"
#include "engine/report/reloc_explain.h"
#include "engine/report/reloc_store.h"
#include "engine/report/report.h"
#include "maps/lsmap_file.h"
#include "tests/maps/lsmap_test_maps.h"
#include "tests/testing/qt_plots.h"
#include "tests/testing/registry.h"
#include "tests/testing/test_data.h"

namespace locstudio {
namespace {

namespace fs = std::filesystem;

std::string ProjectText(const std::string& map) {
  const std::string scenario =
      (fs::path(LOCSTUDIO_REPORT_TEST_SOURCE_DIR) / "projects/static-corridor/scenario.yaml").string();
  return "name: reloc\ninput:\n  simulate: " + scenario +
         "\n  set: [scenario.duration=4, lidar.beams=120, camera.rate=4, camera.width=160, camera.height=120, "
         "camera.fx=131, camera.fy=131]\nmap: {" +
         map +
         "}\nreport: {map_width: 480, map_height: 240, plot_width: 400, plot_height: 200}\n"
         "pipelines:\n  - {name: amcl, pipeline: amcl, seed: 2, params: {amcl: {max_particles: 200, min_particles: "
         "100}}}\n";
}

// The corridor's grid with six keyframes on the ground truth, 1 m apart in time.
void WriteMap(const std::string& path, const Session& built) {
  HybridMap map = testing::SyntheticHybridMap(11, 6, 48);
  map.grids.clear();
  map.grids.emplace(kLocalizationGrid, *built.map());
  map.annotations = {};
  map.octomap_bt.reset();
  const Trajectory& gt = built.ground_truth();
  for (std::size_t i = 0; i < map.keyframes.size(); ++i) {
    const Timestamp t = gt[0].stamp + SecondsToStamp(0.6 * static_cast<double>(i));
    map.keyframes[i].T_map_base = *gt.At(t);
    map.keyframes[i].stamp = t;
  }
  ASSERT_TRUE(map.Validate().ok()) << map.Validate().message();
  ASSERT_TRUE(WriteLsmap(path, map).ok());
}

RelocMatch Match(const HybridMap& map, std::size_t k, double d_rs, double d_nrs) {
  return {k, map.keyframes[k].id, d_rs, d_nrs, map.keyframes[k].T_map_base.ToPose2()};
}

// Attempt at `t_s` from the log's start: top-3 keyframes from `first`, two clusters, two candidates.
RelocAttempt Attempt(const Session& s, double t_s, std::size_t first, bool accepted, bool below_least) {
  const HybridMap& map = *s.hybrid_map();
  RelocAttempt a;
  a.stamp = s.info().log_start + SecondsToStamp(t_s);
  a.trigger = "low ESS, every 1 s";
  for (std::size_t j = 0; j < 3; ++j) a.observation.top.push_back(Match(map, first + j, 0.2 + 0.1 * j, 0.9 - 0.1 * j));
  a.observation.worst_distance = 1.4;
  for (std::size_t c : {std::size_t{0}, std::size_t{2}}) {
    KeyframeCluster k;
    k.centre = c;
    k.members = {c};
    k.centre_pose = a.observation.top[c].pose;
    k.centre_distance = a.observation.top[c].distance;
    a.observation.clusters.push_back(k);
  }
  for (std::size_t c = 0; c < 2; ++c) {
    RelocCandidate cand;
    cand.cluster = c;
    cand.keyframe = a.observation.top[a.observation.clusters[c].centre];
    cand.pnp_matches = 40, cand.pnp_inliers = c == 0 ? 25 : 8, cand.pnp_refined = c == 0;
    cand.rough = cand.keyframe.pose;
    cand.pose = cand.keyframe.pose * Pose2(0.2, 0.1, 0.05);
    cand.scan = {60.0 - 20.0 * static_cast<double>(c), 100, 70, 120};
    a.candidates.push_back(cand);
  }
  a.current = s.ground_truth().At(a.stamp)->ToPose2() * Pose2(accepted ? 0.3 : 3.0, 0.0, 0.0);
  a.current_scan = Scan2MapScore{30.0, 100, 40, 120};
  a.judgement = {accepted, accepted ? 0.35 : 3.1, below_least ? 0.0 : 1.2, true, below_least};
  a.accepted = accepted;
  a.pose = a.candidates[0].pose;
  a.reason = accepted      ? "d_pose 0.35 m <= T_pose 1.20 m"
             : below_least ? "d_nrs 0.60 <= l_nrs 0.70"
                           : "d_pose 3.10 m > T_pose 1.20 m";
  a.total_ms = 42.0;
  return a;
}

// Distinct colours in a PNG (a blank figure has one or two).
std::size_t Colours(const std::string& path) {
  QImage img(QString::fromStdString(path));
  std::set<QRgb> colours;
  for (int y = 0; y < img.height(); y += 3) {
    for (int x = 0; x < img.width(); x += 3) colours.insert(img.pixel(x, y));
  }
  return colours.size();
}

TEST(RelocReportTest, SectionTableCsvFiguresAndStoredAttempts) {
  testing::TempDir dir;
  auto built_project = Project::Parse(ProjectText("build: ground_truth"), dir.File("built.yaml"), *testing::Registry());
  ASSERT_TRUE(built_project.ok()) << built_project.status().ToString();
  auto built = Session::Open(*built_project, testing::Registry());
  ASSERT_TRUE(built.ok()) << built.status().ToString();
  WriteMap(dir.File("map.lsmap"), **built);
  const std::string project_path = dir.File("project.yaml");
  testing::WriteText(project_path, ProjectText("file: map.lsmap"));
  auto project = Project::Load(project_path, *testing::Registry());
  ASSERT_TRUE(project.ok()) << project.status().ToString();
  auto session = Session::Open(*project, testing::Registry());
  ASSERT_TRUE(session.ok()) << session.status().ToString();
  Session& s = **session;
  ASSERT_EQ(s.hybrid_map()->keyframes.size(), 6u);
  auto ran = s.RunPipeline(0);
  ASSERT_TRUE(ran.ok()) << ran.status().ToString();
  auto run = std::make_shared<PipelineRun>(**ran);
  run->run.relocalizations = {Attempt(s, 1.0, 0, false, true), Attempt(s, 2.0, 2, false, false),
                              Attempt(s, 3.0, 3, true, false)};
  run->run.relocalizations[1].slide_lost_beams = 3;  // the pinned-pose rule's slide, kept with the attempt
  run->run.relocalizations[1].slide_direction_rad = 1.5;
  s.SetResult(0, run);

  ReportRequest request;
  request.out_dir = dir.File("report");
  auto summary = WriteSessionReport(s, project_path, testing::PlotRenderer(), request);
  ASSERT_TRUE(summary.ok()) << summary.status().ToString();
  const std::string html = ReadFileToString(summary->index_html).value();
  EXPECT_NE(html.find("<section id=reloc><h2>Relocalization</h2>"), std::string::npos);
  EXPECT_NE(html.find("d_pose 3.10 m &gt; T_pose 1.20 m"), std::string::npos);
  const std::string csv = ReadFileToString(request.out_dir + "/relocalizations_amcl.csv").value();
  std::vector<std::string> rows;
  for (std::size_t at = 0, next; at < csv.size(); at = next + 1) {
    next = csv.find('\n', at);
    rows.push_back(csv.substr(at, next - at));
  }
  ASSERT_EQ(rows.size(), 4u) << csv;
  EXPECT_EQ(rows[0].rfind("t_s,trigger,best_keyframe_id,", 0), 0u);
  EXPECT_EQ(
      rows[1].rfind("1.000,\"low ESS, every 1 s\"," + std::to_string(s.hybrid_map()->keyframes[0].id) + ",0.2,", 0), 0u)
      << rows[1];
  EXPECT_NE(rows[3].find(",0.35,1.2,1,0,1,2.5"), std::string::npos) << rows[3];  // judged, not below l_nrs, accepted
  // Three figures (all attempts: under the cap), each with the images and the map.
  for (int i = 0; i < 3; ++i) {
    const std::string png = request.out_dir + "/reloc_amcl_" + std::to_string(i) + ".png";
    ASSERT_TRUE(fs::exists(png)) << png;
    EXPECT_GT(Colours(png), 200u) << png;
  }
  EXPECT_TRUE(fs::exists(request.out_dir + "/plots/reloc_judgement_amcl.png"));
  // Stored beside the run and read back.
  const std::string stored = ReadFileToString(request.out_dir + "/runs/amcl/relocalizations.json").value();
  auto back = ParseRelocAttemptsJson(stored, "relocalizations.json");
  ASSERT_TRUE(back.ok()) << back.status().ToString();
  ASSERT_EQ(back->size(), 3u);
  EXPECT_EQ(RelocAttemptsCsv(*back, s.info().log_start), csv);
  EXPECT_EQ((*back)[2].candidates[1].pnp_inliers, 8);
  EXPECT_FALSE((*back)[0].observation.stable_place.has_value());
  EXPECT_FALSE((*back)[0].slide_lost_beams.has_value());
  ASSERT_TRUE((*back)[1].slide_lost_beams.has_value());
  EXPECT_EQ(*(*back)[1].slide_lost_beams, 3);
  EXPECT_DOUBLE_EQ((*back)[1].slide_direction_rad, 1.5);
  EXPECT_NE(rows[2].find(",3,"), std::string::npos) << rows[2];

  // A reusing report of the project finds the stored run and still explains it.
  request.reuse = true;
  auto again = WriteProjectReport(project_path, testing::Registry(), testing::PlotRenderer(), request);
  ASSERT_TRUE(again.ok()) << again.status().ToString();
  EXPECT_EQ(again->runs_reused, 1u);
  EXPECT_NE(ReadFileToString(again->index_html).value().find("<section id=reloc>"), std::string::npos);
  if (const char* keep = std::getenv("LOCSTUDIO_KEEP_RELOC_REPORT"))
    fs::copy(request.out_dir, keep, fs::copy_options::recursive);
}

TEST(RelocReportTest, ExplainsAcceptedFirstThenRefusedUpToTheCap) {
  std::vector<RelocAttempt> a(10);
  a[7].accepted = a[8].accepted = true;
  EXPECT_EQ(ExplainedAttempts(a, 6), (std::vector<std::size_t>{0, 1, 2, 3, 7, 8}));
  EXPECT_EQ(ExplainedAttempts(a, 1), (std::vector<std::size_t>{7}));
  EXPECT_TRUE(ExplainedAttempts({}, 6).empty());
}

// The figure's canvas: an image scaled into a box keeps its aspect and is
// centred; text leaves ink right of x and around its baseline only.
TEST(RelocReportTest, CanvasFitsImagesAndDrawsText) {
  Image fig = FilledImage(100, 100, {255, 255, 255});
  Image src = FilledImage(40, 20, {200, 0, 0});
  DrawImageFitted(fig, src, 0, 0, 100, 100);
  const auto red = [&](int x, int y) { return fig.data[static_cast<std::size_t>(y * 100 + x) * 3 + 1] == 0; };
  EXPECT_TRUE(red(50, 25));
  EXPECT_TRUE(red(0, 74));
  EXPECT_TRUE(red(99, 50));
  EXPECT_FALSE(red(50, 24));
  EXPECT_FALSE(red(50, 75));
  auto text = TextPainter::Create();
  ASSERT_TRUE(text.ok()) << text.status().ToString();
  Image canvas = FilledImage(200, 40, {255, 255, 255});
  const int advance = (*text)->Draw(canvas, 10, 30, "d_rs 0.229", 16, {0, 0, 0});
  EXPECT_EQ(advance, (*text)->Width("d_rs 0.229", 16));
  EXPECT_GT(advance, 50);
  int ink = 0, min_x = 200, max_x = 0, min_y = 40, max_y = 0;
  for (int y = 0; y < 40; ++y) {
    for (int x = 0; x < 200; ++x) {
      if (canvas.data[static_cast<std::size_t>(y * 200 + x) * 3] > 128) continue;
      ++ink, min_x = std::min(min_x, x), max_x = std::max(max_x, x), min_y = std::min(min_y, y),
             max_y = std::max(max_y, y);
    }
  }
  EXPECT_GT(ink, 60);
  EXPECT_GE(min_x, 10);
  EXPECT_LE(max_x, 10 + advance);
  EXPECT_GE(min_y, 30 - 16);
  EXPECT_LE(max_y, 30 + 6);  // the descender of '_'
}

}  // namespace
}  // namespace locstudio
