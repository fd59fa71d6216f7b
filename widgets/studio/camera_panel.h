#pragma once
// CameraPanel: the colour image of the RGB-D frame nearest the timeline
// cursor, or a placeholder when the log has no camera. With a visual run set
// (setRun), the frame's features are drawn over it, as that run saw them
// (FrameFeatures kept per step): detected keypoints grey, descriptor matches
// yellow with a line to where they were in the matched keyframe, RANSAC
// inliers green; for the consensus filter (VACF) also the people detector's
// boxes with their scores (magenta) and the optical-flow tracks as arrows
// (cyan); a caption gives the counts (people, flow direction), or says the
// step failed.
//
// The frame on display is the last one at or before the cursor; with a run
// set that kept features for some frames only (the consensus filter steps
// on the laser scans, 10 Hz, and keeps the frame before each scan), the
// last frame the run kept features for, so the overlay is always drawn on
// the image it was found in. The caption's step is the run's first step at
// or after that frame (the step that used it).

#include <QLabel>

#include "engine/core/time.h"

namespace locstudio {

class SensorLog;
class RgbdFrame;
struct RunResult;
struct FrameFeatures;
struct StepDiagnostics;

class CameraPanel : public QLabel {
  Q_OBJECT

 public:
  explicit CameraPanel(QWidget* parent = nullptr);
  void setLog(const SensorLog* log);
  void setCursor(Timestamp stamp);
  // The run whose features are overlaid (null: none). Not owned; the caller
  // keeps it alive while set.
  void setRun(const RunResult* run, const QString& name = {});
  bool showsImage() const { return shows_image_; }
  // The stamp of the RGB-D frame on display, -1 when none.
  Timestamp shownStamp() const { return shows_image_ ? shown_ : -1; }
  // The overlay on display: its features (null when none) and caption.
  const FrameFeatures* shownFeatures() const { return shown_features_; }
  QString caption() const { return caption_; }

 private:
  // Picks the frame for cursor_ (see the header) and redraws when it
  // changed or `force`; false when there is no frame to show.
  bool showFrame(bool force);
  void redraw();
  const SensorLog* log_ = nullptr;
  Timestamp cursor_ = -1;
  const RunResult* run_ = nullptr;
  const RgbdFrame* frame_ = nullptr;  // in log_, on display
  QString run_name_;
  Timestamp shown_ = -1;
  bool shows_image_ = false;
  const FrameFeatures* shown_features_ = nullptr;
  QString caption_;
};

}  // namespace locstudio
