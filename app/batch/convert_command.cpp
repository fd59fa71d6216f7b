// locstudio-batch convert: between the log, trajectory and map formats.

#include <CLI/CLI.hpp>

#include <cstdio>
#include <filesystem>

#include "app/batch/commands.h"
#include "app/batch/exit_codes.h"
#include "app/batch/lsmap_export.h"
#include "app/batch/output.h"
#include "engine/core/parse.h"
#include "engine/io/carmen_log.h"
#include "engine/io/format.h"
#include "engine/io/gt_points_io.h"
#include "engine/io/map_server.h"
#include "engine/io/native_dataset.h"
#include "engine/io/trajectory_io.h"

namespace locstudio::batch {

namespace {

struct ConvertArgs {
  std::string in;
  std::string out;
  std::string from;
  std::string to;
  double resolution_m = 0.0;  // 0: not given (a bare map image needs it)
  std::string origin = "0,0,0";
  std::string grid;  // .lsmap input: the grid a map output takes
};

bool EndsWith(const std::string& s, const std::string& suffix) {
  return s.size() >= suffix.size() && s.compare(s.size() - suffix.size(), suffix.size(), suffix) == 0;
}

FileFormat TargetFromName(const std::string& out) {
  if (EndsWith(out, ".log") || EndsWith(out, ".log.gz") || EndsWith(out, ".clf") || EndsWith(out, ".clf.gz")) {
    return FileFormat::kCarmenLog;
  }
  if (EndsWith(out, ".yaml")) return FileFormat::kMapServerYaml;
  if (EndsWith(out, ".lsmap")) return FileFormat::kLsmap;
  if (EndsWith(out, ".tum") || EndsWith(out, ".txt")) return FileFormat::kTumTrajectory;
  if (EndsWith(out, ".kitti")) return FileFormat::kKittiPoses;
  if (EndsWith(out, ".csv")) return FileFormat::kGtPointsCsv;
  if (std::filesystem::path(out).extension().empty()) return FileFormat::kNativeDataset;
  return FileFormat::kUnknown;
}

Status WriteTrajectory(const std::string& out, FileFormat to, const Trajectory& t) {
  if (to == FileFormat::kTumTrajectory) return WriteTumTrajectory(out, t);
  if (to == FileFormat::kKittiPoses) return WriteKittiPoses(out, t, out + ".times");
  return InvalidArgument(std::string("a trajectory converts to tum or kitti, not ") + FileFormatName(to));
}

Status Convert(const ConvertArgs& a) {
  FileFormat from = a.from.empty() ? DetectFileFormat(a.in) : FileFormatFromName(a.from);
  if (!a.from.empty() && from == FileFormat::kUnknown)
    return InvalidArgument("--from: unknown format '" + a.from + "'");
  if (from == FileFormat::kLsmap) return ExportLsmap(a.in, a.out, a.to, a.grid);
  if (!a.grid.empty()) return InvalidArgument("--grid: applies to an .lsmap input only");
  FileFormat to = a.to.empty() ? TargetFromName(a.out) : FileFormatFromName(a.to);
  if (to == FileFormat::kUnknown) {
    return InvalidArgument("cannot tell the output format of '" + a.out +
                           "'; give --to (one of: carmen, native, "
                           "tum, kitti, map, lsmap, gt-points)");
  }
  switch (from) {
    case FileFormat::kCarmenLog:
    case FileFormat::kTumRgbdFolder:
    case FileFormat::kNativeDataset: {
      LS_ASSIGN_OR_RETURN(const SensorLog log, LoadSensorLog(a.in, from));
      if (to == FileFormat::kCarmenLog) return WriteCarmenLog(a.out, log);
      if (to == FileFormat::kNativeDataset) return WriteNativeDataset(a.out, log);
      const Trajectory gt = GroundTruthTrajectory(log);
      if (gt.empty()) return NotFound(a.in + ": the log has no ground truth to write as a trajectory");
      return WriteTrajectory(a.out, to, gt);
    }
    case FileFormat::kTumTrajectory:
    case FileFormat::kKittiPoses: {
      LS_ASSIGN_OR_RETURN(const Trajectory t, LoadTrajectory(a.in, from));
      return WriteTrajectory(a.out, to, t);
    }
    case FileFormat::kMapServerYaml:
    case FileFormat::kMapImage: {
      if (to != FileFormat::kMapServerYaml && to != FileFormat::kLsmap) {
        return InvalidArgument("a map converts to a map_server YAML (.yaml) or a hybrid map (.lsmap)");
      }
      MapServerMetadata meta;
      OccupancyGrid grid;
      if (from == FileFormat::kMapServerYaml) {
        LS_ASSIGN_OR_RETURN(grid, ReadMapServerMap(a.in, &meta));
      } else {
        const auto f = SplitFields(a.origin, ',');
        const auto x = f.size() == 3 ? ParseDouble(f[0]) : std::nullopt;
        const auto y = f.size() == 3 ? ParseDouble(f[1]) : std::nullopt;
        const auto yaw = f.size() == 3 ? ParseDouble(f[2]) : std::nullopt;
        if (!x || !y || !yaw) return InvalidArgument("--origin: expected x,y,yaw, got '" + a.origin + "'");
        if (!(a.resolution_m > 0.0)) {
          return InvalidArgument("--resolution: " + a.in +
                                 " is a bare map image, which does not say its resolution; give --resolution M "
                                 "(m/cell)");
        }
        meta.resolution_m = a.resolution_m;
        meta.origin = Pose2(*x, *y, *yaw);
        LS_ASSIGN_OR_RETURN(grid, ReadMapImage(a.in, meta));
      }
      if (to == FileFormat::kLsmap) return WriteGridAsLsmap(grid, a.in, a.out);
      return WriteMapServerMap(a.out, grid, meta);
    }
    case FileFormat::kGtPointsCsv: {
      if (to != FileFormat::kGtPointsCsv) return InvalidArgument("ground-truth points convert to CSV only");
      LS_ASSIGN_OR_RETURN(const auto points, ReadGtPointsCsv(a.in));
      return WriteGtPointsCsv(a.out, points);
    }
    case FileFormat::kLsmap:
    case FileFormat::kUnknown: break;
  }
  LS_RETURN_IF_ERROR(CheckDetectable(a.in));
  return Unsupported(a.in + ": unrecognized input format; give --from");
}

}  // namespace

void RegisterConvert(CLI::App& app, int* exit_code) {
  auto args = std::make_shared<ConvertArgs>();
  CLI::App* cmd = app.add_subcommand(
      "convert",
      "Convert between formats: logs (CARMEN, TUM RGB-D folder, locstudio dataset folder) to CARMEN or a dataset "
      "folder, or their ground truth to TUM/KITTI; trajectories between TUM and KITTI; maps (map_server YAML or a bare "
      "PGM/PNG) to map_server YAML+PGM or a hybrid map (.lsmap); a hybrid map (.lsmap) to its grid (.yaml), its "
      "OctoMap (.bt) or its keyframes (a folder: rgb/, depth/, poses.tum, cameras.csv, gist.csv, orb.csv). The "
      "output format follows the output name (.log/.log.gz carmen, no extension dataset folder (keyframes folder "
      "for an .lsmap), .tum/.txt TUM, .kitti KITTI, .yaml map, .lsmap hybrid map, .bt OctoMap, .csv points) or "
      "--to.");
  cmd->add_option("input", args->in, "input file or folder")->required();
  cmd->add_option("output", args->out, "output file or folder")->required();
  cmd->add_option("--from", args->from, "input format, when detection is not enough");
  cmd->add_option("--to", args->to,
                  "output format: carmen, native, tum, kitti, map, lsmap, gt-points; of an .lsmap: map, octomap, "
                  "keyframes");
  cmd->add_option("--grid", args->grid, "of an .lsmap: the grid to write as a map (default: localization)");
  cmd->add_option("--resolution", args->resolution_m, "resolution of a bare map image, m/cell (required for one)")
      ->check(CLI::PositiveNumber);
  cmd->add_option("--origin", args->origin, "origin x,y,yaw of a bare map image");
  cmd->callback([args, exit_code] {
    const Status s = Convert(*args);
    if (!s.ok()) {
      *exit_code = Fail(s);
      return;
    }
    std::printf("wrote %s\n", args->out.c_str());
    *exit_code = kExitOk;
  });
}

}  // namespace locstudio::batch
