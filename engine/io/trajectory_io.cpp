#include "engine/io/trajectory_io.h"

#include <Eigen/SVD>
#include <algorithm>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <memory>
#include <string_view>
#include <unordered_map>
#include <vector>

#include "engine/core/file_util.h"
#include "engine/core/parse.h"
#include "engine/core/time.h"
#include "engine/io/text_reader.h"

namespace locstudio {

namespace {

constexpr std::size_t kTumValues = 8;
constexpr std::size_t kKittiValues = 12;
constexpr Duration kKittiDefaultPeriod = kNanosPerSecond / 10;  // 10 Hz, the KITTI camera rate
constexpr double kMaxOrthonormalityError = 1e-3;
// Two lines with one stamp: the TUM benchmark's own ground truth has a few,
// their poses a millimetre apart (stamps printed to 0.1 ms at 100 Hz); the
// later one is kept, as associate.py does. Farther apart, the file holds two
// trajectories or a bad clock, and the evaluation would be meaningless.
constexpr double kDuplicateStampTolerance_m = 0.05;
constexpr double kDuplicateStampTolerance_rad = 0.05;

// A token as shown in an error message: at most 32 characters, control and
// non-ASCII bytes replaced, so a garbled file still gives a readable message.
std::string Quote(std::string_view token) {
  std::string out = "'";
  for (std::size_t i = 0; i < token.size() && i < 32; ++i) {
    const auto c = static_cast<unsigned char>(token[i]);
    out += (c >= 0x20 && c < 0x7f) ? static_cast<char>(c) : '?';
  }
  if (token.size() > 32) out += "...";
  return out + "'";
}

// Skipped lines: blank ones and '#' comments.
bool IsContentLine(std::string_view line) {
  const std::string_view t = TrimWhitespace(line);
  return !t.empty() && t.front() != '#';
}

// Values separated by spaces, tabs or commas (as the TUM scripts accept).
std::vector<std::string_view> SplitValues(std::string& line) {
  std::replace(line.begin(), line.end(), ',', ' ');
  return SplitWhitespace(line);
}

std::string TrajectoryName(const std::string& path) { return std::filesystem::path(path).stem().string(); }

// Shortest text that parses back to exactly `value`.
void AppendDouble(std::string* out, double value) {
  char buf[64];
  const auto result = std::to_chars(buf, buf + sizeof(buf), value);
  out->append(buf, result.ptr);
}

// Seconds with up to 9 decimals, trailing zeros dropped (exact).
std::string StampText(Timestamp stamp) {
  std::string s = FormatSeconds(stamp, 9);
  while (s.back() == '0') s.pop_back();
  if (s.back() == '.') s += '0';
  return s;
}

// Poses of one stamp: an error naming both lines when they disagree.
class DuplicateStamps {
 public:
  Status Check(const TextReader& reader, Timestamp stamp, const Pose3& pose) {
    const auto [it, inserted] = first_.try_emplace(stamp, First{reader.line_number(), pose});
    if (inserted) return Status::Ok();
    const Pose3 d = it->second.pose.Inverse() * pose;
    const double dt = d.translation().norm(), dr = d.RotationAngle();
    if (dt <= kDuplicateStampTolerance_m && dr <= kDuplicateStampTolerance_rad) return Status::Ok();
    char what[200];
    std::snprintf(what, sizeof what,
                  "timestamp %s is also on line %ld with a pose %.3f m and %.1f deg away; a trajectory has one pose "
                  "per stamp",
                  StampText(stamp).c_str(), it->second.line, dt, dr * 180.0 / M_PI);
    return reader.Error(what);
  }

 private:
  struct First {
    long line;
    Pose3 pose;
  };
  std::unordered_map<Timestamp, First> first_;
};

// Normalizes q; fails for a zero quaternion. Scales by the largest component
// first so that 1e-300 or 1e300 components do not underflow or overflow.
std::optional<Eigen::Quaterniond> NormalizedQuaternion(double x, double y, double z, double w) {
  const double largest = std::max({std::abs(x), std::abs(y), std::abs(z), std::abs(w)});
  if (!(largest > 0.0)) return std::nullopt;
  Eigen::Quaterniond q(w / largest, x / largest, y / largest, z / largest);
  q.normalize();
  return q;
}

Expected<std::vector<double>> ParseNumbers(const TextReader& reader, const std::vector<std::string_view>& tokens,
                                           std::size_t first, const char* const* names) {
  std::vector<double> values;
  values.reserve(tokens.size() - first);
  for (std::size_t i = first; i < tokens.size(); ++i) {
    const auto v = ParseDouble(tokens[i]);
    if (!v) {
      return reader.Error("expected a finite number for " + std::string(names[i]) + ", got " + Quote(tokens[i]));
    }
    values.push_back(*v);
  }
  return values;
}

const char* const kTumNames[kTumValues] = {"timestamp", "tx", "ty", "tz", "qx", "qy", "qz", "qw"};
const char* const kKittiNames[kKittiValues] = {"r11", "r12", "r13", "tx",  "r21", "r22",
                                               "r23", "ty",  "r31", "r32", "r33", "tz"};

Expected<std::vector<Timestamp>> ReadTimes(const std::string& times_path) {
  LS_ASSIGN_OR_RETURN(std::unique_ptr<TextReader> reader, TextReader::Open(times_path));
  std::vector<Timestamp> stamps;
  std::string line;
  while (reader->NextLine(&line)) {
    if (!IsContentLine(line)) continue;
    const auto tokens = SplitValues(line);
    if (tokens.size() != 1) {
      return reader->Error("expected one timestamp in seconds per line, got " + std::to_string(tokens.size()) +
                           " values");
    }
    const auto stamp = ParseSeconds(tokens[0]);
    if (!stamp) return reader->Error("expected a timestamp in seconds, got " + Quote(tokens[0]));
    stamps.push_back(*stamp);
  }
  LS_RETURN_IF_ERROR(reader->status());
  return stamps;
}

}  // namespace

Expected<Trajectory> ReadTumTrajectory(const std::string& path) {
  LS_ASSIGN_OR_RETURN(std::unique_ptr<TextReader> reader, TextReader::Open(path));
  std::vector<StampedPose> poses;
  DuplicateStamps duplicates;
  std::string line;
  while (reader->NextLine(&line)) {
    if (!IsContentLine(line)) continue;
    const auto tokens = SplitValues(line);
    if (tokens.size() != kTumValues) {
      return reader->Error("expected 8 values 'timestamp tx ty tz qx qy qz qw', got " + std::to_string(tokens.size()));
    }
    const auto stamp = ParseSeconds(tokens[0]);
    if (!stamp) return reader->Error("expected a timestamp in seconds, got " + Quote(tokens[0]));
    LS_ASSIGN_OR_RETURN(const std::vector<double> v, ParseNumbers(*reader, tokens, 1, kTumNames));
    const auto q = NormalizedQuaternion(v[3], v[4], v[5], v[6]);
    if (!q) return reader->Error("expected a rotation quaternion 'qx qy qz qw', got the zero quaternion");
    poses.push_back({*stamp, Pose3(*q, Eigen::Vector3d(v[0], v[1], v[2]))});
    LS_RETURN_IF_ERROR(duplicates.Check(*reader, *stamp, poses.back().pose));
  }
  LS_RETURN_IF_ERROR(reader->status());
  if (poses.empty()) return ParseError(path, 0, "expected poses 'timestamp tx ty tz qx qy qz qw', found none");
  Trajectory trajectory(std::move(poses));
  trajectory.name = TrajectoryName(path);
  return trajectory;
}

Status WriteTumTrajectory(const std::string& path, const Trajectory& trajectory) {
  std::string out = "# timestamp tx ty tz qx qy qz qw\n";
  out.reserve(out.size() + trajectory.size() * 120);
  for (const StampedPose& p : trajectory) {
    out += StampText(p.stamp);
    const Eigen::Vector3d& t = p.pose.translation();
    const Eigen::Quaterniond& q = p.pose.rotation();
    for (double v : {t.x(), t.y(), t.z(), q.x(), q.y(), q.z(), q.w()}) {
      out += ' ';
      AppendDouble(&out, v);
    }
    out += '\n';
  }
  return WriteFileAtomic(path, out);
}

Expected<Trajectory> ReadKittiPoses(const std::string& path, const std::string& times_path) {
  LS_ASSIGN_OR_RETURN(std::unique_ptr<TextReader> reader, TextReader::Open(path));
  std::vector<Pose3> poses;
  std::string line;
  while (reader->NextLine(&line)) {
    if (!IsContentLine(line)) continue;
    const auto tokens = SplitValues(line);
    if (tokens.size() != kKittiValues) {
      return reader->Error("expected 12 values (row-major 3x4 matrix [R|t]), got " + std::to_string(tokens.size()));
    }
    LS_ASSIGN_OR_RETURN(const std::vector<double> v, ParseNumbers(*reader, tokens, 0, kKittiNames));
    Eigen::Matrix3d r;
    r << v[0], v[1], v[2], v[4], v[5], v[6], v[8], v[9], v[10];
    const double ortho_error = (r.transpose() * r - Eigen::Matrix3d::Identity()).cwiseAbs().maxCoeff();
    if (!(ortho_error < kMaxOrthonormalityError) || !(r.determinant() > 0.0)) {
      return reader->Error("expected a rotation matrix in columns 1-3 (orthonormal, determinant +1)");
    }
    // Nearest rotation (the file prints ~6 significant digits).
    const Eigen::JacobiSVD<Eigen::Matrix3d> svd(r, Eigen::ComputeFullU | Eigen::ComputeFullV);
    const Eigen::Matrix3d rotation = svd.matrixU() * svd.matrixV().transpose();
    poses.emplace_back(Eigen::Quaterniond(rotation), Eigen::Vector3d(v[3], v[7], v[11]));
  }
  LS_RETURN_IF_ERROR(reader->status());
  if (poses.empty()) return ParseError(path, 0, "expected poses (12 values per line), found none");

  std::vector<Timestamp> stamps;
  if (!times_path.empty()) {
    LS_ASSIGN_OR_RETURN(stamps, ReadTimes(times_path));
    if (stamps.size() != poses.size()) {
      return ParseError(times_path, 0,
                        "expected one stamp per pose of " + path + " (" + std::to_string(poses.size()) + "), got " +
                            std::to_string(stamps.size()));
    }
  } else {
    for (std::size_t i = 0; i < poses.size(); ++i) stamps.push_back(static_cast<Timestamp>(i) * kKittiDefaultPeriod);
  }
  std::vector<StampedPose> stamped;
  stamped.reserve(poses.size());
  for (std::size_t i = 0; i < poses.size(); ++i) stamped.push_back({stamps[i], poses[i]});
  Trajectory trajectory(std::move(stamped));
  trajectory.name = TrajectoryName(path);
  return trajectory;
}

Status WriteKittiPoses(const std::string& path, const Trajectory& trajectory, const std::string& times_path) {
  std::string out;
  std::string times;
  out.reserve(trajectory.size() * 240);
  for (const StampedPose& p : trajectory) {
    const Eigen::Matrix4d m = p.pose.Matrix();
    for (int row = 0; row < 3; ++row) {
      for (int col = 0; col < 4; ++col) {
        if (row > 0 || col > 0) out += ' ';
        AppendDouble(&out, m(row, col));
      }
    }
    out += '\n';
    times += StampText(p.stamp) + '\n';
  }
  LS_RETURN_IF_ERROR(WriteFileAtomic(path, out));
  if (!times_path.empty()) LS_RETURN_IF_ERROR(WriteFileAtomic(times_path, times));
  return Status::Ok();
}

}  // namespace locstudio
