#pragma once
// KeyframeBrowser: the hybrid map's keyframe library in the studio (the
// global-localization paper's map, "A Study of Sensor-Fusion Mechanism for
// Mobile Robot Global Localization", section 4).
//
//  - Browse: one keyframe at a time (spin box, previous / next, or a click on
//    its glyph in the map): its colour image with the ORB keypoints drawn
//    over it (green: the keypoint has a 3-D point, section 5.3; orange: no
//    depth there), its stamp, pose and counts, and its GIST (section 5.1) as
//    a picture: the 4 x 4 tiles, in each a polar glyph with one spoke per
//    Gabor filter, pointing along the image structure the filter responds to
//    (perpendicular to the filter's wave vector), its length the tile's
//    energy for that filter averaged over R, G, B and scaled to the largest
//    of the descriptor; the three scales in three colours (finest outermost).
//  - Query: the GIST of a chosen frame (the keyframe shown, or the log's
//    camera frame at the timeline cursor, whose GIST is computed here) against
//    the whole library (engine/vision/gist_index.h, L2 = Eq. 1 with p = 2):
//    the top-n keyframes with their distances and, where the query's true pose
//    is known (a keyframe's pose, the log's ground truth at the frame), how far
//    each retrieved keyframe is from it. A click on a result shows that
//    keyframe.
//
// Images are decoded on demand (a library holds thousands); nothing here
// writes the map.

#include <QWidget>
#include <memory>
#include <optional>
#include <vector>

#include "engine/core/time.h"
#include "engine/core/trajectory.h"

class QComboBox;
class QLabel;
class QPushButton;
class QSpinBox;
class QTableWidget;

namespace locstudio {

struct HybridMap;
class SensorLog;
class GistIndex;
class GistExtractor;
class GistPicture;

struct KeyframeQueryHit {
  int index = -1;                  // into the library's keyframes
  double distance = 0.0;           // GIST L2 distance
  std::optional<double> offset_m;  // from the query's true position, where known
};

class KeyframeBrowser : public QWidget {
  Q_OBJECT

 public:
  explicit KeyframeBrowser(QWidget* parent = nullptr);
  ~KeyframeBrowser() override;

  // The library to browse (null or without keyframes: a placeholder); the
  // log and its ground truth give the camera-frame queries.
  void setLibrary(std::shared_ptr<const HybridMap> map);
  void setLog(std::shared_ptr<const SensorLog> log, Trajectory ground_truth);
  void setCursor(Timestamp stamp) { cursor_ = stamp; }

  int keyframeCount() const;
  int selected() const { return selected_; }  // -1: none
  void select(int index);

  enum class QuerySource { kSelectedKeyframe = 0, kCameraAtCursor = 1 };
  // Runs the query; false (with the reason in statusText()) when there is
  // nothing to query with.
  bool runQuery(QuerySource source, int top_n);
  const std::vector<KeyframeQueryHit>& hits() const { return hits_; }
  QString statusText() const;

  // The parts, for tests and screenshots.
  const QLabel* imageLabel() const { return image_; }
  const GistPicture* gistPicture() const { return gist_; }
  const QTableWidget* resultsTable() const { return results_; }
  int keypointsDrawn() const { return keypoints_drawn_; }

 signals:
  void keyframeSelected(int index);
  // The retrieved keyframes (indices into the library), best first.
  void queryChanged(const std::vector<int>& indices);

 private:
  void showSelected();
  void showHits(const QString& what);
  std::optional<std::vector<float>> cameraGistAtCursor(Timestamp* stamp);

  std::shared_ptr<const HybridMap> map_;
  std::shared_ptr<const SensorLog> log_;
  Trajectory ground_truth_;
  Timestamp cursor_ = 0;
  Timestamp start_ = 0;  // the log's first stamp: times are shown from it
  std::unique_ptr<GistIndex> index_;
  std::unique_ptr<GistExtractor> extractor_;
  int selected_ = -1;
  int keypoints_drawn_ = 0;
  std::vector<KeyframeQueryHit> hits_;

  QLabel* summary_ = nullptr;
  QSpinBox* number_ = nullptr;
  QPushButton* prev_ = nullptr;
  QPushButton* next_ = nullptr;
  QLabel* details_ = nullptr;
  QLabel* image_ = nullptr;
  GistPicture* gist_ = nullptr;
  QComboBox* source_ = nullptr;
  QSpinBox* top_n_ = nullptr;
  QPushButton* find_ = nullptr;
  QLabel* query_status_ = nullptr;
  QTableWidget* results_ = nullptr;
};

// The GIST glyph picture (see the header comment); public for tests.
class GistPicture : public QWidget {
  Q_OBJECT

 public:
  explicit GistPicture(QWidget* parent = nullptr);
  // 960 values in engine/vision/gist.h's layout; empty: blank.
  void setGist(std::vector<float> gist);
  bool hasGist() const { return !gist_.empty(); }
  QSize sizeHint() const override { return {200, 200}; }

 protected:
  void paintEvent(QPaintEvent* event) override;

 private:
  std::vector<float> gist_;
};

}  // namespace locstudio
