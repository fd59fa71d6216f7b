#pragma once
// ConsensusLane: the timeline's crowd-aware lane for a run of the visually
// adaptive consensus filter (Kang & Lee, "Robust robot localization with
// visually adaptive consensus filters in dynamic corridor environments",
// Sec. 3.2-3.3), so a user sees where the filter switched and why:
//  * top band: Algorithm 3's consensus mode per step, LiDAR (LOE + PL, blue),
//    all (LOE + PL + VOE, grey) or visual (VOE, green);
//  * second band: Algorithm 1's optical-flow direction (stop dark grey,
//    forward white, back red, left amber, right cyan), with a yellow tick
//    where Eq. (6)'s v/L correction was applied;
//  * below: each input's position error against the ground truth (LOE
//    blue, PL red, VOE green, the filter's output yellow: the paper's
//    Fig. 10-13 colours), on one scale (its 95th percentile), and the people
//    count (Algorithm 2) as a magenta step line on its own scale.
// Hovering shows the step under the mouse as text (captionAt); the lane's
// tooltip says what the cursor's step is. The lane stays hidden for runs
// whose diagnostics carry no consensus mode.

#include <array>
#include <optional>
#include <vector>

#include <QString>
#include <QWidget>

#include "engine/core/time.h"

class QPainter;

namespace locstudio {

struct StepDiagnostics;
struct RunResult;
class Trajectory;

// What the lane draws, Qt-free: built once per run.
struct ConsensusTrack {
  struct ModeSpan {
    Timestamp from = 0, to = 0;
    int mode = -1;  // StepDiagnostics::consensus_mode
  };
  struct Step {
    Timestamp stamp = 0;
    int mode = -1, people = -1, flow_direction = -1;
    double flow_velocity = 0.0;
    bool flow_corrected = false;
    // Position error (m) against the ground truth at the step: LOE, PL,
    // VOE, then the filter's output; nullopt where there is none.
    std::array<std::optional<double>, 4> error_m;
  };
  std::vector<Step> steps;
  std::vector<ModeSpan> modes;  // consecutive steps of one mode, to the next step
  int max_people = 0;
  double error_top_m = 1.0;  // the error scale's top (95th percentile, at least 0.1 m)
  bool empty() const { return modes.empty(); }

  // Steps with a consensus mode, errors against `ground_truth` (interpolated
  // at each step; none outside its span or without it).
  static ConsensusTrack Build(const RunResult& run, const Trajectory& ground_truth);
  // The last step at or before `stamp` (the first when all are later); null when empty.
  const Step* StepAt(Timestamp stamp) const;
};

class ConsensusLane : public QWidget {
  Q_OBJECT

 public:
  explicit ConsensusLane(QWidget* parent = nullptr);
  void setRange(Timestamp start, Timestamp end);
  void setCursor(Timestamp stamp);
  // A run (null: none) and the log's ground truth; shows the lane when the
  // run's diagnostics carry consensus modes, hides it otherwise.
  void setRun(const RunResult* run, const Trajectory& ground_truth, const QString& run_name);
  const ConsensusTrack& track() const { return track_; }
  // "12.3 s · visual (VOE) · 3 people · flow forward 0.42 m/s, corrected ·
  // error LOE 0.52 m, PL 0.31 m, VOE 0.12 m, output 0.10 m".
  QString captionAt(Timestamp stamp) const;
  QSize sizeHint() const override { return {200, 44}; }

  static const char* ModeName(int mode);
  static const char* FlowName(int direction);

 protected:
  void paintEvent(QPaintEvent* event) override;
  void mouseMoveEvent(QMouseEvent* event) override;

 private:
  double XOf(Timestamp t) const;
  Timestamp TimeAt(double x) const;
  void paintErrors(QPainter& p, double top, double h) const;
  Timestamp start_ = 0;
  Timestamp end_ = 0;
  Timestamp cursor_ = 0;
  QString run_name_;
  ConsensusTrack track_;
};

}  // namespace locstudio
