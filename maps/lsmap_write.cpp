// WriteLsmap: the map into a temporary beside the target in one
// transaction, fsync, rename (maps/lsmap_file.h says why).

#include <fcntl.h>
#include <sys/file.h>
#include <unistd.h>

#include <cerrno>
#include <chrono>
#include <cstdio>
#include <cstring>
#include <ctime>
#include <filesystem>

#include "engine/core/published_output.h"
#include "maps/lsmap_blobs.h"
#include "maps/lsmap_file.h"
#include "maps/lsmap_schema.h"
#include "maps/lsmap_sqlite.h"

#ifndef LOCSTUDIO_VERSION
#define LOCSTUDIO_VERSION "unknown"
#endif

namespace locstudio {

namespace {

using lsmap::Db;
using lsmap::Statement;

std::string NowUtc() {
  const std::time_t now = std::chrono::system_clock::to_time_t(std::chrono::system_clock::now());
  std::tm tm{};
  gmtime_r(&now, &tm);
  char buf[32];
  std::strftime(buf, sizeof buf, "%Y-%m-%dT%H:%M:%SZ", &tm);
  return buf;
}

// The temporary file: created and flock-ed first (RemoveStaleStaging leaves
// a locked temporary alone), removed unless published. The descriptor stays
// open until SQLite has closed the file: closing any descriptor of a file
// drops the process's POSIX locks on it, SQLite's included.
class Temporary {
 public:
  explicit Temporary(std::string path) : path_(std::move(path)) {}
  ~Temporary() {
    if (!published_ && fd_ >= 0) ::unlink(path_.c_str());
    if (fd_ >= 0) ::close(fd_);
  }
  Temporary(const Temporary&) = delete;
  Temporary& operator=(const Temporary&) = delete;

  Status Create(const std::string& label) {
    fd_ = ::open(path_.c_str(), O_RDWR | O_CREAT | O_TRUNC | O_CLOEXEC, 0644);
    if (fd_ < 0) return IoError(label + ": cannot create temporary file: " + std::strerror(errno));
    ::flock(fd_, LOCK_EX);
    return Status::Ok();
  }
  Status Sync(const std::string& label) const {
    if (::fsync(fd_) != 0) return IoError(label + ": flush failed: " + std::strerror(errno));
    return Status::Ok();
  }
  Status PublishAs(const std::string& target) {
    if (std::rename(path_.c_str(), target.c_str()) != 0) {
      return IoError(target + ": rename failed: " + std::strerror(errno));
    }
    published_ = true;
    return Status::Ok();
  }
  const std::string& path() const { return path_; }

 private:
  std::string path_;
  int fd_ = -1;
  bool published_ = false;
};

Status WriteGrid(Statement& q, const std::string& name, const OccupancyGrid& g) {
  LS_RETURN_IF_ERROR(q.BindText(1, name));
  LS_RETURN_IF_ERROR(q.BindInt(2, g.width()));
  LS_RETURN_IF_ERROR(q.BindInt(3, g.height()));
  LS_RETURN_IF_ERROR(q.BindDouble(4, g.resolution()));
  LS_RETURN_IF_ERROR(q.BindDouble(5, g.origin().x()));
  LS_RETURN_IF_ERROR(q.BindDouble(6, g.origin().y()));
  LS_RETURN_IF_ERROR(q.BindDouble(7, g.origin().yaw()));
  const auto& cells = g.cells();
  LS_RETURN_IF_ERROR(q.BindBlob(8, std::string_view(reinterpret_cast<const char*>(cells.data()), cells.size())));
  LS_RETURN_IF_ERROR(q.BindCrc(9));
  return q.Run();
}

// Binds a pose's 7 values (tx ty tz qx qy qz qw) from parameter `first`.
Status BindPose(Statement& q, int first, const Pose3& T) {
  const Eigen::Vector3d& t = T.translation();
  const Eigen::Quaterniond& r = T.rotation();
  const double v[7] = {t.x(), t.y(), t.z(), r.x(), r.y(), r.z(), r.w()};
  for (int i = 0; i < 7; ++i) LS_RETURN_IF_ERROR(q.BindDouble(first + i, v[i]));
  return Status::Ok();
}

Status WriteKeyframe(Statement& q, const Keyframe& k) {
  const CameraInfo& c = k.camera;
  LS_RETURN_IF_ERROR(q.BindInt(1, k.id));
  LS_RETURN_IF_ERROR(q.BindInt(2, k.stamp));
  LS_RETURN_IF_ERROR(q.BindInt(3, c.width));
  LS_RETURN_IF_ERROR(q.BindInt(4, c.height));
  LS_RETURN_IF_ERROR(q.BindDouble(5, c.fx));
  LS_RETURN_IF_ERROR(q.BindDouble(6, c.fy));
  LS_RETURN_IF_ERROR(q.BindDouble(7, c.cx));
  LS_RETURN_IF_ERROR(q.BindDouble(8, c.cy));
  LS_RETURN_IF_ERROR(q.BindDouble(9, c.depth_scale));
  // Bound without a copy: every packed blob lives until Run().
  const std::string distortion = lsmap::PackDoubles(c.distortion);
  LS_RETURN_IF_ERROR(q.BindBlob(10, distortion));
  LS_RETURN_IF_ERROR(BindPose(q, 11, k.T_map_base));
  LS_RETURN_IF_ERROR(BindPose(q, 18, k.T_base_camera));
  LS_RETURN_IF_ERROR(q.BindInt(25, static_cast<std::int64_t>(k.keypoints.size())));
  LS_RETURN_IF_ERROR(q.BindInt(26, static_cast<std::int64_t>(k.PointCount())));
  const std::string gist = lsmap::PackFloats(k.gist);
  const std::string keypoints = lsmap::PackKeypoints(k.keypoints);
  const std::string descriptors = lsmap::PackDescriptors(k.descriptors);
  const std::string points = lsmap::PackPoints(k.points_map);
  LS_RETURN_IF_ERROR(q.BindBlob(27, gist));
  LS_RETURN_IF_ERROR(q.BindBlob(28, keypoints));
  LS_RETURN_IF_ERROR(q.BindBlob(29, descriptors));
  LS_RETURN_IF_ERROR(q.BindBlob(30, points));
  LS_RETURN_IF_ERROR(q.BindBlob(31, k.rgb_png));
  LS_RETURN_IF_ERROR(q.BindBlob(32, k.depth_png));
  LS_RETURN_IF_ERROR(q.BindCrc(33));
  return q.Run();  // before the packed blobs go: they are bound without a copy
}

Status WriteMeta(Db& db, const MapProvenance& p) {
  LS_ASSIGN_OR_RETURN(Statement meta, Statement::Prepare(db, "INSERT INTO meta VALUES (?, ?, ?)", "meta"));
  const std::pair<const char*, std::string> rows[] = {{"format", lsmap::kFormatName},
                                                      {"schema_version", std::to_string(kLsmapSchemaVersion)},
                                                      {"writer_version", LOCSTUDIO_VERSION},
                                                      {"created_utc", NowUtc()},
                                                      {lsmap::kSlamTrajectoryKey, p.slam_trajectory_tum}};
  for (const auto& [key, value] : rows) {
    if (std::string_view(key) == lsmap::kSlamTrajectoryKey && value.empty()) continue;  // optional row
    LS_RETURN_IF_ERROR(meta.BindText(1, key));
    LS_RETURN_IF_ERROR(meta.BindText(2, value));
    LS_RETURN_IF_ERROR(meta.BindCrc(3));
    LS_RETURN_IF_ERROR(meta.Run());
  }
  LS_ASSIGN_OR_RETURN(Statement q,
                      Statement::Prepare(db, "INSERT INTO provenance VALUES (?, ?, ?, ?, ?, ?)", "provenance"));
  LS_RETURN_IF_ERROR(q.BindText(1, p.source_log_path));
  LS_RETURN_IF_ERROR(q.BindText(2, p.source_log_sha256));
  LS_RETURN_IF_ERROR(q.BindText(3, p.parameters));
  LS_RETURN_IF_ERROR(q.BindInt(4, static_cast<std::int64_t>(p.seed)));  // two's complement above 2^63
  LS_RETURN_IF_ERROR(q.BindText(5, p.program_version));
  LS_RETURN_IF_ERROR(q.BindCrc(6));
  return q.Run();
}

Status WriteAnnotations(Db& db, const HybridMap& map) {
  const MapAnnotations& a = map.annotations;
  if (a.mask) {
    LS_ASSIGN_OR_RETURN(Statement q, Statement::Prepare(db, "INSERT INTO mask VALUES (?,?,?,?,?,?,?,?,?)", "mask"));
    LS_RETURN_IF_ERROR(WriteGrid(q, "mask", *a.mask));
  }
  LS_ASSIGN_OR_RETURN(Statement gt, Statement::Prepare(db,
                                                       "INSERT INTO gt_points (name, stamp_ns, x_m, y_m, yaw_rad, "
                                                       "has_yaw, crc) VALUES (?, ?, ?, ?, ?, ?, ?)",
                                                       "gt_points"));
  for (const GroundTruthPoint& p : a.gt_points) {
    LS_RETURN_IF_ERROR(gt.BindText(1, p.name));
    LS_RETURN_IF_ERROR(gt.BindInt(2, p.stamp));
    LS_RETURN_IF_ERROR(gt.BindDouble(3, p.x_m));
    LS_RETURN_IF_ERROR(gt.BindDouble(4, p.y_m));
    LS_RETURN_IF_ERROR(gt.BindDouble(5, p.yaw_rad));
    LS_RETURN_IF_ERROR(gt.BindInt(6, p.has_yaw ? 1 : 0));
    LS_RETURN_IF_ERROR(gt.BindCrc(7));
    LS_RETURN_IF_ERROR(gt.Run());
  }
  LS_ASSIGN_OR_RETURN(Statement rq,
                      Statement::Prepare(db, "INSERT INTO regions (name, polygon, crc) VALUES (?, ?, ?)", "regions"));
  for (const MapRegion& r : a.regions) {
    const std::string polygon = lsmap::PackPolygon(r.polygon_m);
    LS_RETURN_IF_ERROR(rq.BindText(1, r.name));
    LS_RETURN_IF_ERROR(rq.BindBlob(2, polygon));
    LS_RETURN_IF_ERROR(rq.BindCrc(3));
    LS_RETURN_IF_ERROR(rq.Run());
  }
  if (map.octomap_bt) {
    LS_ASSIGN_OR_RETURN(Statement q, Statement::Prepare(db, "INSERT INTO octomap VALUES (?, ?)", "octomap"));
    LS_RETURN_IF_ERROR(q.BindBlob(1, *map.octomap_bt));
    LS_RETURN_IF_ERROR(q.BindCrc(2));
    LS_RETURN_IF_ERROR(q.Run());
  }
  return Status::Ok();
}

// Steps 2-4 of WriteLsmap: the whole map in one transaction.
Status WriteTables(Db& db, const HybridMap& map, const ProgressFn& progress) {
  // The temporary needs no journal: a failed save deletes it, and nobody
  // reads it before the rename.
  // 16 KiB pages: a 400 KB image spans 25 overflow pages, not 100.
  LS_RETURN_IF_ERROR(
      db.Exec("PRAGMA page_size = 16384; PRAGMA journal_mode = OFF; PRAGMA synchronous = OFF;", "setting up"));
  const std::string app_id = "PRAGMA application_id = " + std::to_string(kLsmapApplicationId) + ";";
  LS_RETURN_IF_ERROR(db.Exec(app_id.c_str(), "setting up"));
  LS_RETURN_IF_ERROR(db.Exec("BEGIN", "starting the transaction"));
  LS_RETURN_IF_ERROR(db.Exec(lsmap::kCreateSchema, "creating tables"));
  LS_RETURN_IF_ERROR(WriteMeta(db, map.provenance));
  {
    const std::string sql = std::string("INSERT INTO grids (") + lsmap::kGridColumns + ") VALUES (?,?,?,?,?,?,?,?,?)";
    LS_ASSIGN_OR_RETURN(Statement q, Statement::Prepare(db, sql.c_str(), "grids"));
    for (const auto& [name, grid] : map.grids) LS_RETURN_IF_ERROR(WriteGrid(q, name, grid));
  }
  LS_RETURN_IF_ERROR(WriteAnnotations(db, map));
  {
    std::string sql = std::string("INSERT INTO keyframes (") + lsmap::kKeyframeColumns + ") VALUES (?";
    for (int i = 1; i < lsmap::kKeyframeColumnCount; ++i) sql += ",?";
    sql += ")";
    LS_ASSIGN_OR_RETURN(Statement q, Statement::Prepare(db, sql.c_str(), "keyframes"));
    const double n = static_cast<double>(map.keyframes.size());
    for (std::size_t i = 0; i < map.keyframes.size(); ++i) {
      LS_RETURN_IF_ERROR(WriteKeyframe(q, map.keyframes[i]));
      ReportProgress(progress, static_cast<double>(i + 1) / n, "keyframes");
    }
  }
  ReportProgress(progress, 1.0, "committing");
  LS_RETURN_IF_ERROR(db.Exec("COMMIT", "committing"));
  return db.Close();
}

}  // namespace

Status WriteLsmap(const std::string& path, const HybridMap& map, const ProgressFn& progress) {
  // 1. Refuse a map that would not read back.
  if (Status s = map.Validate(); !s.ok()) return InvalidArgument(path + ": " + s.message());
  const std::filesystem::path target(path);
  const std::string dir = target.parent_path().string();
  std::error_code ec;
  if (target.has_parent_path()) std::filesystem::create_directories(target.parent_path(), ec);
  RemoveStaleStaging(dir);  // temporaries of killed saves
  // 2. The temporary beside the target (a rename cannot cross file systems).
  Temporary tmp(path + ".tmp." + std::to_string(::getpid()));
  LS_RETURN_IF_ERROR(tmp.Create(path));
  {
    LS_ASSIGN_OR_RETURN(Db db, Db::Open(tmp.path(), Db::Mode::kCreate, path));
    // 3-4. Tables and rows, one transaction, prepared statements reused.
    LS_RETURN_IF_ERROR(WriteTables(db, map, progress));
  }
  // 5. Durable before it is visible, then one rename publishes it.
  ReportProgress(progress, 1.0, "syncing");
  LS_RETURN_IF_ERROR(tmp.Sync(path));
  ReportProgress(progress, 1.0, "publishing");
  LS_RETURN_IF_ERROR(tmp.PublishAs(path));
  AfterRename();
  return FsyncFolder(dir);
}

}  // namespace locstudio
