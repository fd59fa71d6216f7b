#include "engine/scanmatch/lidar_odometry.h"

#include <algorithm>
#include <cmath>

#include <Eigen/LU>

#include "engine/core/check.h"
#include "engine/scanmatch/scan_points.h"

namespace locstudio {

namespace {

constexpr double kSubmapPaddingM = 5.0;  // submaps grow in steps of at least this much
constexpr double kClampMin = 0.1;        // Cartographer's submap probability bounds
constexpr double kClampMax = 0.9;
constexpr double kMatchRegionSlackM = 2.0;  // match grids cover a bit more than a scan reaches, for reuse

// T * p for many points with one cos / sin (the arithmetic of Pose2::operator*).
struct Transformer {
  explicit Transformer(const Pose2& T) : c(std::cos(T.yaw())), s(std::sin(T.yaw())), x(T.x()), y(T.y()) {}
  Eigen::Vector2d operator()(const Eigen::Vector2d& p) const {
    return {x + c * p.x() - s * p.y(), y + s * p.x() + c * p.y()};
  }
  double c, s, x, y;
};

}  // namespace

const FieldTable<SubmapParams>& SubmapParams::Fields() {
  using C = SubmapParams;
  static const auto table =
      FieldTable<C>()
          .Double("resolution", &C::resolution_m, "m", 0.01, 1.0, "submap cell size")
          .Int("scans", &C::scans, "", 1, 100000, "scans per submap before the next one starts")
          .Double("motion_min_distance", &C::motion_min_distance_m, "m", 0.0, 100.0,
                  "travel since the last inserted scan that inserts the next")
          .Double("motion_min_angle", &C::motion_min_angle_rad, "rad", 0.0, 6.3,
                  "rotation since the last inserted scan that inserts the next")
          .Double("prob_hit", &C::prob_hit, "", 0.5, 0.99, "submap occupancy probability of an endpoint cell")
          .Double("prob_miss", &C::prob_miss, "", 0.01, 0.5, "submap occupancy probability of a crossed cell");
  return table;
}

const FieldTable<LidarOdometryConfig>& LidarOdometryConfig::Fields() {
  using C = LidarOdometryConfig;
  static const auto table =
      FieldTable<C>()
          .Double("max_range", &C::max_range_m, "m", 0.5, 200.0, "readings beyond are not matched")
          .Nested("submap", &C::submap)
          .Nested("match", &C::match)
          .Nested("search", &C::search)
          .Nested("refine", &C::refine)
          .Int("min_points", &C::min_points, "", 3, 100000, "fewer valid points: the scan is not matched")
          .Double("min_score", &C::min_score, "", 0.0, 1.0, "best search score below this: keep the prediction")
          .Double("degeneracy_ratio", &C::degeneracy_ratio, "", 0.0, 1.0,
                  "Hessian eigenvalue ratio below which a scan is flagged degenerate")
          .Bool("degenerate_use_prediction", &C::degenerate_use_prediction,
                "in a degenerate scan keep the predicted position along the unconstrained direction")
          .Bool("use_constant_velocity", &C::use_constant_velocity,
                "without odometry, predict with the last scan-to-scan motion");
  return table;
}

Status LidarOdometryConfig::Validate() const {
  if (match.max_distance_m < 2.0 * submap.resolution_m) {
    return InvalidArgument("match.max_distance: must be at least two cells (2 x submap.resolution)");
  }
  if (search.linear_window_m / submap.resolution_m > 200.0) {
    return InvalidArgument(
        "search.linear_window: more than 200 cells each way; raise submap.resolution or shrink the window");
  }
  return Status::Ok();
}

LidarOdometry::LidarOdometry(const LidarOdometryConfig& config) : config_(config) {
  LS_CHECK(ValidateConfig(config, "lidar_odom").ok()) << ValidateConfig(config, "lidar_odom").ToString();
  const SubmapParams& submap = config.submap;
  model_ = {submap.prob_hit, submap.prob_miss, kClampMin, kClampMax, config.max_range_m, 0.0};
  match_params_ = config.match;
  match_params_.padding_cells = 2 * CorrelativeWindowCells(config.search, submap.resolution_m);
}

void LidarOdometry::Reset(const Pose2& start) {
  pose_ = start;
  has_motion_ = false;
  last_insert_.reset();
  submaps_.clear();
  scans_inserted_ = 0;
  submaps_started_ = 0;
  finished_.clear();
  match_grid_submap_ = 0;
  match_grid_scans_ = 0;
  match_region_.setEmpty();
}

bool LidarOdometry::Insert(const LaserScan& scan, const Pose2& T_map_base) {
  const std::optional<Eigen::AlignedBox2d> box = LogOddsGrid::ScanBounds(scan, T_map_base, model_);
  if (!box) return false;
  if (submaps_.empty() || submaps_.back().scans >= config_.submap.scans) {
    submaps_.push_back({LogOddsGrid(0, 0, config_.submap.resolution_m, Eigen::Vector2d::Zero(), model_), 0,
                        ++submaps_started_, T_map_base});
    if (submaps_.size() > 2) {
      if (keep_finished_) {
        Submap& old = submaps_.front();
        finished_.push_back({old.id, old.origin, std::move(old.grid), old.scans});
      }
      submaps_.pop_front();
    }
  }
  // The scan's cells plus one cell of slack; a submap that does not hold
  // them grows by kSubmapPaddingM beyond them, so it is reallocated every
  // few metres of travel rather than at every scan that reaches farther.
  const Eigen::AlignedBox2d needed(box->min().array() - config_.submap.resolution_m,
                                   box->max().array() + config_.submap.resolution_m);
  for (Submap& s : submaps_) {
    const LogOddsGrid& g = s.grid;
    const Eigen::AlignedBox2d extent(g.origin(), g.origin() + g.resolution() * Eigen::Vector2d(g.width(), g.height()));
    const bool fits = g.width() > 0 && g.height() > 0 && extent.contains(needed);
    if (!fits && !s.grid.GrowToContain(*box, kSubmapPaddingM)) continue;  // absurd pose: the submap stays as it is
    s.grid.Integrate(scan, T_map_base);
    ++s.scans;
  }
  last_insert_ = T_map_base;
  ++scans_inserted_;
  return true;
}

std::vector<std::pair<std::size_t, Pose2>> LidarOdometry::active_submaps() const {
  std::vector<std::pair<std::size_t, Pose2>> out;
  for (const Submap& s : submaps_) out.emplace_back(s.id, s.origin);
  return out;
}

std::vector<FinishedSubmap> LidarOdometry::TakeFinishedSubmaps(bool flush) {
  std::vector<FinishedSubmap> out = std::move(finished_);
  finished_.clear();
  if (flush) {
    for (const Submap& s : submaps_) out.push_back({s.id, s.origin, s.grid, s.scans});
  }
  return out;
}

void LidarOdometry::PrepareMatchGrid(const Pose2& predicted) {
  // The part of the submap this scan can reach from anywhere in the search
  // window. A point at range r rotated by up to +-a (the search's largest
  // rotation) sweeps an arc; each half of it (a <= pi) stays within its
  // chord's box grown by the sagitta r (1 - cos(a / 2)), so the box of the
  // points at the two extreme rotations and the predicted one, grown by
  // that, holds every rotated point; the translations add the window, and
  // the distance field and surface fits what they read around a point.
  const double res = config_.submap.resolution_m;
  const double a = CorrelativeSearchRotations(points_, config_.search, res, &ranges_).half_angle();
  const double aw = std::min(a, M_PI);
  const Transformer mid(predicted);
  const Transformer lo(Pose2(predicted.x(), predicted.y(), predicted.yaw() - aw));
  const Transformer hi(Pose2(predicted.x(), predicted.y(), predicted.yaw() + aw));
  Eigen::AlignedBox2d reach;
  double max_range = 0.0;
  for (const Eigen::Vector2d& p : points_) {
    reach.extend(mid(p));
    reach.extend(lo(p));
    reach.extend(hi(p));
    max_range = std::max(max_range, p.norm());
  }
  reach.extend(predicted.translation());
  const double window_m = CorrelativeWindowCells(config_.search, res) * res;
  const double sweep = a <= M_PI ? max_range * (1.0 - std::cos(0.5 * aw)) : 2.0 * max_range;
  const double margin = window_m + res + sweep + config_.match.max_distance_m + config_.match.normal_radius_m;
  reach = Eigen::AlignedBox2d(reach.min().array() - margin, reach.max().array() + margin);
  const Submap& target = submaps_.front();
  if (match_grid_submap_ == target.id && match_grid_scans_ == static_cast<std::size_t>(target.scans) &&
      match_region_.contains(reach)) {
    return;  // still current
  }
  match_region_ =
      Eigen::AlignedBox2d(reach.min().array() - kMatchRegionSlackM, reach.max().array() + kMatchRegionSlackM);
  match_grid_.Build(target.grid, match_params_, &match_region_);
  match_grid_submap_ = target.id;
  match_grid_scans_ = static_cast<std::size_t>(target.scans);
}

void LidarOdometry::Match(const Pose2& predicted, ScanMatchResult* r) {
  // 2. Correlative search.
  const CorrelativeMatch coarse = matcher_.Match(match_grid_, points_, predicted, config_.search);
  if (!(coarse.score >= config_.min_score && coarse.score > 0.0)) return;  // keep the prediction
  // 3. Refinement; a result far outside the search window is not trusted.
  const PoseRefineResult fine = RefinePose(match_grid_, points_, coarse.T_map_base, predicted, config_.refine);
  const double jump = (fine.T_map_base.translation() - coarse.T_map_base.translation()).norm();
  const bool kept =
      jump <= config_.search.linear_window_m + 2.0 * config_.submap.resolution_m &&
      std::abs(AngleDiff(fine.T_map_base.yaw(), coarse.T_map_base.yaw())) <= config_.search.angular_window_rad + 0.05;
  r->T_map_base = kept ? fine.T_map_base : coarse.T_map_base;
  r->iterations = fine.iterations;
  r->converged = kept && fine.converged;
  r->matched = true;
  // Rank deficiency of the refinement (VACF 2.1); in a degenerate scan the
  // position along the weak direction is the prediction's (Zhang et al.
  // 2016, solution remapping), the rest is the match's.
  const Degeneracy degeneracy = AnalyzeDegeneracy(fine.scan_information);
  r->hessian_ratio = degeneracy.ratio;
  r->degenerate = r->hessian_ratio < config_.degeneracy_ratio;
  if (r->degenerate && config_.degenerate_use_prediction) {
    const Eigen::Vector2d& v = degeneracy.weak_direction;
    const Eigen::Vector2d t = r->T_map_base.translation();
    const Eigen::Vector2d remapped = t - v * v.dot(t - predicted.translation());
    r->T_map_base = Pose2(remapped.x(), remapped.y(), r->T_map_base.yaw());
  }
  // Covariance: inverse information, inflated when the residuals are
  // larger than the assumed endpoint noise.
  const double s2 = config_.match.sigma_m * config_.match.sigma_m;
  const double scale = std::max(1.0, fine.rms_residual_m * fine.rms_residual_m / s2);
  const Eigen::Matrix3d cov = fine.information.inverse() * scale;
  if (cov.allFinite()) r->covariance = 0.5 * (cov + cov.transpose());
  // Score: mean likelihood of the points at the result.
  double sum = 0.0;
  const Transformer T(r->T_map_base);
  for (const Eigen::Vector2d& p : points_) sum += match_grid_.Likelihood(T(p));
  r->score = sum / static_cast<double>(points_.size());
}

ScanMatchResult LidarOdometry::AddScan(const LaserScan& scan, const std::optional<Pose2>& odom_delta) {
  ScanMatchResult r;
  ScanToPoints(scan, config_.max_range_m, &points_);
  r.points = static_cast<int>(points_.size());
  r.rank_ratio = ComputePointSpread(points_).rank_ratio;
  const double st = config_.refine.prior_translation_sigma_m, sr = config_.refine.prior_rotation_sigma_rad;
  r.covariance = Eigen::Vector3d(st * st, st * st, sr * sr).asDiagonal();
  if (submaps_.empty()) {  // first scan: it starts the map at the start pose
    r.T_map_base = pose_;
    r.inserted = Insert(scan, pose_);
    return r;
  }
  // 1. Prediction.
  Pose2 predicted = pose_;
  if (odom_delta) {
    predicted = pose_ * *odom_delta;
  } else if (config_.use_constant_velocity && has_motion_) {
    predicted = pose_ * last_motion_;
  }
  r.T_map_base = predicted;
  // 2., 3. Match.
  if (r.points >= config_.min_points) {
    PrepareMatchGrid(predicted);
    Match(predicted, &r);
  }
  last_motion_ = pose_.Inverse() * r.T_map_base;
  has_motion_ = true;
  pose_ = r.T_map_base;
  // 4. Motion filter, insertion.
  const Pose2 moved = last_insert_->Inverse() * pose_;
  if (moved.translation().norm() > config_.submap.motion_min_distance_m ||
      std::abs(moved.yaw()) > config_.submap.motion_min_angle_rad) {
    r.inserted = Insert(scan, pose_);
  }
  return r;
}

}  // namespace locstudio
