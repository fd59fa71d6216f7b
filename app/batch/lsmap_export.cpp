// convert from and to .lsmap (see lsmap_export.h).

#include "app/batch/lsmap_export.h"

#include <cinttypes>
#include <cstdio>
#include <filesystem>

#include "engine/core/file_util.h"
#include "engine/core/published_output.h"
#include "engine/core/time.h"
#include "engine/core/trajectory.h"
#include "engine/io/map_server.h"
#include "engine/io/trajectory_io.h"
#include "maps/lsmap_file.h"

namespace locstudio::batch {

namespace {

namespace fs = std::filesystem;

std::string Lower(std::string s) {
  for (char& c : s) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return s;
}

std::string Num(double v) {
  char buf[40];
  std::snprintf(buf, sizeof buf, "%.9g", v);
  return buf;
}

std::string IdName(std::int64_t id) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%06" PRId64, id);
  return buf;
}

std::string Hex(const OrbDescriptor& d) {
  static const char* kDigits = "0123456789abcdef";
  std::string out;
  out.reserve(d.size() * 2);
  for (std::uint8_t b : d) {
    out += kDigits[b >> 4];
    out += kDigits[b & 15];
  }
  return out;
}

std::string CamerasCsv(const HybridMap& map) {
  std::string out = "id,stamp_s,width,height,fx,fy,cx,cy,depth_scale,bc_tx,bc_ty,bc_tz,bc_qx,bc_qy,bc_qz,bc_qw\n";
  for (const Keyframe& k : map.keyframes) {
    const CameraInfo& c = k.camera;
    const Eigen::Vector3d& t = k.T_base_camera.translation();
    const Eigen::Quaterniond& q = k.T_base_camera.rotation();
    out += std::to_string(k.id) + "," + FormatSeconds(k.stamp, 9) + "," + std::to_string(c.width) + "," +
           std::to_string(c.height);
    for (double v : {c.fx, c.fy, c.cx, c.cy, static_cast<double>(c.depth_scale), t.x(), t.y(), t.z(), q.x(), q.y(),
                     q.z(), q.w()}) {
      out += "," + Num(v);
    }
    out += "\n";
  }
  return out;
}

std::string GistCsv(const HybridMap& map) {
  std::string out = "id,stamp_s";
  for (std::size_t i = 0; i < kKeyframeGistSize; ++i) out += ",g" + std::to_string(i);
  out += "\n";
  for (const Keyframe& k : map.keyframes) {
    out += std::to_string(k.id) + "," + FormatSeconds(k.stamp, 9);
    for (float g : k.gist) out += "," + Num(static_cast<double>(g));
    out += "\n";
  }
  return out;
}

std::string OrbCsv(const HybridMap& map) {
  std::string out = "id,index,x_px,y_px,size_px,angle_deg,response,octave,descriptor,x_m,y_m,z_m\n";
  for (const Keyframe& k : map.keyframes) {
    for (std::size_t i = 0; i < k.keypoints.size(); ++i) {
      const OrbKeypoint& p = k.keypoints[i];
      out += std::to_string(k.id) + "," + std::to_string(i);
      for (float v : {p.x_px, p.y_px, p.size_px, p.angle_deg, p.response}) out += "," + Num(static_cast<double>(v));
      out += "," + std::to_string(p.octave) + "," + Hex(k.descriptors[i]);
      if (const auto& x = k.points_map[i]) {
        out += "," + Num(x->x()) + "," + Num(x->y()) + "," + Num(x->z());
      } else {
        out += ",,,";
      }
      out += "\n";
    }
  }
  return out;
}

Status WriteKeyframeFolder(const std::string& in, const HybridMap& map, const std::string& out) {
  if (map.keyframes.empty()) return NotFound(in + ": the map has no keyframes to export");
  LS_ASSIGN_OR_RETURN(auto publish, PublishedOutput::Begin(out, PublishedOutput::Start::kEmpty));
  const fs::path dir(publish->staging());
  std::error_code ec;
  for (const char* sub : {"rgb", "depth"}) {
    if (!fs::create_directories(dir / sub, ec) && ec)
      return IoError(out + ": cannot make " + sub + "/: " + ec.message());
  }
  Trajectory poses;
  for (const Keyframe& k : map.keyframes) {
    LS_RETURN_IF_ERROR(WriteFileAtomic((dir / "rgb" / (IdName(k.id) + ".png")).string(), k.rgb_png));
    if (!k.depth_png.empty()) {
      LS_RETURN_IF_ERROR(WriteFileAtomic((dir / "depth" / (IdName(k.id) + ".png")).string(), k.depth_png));
    }
    poses.Add(k.stamp, k.T_map_base);
  }
  LS_RETURN_IF_ERROR(WriteTumTrajectory((dir / "poses.tum").string(), poses));
  LS_RETURN_IF_ERROR(WriteFileAtomic((dir / "cameras.csv").string(), CamerasCsv(map)));
  LS_RETURN_IF_ERROR(WriteFileAtomic((dir / "gist.csv").string(), GistCsv(map)));
  LS_RETURN_IF_ERROR(WriteFileAtomic((dir / "orb.csv").string(), OrbCsv(map)));
  return publish->Publish();
}

}  // namespace

Status ExportLsmap(const std::string& in, const std::string& out, const std::string& to, const std::string& grid) {
  const std::string ext = Lower(fs::path(out).extension().string());
  std::string target = to;
  if (target.empty()) {
    if (ext == ".yaml") target = "map";
    if (ext == ".bt") target = "octomap";
    if (ext.empty()) target = "keyframes";
  }
  if (target != "map" && target != "octomap" && target != "keyframes") {
    return InvalidArgument(
        "an .lsmap converts to a map_server map (.yaml), its OctoMap (.bt) or its keyframes (a "
        "folder; --to keyframes), not '" +
        (to.empty() ? out : to) + "'");
  }
  if (!grid.empty() && target != "map") return InvalidArgument("--grid: applies to a map (.yaml) output only");
  LS_ASSIGN_OR_RETURN(const HybridMap map, ReadLsmap(in));
  if (target == "octomap") {
    if (!map.octomap_bt) return NotFound(in + ": the map has no OctoMap to write to " + out);
    return WriteFileAtomic(out, *map.octomap_bt);
  }
  if (target == "keyframes") return WriteKeyframeFolder(in, map, out);
  const std::string name = grid.empty() ? std::string(kLocalizationGrid) : grid;
  const OccupancyGrid* g = map.Grid(name);
  if (g == nullptr) {
    std::string names;
    for (const auto& [n, unused] : map.grids) names += (names.empty() ? "" : ", ") + n;
    return NotFound(in + ": the map has no grid '" + name + "' (it has: " + names + ")");
  }
  MapServerMetadata meta;
  meta.resolution_m = g->resolution();
  meta.origin = g->origin();
  meta.image = fs::path(out).stem().string() + ".pgm";
  return WriteMapServerMap(out, *g, meta);
}

Status WriteGridAsLsmap(const OccupancyGrid& grid, const std::string& source, const std::string& out) {
  HybridMap map;
  map.grids.emplace(kLocalizationGrid, grid);
  map.provenance.source_log_path = "";
  map.provenance.parameters = "converted from: " + source + "\n";
  map.provenance.program_version = std::string("locstudio-batch ") + LOCSTUDIO_VERSION;
  return WriteLsmap(out, map);
}

}  // namespace locstudio::batch
