// SimulateToSink into NativeDatasetStreamWriter (what `simulate` does) gives
// the dataset that writing Simulate's in-memory log gives, file for file,
// with the camera on and off; the sink sees the events in log order and an
// error of the sink stops the run.

#include <gtest/gtest.h>

#include <filesystem>
#include <map>

#include "engine/core/file_util.h"
#include "engine/io/native_dataset.h"
#include "engine/io/native_dataset_stream_writer.h"
#include "engine/sim/scenario.h"
#include "engine/sim/simulator.h"
#include "tests/sim/sim_test_util.h"
#include "tests/testing/test_data.h"

namespace locstudio {
namespace {

namespace fs = std::filesystem;

std::map<std::string, std::string> FolderFiles(const fs::path& folder) {
  std::map<std::string, std::string> files;
  for (const auto& e : fs::recursive_directory_iterator(folder)) {
    if (e.is_regular_file()) files[fs::relative(e.path(), folder).string()] = *ReadFileToString(e.path().string());
  }
  return files;
}

// A small room with people walking and the camera at 160 x 120.
Scenario CameraRoom() {
  Scenario sc = sim_testing::RoomScenario(10, 6);
  sc.settings.duration_s = 1.0;
  sc.waypoints = {{1, 1, 0, 0}, {8, 4, 0, 0}};
  sc.people = {{}};
  sc.people[0].count = 2;
  sc.people[0].has_spawn_box = true;
  sc.people[0].spawn_min = {3, 2};
  sc.people[0].spawn_max = {7, 5};
  sc.camera.enabled = true;
  sc.camera.width = 160;
  sc.camera.height = 120;
  sc.camera.fx = sc.camera.fy = 130;
  return sc;
}

// The dynamic corridor (people, noise, a kidnap-free path) for 6 s, no camera.
Scenario Corridor() {
  auto sc = LoadScenarioFile((sim_testing::PresetDir("dynamic-corridor") / "scenario.yaml").string());
  EXPECT_TRUE(sc.ok()) << sc.status().ToString();
  sc->settings.duration_s = 6.0;
  sc->camera.enabled = false;
  return *sc;
}

void ExpectStreamedEqualsWritten(const Scenario& sc, std::size_t expected_files) {
  testing::TempDir tmp;
  NativeDatasetWriteOptions options;
  options.png_compression = 1;
  auto in_memory = Simulate(sc);
  ASSERT_TRUE(in_memory.ok()) << in_memory.status().ToString();
  ASSERT_TRUE(WriteNativeDataset(tmp.File("written"), in_memory->log, options).ok());

  auto writer = NativeDatasetStreamWriter::Open(tmp.File("streamed"), options);
  ASSERT_TRUE(writer.ok()) << writer.status().ToString();
  auto streamed = SimulateToSink(sc, (*writer)->Sink());
  ASSERT_TRUE(streamed.ok()) << streamed.status().ToString();
  EXPECT_TRUE(streamed->log.empty());  // the events went to the writer
  const Status s = (*writer)->Finish(streamed->log);
  ASSERT_TRUE(s.ok()) << s.ToString();

  const auto a = FolderFiles(tmp.path() / "written"), b = FolderFiles(tmp.path() / "streamed");
  EXPECT_EQ(a.size(), expected_files);
  ASSERT_EQ(a.size(), b.size());
  for (const auto& [rel, bytes] : a) {
    ASSERT_EQ(b.count(rel), 1u) << rel;
    EXPECT_TRUE(b.at(rel) == bytes) << rel;
  }
}

TEST(SimulateStreamTest, StreamedDatasetEqualsTheWrittenLogWithTheCamera) {
  // dataset.yaml, laser, odometry, imu, rgbd, ground truth, 31 x (rgb, depth).
  ExpectStreamedEqualsWritten(CameraRoom(), 6u + 2u * 31u);
}

TEST(SimulateStreamTest, StreamedDatasetEqualsTheWrittenLogWithoutTheCamera) {
  ExpectStreamedEqualsWritten(Corridor(), 6u);
}

TEST(SimulateStreamTest, TheSinkGetsSimulatesEventsInLogOrder) {
  const Scenario sc = Corridor();
  auto in_memory = Simulate(sc);
  ASSERT_TRUE(in_memory.ok());
  std::vector<SensorEvent> seen;
  auto r = SimulateToSink(sc, [&](SensorEvent&& e) {
    seen.push_back(std::move(e));
    return Status::Ok();
  });
  ASSERT_TRUE(r.ok()) << r.status().ToString();
  const SensorLog& log = in_memory->log;
  ASSERT_EQ(seen.size(), log.size());
  for (std::size_t i = 0; i < seen.size(); ++i) {
    ASSERT_EQ(seen[i].index(), log[i].index()) << i;
    ASSERT_EQ(StampOf(seen[i]), StampOf(log[i])) << i;
  }
  EXPECT_EQ(r->log.params, log.params);
  EXPECT_EQ(r->people.size(), in_memory->people.size());
}

TEST(SimulateStreamTest, ASinkErrorStopsTheSimulationAndIsItsResult) {
  int calls = 0;
  auto r =
      SimulateToSink(CameraRoom(), [&](SensorEvent&&) { return ++calls == 40 ? IoError("disk full") : Status::Ok(); });
  ASSERT_FALSE(r.ok());
  EXPECT_EQ(r.status().code(), StatusCode::kIoError);
  EXPECT_EQ(r.status().message(), "disk full");
  EXPECT_EQ(calls, 40);
}

}  // namespace
}  // namespace locstudio
