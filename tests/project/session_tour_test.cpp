// map.keyframes: tour — a keyframe library from a mapping tour of the
// simulated world — and the hybrid map handed to the pipelines that need
// keyframes (LocalizerEntry::needs_keyframes, Localizer::SetHybridMap).

#include <gtest/gtest.h>

#include <cmath>
#include <memory>

#include "engine/project/pipeline_run.h"
#include "engine/project/session.h"
#include "maps/lsmap_file.h"
#include "tests/testing/registry.h"
#include "tests/testing/test_data.h"

namespace locstudio {
namespace {

// A 6 x 4 m room with textured walls and a pillar, 10 s along three legs,
// the camera on at a low resolution.
constexpr char kRoomScenario[] = R"(scenario: {name: tour-room, seed: 7, duration: 10}
world:
  appearance: textured
  walls:
    - {box: [0, 0, 6, 4]}
    - {box: [2.8, 1.8, 3.2, 2.2]}
robot:
  speed: 0.8
  waypoints: [[1, 1], [5, 1], [5, 3], [1, 3]]
lidar: {rate: 5, beams: 90}
camera: {enabled: true, rate: 2, width: 160, height: 120, fx: 80, fy: 80}
)";

std::string ProjectText(const std::string& input, const std::string& map) {
  return "name: tour\ninput:\n" + input + "map: " + map + "\npipelines:\n  - {name: odom, pipeline: lidar_odom}\n";
}

class SessionTourTest : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    dir_ = new testing::TempDir();
    testing::WriteText(dir_->File("scenario.yaml"), kRoomScenario);
    auto project = Project::Parse(ProjectText("  simulate: scenario.yaml\n", "{build: world, keyframes: tour}"),
                                  dir_->File("project.yaml"), *testing::Registry());
    ASSERT_TRUE(project.ok()) << project.status().ToString();
    auto session = Session::Open(std::move(*project), testing::Registry());
    ASSERT_TRUE(session.ok()) << session.status().ToString();
    session_ = session->release();
  }
  static void TearDownTestSuite() {
    delete session_;
    delete dir_;
  }

  static testing::TempDir* dir_;
  static Session* session_;
};

testing::TempDir* SessionTourTest::dir_ = nullptr;
Session* SessionTourTest::session_ = nullptr;

TEST_F(SessionTourTest, TheTourGivesAKeyframeLibraryAlongThePathInTheSameWorld) {
  ASSERT_NE(session_, nullptr);
  const auto hybrid = session_->hybrid_map();
  ASSERT_NE(hybrid, nullptr);
  EXPECT_TRUE(hybrid->Validate().ok());
  ASSERT_NE(hybrid->Grid(kLocalizationGrid), nullptr);
  EXPECT_EQ(hybrid->Grid(kLocalizationGrid)->cells(), session_->map()->cells());
  // A keyframe at least every 1 s (and 0.5 m, 15 deg) of a tour that drives
  // every waypoint: longer than the run's 10 s when the path takes longer,
  // within 20 s here (at 5 Hz, 101 frames at most).
  ASSERT_GT(hybrid->keyframes.size(), 3u);
  EXPECT_LE(hybrid->keyframes.size(), 101u);
  EXPECT_EQ(session_->info().keyframe_source,
            "mapping tour (seed 1007, " + std::to_string(hybrid->keyframes.size()) + " keyframes)");
  std::size_t points = 0;
  int within_run = 0;
  for (const Keyframe& k : hybrid->keyframes) {
    EXPECT_EQ(k.gist.size(), kKeyframeGistSize);
    double energy = 0.0;
    for (float g : k.gist) energy += std::abs(static_cast<double>(g));
    EXPECT_GT(energy, 0.0) << k.id;
    points += k.PointCount();
    // The tour drives the run's path (no noise in the plan): its ground
    // truth is the run's at the keyframe's stamp, while the run lasts.
    if (const auto truth = session_->ground_truth().At(k.stamp)) {
      EXPECT_LT((truth->translation() - k.T_map_base.translation()).norm(), 1e-6) << k.id;
      ++within_run;
    }
    const Eigen::Vector3d p = k.T_map_base.translation();
    EXPECT_TRUE(p.x() > 0.5 && p.x() < 5.5 && p.y() > 0.5 && p.y() < 3.5) << p.transpose();
    for (const auto& q : k.points_map) {
      if (!q) continue;  // 3-D points on the walls of the room (or the pillar), below their 2.5 m height
      EXPECT_TRUE(q->x() > -0.2 && q->x() < 6.2 && q->y() > -0.2 && q->y() < 4.2 && q->z() > -0.1 && q->z() < 2.6)
          << q->transpose();
    }
  }
  EXPECT_GT(points, 20u * hybrid->keyframes.size());
  EXPECT_GT(within_run, 3);
  // Apart along the tour: the first and last keyframes metres apart.
  EXPECT_GT(
      (hybrid->keyframes.front().T_map_base.translation() - hybrid->keyframes.back().T_map_base.translation()).norm(),
      1.5);
  // The run itself keeps its own camera rate (2 Hz over 10 s).
  EXPECT_EQ(session_->info().count(SensorKind::kRgbd), 21u);
  EXPECT_GT(session_->info().tour_s, 0.0);
  EXPECT_EQ(session_->lsmap(), nullptr);  // no .lsmap to save into
}

TEST_F(SessionTourTest, OnAnLsmapTheTourReplacesItsKeyframesInTheRunsButNotInTheFile) {
  ASSERT_NE(session_, nullptr);
  HybridMap own = *session_->hybrid_map();
  own.keyframes.resize(2);  // a library of its own, smaller than the tour's
  ASSERT_TRUE(WriteLsmap(dir_->File("own.lsmap"), own).ok());
  auto project = Project::Parse(ProjectText("  simulate: scenario.yaml\n", "{file: own.lsmap, keyframes: tour}"),
                                dir_->File("project.yaml"), *testing::Registry());
  ASSERT_TRUE(project.ok()) << project.status().ToString();
  auto session = Session::Open(std::move(*project), testing::Registry());
  ASSERT_TRUE(session.ok()) << session.status().ToString();
  const Session& s = **session;
  ASSERT_NE(s.lsmap(), nullptr);
  EXPECT_EQ(s.lsmap()->keyframes.size(), 2u);  // what a Save into own.lsmap starts from
  ASSERT_NE(s.hybrid_map(), nullptr);
  EXPECT_EQ(s.hybrid_map()->keyframes.size(), session_->hybrid_map()->keyframes.size());
  EXPECT_EQ(s.info().keyframe_source, session_->info().keyframe_source);
  EXPECT_EQ(s.Inputs().hybrid_map, s.hybrid_map());
}

// The run's lens covered from 2 s to 6 s: the tour is recorded seeing, so
// the stretch it drives then has keyframes with features like the rest.
TEST(SessionTourCoveredTest, TheTourSeesWhereTheRunsLensIsCovered) {
  testing::TempDir dir;
  testing::WriteText(dir.File("scenario.yaml"), std::string(kRoomScenario) + "camera_covers: [{t: 2, duration: 4}]\n");
  auto project = Project::Parse(ProjectText("  simulate: scenario.yaml\n", "{build: world, keyframes: tour}"),
                                dir.File("project.yaml"), *testing::Registry());
  ASSERT_TRUE(project.ok()) << project.status().ToString();
  auto session = Session::Open(std::move(*project), testing::Registry());
  ASSERT_TRUE(session.ok()) << session.status().ToString();
  const auto hybrid = (*session)->hybrid_map();
  ASSERT_NE(hybrid, nullptr);
  int under_cover = 0;
  for (const Keyframe& k : hybrid->keyframes) {
    const double t = StampToSeconds(k.stamp);
    EXPECT_GT(k.keypoints.size(), 10u) << "keyframe at " << t << " s";
    if (t >= 2.0 && t < 6.0) ++under_cover;
  }
  // 0.8 m/s for 4 s: a keyframe every 0.5 m or 1 s, so 4 at least.
  EXPECT_GE(under_cover, 4);
}

TEST(SessionTourProjectTest, ATourNeedsASimulatedInputAndAMap) {
  auto with_log = Project::Parse(ProjectText("  log: some.log\n", "{file: map.yaml, keyframes: tour}"),
                                 "p/project.yaml", *testing::Registry());
  ASSERT_FALSE(with_log.ok());
  EXPECT_NE(with_log.status().message().find("map.keyframes"), std::string::npos) << with_log.status().message();
  EXPECT_NE(with_log.status().message().find("p/project.yaml:4"), std::string::npos) << with_log.status().message();
  auto without_map =
      Project::Parse(ProjectText("  simulate: s.yaml\n", "{keyframes: tour}"), "p/project.yaml", *testing::Registry());
  ASSERT_FALSE(without_map.ok());
  EXPECT_NE(without_map.status().message().find("map.keyframes"), std::string::npos);
  auto unknown = Project::Parse(ProjectText("  simulate: s.yaml\n", "{build: world, keyframes: lsmap}"),
                                "p/project.yaml", *testing::Registry());
  ASSERT_FALSE(unknown.ok());
  EXPECT_NE(unknown.status().message().find("map.keyframes"), std::string::npos) << unknown.status().message();
}

TEST(SessionTourProjectTest, TheTourSettingsAndTheKeyframesSectionRoundTrip) {
  auto p = Project::Parse(ProjectText("  simulate: s.yaml\n",
                                      "{build: world, keyframes: tour, tour_seed: 5, tour_camera_rate: 3}\n"
                                      "keyframes: {min_distance: 0.25, orb_features: 300}"),
                          "p/project.yaml", *testing::Registry());
  ASSERT_TRUE(p.ok()) << p.status().ToString();
  EXPECT_EQ(p->map.keyframes, "tour");
  EXPECT_EQ(p->map.tour_seed, 5);
  EXPECT_DOUBLE_EQ(p->map.tour_camera_rate_hz, 3.0);
  EXPECT_DOUBLE_EQ(p->keyframes.min_distance_m, 0.25);
  EXPECT_EQ(p->keyframes.orb_features, 300);
  auto again = Project::Parse(p->ToYaml(), "p/project.yaml", *testing::Registry());
  ASSERT_TRUE(again.ok()) << again.status().ToString() << "\n" << p->ToYaml();
  EXPECT_EQ(again->map.tour_seed, 5);
  EXPECT_DOUBLE_EQ(again->keyframes.min_distance_m, 0.25);
  EXPECT_EQ(again->keyframes.orb_features, 300);
}

// A pipeline that needs keyframes and records the hybrid map it was given.
struct ProbeRecord {
  std::shared_ptr<const HybridMap> given;
  int calls = 0;
  bool refuse = false;
};

class KeyframeProbe : public Localizer {
 public:
  explicit KeyframeProbe(ProbeRecord* record) : record_(record) {}
  std::string Name() const override { return "keyframe_probe"; }
  Status SetHybridMap(std::shared_ptr<const HybridMap> map) override {
    ++record_->calls;
    record_->given = std::move(map);
    return record_->refuse ? InvalidArgument("keyframe_probe: no keyframe of the kind it needs") : Status::Ok();
  }
  Status Reset(const InitialPose&) override { return Status::Ok(); }
  void Process(const SensorEvent&) override {}
  std::optional<PoseEstimate> Estimate() const override { return std::nullopt; }
  StepDiagnostics Diagnostics() const override { return {}; }

 private:
  ProbeRecord* record_;
};

class KeyframeProbeFactory : public LocalizerFactory {
 public:
  explicit KeyframeProbeFactory(ProbeRecord* record) : record_(record) {}
  std::vector<ConfigView> Parameters() override { return {}; }
  Expected<std::unique_ptr<Localizer>> Create(std::shared_ptr<const OccupancyGrid>, std::uint64_t) override {
    return std::unique_ptr<Localizer>(std::make_unique<KeyframeProbe>(record_));
  }

 private:
  ProbeRecord* record_;
};

TEST_F(SessionTourTest, APipelineThatNeedsKeyframesGetsTheHybridMapOrIsRefused) {
  ASSERT_NE(session_, nullptr);
  ProbeRecord record;
  LocalizerRegistry registry;
  LocalizerEntry entry;
  entry.name = "keyframe_probe";
  entry.needs_map = false;
  entry.needs_keyframes = true;
  entry.make_factory = [&record] { return std::make_unique<KeyframeProbeFactory>(&record); };
  registry.Add(entry);
  EXPECT_TRUE(DefaultPipelines(registry).empty());  // not every map has keyframes
  PipelineSpec spec;
  spec.name = "probe";
  spec.pipeline = "keyframe_probe";
  spec.init = "global";

  RunInputs inputs = session_->Inputs();
  ASSERT_EQ(inputs.hybrid_map, session_->hybrid_map());
  auto run = RunPipelineOnLog(registry, spec, inputs);
  ASSERT_TRUE(run.ok()) << run.status().ToString();
  EXPECT_EQ(record.calls, 1);
  EXPECT_EQ(record.given, session_->hybrid_map());

  record.refuse = true;  // its error stops the run
  auto refused = RunPipelineOnLog(registry, spec, inputs);
  ASSERT_FALSE(refused.ok());
  EXPECT_NE(refused.status().message().find("no keyframe of the kind"), std::string::npos);
  record.refuse = false;

  RunInputs without = inputs;
  without.hybrid_map = nullptr;
  auto missing = RunPipelineOnLog(registry, spec, without);
  ASSERT_FALSE(missing.ok());
  EXPECT_EQ(missing.status().message(),
            "pipeline 'keyframe_probe' (probe) needs a hybrid map with keyframes: map.file an .lsmap with a keyframe "
            "library, or map.keyframes: tour for a simulated input");
  auto empty = std::make_shared<HybridMap>(*inputs.hybrid_map);
  empty->keyframes.clear();
  without.hybrid_map = empty;
  EXPECT_FALSE(RunPipelineOnLog(registry, spec, without).ok());
  EXPECT_EQ(record.calls, 2);  // neither refused run built the localizer
}

}  // namespace
}  // namespace locstudio
