#include "engine/core/trajectory.h"

#include <algorithm>

#include "engine/core/check.h"

namespace locstudio {

namespace {
bool StampLess(const StampedPose& a, const StampedPose& b) { return a.stamp < b.stamp; }
}  // namespace

Trajectory::Trajectory(std::vector<StampedPose> poses) : poses_(std::move(poses)) {
  std::stable_sort(poses_.begin(), poses_.end(), StampLess);
}

void Trajectory::Add(Timestamp stamp, const Pose3& pose) {
  StampedPose sp{stamp, pose};
  if (poses_.empty() || poses_.back().stamp <= stamp) {
    poses_.push_back(sp);
    return;
  }
  poses_.insert(std::upper_bound(poses_.begin(), poses_.end(), sp, StampLess), sp);
}

Timestamp Trajectory::StartStamp() const {
  LS_CHECK(!poses_.empty());
  return poses_.front().stamp;
}

Timestamp Trajectory::EndStamp() const {
  LS_CHECK(!poses_.empty());
  return poses_.back().stamp;
}

std::optional<Pose3> Trajectory::At(Timestamp stamp, InterpolationMode mode) const {
  if (poses_.empty() || stamp < poses_.front().stamp || stamp > poses_.back().stamp) return std::nullopt;
  auto hi = std::lower_bound(poses_.begin(), poses_.end(), StampedPose{stamp, {}}, StampLess);
  if (hi->stamp == stamp) return hi->pose;
  auto lo = hi - 1;
  const double t = static_cast<double>(stamp - lo->stamp) / static_cast<double>(hi->stamp - lo->stamp);
  if (mode == InterpolationMode::kSE2) {
    return Pose3::FromPose2(Pose2::Interpolate(lo->pose.ToPose2(), hi->pose.ToPose2(), t));
  }
  return Pose3::Interpolate(lo->pose, hi->pose, t);
}

std::size_t Trajectory::ClosestIndex(Timestamp stamp) const {
  LS_CHECK(!poses_.empty());
  auto hi = std::lower_bound(poses_.begin(), poses_.end(), StampedPose{stamp, {}}, StampLess);
  if (hi == poses_.begin()) return 0;
  if (hi == poses_.end()) return poses_.size() - 1;
  auto lo = hi - 1;
  const auto i_hi = static_cast<std::size_t>(hi - poses_.begin());
  return (stamp - lo->stamp <= hi->stamp - stamp) ? i_hi - 1 : i_hi;
}

double Trajectory::PathLength() const {
  double length = 0.0;
  for (std::size_t i = 1; i < poses_.size(); ++i) {
    length += (poses_[i].pose.translation() - poses_[i - 1].pose.translation()).norm();
  }
  return length;
}

}  // namespace locstudio
