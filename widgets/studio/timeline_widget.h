#pragma once
// TimelineWidget: a scrubber over the log's time with play/pause and a
// speed choice. One cursor time (ns) that the map, camera and plots follow.
// Under the slider, a health lane for one run: stretches where the run's
// tracking failed (visual odometry lost: motion unknown) in red, where the
// lost-track detector flagged it in orange, and the VO+IMU EKF's normalized
// innovation squared as a line (scaled to the lane; the chi-square 95 %
// bound of its dimension, when given, as a dashed line). Under it, for a
// run of the consensus filter, the crowd-aware lane (consensus_lane.h), and
// for a relocalizing run the relocalization lane (reloc_lane.h): a marker per
// attempt, accepted green, refused grey; clicking one asks for its explainer.

#include <utility>
#include <vector>

#include <QString>
#include <QWidget>

#include "engine/core/time.h"

class QSlider;
class QLabel;
class QToolButton;
class QComboBox;
class QTimer;

namespace locstudio {

class ConsensusLane;
class RelocLane;
class Trajectory;
struct RunResult;
struct StepDiagnostics;

class HealthLane : public QWidget {
  Q_OBJECT

 public:
  explicit HealthLane(QWidget* parent = nullptr);
  void setRange(Timestamp start, Timestamp end);
  void setCursor(Timestamp stamp);
  // One run's per-step diagnostics (copied in the parts drawn); empty: none.
  void setHealth(const std::vector<StepDiagnostics>& diagnostics, const QString& run_name, double nis_bound = 0.0);
  using Span = std::pair<Timestamp, Timestamp>;
  const std::vector<Span>& failureSpans() const { return failed_; }
  const std::vector<Span>& lostSpans() const { return lost_; }
  const std::vector<std::pair<Timestamp, double>>& nis() const { return nis_; }
  QSize sizeHint() const override { return {200, 12}; }

 protected:
  void paintEvent(QPaintEvent* event) override;

 private:
  double XOf(Timestamp t) const;
  Timestamp start_ = 0;
  Timestamp end_ = 0;
  Timestamp cursor_ = 0;
  std::vector<Span> failed_;
  std::vector<Span> lost_;
  std::vector<std::pair<Timestamp, double>> nis_;
  double nis_top_ = 1.0;
  double nis_bound_ = 0.0;
};

class TimelineWidget : public QWidget {
  Q_OBJECT

 public:
  explicit TimelineWidget(QWidget* parent = nullptr);

  void setRange(Timestamp start, Timestamp end);
  void setCursor(Timestamp stamp);
  Timestamp cursor() const { return cursor_; }
  bool isPlaying() const;
  void setPlaying(bool on);
  void setSpeed(double factor);
  HealthLane* healthLane() const { return lane_; }
  ConsensusLane* consensusLane() const { return consensus_; }
  // The run the consensus lane shows (null: none); the timeline grows by the
  // lane's height while it shows one (a run with consensus modes).
  void setConsensusRun(const RunResult* run, const Trajectory& ground_truth, const QString& run_name);
  RelocLane* relocLane() const { return reloc_; }
  // The run the relocalization lane shows (null or no attempts: hidden).
  void setRelocRun(const RunResult* run, const QString& run_name);

 signals:
  void cursorChanged(long long stamp);
  // A relocalization marker was clicked: attempt `index` of the lane's run.
  void relocAttemptClicked(int index);

 private:
  void advance();
  void updateLabel();
  QSlider* slider_;
  HealthLane* lane_;
  ConsensusLane* consensus_;
  RelocLane* reloc_;
  QLabel* label_;
  QToolButton* play_;
  QComboBox* speed_;
  QTimer* timer_;
  Timestamp start_ = 0;
  Timestamp end_ = 0;
  Timestamp cursor_ = 0;
  qint64 last_tick_ms_ = 0;
  void updateHeight();
};

}  // namespace locstudio
