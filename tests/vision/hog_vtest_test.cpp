// HogPeopleDetector (engine/vision/people_detector.h) on real pedestrians:
// OpenCV's vtest.avi (Debian's opencv-doc) against the hand-labelled people
// of tests/data/vtest_people.csv (its header gives the labelling rule).
//
// Two measures, both printed:
//  - boxes: detections matched greedily (by falling score) to labelled
//    people; a detection matches an unmatched person when the person's box
//    and the detection's inner person box have IoU >= 0.5. The inner box is
//    the part of the 64 x 128 HOG window the person fills in the training
//    set (Dalal & Triggs' INRIA windows: 16 px margin above and below, the
//    body about half the window's width): the centre 50 % of the width and
//    75 % of the height. Precision = matched / detections, recall = matched
//    / labelled people.
//  - counts: per frame, min(detected, labelled) people are counted right;
//    precision and recall of the count over all frames.
// Recall is also given for people at least 96 px tall (the body height in
// the window at scale 1). The detector runs with its defaults but upscale
// 1.5: vtest's people are 60-150 px tall. LOCSTUDIO_HOG_VTEST_DUMP=<folder>
// writes the frames with the labels and detections as PNG.
#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>
#include <string>
#include <vector>

#include <gtest/gtest.h>
#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <opencv2/videoio.hpp>

#include "engine/vision/people_detector.h"
#include "tests/testing/test_data.h"

namespace locstudio {
namespace {

constexpr const char* kVideo = "/usr/share/doc/opencv-doc/examples/data/vtest.avi";

struct LabelledFrame {
  int index = 0;
  std::vector<PersonBox> people;
};

std::string SourceDir() {
  const char* src = std::getenv("LOCSTUDIO_SOURCE_DIR");
  return src != nullptr && *src != '\0' ? src : LOCSTUDIO_TEST_SOURCE_DIR;
}

std::vector<LabelledFrame> ReadLabels() {
  std::ifstream in(SourceDir() + "/tests/data/vtest_people.csv");
  EXPECT_TRUE(in.good()) << "tests/data/vtest_people.csv missing";
  std::vector<LabelledFrame> frames;
  std::string line;
  while (std::getline(in, line)) {
    if (line.empty() || line[0] == '#' || line.rfind("frame", 0) == 0) continue;
    std::stringstream row(line);
    std::string index, count, boxes;
    std::getline(row, index, ',');
    std::getline(row, count, ',');
    std::getline(row, boxes);
    LabelledFrame f;
    f.index = std::stoi(index);
    std::stringstream list(boxes);
    std::string box;
    while (std::getline(list, box, ';')) {
      float x0, y0, x1, y1;
      EXPECT_EQ(std::sscanf(box.c_str(), "%f %f %f %f", &x0, &y0, &x1, &y1), 4) << line;
      f.people.push_back({x0, y0, x1 - x0, y1 - y0, 0.0});
    }
    EXPECT_EQ(static_cast<int>(f.people.size()), std::stoi(count)) << line;
    frames.push_back(std::move(f));
  }
  return frames;
}

// The labelled frames of the video as RGB images.
std::map<int, Image> ReadFrames(const std::vector<LabelledFrame>& labels) {
  std::map<int, Image> out;
  cv::VideoCapture video(kVideo);
  EXPECT_TRUE(video.isOpened()) << kVideo;
  const int last = labels.empty() ? -1 : labels.back().index;
  cv::Mat bgr, rgb;
  for (int i = 0; i <= last && video.read(bgr); ++i) {
    const bool wanted = std::any_of(labels.begin(), labels.end(), [i](const LabelledFrame& f) { return f.index == i; });
    if (!wanted) continue;
    cv::cvtColor(bgr, rgb, cv::COLOR_BGR2RGB);
    Image image;
    image.width = rgb.cols;
    image.height = rgb.rows;
    image.channels = 3;
    image.data.assign(rgb.data, rgb.data + rgb.total() * 3);
    out[i] = std::move(image);
  }
  return out;
}

double Iou(const PersonBox& a, const PersonBox& b) {
  const double ix = std::max(0.0f, std::min(a.x + a.w, b.x + b.w) - std::max(a.x, b.x));
  const double iy = std::max(0.0f, std::min(a.y + a.h, b.y + b.h) - std::max(a.y, b.y));
  const double inter = ix * iy;
  return inter / (static_cast<double>(a.w * a.h + b.w * b.h) - inter);
}

PersonBox InnerBox(const PersonBox& d) { return {d.x + 0.25f * d.w, d.y + 0.125f * d.h, 0.5f * d.w, 0.75f * d.h, 0}; }

// The frame with the labelled people (red) and the detections' inner boxes (green, with their score).
void Dump(const std::string& path, const Image& rgb, const std::vector<PersonBox>& people,
          const std::vector<PersonBox>& found) {
  cv::Mat m(rgb.height, rgb.width, CV_8UC3, const_cast<std::uint8_t*>(rgb.data.data())), bgr;
  cv::cvtColor(m, bgr, cv::COLOR_RGB2BGR);
  auto rect = [](const PersonBox& b) {
    return cv::Rect(static_cast<int>(b.x), static_cast<int>(b.y), static_cast<int>(b.w), static_cast<int>(b.h));
  };
  for (const PersonBox& p : people) cv::rectangle(bgr, rect(p), {0, 0, 255}, 1);
  for (const PersonBox& d : found) {
    const PersonBox b = InnerBox(d);
    cv::rectangle(bgr, rect(b), {0, 255, 0}, 1);
    cv::putText(bgr, std::to_string(d.score).substr(0, 4), {static_cast<int>(b.x), static_cast<int>(b.y)},
                cv::FONT_HERSHEY_PLAIN, 0.8, {0, 255, 0});
  }
  cv::imwrite(path, bgr);
}

struct Tally {
  int detections = 0, people = 0, matched = 0;
  int tall_people = 0, tall_matched = 0;
  int count_right = 0, counted = 0;
  double Precision() const { return detections > 0 ? static_cast<double>(matched) / detections : 0.0; }
  double Recall() const { return people > 0 ? static_cast<double>(matched) / people : 0.0; }
  double TallRecall() const { return tall_people > 0 ? static_cast<double>(tall_matched) / tall_people : 0.0; }
  double CountPrecision() const { return counted > 0 ? static_cast<double>(count_right) / counted : 0.0; }
  double CountRecall() const { return people > 0 ? static_cast<double>(count_right) / people : 0.0; }
};

void Score(std::vector<PersonBox> found, const std::vector<PersonBox>& people, Tally* t) {
  std::sort(found.begin(), found.end(), [](const PersonBox& a, const PersonBox& b) { return a.score > b.score; });
  std::vector<bool> taken(people.size(), false);
  for (const PersonBox& d : found) {
    int best = -1;
    double best_iou = 0.5;
    for (std::size_t j = 0; j < people.size(); ++j) {
      const double iou = Iou(InnerBox(d), people[j]);
      if (!taken[j] && iou >= best_iou) best = static_cast<int>(j), best_iou = iou;
    }
    if (best < 0) continue;
    taken[static_cast<std::size_t>(best)] = true;
    ++t->matched;
    if (people[static_cast<std::size_t>(best)].h >= 96.0f) ++t->tall_matched;
  }
  for (const PersonBox& p : people) t->tall_people += p.h >= 96.0f ? 1 : 0;
  t->detections += static_cast<int>(found.size());
  t->people += static_cast<int>(people.size());
  t->counted += static_cast<int>(found.size());
  t->count_right += static_cast<int>(std::min(found.size(), people.size()));
}

TEST(HogVtestTest, PrecisionAndRecallOnHandLabelledPedestrians) {
  if (!std::filesystem::exists(kVideo)) {
    const std::string why = std::string("pedestrian video not found: ") + kVideo + " (Debian package opencv-doc)";
    if (testing::DataRequired()) FAIL() << why;
    GTEST_SKIP() << why;
  }
  const std::vector<LabelledFrame> labels = ReadLabels();
  ASSERT_GE(labels.size(), 30u);
  const std::map<int, Image> frames = ReadFrames(labels);
  ASSERT_EQ(frames.size(), labels.size());
  HogPeopleConfig config;
  config.upscale = 1.5;  // vtest's people are 60-150 px tall, the window's body 96 px
  const HogPeopleDetector hog(config);
  Tally t;
  for (const LabelledFrame& f : labels) {
    Expected<std::vector<PersonBox>> found = hog.Detect(frames.at(f.index));
    ASSERT_TRUE(found.ok()) << found.status().ToString();
    Score(*found, f.people, &t);
    if (const char* dump = std::getenv("LOCSTUDIO_HOG_VTEST_DUMP")) {
      Dump(std::string(dump) + "/vtest_" + std::to_string(f.index) + ".png", frames.at(f.index), f.people, *found);
    }
  }
  std::printf(
      "vtest HOG (upscale %.2f, %zu frames, %d people, %d >= 96 px): boxes precision %.3f recall %.3f "
      "(>= 96 px: %.3f); counts precision %.3f recall %.3f; %d detections\n",
      config.upscale, labels.size(), t.people, t.tall_people, t.Precision(), t.Recall(), t.TallRecall(),
      t.CountPrecision(), t.CountRecall(), t.detections);
  // Measured: boxes 0.712 / 0.810 (>= 96 px: 0.875), counts 0.851 / 0.969.
  EXPECT_GE(t.Precision(), 0.65);
  EXPECT_GE(t.Recall(), 0.75);
  EXPECT_GE(t.TallRecall(), 0.8);
  EXPECT_GE(t.CountPrecision(), 0.8);
  EXPECT_GE(t.CountRecall(), 0.92);
}

// PeopleCounter with HOG on real frames: the worker thread changes nothing
// but the wall time (every frame due: rate = the video's 10 Hz).
TEST(HogVtestTest, CounterGivesTheSameCountsAndBoxesWithAndWithoutTheWorker) {
  if (!std::filesystem::exists(kVideo)) {
    const std::string why = std::string("pedestrian video not found: ") + kVideo + " (Debian package opencv-doc)";
    if (testing::DataRequired()) FAIL() << why;
    GTEST_SKIP() << why;
  }
  std::vector<LabelledFrame> labels = ReadLabels();
  labels.resize(std::min<std::size_t>(labels.size(), 8));
  const std::map<int, Image> frames = ReadFrames(labels);
  std::vector<std::vector<PeopleCount>> runs;
  for (const bool worker : {false, true}) {
    PeopleCounterConfig config;
    config.rate_hz = 10.0;
    config.worker = worker;
    PeopleCounter counter(config, {}, 1);
    ASSERT_TRUE(counter.Reset().ok());
    std::vector<PeopleCount> counts;
    std::size_t k = 0;
    for (const auto& [index, image] : frames) {
      Expected<PeopleCount> c = counter.Process(static_cast<Timestamp>(index) * 100'000'000, k++, image);
      ASSERT_TRUE(c.ok()) << c.status().ToString();
      counts.push_back(*c);
    }
    EXPECT_GT(counter.DetectorSeconds(), 0.0);
    runs.push_back(std::move(counts));
  }
  int people = 0;
  for (std::size_t i = 0; i < runs[0].size(); ++i) {
    EXPECT_EQ(runs[0][i].valid, i > 0) << "frame " << i << ": the first count comes one period late";
    EXPECT_EQ(runs[0][i].count, runs[1][i].count) << i;
    EXPECT_EQ(runs[0][i].stamp, runs[1][i].stamp) << i;
    ASSERT_EQ(runs[0][i].boxes.size(), runs[1][i].boxes.size()) << i;
    for (std::size_t b = 0; b < runs[0][i].boxes.size(); ++b) {
      EXPECT_EQ(runs[0][i].boxes[b].x, runs[1][i].boxes[b].x);
      EXPECT_EQ(runs[0][i].boxes[b].score, runs[1][i].boxes[b].score);
    }
    people += runs[0][i].count;
  }
  EXPECT_GT(people, 0);
}

}  // namespace
}  // namespace locstudio
