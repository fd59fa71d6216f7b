#include "widgets/studio/consensus_lane.h"

#include <algorithm>
#include <cmath>

#include <QMouseEvent>
#include <QPainter>
#include <QToolTip>

#include "engine/core/trajectory.h"
#include "engine/pipeline/runner.h"

namespace locstudio {

namespace {

// Mode bands, flow bands and error lines (LOE, PL, VOE, output).
const QColor kModeColor[3] = {QColor(70, 120, 210), QColor(150, 150, 150), QColor(60, 170, 90)};
const QColor kFlowColor[5] = {QColor(85, 85, 85), QColor(225, 225, 225), QColor(210, 65, 65), QColor(225, 160, 30),
                              QColor(30, 175, 195)};
const QColor kErrorColor[4] = {QColor(80, 140, 255), QColor(240, 70, 70), QColor(70, 200, 100), QColor(250, 215, 40)};
const QColor kPeopleColor(227, 119, 194);
const char* const kInputName[4] = {"LOE", "PL", "VOE", "output"};

constexpr double kModeH = 6.0, kFlowH = 5.0, kGap = 1.0;

std::optional<double> ErrorAt(const Trajectory& gt, Timestamp stamp, double x, double y) {
  if (!std::isfinite(x) || !std::isfinite(y) || gt.empty()) return std::nullopt;
  const auto g = gt.At(stamp, InterpolationMode::kSE2);
  if (!g) return std::nullopt;
  return std::hypot(x - g->translation().x(), y - g->translation().y());
}

}  // namespace

ConsensusTrack ConsensusTrack::Build(const RunResult& run, const Trajectory& ground_truth) {
  ConsensusTrack t;
  std::vector<double> errors;
  for (const StepDiagnostics& d : run.diagnostics) {
    if (d.consensus_mode < 0) continue;
    Step s;
    s.stamp = d.stamp;
    s.mode = d.consensus_mode;
    s.people = d.people;
    s.flow_direction = d.flow_direction;
    s.flow_velocity = d.flow_velocity;
    s.flow_corrected = d.flow_corrected;
    for (std::size_t k = 0; k < 3; ++k) s.error_m[k] = ErrorAt(ground_truth, d.stamp, d.inputs[k].x, d.inputs[k].y);
    if (!run.trajectory.empty()) {
      const auto& out = run.trajectory[run.trajectory.ClosestIndex(d.stamp)];
      if (out.stamp == d.stamp) {
        s.error_m[3] = ErrorAt(ground_truth, d.stamp, out.pose.translation().x(), out.pose.translation().y());
      }
    }
    for (const auto& e : s.error_m) {
      if (e) errors.push_back(*e);
    }
    t.max_people = std::max(t.max_people, s.people);
    if (!t.modes.empty() && t.modes.back().mode == s.mode) {
      t.modes.back().to = s.stamp;
    } else {
      if (!t.modes.empty()) t.modes.back().to = s.stamp;  // a span lasts to the next step
      t.modes.push_back({s.stamp, s.stamp, s.mode});
    }
    t.steps.push_back(s);
  }
  t.error_top_m = 0.1;
  if (!errors.empty()) {
    const std::size_t k = (errors.size() - 1) * 95 / 100;
    std::nth_element(errors.begin(), errors.begin() + static_cast<std::ptrdiff_t>(k), errors.end());
    t.error_top_m = std::max(t.error_top_m, 1.2 * errors[k]);
  }
  return t;
}

const ConsensusTrack::Step* ConsensusTrack::StepAt(Timestamp stamp) const {
  if (steps.empty()) return nullptr;
  auto it = std::upper_bound(steps.begin(), steps.end(), stamp, [](Timestamp t, const Step& s) { return t < s.stamp; });
  return it == steps.begin() ? &steps.front() : &*std::prev(it);
}

ConsensusLane::ConsensusLane(QWidget* parent) : QWidget(parent) {
  setMinimumHeight(40);
  setSizePolicy(QSizePolicy::Expanding, QSizePolicy::Fixed);
  setMouseTracking(true);
  hide();
}

const char* ConsensusLane::ModeName(int mode) {
  switch (mode) {
    case 0: return "LiDAR (LOE + PL)";
    case 1: return "all (LOE + PL + VOE)";
    case 2: return "visual (VOE)";
    default: return "no mode";
  }
}

const char* ConsensusLane::FlowName(int direction) {
  switch (direction) {
    case 0: return "stop";
    case 1: return "forward";
    case 2: return "back";
    case 3: return "left";
    case 4: return "right";
    default: return "no flow";
  }
}

void ConsensusLane::setRange(Timestamp start, Timestamp end) {
  start_ = start;
  end_ = std::max(start, end);
  update();
}

void ConsensusLane::setCursor(Timestamp stamp) {
  cursor_ = stamp;
  if (!track_.empty()) setToolTip(captionAt(stamp));
  update();
}

void ConsensusLane::setRun(const RunResult* run, const Trajectory& ground_truth, const QString& run_name) {
  track_ = run != nullptr ? ConsensusTrack::Build(*run, ground_truth) : ConsensusTrack{};
  run_name_ = run_name;
  setVisible(!track_.empty());
  setToolTip(track_.empty() ? QString() : captionAt(cursor_));
  update();
}

QString ConsensusLane::captionAt(Timestamp stamp) const {
  const ConsensusTrack::Step* s = track_.StepAt(stamp);
  if (s == nullptr) return tr("No consensus-filter run");
  QString text = QString::fromStdString(FormatSeconds(s->stamp - start_, 1)) + " s";
  if (!run_name_.isEmpty()) text = run_name_ + " · " + text;
  text += " · " + QString::fromLatin1(ModeName(s->mode));
  if (s->people >= 0) text += " · " + tr("%n people", nullptr, s->people);
  if (s->flow_direction >= 0) {
    text += " · " + tr("flow %1").arg(QString::fromLatin1(FlowName(s->flow_direction)));
    if (std::isfinite(s->flow_velocity)) text += " " + QString::number(s->flow_velocity, 'f', 2) + " m/s";
    if (s->flow_corrected) text += tr(", corrected");
  }
  QStringList errors;
  for (std::size_t k = 0; k < s->error_m.size(); ++k) {
    if (s->error_m[k]) errors << QString("%1 %2 m").arg(kInputName[k]).arg(*s->error_m[k], 0, 'f', 2);
  }
  if (!errors.isEmpty()) text += " · " + tr("error ") + errors.join(", ");
  return text;
}

double ConsensusLane::XOf(Timestamp t) const {
  if (end_ <= start_) return 0.0;
  return static_cast<double>(t - start_) / static_cast<double>(end_ - start_) * width();
}

Timestamp ConsensusLane::TimeAt(double x) const {
  if (width() <= 0) return start_;
  return start_ + static_cast<Timestamp>(std::clamp(x / width(), 0.0, 1.0) * static_cast<double>(end_ - start_));
}

void ConsensusLane::paintErrors(QPainter& p, double top, double h) const {
  p.setRenderHint(QPainter::Antialiasing);
  auto y_of = [&](double v, double scale) { return top + h - 1.0 - std::min(1.0, v / scale) * (h - 2.0); };
  // The people count: a step line on its own scale (the run's largest count).
  if (track_.max_people > 0) {
    QPolygonF people;
    for (const auto& s : track_.steps) {
      if (s.people < 0) continue;
      const double y = y_of(s.people, track_.max_people);
      if (!people.isEmpty()) people << QPointF(XOf(s.stamp), people.back().y());
      people << QPointF(XOf(s.stamp), y);
    }
    p.setPen(QPen(kPeopleColor, 1.5));
    p.drawPolyline(people);
  }
  for (std::size_t k = 0; k < 4; ++k) {
    QPolygonF line;
    auto flush = [&] {
      if (line.size() > 1) p.drawPolyline(line);
      line.clear();
    };
    p.setPen(QPen(kErrorColor[k], k == 3 ? 1.6 : 1.1));
    for (const auto& s : track_.steps) {
      if (!s.error_m[k]) {
        flush();
        continue;
      }
      line << QPointF(XOf(s.stamp), y_of(*s.error_m[k], track_.error_top_m));
    }
    flush();
  }
}

void ConsensusLane::paintEvent(QPaintEvent* /*event*/) {
  QPainter p(this);
  p.fillRect(rect(), QColor(40, 40, 40));
  const double h = height();
  for (const auto& m : track_.modes) {
    if (m.mode < 0 || m.mode > 2) continue;
    p.fillRect(QRectF(XOf(m.from), 0, std::max(1.0, XOf(m.to) - XOf(m.from)), kModeH), kModeColor[m.mode]);
  }
  const double flow_top = kModeH + kGap;
  for (std::size_t i = 0; i < track_.steps.size(); ++i) {
    const auto& s = track_.steps[i];
    const Timestamp to = i + 1 < track_.steps.size() ? track_.steps[i + 1].stamp : s.stamp;
    if (s.flow_direction >= 0 && s.flow_direction <= 4) {
      p.fillRect(QRectF(XOf(s.stamp), flow_top, std::max(1.0, XOf(to) - XOf(s.stamp)), kFlowH),
                 kFlowColor[s.flow_direction]);
    }
    if (s.flow_corrected) p.fillRect(QRectF(XOf(s.stamp), flow_top, 1.0, 2.0), QColor(250, 215, 40));
  }
  const double plot_top = flow_top + kFlowH + kGap;
  paintErrors(p, plot_top, h - plot_top);
  p.setRenderHint(QPainter::Antialiasing, false);
  p.setPen(QPen(QColor(200, 200, 200), 1.0));
  p.setFont(QFont(font().family(), 7));
  p.drawText(QRectF(2, plot_top, width() - 4, h - plot_top), Qt::AlignRight | Qt::AlignTop,
             tr("err ≤ %1 m · people ≤ %2").arg(track_.error_top_m, 0, 'f', 2).arg(track_.max_people));
  p.setPen(QPen(Qt::white, 1.0));
  p.drawLine(QPointF(XOf(cursor_), 0), QPointF(XOf(cursor_), h));
}

void ConsensusLane::mouseMoveEvent(QMouseEvent* event) {
  if (!track_.empty())
    QToolTip::showText(event->globalPosition().toPoint(), captionAt(TimeAt(event->position().x())), this);
  QWidget::mouseMoveEvent(event);
}

}  // namespace locstudio
