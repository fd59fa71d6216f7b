// WriteCarmenLog: the inverse of carmen_log.cpp's reader (see carmen_log.h).

#include <zlib.h>

#include <charconv>
#include <cmath>
#include <limits>
#include <map>
#include <optional>
#include <vector>

#include "engine/core/file_util.h"
#include "engine/io/carmen_log.h"

namespace locstudio {
namespace {

const char* const kHost = "locstudio";

bool SamePose(const Pose2& a, const Pose2& b) { return a.x() == b.x() && a.y() == b.y() && a.yaw() == b.yaw(); }

void Append(std::string* out, double v) {
  char buf[32];
  out->push_back(' ');
  out->append(buf, std::to_chars(buf, buf + sizeof(buf), v).ptr);
}
void Append(std::string* out, float v) {
  char buf[32];
  out->push_back(' ');
  out->append(buf, std::to_chars(buf, buf + sizeof(buf), v).ptr);
}
void Append(std::string* out, const Pose2& p) {
  Append(out, p.x());
  Append(out, p.y());
  Append(out, p.yaw());
}
void AppendStamp(std::string* out, Timestamp s) {
  const std::string t = FormatSeconds(s, s % 1000 == 0 ? 6 : 9);
  *out += " " + t + " " + kHost + " " + t + "\n";
}

// FLASER / RLASER when the geometry is CARMEN's guess for the beam count,
// else ROBOTLASER1 / ROBOTLASER2 (which carry start angle, resolution, range).
void AppendScan(std::string* out, const LaserScan& s, const Pose2& base, float sensor_range_max_m) {
  const bool rear = s.sensor == "rear";
  const std::size_t n = s.ranges_m.size();
  const bool old_format = s.angle_min_rad == static_cast<float>(-M_PI / 2.0) &&
                          s.angle_increment_rad == static_cast<float>(CarmenFlaserAngleIncrement(n)) &&
                          s.range_max_m == sensor_range_max_m;
  if (old_format) {
    *out += (rear ? "RLASER " : "FLASER ") + std::to_string(n);
  } else {
    *out += rear ? "ROBOTLASER2 0" : "ROBOTLASER1 0";
    Append(out, s.angle_min_rad);
    Append(out, static_cast<double>(s.angle_increment_rad) * static_cast<double>(n > 0 ? n - 1 : 0));
    Append(out, s.angle_increment_rad);
    Append(out, s.range_max_m);
    *out += " 0.01 0 " + std::to_string(n);
  }
  for (float r : s.ranges_m) Append(out, r);
  if (!old_format) *out += " 0";  // no remissions
  Append(out, base * s.T_base_laser);
  Append(out, s.has_odom_pose ? s.T_odom_base : base);
  if (!old_format) *out += " 0 0 0 0 0";  // tv rv forward_safety side_safety turn_axis
  AppendStamp(out, s.stamp);
}

Expected<std::string> Gzip(const std::string& text, const std::string& path) {
  if (text.size() > std::numeric_limits<uInt>::max() / 2)
    return Unsupported(path + ": log too large to gzip in one piece");
  z_stream zs{};
  if (deflateInit2(&zs, 6, Z_DEFLATED, 15 + 16, 8, Z_DEFAULT_STRATEGY) != Z_OK)
    return IoError(path + ": cannot start gzip");
  std::string out(deflateBound(&zs, static_cast<uLong>(text.size())), '\0');
  zs.next_in = reinterpret_cast<Bytef*>(const_cast<char*>(text.data()));
  zs.avail_in = static_cast<uInt>(text.size());
  zs.next_out = reinterpret_cast<Bytef*>(out.data());
  zs.avail_out = static_cast<uInt>(out.size());
  const int rc = deflate(&zs, Z_FINISH);
  out.resize(zs.total_out);
  deflateEnd(&zs);
  if (rc != Z_STREAM_END) return IoError(path + ": gzip compression failed");
  return out;
}

bool EndsWith(const std::string& s, const std::string& suffix) {
  return s.size() >= suffix.size() && s.compare(s.size() - suffix.size(), suffix.size(), suffix) == 0;
}

}  // namespace

Status WriteCarmenLog(const std::string& path, const SensorLog& log) {
  // One mount and maximum range per laser, from its first scan.
  std::optional<LaserScan> first[2];
  for (const LaserScan* s : log.All<LaserScan>()) {
    std::optional<LaserScan>& f = first[s->sensor == "rear" ? 1 : 0];
    if (!f) f = *s;
    if (!SamePose(f->T_base_laser, s->T_base_laser)) {
      return InvalidArgument(path + ": laser '" + s->sensor + "' changes T_base_laser at stamp " +
                             FormatSeconds(s->stamp) + "; a CARMEN log holds one mount per laser");
    }
  }
  std::string out =
      "# CARMEN log written by locstudio\n# message formats defined: PARAM ODOM FLASER RLASER ROBOTLASER1 "
      "ROBOTLASER2\n";
  std::map<std::string, std::string> params;
  for (const auto& [k, v] : log.params) {
    if (k.rfind("locstudio.", 0) == 0) continue;
    const bool plain = !k.empty() && !v.empty() && k.find_first_of(" \t\r\n") == std::string::npos &&
                       v.find_first_of(" \t\r\n") == std::string::npos && k[0] != '#';
    if (plain)
      params[k] = v;
    else
      out += "# skipped a PARAM whose name or value is empty or has spaces\n";
  }
  for (int i = 0; i < 2; ++i) {
    if (!first[i]) continue;
    const std::string side = i == 1 ? "rear" : "front";
    const Pose2& m = first[i]->T_base_laser;
    std::string pose;
    Append(&pose, m);
    for (char& ch : pose) ch = ch == ' ' ? ',' : ch;
    params["locstudio." + side + "laser_pose"] = pose.substr(1);
    std::string num;
    Append(&num, first[i]->range_max_m);
    params["robot_" + side + "_laser_max"] = num.substr(1);
    const bool expressible = std::abs(m.y()) < 1e-12 && std::abs(AngleDiff(m.yaw(), i == 1 ? M_PI : 0.0)) < 1e-12;
    if (expressible) {
      num.clear();
      Append(&num, i == 1 ? -m.x() : m.x());
      params["robot_" + side + "laser_offset"] = num.substr(1);
    } else {
      params.erase("robot_" + side + "laser_offset");
    }
  }
  for (const auto& [k, v] : params) out += "PARAM " + k + " " + v + " 0 " + kHost + " 0\n";

  for (std::size_t begin = 0, end = 0; begin < log.size(); begin = end) {
    // A group of events with one stamp: its k-th scan takes its k-th ground-truth pose.
    std::vector<const GroundTruthPose*> gts;
    for (end = begin; end < log.size() && StampOf(log[end]) == StampOf(log[begin]); ++end) {
      if (const auto* g = std::get_if<GroundTruthPose>(&log[end])) gts.push_back(g);
    }
    std::size_t rank = 0;
    for (std::size_t i = begin; i < end; ++i) {
      if (const auto* o = std::get_if<Odometry>(&log[i])) {
        out += "ODOM";
        Append(&out, o->T_odom_base);
        Append(&out, o->v_mps);
        Append(&out, o->omega_rps);
        out += " 0";
        AppendStamp(&out, o->stamp);
      } else if (const auto* s = std::get_if<LaserScan>(&log[i])) {
        const Pose2 base = !gts.empty() ? gts[std::min(rank++, gts.size() - 1)]->T_world_base.ToPose2()
                                        : (s->has_odom_pose ? s->T_odom_base : Pose2());
        AppendScan(&out, *s, base, first[s->sensor == "rear" ? 1 : 0]->range_max_m);
      }
    }
  }
  if (!EndsWith(path, ".gz")) return WriteFileAtomic(path, out);
  LS_ASSIGN_OR_RETURN(const std::string gz, Gzip(out, path));
  return WriteFileAtomic(path, gz);
}

}  // namespace locstudio
