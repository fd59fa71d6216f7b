#pragma once
// RelocLane: the timeline's relocalization lane for one run of a
// relocalizing pipeline (engine/reloc/reloc_attempt.h): a marker at each
// attempt's stamp, green where the pose update was accepted, grey where it
// was refused. Clicking a marker emits attemptClicked with its index in the
// run's attempts (the studio opens the explainer, reloc_explainer.h). The
// lane stays hidden for runs without attempts.

#include <vector>

#include <QString>
#include <QWidget>

#include "engine/core/time.h"

namespace locstudio {

struct RelocAttempt;

class RelocLane : public QWidget {
  Q_OBJECT

 public:
  explicit RelocLane(QWidget* parent = nullptr);
  void setRange(Timestamp start, Timestamp end);
  void setCursor(Timestamp stamp);
  // The run's attempts (copied: stamp and verdict); empty hides the lane.
  void setAttempts(const std::vector<RelocAttempt>& attempts, const QString& run_name);
  struct Marker {
    Timestamp stamp = 0;
    bool accepted = false;
  };
  const std::vector<Marker>& markers() const { return markers_; }
  // The marker's x in the lane (pixels), for clicks and tests.
  double xOf(Timestamp t) const;
  // The attempt under x (within 5 px, the nearest), or -1.
  int attemptAt(double x) const;
  QSize sizeHint() const override { return {200, 12}; }

 signals:
  void attemptClicked(int index);

 protected:
  void paintEvent(QPaintEvent* event) override;
  void mousePressEvent(QMouseEvent* event) override;

 private:
  Timestamp start_ = 0;
  Timestamp end_ = 0;
  Timestamp cursor_ = 0;
  std::vector<Marker> markers_;
};

}  // namespace locstudio
