#include "engine/sim/synthetic_run.h"

#include <cmath>

#include "engine/core/rng.h"

namespace locstudio {

namespace {

// Pose on a rounded-rectangle loop at arc length s (counter-clockwise,
// starting at the lower-left straight, heading +x).
Pose2 LoopPose(double s, double w, double h) {
  const double r = 0.25 * std::min(w, h);  // corner radius
  const double lx = w - 2 * r, ly = h - 2 * r;
  const double corner = 0.5 * M_PI * r;
  const double perimeter = 2 * lx + 2 * ly + 4 * corner;
  s = std::fmod(s, perimeter);
  if (s < 0) s += perimeter;
  struct Segment {
    double length;
    bool arc;
  };
  const Segment segments[] = {{lx, false}, {corner, true}, {ly, false}, {corner, true},
                              {lx, false}, {corner, true}, {ly, false}, {corner, true}};
  Pose2 start(r, 0.0, 0.0);
  for (const auto& seg : segments) {
    if (s <= seg.length) {
      if (!seg.arc) return start * Pose2(s, 0.0, 0.0);
      const double a = s / r;
      return start * Pose2(r * std::sin(a), r * (1 - std::cos(a)), a);
    }
    start = seg.arc ? start * Pose2(r, r, 0.5 * M_PI) : start * Pose2(seg.length, 0.0, 0.0);
    s -= seg.length;
  }
  return start;
}

}  // namespace

const FieldTable<SyntheticRunConfig>& SyntheticRunConfig::Fields() {
  using C = SyntheticRunConfig;
  static const auto table =
      FieldTable<C>()
          .Double("duration", &C::duration_s, "s", 1.0, 36000.0, "length of the run")
          .Double("rate", &C::rate_hz, "Hz", 0.1, 1000.0, "pose rate of truth and estimate")
          .Double("speed", &C::speed_mps, "m/s", 0.01, 10.0, "driving speed along the loop")
          .Double("loop_width", &C::loop_width_m, "m", 2.0, 1000.0, "outer width of the corridor loop")
          .Double("loop_height", &C::loop_height_m, "m", 2.0, 1000.0, "outer height of the corridor loop")
          .Double("drift_translation_sigma", &C::drift_translation_sigma, "1/sqrt(m)", 0.0, 1.0,
                  "random-walk translation drift of the estimate per travelled metre")
          .Double("drift_rotation_sigma", &C::drift_rotation_sigma_rad, "rad/sqrt(m)", 0.0, 1.0,
                  "random-walk heading drift of the estimate per travelled metre")
          .Double("correction_interval", &C::correction_interval_s, "s", 0.0, 3600.0,
                  "how often the estimate is pulled back toward truth (0 = never)")
          .Double("correction_gain", &C::correction_gain, "", 0.0, 1.0, "fraction of the error a correction removes")
          .Int("gt_points", &C::gt_points, "", 0, 1000, "number of pre-surveyed ground-truth points")
          .Int("seed", &C::seed, "", 0, 2147483647, "random seed");
  return table;
}

Status SyntheticRunConfig::Validate() const {
  if (duration_s * rate_hz > 1e7) return InvalidArgument("duration: duration x rate exceeds 10 million poses");
  return Status::Ok();
}

SyntheticRun MakeSyntheticRun(const SyntheticRunConfig& c) {
  Rng rng(static_cast<std::uint64_t>(c.seed));
  SyntheticRun run;
  run.ground_truth.name = "ground truth";
  run.estimate.name = "estimate";
  const auto steps = static_cast<long>(std::floor(c.duration_s * c.rate_hz)) + 1;
  const double dt = 1.0 / c.rate_hz;
  const auto correction_every =
      c.correction_interval_s > 0 ? std::max(1L, std::lround(c.correction_interval_s * c.rate_hz)) : 0L;
  Pose2 truth_prev = LoopPose(0.0, c.loop_width_m, c.loop_height_m);
  Pose2 est = truth_prev;
  for (long k = 0; k < steps; ++k) {
    const Timestamp stamp = SecondsToStamp(static_cast<double>(k) * dt);
    const Pose2 truth = LoopPose(c.speed_mps * static_cast<double>(k) * dt, c.loop_width_m, c.loop_height_m);
    if (k > 0) {
      // Dead reckoning: apply the true increment with noise that grows with
      // the distance travelled.
      const Pose2 delta = truth_prev.Inverse() * truth;
      const double d = std::hypot(delta.x(), delta.y());
      const double st = c.drift_translation_sigma * std::sqrt(d);
      const double sr = c.drift_rotation_sigma_rad * std::sqrt(d);
      est = est *
            Pose2(delta.x() + rng.Gaussian(0, st), delta.y() + rng.Gaussian(0, st), delta.yaw() + rng.Gaussian(0, sr));
      if (correction_every > 0 && k % correction_every == 0) {
        const Pose2 err = truth.Inverse() * est;  // est relative to truth
        est = truth * Pose2(err.x() * (1 - c.correction_gain), err.y() * (1 - c.correction_gain),
                            err.yaw() * (1 - c.correction_gain));
      }
    }
    run.ground_truth.Add(stamp, truth);
    run.estimate.Add(stamp, est);
    truth_prev = truth;
  }
  for (int i = 0; i < c.gt_points; ++i) {
    // Spread over the run, away from its ends.
    const double t = c.duration_s * (i + 0.5) / c.gt_points;
    const Timestamp stamp = SecondsToStamp(std::round(t * c.rate_hz) / c.rate_hz);
    const Pose2 p = run.ground_truth.At(stamp)->ToPose2();
    run.gt_points.push_back({"P" + std::to_string(i + 1), stamp, p.x(), p.y(), p.yaw(), true});
  }
  return run;
}

}  // namespace locstudio
