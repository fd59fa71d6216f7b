// locstudio-batch info: what is in a log, map, trajectory or points file.

#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <map>

#include "app/batch/commands.h"
#include "app/batch/exit_codes.h"
#include "app/batch/output.h"
#include "engine/eval/odometry_check.h"
#include "engine/io/format.h"
#include "engine/io/gt_points_io.h"
#include "engine/io/map_server.h"
#include "maps/lsmap_file.h"

namespace locstudio::batch {

namespace {

using nlohmann::ordered_json;

double Round(double v, int digits) {
  const double f = std::pow(10.0, digits);
  return std::round(v * f) / f;
}

ordered_json StampRange(Timestamp start, Timestamp end) {
  return {{"start_s", FormatSeconds(start, 6)},
          {"end_s", FormatSeconds(end, 6)},
          {"duration_s", Round(StampToSeconds(end - start), 3)}};
}

ordered_json DescribeLog(const SensorLog& log) {
  ordered_json j;
  j["name"] = log.name;
  if (!log.empty()) j["time"] = StampRange(log.StartStamp(), log.EndStamp());
  ordered_json counts = ordered_json::object();
  for (int k = 0; k < kSensorKindCount; ++k) {
    const auto kind = static_cast<SensorKind>(k);
    counts[SensorKindName(kind)] = log.Count(kind);
  }
  j["messages"] = counts;
  // Laser sensors: beams, field of view, range limits, rate.
  std::map<std::string, std::vector<const LaserScan*>> lasers;
  for (const LaserScan* s : log.All<LaserScan>()) lasers[s->sensor].push_back(s);
  for (const auto& [sensor, scans] : lasers) {
    const LaserScan& first = *scans.front();
    const double increment = static_cast<double>(first.angle_increment_rad);
    const double fov = increment * static_cast<double>(first.ranges_m.size() - 1);
    ordered_json l{{"scans", scans.size()},
                   {"beams", first.ranges_m.size()},
                   {"angle_min_deg", Round(static_cast<double>(first.angle_min_rad) * 180.0 / M_PI, 3)},
                   {"angle_increment_deg", Round(increment * 180.0 / M_PI, 4)},
                   {"fov_deg", Round(fov * 180.0 / M_PI, 3)},
                   {"range_max_m", static_cast<double>(first.range_max_m)},
                   {"laser_offset", {first.T_base_laser.x(), first.T_base_laser.y(), first.T_base_laser.yaw()}}};
    const double span = StampToSeconds(scans.back()->stamp - first.stamp);
    if (scans.size() > 1 && span > 0) l["rate_hz"] = Round(static_cast<double>(scans.size() - 1) / span, 3);
    j["lasers"][sensor] = l;
  }
  if (log.has_camera) {
    const CameraInfo& c = log.camera;
    j["camera"] = {{"width", c.width}, {"height", c.height},          {"fx", c.fx}, {"fy", c.fy}, {"cx", c.cx},
                   {"cy", c.cy},       {"depth_scale", c.depth_scale}};
  }
  const Trajectory gt = GroundTruthTrajectory(log);
  if (!gt.empty()) j["ground_truth"] = {{"poses", gt.size()}, {"path_length_m", Round(gt.PathLength(), 3)}};
  // What a filter driven by this odometry has to absorb per step.
  const OdometryCheck odo = CheckOdometry(log, gt);
  if (odo.steps > 0) {
    ordered_json o{{"steps", odo.steps},
                   {"translation_error_median_m", Round(odo.translation_error_median_m, 4)},
                   {"translation_error_p95_m", Round(odo.translation_error_p95_m, 4)},
                   {"rotation_error_median_deg", Round(odo.rotation_error_median_deg, 3)},
                   {"rotation_error_p95_deg", Round(odo.rotation_error_p95_deg, 3)},
                   {"backward_steps",
                    {{"ground_truth", odo.ground_truth_backward_steps}, {"odometry", odo.odometry_backward_steps}}},
                   {"opposite_direction_steps", odo.opposite_direction_steps}};
    if (odo.longest_opposite_run_steps > 0) {
      const Timestamp t0 = log.StartStamp();
      o["longest_opposite_run"] = {{"from_s", Round(StampToSeconds(odo.longest_opposite_run_start - t0), 3)},
                                   {"to_s", Round(StampToSeconds(odo.longest_opposite_run_end - t0), 3)},
                                   {"steps", odo.longest_opposite_run_steps},
                                   {"distance_m", Round(odo.longest_opposite_run_distance_m, 3)}};
    }
    j["odometry_vs_ground_truth"] = o;
  }
  if (!log.params.empty()) {
    ordered_json p = ordered_json::object();
    for (const auto& [k, v] : log.params) p[k] = v;
    j["params"] = p;
  }
  return j;
}

ordered_json DescribeTrajectory(const Trajectory& t) {
  ordered_json j{{"poses", t.size()}};
  if (t.empty()) return j;
  j["time"] = StampRange(t.StartStamp(), t.EndStamp());
  j["path_length_m"] = Round(t.PathLength(), 4);
  Eigen::Vector3d lo = t[0].pose.translation(), hi = lo;
  for (const auto& p : t) {
    lo = lo.cwiseMin(p.pose.translation());
    hi = hi.cwiseMax(p.pose.translation());
  }
  j["bounds_min_m"] = {Round(lo.x(), 4), Round(lo.y(), 4), Round(lo.z(), 4)};
  j["bounds_max_m"] = {Round(hi.x(), 4), Round(hi.y(), 4), Round(hi.z(), 4)};
  const double span = StampToSeconds(t.EndStamp() - t.StartStamp());
  if (t.size() > 1 && span > 0) j["rate_hz"] = Round(static_cast<double>(t.size() - 1) / span, 3);
  return j;
}

ordered_json DescribeMap(const OccupancyGrid& g, const MapServerMetadata& meta) {
  const auto c = g.Count();
  return {{"width_cells", g.width()},
          {"height_cells", g.height()},
          {"resolution_m", g.resolution()},
          {"size_m", {Round(g.WidthM(), 4), Round(g.HeightM(), 4)}},
          {"origin", {g.origin().x(), g.origin().y(), g.origin().yaw()}},
          {"mode", meta.mode},
          {"negate", meta.negate},
          {"occupied_thresh", meta.occupied_thresh},
          {"free_thresh", meta.free_thresh},
          {"cells", {{"free", c.free}, {"occupied", c.occupied}, {"unknown", c.unknown}, {"other", c.intermediate}}}};
}

// ReadLsmapInfo's counts (no images or cells read), with each grid's cells.
Expected<ordered_json> DescribeLsmap(const std::string& path) {
  LS_ASSIGN_OR_RETURN(const LsmapInfo info, ReadLsmapInfo(path));
  ordered_json grids = ordered_json::object();
  for (const LsmapInfo::Grid& g : info.grids) {
    grids[g.name] = {{"width_cells", g.width},
                     {"height_cells", g.height},
                     {"cells", static_cast<long long>(g.width) * g.height},
                     {"resolution_m", g.resolution_m},
                     {"size_m", {Round(g.width * g.resolution_m, 4), Round(g.height * g.resolution_m, 4)}}};
  }
  const MapProvenance& p = info.provenance;
  return ordered_json{
      {"schema_version", info.schema_version},
      {"writer_version", info.writer_version},
      {"created_utc", info.created_utc},
      {"grids", grids},
      {"keyframes",
       {{"count", info.keyframes},
        {"keypoints", info.keypoints},
        {"points_3d", info.keypoint_points},
        {"image_bytes", info.image_bytes}}},
      {"octomap", !info.has_octomap ? ordered_json("none")
                  : info.octomap_problem.empty()
                      ? ordered_json{{"bytes", info.octomap_bytes},
                                     {"voxels", info.octomap_voxels},
                                     {"resolution_m", info.octomap_resolution_m}}
                      : ordered_json{{"bytes", info.octomap_bytes}, {"problem", info.octomap_problem}}},
      {"annotations", {{"gt_points", info.gt_points}, {"mask", info.has_mask}, {"regions", info.regions}}},
      {"provenance",
       {{"source_log", p.source_log_path},
        {"source_log_sha256", p.source_log_sha256},
        {"seed", p.seed},
        {"program_version", p.program_version},
        {"parameters", p.parameters}}}};
}

void PrintText(const ordered_json& j, int indent) {
  const std::string pad(static_cast<std::size_t>(indent) * 2, ' ');
  for (const auto& [key, value] : j.items()) {
    if (value.is_object()) {
      std::printf("%s%s:\n", pad.c_str(), key.c_str());
      PrintText(value, indent + 1);
    } else {
      std::string text = value.is_string() ? value.get<std::string>() : value.dump();
      if (text.find('\n') != std::string::npos) {
        // A block (an .lsmap's builder parameters): one indented line each.
        std::printf("%s%s: |\n", pad.c_str(), key.c_str());
        for (std::string_view rest = text; !rest.empty();) {
          const std::size_t end = rest.find('\n');
          std::printf("%s  %.*s\n", pad.c_str(), static_cast<int>(rest.substr(0, end).size()), rest.data());
          rest = end == std::string_view::npos ? std::string_view() : rest.substr(end + 1);
        }
        continue;
      }
      std::printf("%s%s: %s\n", pad.c_str(), key.c_str(), text.c_str());
    }
  }
}

struct InfoArgs {
  std::vector<std::string> files;
  bool json = false;
  double resolution_m = 0.05;
};

Expected<ordered_json> Describe(const std::string& path, const InfoArgs& a) {
  const FileFormat format = DetectFileFormat(path);
  ordered_json j{{"file", path}, {"format", FileFormatName(format)}};
  switch (format) {
    case FileFormat::kCarmenLog:
    case FileFormat::kTumRgbdFolder:
    case FileFormat::kNativeDataset: {
      LS_ASSIGN_OR_RETURN(const SensorLog log, LoadSensorLog(path, format));
      j["log"] = DescribeLog(log);
      return j;
    }
    case FileFormat::kTumTrajectory:
    case FileFormat::kKittiPoses: {
      LS_ASSIGN_OR_RETURN(const Trajectory t, LoadTrajectory(path, format));
      j["trajectory"] = DescribeTrajectory(t);
      return j;
    }
    case FileFormat::kMapServerYaml: {
      MapServerMetadata meta;
      LS_ASSIGN_OR_RETURN(const OccupancyGrid g, ReadMapServerMap(path, &meta));
      j["map"] = DescribeMap(g, meta);
      return j;
    }
    case FileFormat::kMapImage: {
      MapServerMetadata meta;
      meta.resolution_m = a.resolution_m;
      LS_ASSIGN_OR_RETURN(const OccupancyGrid g, ReadMapImage(path, meta));
      j["map"] = DescribeMap(g, meta);
      j["map"]["note"] = "bare image: resolution from --resolution, origin 0,0,0";
      return j;
    }
    case FileFormat::kGtPointsCsv: {
      LS_ASSIGN_OR_RETURN(const auto points, ReadGtPointsCsv(path));
      ordered_json list = ordered_json::array();
      for (const auto& p : points) {
        list.push_back({{"name", p.name}, {"stamp_s", FormatSeconds(p.stamp, 6)}, {"x_m", p.x_m}, {"y_m", p.y_m}});
      }
      j["gt_points"] = {{"count", points.size()}, {"points", list}};
      return j;
    }
    case FileFormat::kLsmap: {
      LS_ASSIGN_OR_RETURN(j["hybrid_map"], DescribeLsmap(path));
      return j;
    }
    case FileFormat::kUnknown: break;
  }
  LS_RETURN_IF_ERROR(CheckDetectable(path));
  return Unsupported(path +
                     ": unrecognized format (supported: CARMEN logs, TUM RGB-D folders, locstudio datasets, "
                     "TUM/KITTI trajectories, map_server maps, .lsmap hybrid maps, ground-truth point CSVs)");
}

int RunInfo(const InfoArgs& a) {
  int code = kExitOk;
  ordered_json all = ordered_json::array();
  for (const auto& path : a.files) {
    auto j = Describe(path, a);
    if (!j.ok()) {
      code = Fail(j.status());
      continue;
    }
    if (a.json) {
      all.push_back(*j);
    } else {
      PrintText(*j, 0);
    }
  }
  if (a.json) std::printf("%s\n", (all.size() == 1 ? all[0] : all).dump(2).c_str());
  return code;
}

}  // namespace

void RegisterInfo(CLI::App& app, int* exit_code) {
  auto args = std::make_shared<InfoArgs>();
  CLI::App* cmd = app.add_subcommand(
      "info",
      "Describe logs (messages per type, duration, sensor parameters), maps (size, resolution, origin, cell "
      "counts), hybrid maps (.lsmap: grids, keyframes, 3-D points, OctoMap size, annotations, provenance), "
      "trajectories and ground-truth point files.");
  cmd->add_option("files", args->files, "files or folders to describe")->required();
  cmd->add_flag("--json", args->json, "print JSON instead of text");
  cmd->add_option("--resolution", args->resolution_m, "resolution of a bare map image, m/cell")
      ->check(CLI::PositiveNumber);
  cmd->callback([args, exit_code] { *exit_code = RunInfo(*args); });
}

}  // namespace locstudio::batch
