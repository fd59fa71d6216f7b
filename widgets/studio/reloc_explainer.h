#pragma once
// RelocExplainer: why a relocalization attempt was accepted or refused
// (Chen et al., "A Study of Sensor-Fusion Mechanism for Mobile Robot Global
// Localization", Secs. 5-6), the studio's twin of the report's explainer
// figure (engine/report/reloc_explain.h): the query image, the top-k
// retrieved keyframes with their d_rs (Eq. 1), the candidates ranked by
// their Scan2Map score (Eq. 4) against the current pose's beside a crop of
// the map with the clusters (widgets/studio/reloc_map_crop.h), Eq. 5's
// d_pose against T_pose, and the verdict with its reason. A non-modal dialog the
// timeline's relocalization lane opens.

#include <optional>

#include <QDialog>
#include <QString>

#include "engine/core/pose.h"
#include "engine/core/time.h"
#include "engine/reloc/reloc_attempt.h"
#include "engine/sensors/image.h"

class QLabel;
class QTableWidget;
class QHBoxLayout;

namespace locstudio {

struct HybridMap;
class OccupancyGrid;

class RelocExplainer : public QDialog {
  Q_OBJECT

 public:
  explicit RelocExplainer(QWidget* parent = nullptr);
  static constexpr int kTopK = 5;
  // Shows attempt `index` of `run_name`; `map` gives the keyframe images
  // (null: none), `query` the camera frame at the attempt (nullopt: none),
  // `grid` the map crop (null: none) with `truth` the ground truth at the
  // attempt (nullopt: none).
  void setAttempt(const RelocAttempt& attempt, int index, const QString& run_name, Timestamp log_start,
                  const HybridMap* map, const std::optional<Image>& query, const OccupancyGrid* grid = nullptr,
                  const std::optional<Pose2>& truth = std::nullopt);
  int index() const { return index_; }
  const RelocAttempt& attempt() const { return attempt_; }
  QString verdictText() const;
  QString judgementText() const;
  bool showsQueryImage() const;
  int thumbnailCount() const;  // keyframe thumbnails with an image
  bool showsMapCrop() const;
  QTableWidget* candidates() const { return candidates_; }

 private:
  void fillThumbnails(const HybridMap* map);
  void fillCandidates();
  RelocAttempt attempt_;
  int index_ = -1;
  QLabel* title_;
  QLabel* query_;
  QLabel* map_crop_;
  QHBoxLayout* thumbs_;
  QTableWidget* candidates_;
  QLabel* judgement_;
  QLabel* verdict_;
  int thumbnails_with_image_ = 0;
};

}  // namespace locstudio
