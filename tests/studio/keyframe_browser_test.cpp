// The keyframe browser on a real keyframe library: the fast-textureless
// preset's loop (textured walls, 20 s, camera at 3 Hz) simulated, its
// keyframes built by the library builder from the true poses, then browsed
// and queried through the widget. Retrieval of a keyframe by its own GIST
// must put it first at distance 0; a camera frame between keyframes must
// retrieve a keyframe close to where the robot truly was.

#include "widgets/studio/keyframe_browser.h"

#include <gtest/gtest.h>

#include <QApplication>
#include <QDir>
#include <QImage>
#include <QLabel>
#include <QPixmap>
#include <QSignalSpy>
#include <QTableWidget>
#include <cstdlib>
#include <memory>

#include "engine/sim/scenario.h"
#include "engine/sim/simulator.h"
#include "engine/vision/keyframe_builder.h"
#include "maps/hybrid_map.h"
#include "widgets/studio/keyframes.h"

namespace locstudio {
namespace {

class KeyframeBrowserTest : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    auto scenario =
        LoadScenarioFile(std::string(LOCSTUDIO_TEST_SOURCE_DIR) + "/projects/fast-textureless/scenario.yaml");
    ASSERT_TRUE(scenario.ok()) << scenario.status().message();
    scenario->settings.duration_s = 20.0;
    scenario->world.appearance = "textured";
    for (WallSegment& w : scenario->walls) w.appearance.clear();
    scenario->camera.enabled = true;
    scenario->camera.rate_hz = 3.0;
    auto sim = Simulate(*scenario);
    ASSERT_TRUE(sim.ok()) << sim.status().message();
    auto shared = std::make_shared<SimulationResult>(std::move(*sim));
    log_ = std::shared_ptr<const SensorLog>(shared, &shared->log);
    truth_ = std::make_shared<Trajectory>();
    log_->ForEach<GroundTruthPose>([](const GroundTruthPose& p) { truth_->Add(p.stamp, p.T_world_base); });
    auto source = InMemoryLogSource(log_);
    auto library = BuildKeyframeLibrary(*source, *truth_, KeyframeBuilderConfig{});
    ASSERT_TRUE(library.ok()) << library.status().message();
    auto map = std::make_shared<HybridMap>();
    map->keyframes = std::move(library->keyframes);
    map_ = map;
  }
  static void TearDownTestSuite() {
    map_.reset();
    truth_.reset();
    log_.reset();
  }

  static void Save(QWidget& w, const char* name) {
    const char* dir = std::getenv("LOCSTUDIO_SCREENSHOT_DIR");
    if (dir == nullptr || *dir == '\0') return;
    QDir().mkpath(dir);
    w.grab().save(QString("%1/%2.png").arg(dir, name));
  }

  static inline std::shared_ptr<const SensorLog> log_;
  static inline std::shared_ptr<Trajectory> truth_;
  static inline std::shared_ptr<const HybridMap> map_;
};

TEST_F(KeyframeBrowserTest, WithoutALibraryItSaysHowToGetOne) {
  KeyframeBrowser browser;
  EXPECT_EQ(browser.keyframeCount(), 0);
  EXPECT_EQ(browser.selected(), -1);
  EXPECT_FALSE(browser.runQuery(KeyframeBrowser::QuerySource::kSelectedKeyframe, 5));
  EXPECT_TRUE(browser.hits().empty());
  EXPECT_FALSE(browser.gistPicture()->hasGist());
  browser.setLibrary(std::make_shared<HybridMap>());
  EXPECT_EQ(browser.keyframeCount(), 0);
}

TEST_F(KeyframeBrowserTest, ShowsAKeyframesImageFeaturesAndGist) {
  ASSERT_GE(map_->keyframes.size(), 10u);
  KeyframeBrowser browser;
  browser.resize(420, 640);
  browser.setLog(log_, *truth_);
  QSignalSpy selected(&browser, &KeyframeBrowser::keyframeSelected);
  browser.setLibrary(map_);
  EXPECT_EQ(browser.keyframeCount(), static_cast<int>(map_->keyframes.size()));
  EXPECT_EQ(browser.selected(), 0);

  const int k = 7;
  browser.select(k);
  EXPECT_EQ(browser.selected(), k);
  ASSERT_EQ(selected.count(), 2);  // 0 on load, then k
  EXPECT_EQ(selected.last().at(0).toInt(), k);
  browser.select(k);  // the same again: no signal
  EXPECT_EQ(selected.count(), 2);
  browser.select(-1);  // out of range: ignored
  EXPECT_EQ(browser.selected(), k);

  const Keyframe& kf = map_->keyframes[k];
  ASSERT_GT(kf.keypoints.size(), 50u);
  EXPECT_EQ(browser.keypointsDrawn(), static_cast<int>(kf.keypoints.size()));
  ASSERT_FALSE(browser.imageLabel()->pixmap().isNull());
  EXPECT_TRUE(browser.gistPicture()->hasGist());
  browser.show();
  QApplication::processEvents();
  // The GIST picture draws spokes: many pixels differ from the background.
  const QImage gist = const_cast<GistPicture*>(browser.gistPicture())->grab().toImage();
  int lit = 0;
  for (int y = 0; y < gist.height(); ++y) {
    for (int x = 0; x < gist.width(); ++x) lit += qGray(gist.pixel(x, y)) > 120;
  }
  EXPECT_GT(lit, gist.width() * gist.height() / 50);
  Save(browser, "keyframe_browser");
}

TEST_F(KeyframeBrowserTest, AKeyframeRetrievesItselfFirstAtDistanceZero) {
  KeyframeBrowser browser;
  browser.setLibrary(map_);
  const int k = static_cast<int>(map_->keyframes.size()) / 2;
  browser.select(k);
  QSignalSpy changed(&browser, &KeyframeBrowser::queryChanged);
  ASSERT_TRUE(browser.runQuery(KeyframeBrowser::QuerySource::kSelectedKeyframe, 5));
  ASSERT_EQ(browser.hits().size(), 5u);
  EXPECT_EQ(browser.hits()[0].index, k);
  EXPECT_FLOAT_EQ(static_cast<float>(browser.hits()[0].distance), 0.0f);
  ASSERT_TRUE(browser.hits()[0].offset_m.has_value());
  EXPECT_DOUBLE_EQ(*browser.hits()[0].offset_m, 0.0);
  for (std::size_t i = 1; i < browser.hits().size(); ++i) {
    EXPECT_GE(browser.hits()[i].distance, browser.hits()[i - 1].distance);
    EXPECT_NE(browser.hits()[i].index, k);
  }
  ASSERT_EQ(changed.count(), 1);
  EXPECT_EQ(changed.last().at(0).value<std::vector<int>>().size(), 5u);
  EXPECT_EQ(browser.resultsTable()->rowCount(), 5);
  EXPECT_EQ(browser.resultsTable()->item(0, 1)->text(), QString::number(k + 1));

  // A click on a result shows that keyframe.
  QSignalSpy selected(&browser, &KeyframeBrowser::keyframeSelected);
  auto* table = const_cast<QTableWidget*>(browser.resultsTable());
  emit table->cellClicked(2, 0);
  EXPECT_EQ(browser.selected(), browser.hits()[2].index);
  EXPECT_EQ(selected.count(), 1);
}

TEST_F(KeyframeBrowserTest, TheCameraFrameAtTheCursorRetrievesANearbyKeyframe) {
  KeyframeBrowser browser;
  browser.setLibrary(map_);
  browser.setLog(log_, *truth_);
  // Camera frames that are not keyframes, from the second half of the drive.
  std::vector<Timestamp> stamps;
  log_->ForEach<RgbdFrame>([&](const RgbdFrame& f) {
    const bool keyframe = std::any_of(map_->keyframes.begin(), map_->keyframes.end(),
                                      [&](const Keyframe& kf) { return kf.stamp == f.stamp; });
    if (!keyframe) stamps.push_back(f.stamp);
  });
  ASSERT_GE(stamps.size(), 10u);
  int near = 0, asked = 0;
  for (std::size_t i = stamps.size() / 2; i < stamps.size(); i += 3) {
    browser.setCursor(stamps[i]);
    ASSERT_TRUE(browser.runQuery(KeyframeBrowser::QuerySource::kCameraAtCursor, 3))
        << browser.statusText().toStdString();
    ASSERT_FALSE(browser.hits().empty());
    ASSERT_TRUE(browser.hits()[0].offset_m.has_value());
    EXPECT_GT(browser.hits()[0].distance, 0.0);  // not a keyframe's own image
    near += *browser.hits()[0].offset_m <= 1.0;
    ++asked;
  }
  EXPECT_GE(near, (asked * 8 + 9) / 10) << near << " of " << asked << " within 1 m";
  // Before the log's first camera frame there is nothing to query with.
  browser.setCursor(log_->StartStamp() - 1);
  EXPECT_FALSE(browser.runQuery(KeyframeBrowser::QuerySource::kCameraAtCursor, 3));
  EXPECT_TRUE(browser.statusText().contains("no camera frame"));
}

TEST_F(KeyframeBrowserTest, LibraryMarkersSitAtTheCameras) {
  const auto markers = LibraryKeyframes(map_->keyframes);
  ASSERT_EQ(markers.size(), map_->keyframes.size());
  for (std::size_t i = 0; i < markers.size(); ++i) {
    EXPECT_EQ(markers[i].library_index, static_cast<int>(i));
    EXPECT_EQ(markers[i].stamp, map_->keyframes[i].stamp);
    const Eigen::Vector3d c = map_->keyframes[i].T_map_camera().translation();
    EXPECT_NEAR(markers[i].T_map_camera.x(), c.x(), 1e-9);
    EXPECT_NEAR(markers[i].T_map_camera.y(), c.y(), 1e-9);
    // The heading is the optical axis on the floor, near the base's heading for a forward camera.
    const double d = std::remainder(markers[i].T_map_camera.yaw() - map_->keyframes[i].T_map_base.Yaw(), 2 * M_PI);
    EXPECT_LT(std::abs(d), 0.2);
  }
  const Pose2& m = markers[3].T_map_camera;
  EXPECT_EQ(NearestKeyframe(markers, {m.x() + 0.02, m.y()}, 0.1), 3);
}

}  // namespace
}  // namespace locstudio
