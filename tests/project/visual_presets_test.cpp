// The visual pipelines on the presets made for them, through a project and
// a session as the batch tool and the studio run them (RGB-TOF paper,
// "Accurate 3D Localization Using RGB-TOF Camera and IMU for Industrial
// Mobile Robots", Sec. 5):
//  * fast-textureless (white walls, 1-1.5 m/s, motion blur): visual
//    odometry loses track in stretches, and the VO+IMU EKF, which keeps
//    predicting with the gyro there, halves its error or better;
//  * static-corridor (posters on the walls, 1 m/s): our VO drifts no more
//    per 10 m than OpenCV's cv::rgbd odometry.
// The presets are cut short (the whole runs are in the report); the bounds
// are the acceptance figures, not this cut's measured values.

#include <gtest/gtest.h>

#include <filesystem>

#include "engine/project/session.h"
#include "engine/report/metrics.h"
#include "tests/testing/project_session.h"

namespace locstudio {
namespace {

namespace fs = std::filesystem;

std::unique_ptr<Session> OpenPreset(const std::string& preset, double duration_s,
                                    const std::vector<std::string>& pipelines) {
  const std::string scenario =
      (fs::path(LOCSTUDIO_PROJECT_TEST_SOURCE_DIR) / "projects" / preset / "scenario.yaml").string();
  std::string text = "name: " + preset + "-cut\ninput:\n  simulate: " + scenario +
                     "\n  set: [scenario.duration=" + std::to_string(duration_s) + "]\nmap:\n  build: ground_truth\n" +
                     "pipelines:\n";
  for (const auto& p : pipelines) text += "  - {name: " + p + ", pipeline: " + p + ", init: gt}\n";
  return testing::OpenProjectText(text, preset + "/project.yaml");
}

using testing::RunEvaluated;

TEST(VisualPresetsTest, FastTexturelessEkfHalvesTheVisualOdometryError) {
  auto session = OpenPreset("fast-textureless", 40.0, {"vo", "vio_ekf"});
  ASSERT_NE(session, nullptr);
  const std::size_t frames = session->log().Count(SensorKind::kRgbd);
  const auto vo = RunEvaluated(*session, 0);
  const auto ekf = RunEvaluated(*session, 1);
  ASSERT_TRUE(vo && ekf);
  // One pose per camera frame for both.
  EXPECT_EQ(vo->run.trajectory.size(), frames);
  EXPECT_EQ(ekf->run.trajectory.size(), frames);

  // The failure case happens: the VO loses track in stretches.
  const auto vo_health = VisualHealthOf(vo->run.diagnostics);
  ASSERT_TRUE(vo_health.has_value());
  EXPECT_GE(vo_health->failure_stretches, 1u);
  EXPECT_GT(vo_health->failed, frames / 50);
  // The EKF updates with the VO where it tracks (NIS there; none where it
  // failed, at the frame that re-anchors it after a loss and where the
  // gate rejected the update).
  const auto ekf_health = VisualHealthOf(ekf->run.diagnostics);
  ASSERT_TRUE(ekf_health.has_value());
  EXPECT_LE(ekf_health->nis_updates + ekf_health->failed, ekf_health->steps);
  EXPECT_GT(ekf_health->nis_updates, ekf_health->steps / 10);

  const double vo_rms = vo->evaluation->ate.translation_m.rmse;
  const double ekf_rms = ekf->evaluation->ate.translation_m.rmse;
  EXPECT_LE(ekf_rms, 0.5 * vo_rms) << "vo " << vo_rms << " m, vio_ekf " << ekf_rms << " m";
  EXPECT_LE(ekf->evaluation->rpe_table.rms, vo->evaluation->rpe_table.rms);
}

TEST(VisualPresetsTest, StaticCorridorOurVoDriftsNoMoreThanOpenCvs) {
  auto session = OpenPreset("static-corridor", 30.0, {"vo", "vo_opencv_rgbd"});
  ASSERT_NE(session, nullptr);
  const auto ours = RunEvaluated(*session, 0);
  const auto peer = RunEvaluated(*session, 1);
  ASSERT_TRUE(ours && peer);
  ASSERT_GT(ours->evaluation->drift_10m_m.count, 10u);
  ASSERT_GT(peer->evaluation->drift_10m_m.count, 10u);
  const double d_ours = ours->evaluation->drift_10m_m.mean, d_peer = peer->evaluation->drift_10m_m.mean;
  EXPECT_LE(d_ours, d_peer) << "vo " << d_ours << " m, vo_opencv_rgbd " << d_peer << " m per 10 m";
  EXPECT_LT(d_ours, 0.1);  // 1 % of the distance on textured walls
  EXPECT_LE(ours->evaluation->ate.translation_m.rmse, peer->evaluation->ate.translation_m.rmse);
}

}  // namespace
}  // namespace locstudio
