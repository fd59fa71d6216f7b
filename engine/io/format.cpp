#include "engine/io/format.h"

#include <algorithm>
#include <filesystem>

#include "engine/core/file_util.h"
#include "engine/core/parse.h"
#include "engine/io/carmen_log.h"
#include "engine/io/native_dataset.h"
#include "engine/io/text_reader.h"
#include "engine/io/trajectory_io.h"
#include "engine/io/tum_rgbd.h"

namespace locstudio {

namespace fs = std::filesystem;

namespace {

struct NameEntry {
  FileFormat format;
  const char* name;
};
constexpr NameEntry kNames[] = {
    {FileFormat::kCarmenLog, "carmen"},     {FileFormat::kTumRgbdFolder, "tum-rgbd"},
    {FileFormat::kNativeDataset, "native"}, {FileFormat::kTumTrajectory, "tum"},
    {FileFormat::kKittiPoses, "kitti"},     {FileFormat::kMapServerYaml, "map"},
    {FileFormat::kMapImage, "map-image"},   {FileFormat::kGtPointsCsv, "gt-points"},
    {FileFormat::kLsmap, "lsmap"},
};

std::string Lower(std::string s) {
  std::transform(s.begin(), s.end(), s.begin(), [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  return s;
}

FileFormat DetectTextFormat(const std::string& path) {
  auto reader = TextReader::Open(path);
  if (!reader.ok()) return FileFormat::kUnknown;
  std::string line;
  for (int n = 0; n < 200 && (*reader)->NextLine(&line); ++n) {
    const std::string_view trimmed = TrimWhitespace(line);
    if (trimmed.empty() || trimmed.front() == '#') continue;
    const auto tokens = SplitWhitespace(trimmed);
    const std::string_view first = tokens.front();
    if (first == "FLASER" || first == "RLASER" || first == "ODOM" || first == "ROBOTLASER1" || first == "PARAM" ||
        first == "NEFF" || first == "SYNC" || first == "TRUEPOS" || first == "RAWLASER1") {
      return FileFormat::kCarmenLog;
    }
    if (first.rfind("image:", 0) == 0 || first == "resolution:" || first == "origin:") {
      return FileFormat::kMapServerYaml;
    }
    if (Lower(std::string(trimmed)).rfind("name,stamp_s", 0) == 0) return FileFormat::kGtPointsCsv;
    bool numeric = true;
    for (auto t : tokens) numeric = numeric && ParseDouble(t).has_value();
    if (numeric && tokens.size() == 8) return FileFormat::kTumTrajectory;
    if (numeric && tokens.size() == 12) return FileFormat::kKittiPoses;
    return FileFormat::kUnknown;
  }
  return FileFormat::kUnknown;
}

}  // namespace

const char* FileFormatName(FileFormat format) {
  for (const auto& e : kNames) {
    if (e.format == format) return e.name;
  }
  return "unknown";
}

FileFormat FileFormatFromName(const std::string& name) {
  for (const auto& e : kNames) {
    if (name == e.name) return e.format;
  }
  return FileFormat::kUnknown;
}

std::vector<std::string> FileFormatNames() {
  std::vector<std::string> out;
  for (const auto& e : kNames) out.emplace_back(e.name);
  return out;
}

FileFormat DetectFileFormat(const std::string& path) {
  std::error_code ec;
  if (fs::is_directory(path, ec)) {
    if (fs::exists(fs::path(path) / "dataset.yaml", ec)) return FileFormat::kNativeDataset;
    if (fs::exists(fs::path(path) / "rgb.txt", ec) && fs::exists(fs::path(path) / "depth.txt", ec)) {
      return FileFormat::kTumRgbdFolder;
    }
    return FileFormat::kUnknown;
  }
  if (!fs::is_regular_file(path, ec)) return FileFormat::kUnknown;
  const std::string ext = Lower(fs::path(path).extension().string());
  if (ext == ".pgm" || ext == ".png") return FileFormat::kMapImage;
  if (IsLsmapPath(path)) return FileFormat::kLsmap;
  return DetectTextFormat(path);
}

bool IsLsmapPath(const std::string& path) { return Lower(fs::path(path).extension().string()) == ".lsmap"; }

Status CheckDetectable(const std::string& path) {
  std::error_code ec;
  if (fs::is_directory(path, ec)) return Status::Ok();
  if (!fs::exists(path, ec)) return NotFound(path + ": no such file or folder");
  return CheckInputFile(path);
}

Expected<SensorLog> LoadSensorLog(const std::string& path, FileFormat format) {
  if (format == FileFormat::kUnknown) format = DetectFileFormat(path);
  switch (format) {
    case FileFormat::kCarmenLog: return ReadCarmenLog(path);
    case FileFormat::kTumRgbdFolder: return ReadTumRgbdSequence(path);
    case FileFormat::kNativeDataset: return ReadNativeDataset(path);
    default: break;
  }
  LS_RETURN_IF_ERROR(CheckDetectable(path));
  return Unsupported(path +
                     ": not a sensor log (expected a CARMEN log, a TUM RGB-D folder or a locstudio dataset "
                     "folder; detected: " +
                     FileFormatName(format) + ")");
}

namespace {

// A native dataset streamed from its folder; `kinds` as NativeDatasetStreamOptions.
class DatasetSource final : public LogSource {
 public:
  DatasetSource(std::string folder, SensorLogInfo info, unsigned kinds)
      : folder_(std::move(folder)), info_(std::move(info)), kinds_(kinds) {}
  Expected<std::unique_ptr<SensorStream>> Open() const override {
    NativeDatasetStreamOptions options;
    options.kinds = kinds_;
    return OpenNativeDatasetStream(folder_, options);
  }
  const SensorLogInfo& info() const override { return info_; }

 private:
  std::string folder_;
  SensorLogInfo info_;
  unsigned kinds_;
};

Expected<std::shared_ptr<const LogSource>> OpenDatasetSource(const std::string& folder, unsigned kinds) {
  // Opening checks dataset.yaml and every file's header and first row now.
  NativeDatasetStreamOptions options;
  options.kinds = kinds;
  LS_ASSIGN_OR_RETURN(auto first, OpenNativeDatasetStream(folder, options));
  return std::shared_ptr<const LogSource>(std::make_shared<DatasetSource>(folder, first->info(), kinds));
}

}  // namespace

Expected<std::shared_ptr<const LogSource>> OpenLogSource(const std::string& path, FileFormat format) {
  if (format == FileFormat::kUnknown) format = DetectFileFormat(path);
  if (format == FileFormat::kNativeDataset) return OpenDatasetSource(path, ~0u);
  LS_ASSIGN_OR_RETURN(SensorLog log, LoadSensorLog(path, format));
  return InMemoryLogSource(std::make_shared<const SensorLog>(std::move(log)));
}

Expected<Trajectory> GroundTruthTrajectory(const LogSource& source) {
  LS_ASSIGN_OR_RETURN(auto stream, source.Open());
  Trajectory t;
  t.name = source.info().name.empty() ? "ground truth" : source.info().name + " ground truth";
  LS_RETURN_IF_ERROR(
      ForEachEvent<GroundTruthPose>(*stream, [&](const GroundTruthPose& g) { t.Add(g.stamp, g.T_world_base); }));
  return t;
}

Trajectory GroundTruthTrajectory(const SensorLog& log) {
  Trajectory t;
  t.name = log.name.empty() ? "ground truth" : log.name + " ground truth";
  log.ForEach<GroundTruthPose>([&](const GroundTruthPose& g) { t.Add(g.stamp, g.T_world_base); });
  return t;
}

Expected<Trajectory> LoadTrajectory(const std::string& path, FileFormat format) {
  if (format == FileFormat::kUnknown) format = DetectFileFormat(path);
  Expected<Trajectory> result = Unsupported("");
  switch (format) {
    case FileFormat::kTumTrajectory: {
      result = ReadTumTrajectory(path);
      break;
    }
    case FileFormat::kKittiPoses: {
      result = ReadKittiPoses(path);
      break;
    }
    case FileFormat::kNativeDataset: {
      // Only ground_truth.csv is read, a row at a time.
      LS_ASSIGN_OR_RETURN(auto source, OpenDatasetSource(path, 1u << static_cast<unsigned>(SensorKind::kGroundTruth)));
      LS_ASSIGN_OR_RETURN(Trajectory t, GroundTruthTrajectory(*source));
      if (t.empty()) return NotFound(path + ": the log has no ground-truth poses");
      return t;
    }
    case FileFormat::kCarmenLog:
    case FileFormat::kTumRgbdFolder: {
      LS_ASSIGN_OR_RETURN(const SensorLog log, LoadSensorLog(path, format));
      Trajectory t = GroundTruthTrajectory(log);
      if (t.empty()) return NotFound(path + ": the log has no ground-truth poses");
      return t;
    }
    default: {
      LS_RETURN_IF_ERROR(CheckDetectable(path));
      return Unsupported(path +
                         ": not a trajectory (expected TUM 't tx ty tz qx qy qz qw' lines, KITTI 3x4 "
                         "poses, or a log with ground truth; detected: " +
                         FileFormatName(format) + ")");
    }
  }
  if (result.ok() && result->name.empty()) result->name = fs::path(path).stem().string();
  return result;
}

}  // namespace locstudio
