#pragma once
// Trajectory: stamped poses, sorted by stamp, with interpolation.

#include <optional>
#include <string>
#include <vector>

#include "engine/core/pose.h"
#include "engine/core/time.h"

namespace locstudio {

struct StampedPose {
  Timestamp stamp = 0;
  Pose3 pose;  // T_world_body
};

enum class InterpolationMode {
  kSE3,  // translation linear, rotation slerp
  kSE2,  // planar: constant twist in the x-y plane, z and tilt dropped
};

class Trajectory {
 public:
  Trajectory() = default;
  explicit Trajectory(std::vector<StampedPose> poses);  // sorts (stable) by stamp

  // Inserts keeping the order; a pose with the same stamp as an existing one
  // goes after it.
  void Add(Timestamp stamp, const Pose3& pose);
  void Add(Timestamp stamp, const Pose2& pose) { Add(stamp, Pose3::FromPose2(pose)); }

  bool empty() const { return poses_.empty(); }
  std::size_t size() const { return poses_.size(); }
  const StampedPose& operator[](std::size_t i) const { return poses_[i]; }
  const std::vector<StampedPose>& poses() const { return poses_; }
  std::vector<StampedPose>::const_iterator begin() const { return poses_.begin(); }
  std::vector<StampedPose>::const_iterator end() const { return poses_.end(); }

  Timestamp StartStamp() const;
  Timestamp EndStamp() const;

  // Pose at `stamp`, interpolated between the two neighbouring poses.
  // nullopt outside [StartStamp(), EndStamp()] or when empty.
  std::optional<Pose3> At(Timestamp stamp, InterpolationMode mode = InterpolationMode::kSE3) const;

  // Index of the pose whose stamp is closest to `stamp` (ties: earlier).
  // Requires a non-empty trajectory.
  std::size_t ClosestIndex(Timestamp stamp) const;

  // Length of the path through all positions, metres.
  double PathLength() const;

  std::string name;  // shown in legends and tables, e.g. "amcl" or "ground truth"

 private:
  std::vector<StampedPose> poses_;
};

}  // namespace locstudio
