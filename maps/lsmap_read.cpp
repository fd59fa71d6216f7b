// ReadLsmap and ReadLsmapInfo: each row read, type- and CRC-checked, and
// its blobs checked against the sizes the row states.

#include <cmath>
#include <cstring>
#include <limits>

#include "maps/lsmap_blobs.h"
#include "maps/lsmap_file.h"
#include "maps/octomap_voxels.h"
#include "maps/lsmap_open.h"
#include "maps/lsmap_schema.h"
#include "maps/lsmap_sqlite.h"

namespace locstudio {

namespace {

using lsmap::Db;
using lsmap::Statement;

constexpr std::int64_t kMaxGridSide = 1 << 20;
constexpr std::int64_t kMaxGridCells = std::int64_t{1} << 32;
constexpr std::int64_t kMaxKeypoints = 1 << 20;

// "map.lsmap: keyframe 12: gist blob is 100 bytes, expected 3840".
Status InRow(const Db& db, const std::string& row, const Status& s) {
  if (s.ok()) return s;
  return ParseError(db.label(), 0, row + ": " + s.message());
}

Status ReadGrids(Db& db, const char* table, std::map<std::string, OccupancyGrid>* out) {
  const std::string sql = std::string("SELECT ") + lsmap::kGridColumns + " FROM " + table + " ORDER BY name";
  LS_ASSIGN_OR_RETURN(Statement q, Statement::Prepare(db, sql.c_str(), table));
  for (;;) {
    LS_ASSIGN_OR_RETURN(const bool more, q.Next());
    if (!more) return Status::Ok();
    const std::string name = q.Text(0);
    const std::int64_t w = q.Int(1), h = q.Int(2);
    const double res = q.Double(3), x = q.Double(4), y = q.Double(5), yaw = q.Double(6);
    const std::string_view cells = q.Blob(7);
    const std::string row = std::string(std::string_view(table) == "mask" ? "mask" : "grid") + " '" + name + "'";
    LS_RETURN_IF_ERROR(q.TypeStatus(row));
    if (w <= 0 || h <= 0 || w > kMaxGridSide || h > kMaxGridSide || w * h > kMaxGridCells) {
      return InRow(db, row, DataError("size " + std::to_string(w) + " x " + std::to_string(h) + " is not valid"));
    }
    if (!(res > 0.0) || !std::isfinite(res) || !std::isfinite(x) || !std::isfinite(y) || !std::isfinite(yaw)) {
      return InRow(db, row, DataError("resolution and origin must be finite, the resolution positive"));
    }
    if (cells.size() != static_cast<std::size_t>(w * h)) {
      return InRow(db, row,
                   DataError("cells blob is " + std::to_string(cells.size()) + " bytes, expected " + std::to_string(w) +
                             " x " + std::to_string(h) + " = " + std::to_string(w * h)));
    }
    LS_RETURN_IF_ERROR(q.RowStatus(8, row));
    OccupancyGrid grid(static_cast<int>(w), static_cast<int>(h), res, Pose2(x, y, yaw));
    std::memcpy(grid.mutable_cells().data(), cells.data(), cells.size());
    (*out)[name] = std::move(grid);
  }
}

Pose3 ReadPose(Statement& q, int first) {
  double v[7];
  for (int i = 0; i < 7; ++i) v[i] = q.Double(first + i);
  return Pose3(Eigen::Quaterniond(v[6], v[3], v[4], v[5]), Eigen::Vector3d(v[0], v[1], v[2]));
}

// One keyframes row (column order: lsmap::kKeyframeColumns).
Status ReadKeyframe(Db& db, Statement& q, Keyframe* k) {
  k->id = q.Int(0);
  k->stamp = q.Int(1);
  const std::int64_t w = q.Int(2), h = q.Int(3);
  k->camera.fx = q.Double(4);
  k->camera.fy = q.Double(5);
  k->camera.cx = q.Double(6);
  k->camera.cy = q.Double(7);
  k->camera.depth_scale = q.Double(8);
  const std::string_view distortion = q.Blob(9);
  k->T_map_base = ReadPose(q, 10);
  k->T_base_camera = ReadPose(q, 17);
  const std::int64_t n = q.Int(24), with_points = q.Int(25);
  const std::string_view gist = q.Blob(26);
  const std::string_view keypoints = q.Blob(27), descriptors = q.Blob(28), points = q.Blob(29);
  k->rgb_png = std::string(q.Blob(30));
  k->depth_png = std::string(q.Blob(31));
  const std::string row = "keyframe " + std::to_string(k->id);
  LS_RETURN_IF_ERROR(q.TypeStatus(row));
  const int max_int = std::numeric_limits<int>::max();
  if (w <= 0 || h <= 0 || w > max_int || h > max_int) {
    return InRow(db, row, DataError("image size " + std::to_string(w) + " x " + std::to_string(h) + " is not valid"));
  }
  k->camera.width = static_cast<int>(w);
  k->camera.height = static_cast<int>(h);
  if (n < 0 || n > kMaxKeypoints) {
    return InRow(db, row, DataError("keypoint_count " + std::to_string(n) + " is not valid"));
  }
  const auto count = static_cast<std::size_t>(n);
  LS_RETURN_IF_ERROR(InRow(db, row, lsmap::UnpackDoubles(distortion, "distortion", &k->camera.distortion)));
  LS_RETURN_IF_ERROR(InRow(db, row, lsmap::UnpackFloats(gist, kKeyframeGistSize, "gist", &k->gist)));
  LS_RETURN_IF_ERROR(InRow(db, row, lsmap::UnpackKeypoints(keypoints, count, &k->keypoints)));
  LS_RETURN_IF_ERROR(InRow(db, row, lsmap::UnpackDescriptors(descriptors, count, &k->descriptors)));
  LS_RETURN_IF_ERROR(InRow(db, row, lsmap::UnpackPoints(points, count, &k->points_map)));
  if (k->PointCount() != static_cast<std::size_t>(with_points)) {
    return InRow(db, row,
                 DataError("point_count is " + std::to_string(with_points) + ", the points blob has " +
                           std::to_string(k->PointCount())));
  }
  LS_RETURN_IF_ERROR(q.RowStatus(32, row));
  Status valid = k->Validate();  // names the keyframe itself
  if (!valid.ok()) return ParseError(db.label(), 0, valid.message());
  return Status::Ok();
}

Status ReadKeyframes(Db& db, std::vector<Keyframe>* out) {
  const std::string sql = std::string("SELECT ") + lsmap::kKeyframeColumns + " FROM keyframes ORDER BY seq";
  LS_ASSIGN_OR_RETURN(Statement q, Statement::Prepare(db, sql.c_str(), "keyframes"));
  for (;;) {
    LS_ASSIGN_OR_RETURN(const bool more, q.Next());
    if (!more) return Status::Ok();
    Keyframe k;
    LS_RETURN_IF_ERROR(ReadKeyframe(db, q, &k));
    out->push_back(std::move(k));
  }
}

Status ReadProvenance(Db& db, MapProvenance* p) {
  LS_ASSIGN_OR_RETURN(Statement q, Statement::Prepare(db,
                                                      "SELECT source_log_path, source_log_sha256, parameters, seed, "
                                                      "program_version, crc FROM provenance",
                                                      "provenance"));
  LS_ASSIGN_OR_RETURN(const bool row, q.Next());
  if (!row) return ParseError(db.label(), 0, "provenance: no row");
  p->source_log_path = q.Text(0);
  p->source_log_sha256 = q.Text(1);
  p->parameters = q.Text(2);
  p->seed = static_cast<std::uint64_t>(q.Int(3));
  p->program_version = q.Text(4);
  LS_RETURN_IF_ERROR(q.RowStatus(5, "provenance"));
  LS_ASSIGN_OR_RETURN(const bool second, q.Next());
  if (second) return ParseError(db.label(), 0, "provenance: more than one row");
  const std::string sql =
      std::string("SELECT key, value, crc FROM meta WHERE key = '") + lsmap::kSlamTrajectoryKey + "'";
  LS_ASSIGN_OR_RETURN(Statement t, Statement::Prepare(db, sql.c_str(), "meta"));
  LS_ASSIGN_OR_RETURN(const bool has_trajectory, t.Next());
  if (has_trajectory) {
    t.Text(0);  // the key: every column before the crc is read for it
    p->slam_trajectory_tum = t.Text(1);
    LS_RETURN_IF_ERROR(t.RowStatus(2, std::string("meta ") + lsmap::kSlamTrajectoryKey));
  }
  return Status::Ok();
}

Status ReadAnnotations(Db& db, HybridMap* map) {
  MapAnnotations& a = map->annotations;
  std::map<std::string, OccupancyGrid> masks;
  LS_RETURN_IF_ERROR(ReadGrids(db, "mask", &masks));
  if (masks.size() > 1) return ParseError(db.label(), 0, "mask: more than one row");
  if (!masks.empty()) a.mask = std::move(masks.begin()->second);
  LS_ASSIGN_OR_RETURN(Statement gt,
                      Statement::Prepare(db,
                                         "SELECT name, stamp_ns, x_m, y_m, yaw_rad, has_yaw, crc FROM gt_points "
                                         "ORDER BY seq",
                                         "gt_points"));
  for (;;) {
    LS_ASSIGN_OR_RETURN(const bool more, gt.Next());
    if (!more) break;
    GroundTruthPoint p;
    p.name = gt.Text(0);
    p.stamp = gt.Int(1);
    p.x_m = gt.Double(2);
    p.y_m = gt.Double(3);
    p.yaw_rad = gt.Double(4);
    p.has_yaw = gt.Int(5) != 0;
    LS_RETURN_IF_ERROR(gt.RowStatus(6, "ground-truth point '" + p.name + "'"));
    a.gt_points.push_back(std::move(p));
  }
  LS_ASSIGN_OR_RETURN(Statement rq,
                      Statement::Prepare(db, "SELECT name, polygon, crc FROM regions ORDER BY seq", "regions"));
  for (;;) {
    LS_ASSIGN_OR_RETURN(const bool more, rq.Next());
    if (!more) break;
    MapRegion r;
    r.name = rq.Text(0);
    const std::string_view polygon = rq.Blob(1);
    const std::string row = "region '" + r.name + "'";
    LS_RETURN_IF_ERROR(rq.RowStatus(2, row));
    LS_RETURN_IF_ERROR(InRow(db, row, lsmap::UnpackPolygon(polygon, &r.polygon_m)));
    a.regions.push_back(std::move(r));
  }
  LS_ASSIGN_OR_RETURN(Statement oq, Statement::Prepare(db, "SELECT bt, crc FROM octomap", "octomap"));
  LS_ASSIGN_OR_RETURN(const bool has_octomap, oq.Next());
  if (has_octomap) {
    map->octomap_bt = std::string(oq.Blob(0));
    LS_RETURN_IF_ERROR(oq.RowStatus(1, "octomap"));
    LS_ASSIGN_OR_RETURN(const bool second, oq.Next());
    if (second) return ParseError(db.label(), 0, "octomap: more than one row");
  }
  return Status::Ok();
}

// One integer from a query without a CRC (counts and sums).
Expected<std::int64_t> QueryInt(Db& db, const char* sql, const char* what) {
  LS_ASSIGN_OR_RETURN(Statement q, Statement::Prepare(db, sql, what));
  LS_ASSIGN_OR_RETURN(const bool row, q.Next());
  if (!row) return ParseError(db.label(), 0, std::string(what) + ": no result");
  const std::int64_t v = q.Int(0);
  LS_RETURN_IF_ERROR(q.RowStatus(-1, what));
  return v;
}

}  // namespace

Expected<HybridMap> ReadLsmap(const std::string& path) {
  lsmap::Meta meta;
  LS_ASSIGN_OR_RETURN(Db db, lsmap::OpenForReading(path, /*check_pages=*/true, &meta));
  HybridMap map;
  LS_RETURN_IF_ERROR(ReadProvenance(db, &map.provenance));
  LS_RETURN_IF_ERROR(ReadGrids(db, "grids", &map.grids));
  LS_RETURN_IF_ERROR(ReadAnnotations(db, &map));
  LS_RETURN_IF_ERROR(ReadKeyframes(db, &map.keyframes));
  if (Status s = map.Validate(); !s.ok()) return ParseError(path, 0, s.message());
  return map;
}

namespace {

// The OctoMap row's occupied leaves (its CRC checked; bytes that are not an
// OctoMap are a problem to report, not an error: the rest of the map reads).
Status CountOctomapVoxels(Db& db, LsmapInfo* info) {
  LS_ASSIGN_OR_RETURN(Statement q, Statement::Prepare(db, "SELECT bt, crc FROM octomap", "octomap"));
  LS_ASSIGN_OR_RETURN(const bool row, q.Next());
  if (!row) return Status::Ok();
  const std::string_view bt = q.Blob(0);
  LS_RETURN_IF_ERROR(q.RowStatus(1, "octomap"));
  auto voxels = ReadOctomapVoxels(bt, db.label() + ": octomap");
  if (!voxels.ok()) {
    info->octomap_problem = voxels.status().message();
    return Status::Ok();
  }
  info->octomap_voxels = voxels->occupied.size();
  info->octomap_resolution_m = voxels->resolution_m;
  return Status::Ok();
}

}  // namespace

Expected<LsmapInfo> ReadLsmapInfo(const std::string& path) {
  lsmap::Meta meta;
  LS_ASSIGN_OR_RETURN(Db db, lsmap::OpenForReading(path, /*check_pages=*/false, &meta));
  LsmapInfo info;
  info.schema_version = meta.schema_version;
  info.writer_version = meta.writer_version;
  info.created_utc = meta.created_utc;
  LS_RETURN_IF_ERROR(ReadProvenance(db, &info.provenance));
  {
    LS_ASSIGN_OR_RETURN(Statement q, Statement::Prepare(db,
                                                        "SELECT name, width, height, resolution_m FROM grids "
                                                        "ORDER BY name",
                                                        "grids"));
    for (;;) {
      LS_ASSIGN_OR_RETURN(const bool more, q.Next());
      if (!more) break;
      LsmapInfo::Grid g;
      g.name = q.Text(0);
      g.width = static_cast<int>(q.Int(1));
      g.height = static_cast<int>(q.Int(2));
      g.resolution_m = q.Double(3);
      LS_RETURN_IF_ERROR(q.RowStatus(-1, "grid '" + g.name + "'"));
      info.grids.push_back(g);
    }
  }
  // length() reads a blob's size from its row header, not its pages.
  const std::pair<std::size_t*, const char*> counts[] = {
      {&info.keyframes, "SELECT count(*) FROM keyframes"},
      {&info.keypoints, "SELECT coalesce(sum(keypoint_count), 0) FROM keyframes"},
      {&info.keypoint_points, "SELECT coalesce(sum(point_count), 0) FROM keyframes"},
      {&info.image_bytes, "SELECT coalesce(sum(length(rgb_png) + length(depth_png)), 0) FROM keyframes"},
      {&info.gt_points, "SELECT count(*) FROM gt_points"},
      {&info.regions, "SELECT count(*) FROM regions"},
      {&info.octomap_bytes, "SELECT coalesce(sum(length(bt)), 0) FROM octomap"}};
  for (const auto& [out, sql] : counts) {
    LS_ASSIGN_OR_RETURN(const std::int64_t v, QueryInt(db, sql, "counting rows"));
    *out = static_cast<std::size_t>(v);
  }
  LS_ASSIGN_OR_RETURN(const std::int64_t masks, QueryInt(db, "SELECT count(*) FROM mask", "counting rows"));
  LS_ASSIGN_OR_RETURN(const std::int64_t octomaps, QueryInt(db, "SELECT count(*) FROM octomap", "counting rows"));
  info.has_mask = masks > 0;
  info.has_octomap = octomaps > 0;
  if (info.has_octomap) LS_RETURN_IF_ERROR(CountOctomapVoxels(db, &info));
  return info;
}

}  // namespace locstudio
