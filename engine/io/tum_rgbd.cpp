#include "engine/io/tum_rgbd.h"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <limits>
#include <map>
#include <tuple>
#include <vector>

#include "engine/core/parse.h"
#include "engine/io/csv_row.h"
#include "engine/io/image_io.h"
#include "engine/io/text_reader.h"

namespace locstudio {

namespace {

namespace fs = std::filesystem;

// Bound on the candidate pairs of the association (memory: ~40 bytes each).
constexpr std::size_t kMaxCandidates = std::size_t{1} << 24;

struct StampedFile {
  Timestamp stamp = 0;
  std::string path;
};

// One content line's tokens. associate.py treats ',' and tabs as spaces too.
std::vector<std::string_view> Tokens(std::string& line) {
  std::replace(line.begin(), line.end(), ',', ' ');
  return SplitWhitespace(line);
}

bool IsComment(std::string_view line) {
  line = TrimWhitespace(line);
  return line.empty() || line.front() == '#';
}

Status BadStamp(const TextReader& reader, std::string_view token) {
  return reader.Error("expected a timestamp in seconds, got " + QuoteForMessage(token));
}

// rgb.txt / depth.txt: "timestamp filename", paths relative to the folder.
Expected<std::vector<StampedFile>> ReadFileList(const fs::path& folder, const std::string& name) {
  LS_ASSIGN_OR_RETURN(auto reader, TextReader::Open((folder / name).string()));
  std::vector<StampedFile> files;
  std::map<Timestamp, long> first_line;
  std::string line;
  while (reader->NextLine(&line)) {
    if (IsComment(line)) continue;
    const auto tokens = Tokens(line);
    if (tokens.size() != 2) {
      return reader->Error("expected 'timestamp filename', got " + std::to_string(tokens.size()) + " fields");
    }
    const auto stamp = ParseSeconds(tokens[0]);
    if (!stamp) return BadStamp(*reader, tokens[0]);
    const auto [it, inserted] = first_line.emplace(*stamp, reader->line_number());
    if (!inserted) {
      return reader->Error("expected a new timestamp, got " + std::string(tokens[0]) + " again (first on line " +
                           std::to_string(it->second) + ")");
    }
    const fs::path file(tokens[1]);
    files.push_back({*stamp, (file.is_absolute() ? file : folder / file).string()});
  }
  LS_RETURN_IF_ERROR(reader->status());
  std::sort(files.begin(), files.end(), [](const auto& a, const auto& b) { return a.stamp < b.stamp; });
  return files;
}

// A line of `count` numbers after the stamp (accelerometer.txt, groundtruth.txt).
Status ParseNumbers(const TextReader& reader, std::string& line, std::size_t count, const char* layout,
                    Timestamp* stamp, double* values) {
  const auto tokens = Tokens(line);
  if (tokens.size() != count + 1) {
    return reader.Error(std::string("expected '") + layout + "', got " + std::to_string(tokens.size()) + " fields");
  }
  const auto t = ParseSeconds(tokens[0]);
  if (!t) return BadStamp(reader, tokens[0]);
  *stamp = *t;
  for (std::size_t k = 0; k < count; ++k) {
    const auto v = ParseDouble(tokens[k + 1]);
    if (!v)
      return reader.Error("expected a finite number in field " + std::to_string(k + 2) + ", got " +
                          QuoteForMessage(tokens[k + 1]));
    values[k] = *v;
  }
  return Status::Ok();
}

Status ReadAccelerometer(const fs::path& path, std::vector<SensorEvent>* events) {
  LS_ASSIGN_OR_RETURN(auto reader, TextReader::Open(path.string()));
  std::string line;
  while (reader->NextLine(&line)) {
    if (IsComment(line)) continue;
    Imu imu;
    double a[3];
    LS_RETURN_IF_ERROR(ParseNumbers(*reader, line, 3, "timestamp ax ay az", &imu.stamp, a));
    imu.accel_mps2 = Eigen::Vector3d(a[0], a[1], a[2]);
    imu.has_gyro = false;
    events->push_back(std::move(imu));
  }
  return reader->status();
}

Status ReadGroundTruth(const fs::path& path, std::vector<SensorEvent>* events) {
  LS_ASSIGN_OR_RETURN(auto reader, TextReader::Open(path.string()));
  std::string line;
  while (reader->NextLine(&line)) {
    if (IsComment(line)) continue;
    GroundTruthPose gt;
    double v[7];
    LS_RETURN_IF_ERROR(ParseNumbers(*reader, line, 7, "timestamp tx ty tz qx qy qz qw", &gt.stamp, v));
    const Eigen::Quaterniond q(v[6], v[3], v[4], v[5]);  // file order qx qy qz qw
    if (!(q.norm() > 1e-9) || !std::isfinite(q.norm())) {
      return reader->Error("expected a non-zero quaternion qx qy qz qw, got a norm of " + FormatShortest(q.norm()));
    }
    gt.T_world_base = Pose3(q, Eigen::Vector3d(v[0], v[1], v[2]));
    events->push_back(std::move(gt));
  }
  return reader->status();
}

// Saturating a + b: stamps near the int64 range must not overflow.
Timestamp AddSat(Timestamp a, Timestamp b) {
  Timestamp r = 0;
  if (__builtin_add_overflow(a, b, &r)) {
    return b > 0 ? std::numeric_limits<Timestamp>::max() : std::numeric_limits<Timestamp>::min();
  }
  return r;
}

// associate.py: candidates (|a - (b + offset)|, a, b) with difference below
// max_difference, sorted, taken greedily with each stamp used once, then
// sorted by a. Returns index pairs (rgb, depth).
Expected<std::vector<std::pair<std::size_t, std::size_t>>> Associate(const std::vector<StampedFile>& rgb,
                                                                     const std::vector<StampedFile>& depth,
                                                                     Duration offset, Duration max_difference) {
  std::vector<Timestamp> shifted;  // depth stamps + offset, still sorted
  shifted.reserve(depth.size());
  for (const auto& d : depth) shifted.push_back(AddSat(d.stamp, offset));
  std::vector<std::tuple<Duration, Timestamp, Timestamp, std::size_t, std::size_t>> candidates;
  for (std::size_t i = 0; i < rgb.size(); ++i) {
    const Timestamp a = rgb[i].stamp;
    auto it = std::upper_bound(shifted.begin(), shifted.end(), AddSat(a, -max_difference));
    for (; it != shifted.end() && *it < AddSat(a, max_difference); ++it) {
      const std::size_t j = static_cast<std::size_t>(it - shifted.begin());
      const Duration diff = *it > a ? *it - a : a - *it;
      if (diff < max_difference) candidates.emplace_back(diff, a, depth[j].stamp, i, j);
    }
    if (candidates.size() > kMaxCandidates) {
      return InvalidArgument("rgb/depth association: more than " + std::to_string(kMaxCandidates) +
                             " candidate pairs; max_difference is far too large for this sequence");
    }
  }
  std::sort(candidates.begin(), candidates.end());
  std::vector<bool> rgb_used(rgb.size(), false), depth_used(depth.size(), false);
  std::vector<std::pair<std::size_t, std::size_t>> matches;
  for (const auto& [diff, a, b, i, j] : candidates) {
    if (rgb_used[i] || depth_used[j]) continue;
    rgb_used[i] = depth_used[j] = true;
    matches.emplace_back(i, j);
  }
  std::sort(matches.begin(), matches.end());  // rgb is sorted by stamp, so by index
  return matches;
}

void SetPinhole(CameraInfo* cam, double fx, double fy, double cx, double cy) {
  cam->fx = fx;
  cam->fy = fy;
  cam->cx = cx;
  cam->cy = cy;
}

// Intrinsics published with the benchmark for the three Kinect cameras.
CameraInfo CameraFor(const std::string& folder_name, std::string* which) {
  CameraInfo cam;  // defaults: ROS 525 / 319.5 / 239.5, 640 x 480
  cam.depth_scale = 5000.0;
  *which = "default";
  const std::string prefix = "rgbd_dataset_freiburg";
  const auto at = folder_name.find(prefix);
  if (at == std::string::npos || at + prefix.size() >= folder_name.size()) return cam;
  switch (folder_name[at + prefix.size()]) {
    case '1':
      SetPinhole(&cam, 517.3, 516.5, 318.6, 255.3);
      cam.distortion = {0.2624, -0.9531, -0.0054, 0.0026, 1.1633};
      *which = "freiburg1";
      break;
    case '2':
      SetPinhole(&cam, 520.9, 521.0, 325.1, 249.7);
      cam.distortion = {0.2312, -0.7849, -0.0033, -0.0001, 0.9172};
      *which = "freiburg2";
      break;
    case '3':
      SetPinhole(&cam, 535.4, 539.2, 320.1, 247.6);  // fr3 images are already undistorted
      *which = "freiburg3";
      break;
    default: break;
  }
  return cam;
}

}  // namespace

const FieldTable<TumRgbdOptions>& TumRgbdOptions::Fields() {
  static const auto table = FieldTable<TumRgbdOptions>()
                                .Double("max_difference", &TumRgbdOptions::max_difference_s, "s", 0.0, 10.0,
                                        "largest stamp difference of an associated colour/depth pair")
                                .Double("offset", &TumRgbdOptions::offset_s, "s", -1000.0, 1000.0,
                                        "time offset added to the depth stamps before matching");
  return table;
}

Status TumRgbdOptions::Validate() const { return Status::Ok(); }

Expected<SensorLog> ReadTumRgbdSequence(const std::string& folder, const TumRgbdOptions& options) {
  LS_RETURN_IF_ERROR(ValidateConfig(options, "tum_rgbd"));
  const fs::path dir(folder);
  std::error_code ec;
  if (!fs::is_directory(dir, ec)) return NotFound(folder + ": no such folder (expected a TUM RGB-D sequence)");
  LS_ASSIGN_OR_RETURN(const auto rgb, ReadFileList(dir, "rgb.txt"));
  LS_ASSIGN_OR_RETURN(const auto depth, ReadFileList(dir, "depth.txt"));

  std::vector<SensorEvent> events;
  const ImageLoader loader = MakeFileImageLoader();
  LS_ASSIGN_OR_RETURN(const auto pairs, Associate(rgb, depth, SecondsToStamp(options.offset_s),
                                                  SecondsToStamp(options.max_difference_s)));
  for (const auto& [i, j] : pairs) {
    RgbdFrame frame;
    frame.stamp = rgb[i].stamp;
    frame.depth_stamp = depth[j].stamp;
    frame.rgb_path = rgb[i].path;
    frame.depth_path = depth[j].path;
    frame.SetLoader(loader);
    events.push_back(std::move(frame));
  }
  if (fs::exists(dir / "accelerometer.txt", ec))
    LS_RETURN_IF_ERROR(ReadAccelerometer(dir / "accelerometer.txt", &events));
  if (fs::exists(dir / "groundtruth.txt", ec)) LS_RETURN_IF_ERROR(ReadGroundTruth(dir / "groundtruth.txt", &events));
  // Stable: equal stamps keep the order frames, accelerometer, ground truth.
  std::stable_sort(events.begin(), events.end(),
                   [](const SensorEvent& a, const SensorEvent& b) { return StampOf(a) < StampOf(b); });

  SensorLog log;
  for (auto& e : events) log.Add(std::move(e));
  const fs::path name_path = dir.filename().empty() ? dir.parent_path() : dir;
  log.name = name_path.filename().string();
  log.source = folder;
  log.has_camera = true;
  std::string which;
  log.camera = CameraFor(log.name, &which);
  log.params["tum_rgbd.intrinsics"] = which;
  return log;
}

}  // namespace locstudio
