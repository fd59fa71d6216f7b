#include "engine/mapping/slam/slam.h"

#include <algorithm>
#include <chrono>
#include <limits>
#include <map>
#include <optional>
#include <vector>

#include "engine/core/check.h"
#include "engine/mapping/slam/loop_closer.h"
#include "engine/mapping/slam/pose_graph_2d.h"
#include "engine/scanmatch/lidar_odometry.h"
#include "engine/scanmatch/scan_points.h"

namespace locstudio {

namespace {

using Clock = std::chrono::steady_clock;

// Keeps max_points of the points, evenly spaced in scan order (all when
// max_points is 0 or not smaller).
void Thin(int max_points, std::vector<Eigen::Vector2d>* points) {
  const std::size_t n = points->size();
  if (max_points <= 0 || n <= static_cast<std::size_t>(max_points)) return;
  const std::size_t m = static_cast<std::size_t>(max_points);
  for (std::size_t k = 0; k < m; ++k) (*points)[k] = (*points)[k * n / m];
  points->resize(m);
}

double Since(Clock::time_point t0) { return std::chrono::duration<double>(Clock::now() - t0).count(); }

class SlamBuilder {
 public:
  explicit SlamBuilder(const SlamConfig& config)
      : config_(config), odometry_(config.front_end), closer_(config.loop, config.front_end.match) {
    odometry_.KeepFinishedSubmaps(true);
  }

  void AddScan(const LaserScan& scan, const std::optional<Pose2>& odom_now);
  SlamResult Finish();

 private:
  struct Node {
    Timestamp stamp = 0;
    Pose2 local;
    std::size_t vertex = 0;
  };
  struct Submap {
    Pose2 origin;  // local
    std::size_t vertex = 0;
    std::vector<std::size_t> nodes;  // indices into nodes_
    bool finished = false;
  };
  void RegisterSubmaps();
  void AddLocalEdge(std::size_t submap_id, std::size_t node);
  void TakeFinishedSubmaps();
  void SearchLoops(std::size_t node);
  double NearestDistance(const Submap& submap, const Eigen::Vector2d& p) const;
  void Optimize();

  SlamConfig config_;
  LidarOdometry odometry_;
  LoopCloser closer_;
  PoseGraph2D graph_;
  std::vector<Node> nodes_;
  std::map<std::size_t, Submap> submaps_;
  Pose2 correction_;  // global * local^-1 of the newest node after the last optimization
  std::optional<Pose2> odom_prev_;
  std::vector<Eigen::Vector2d> points_;
  std::size_t loops_since_optimize_ = 0;
  SlamResult result_;
};

void SlamBuilder::AddScan(const LaserScan& scan, const std::optional<Pose2>& odom_now) {
  if (nodes_.empty()) odometry_.Reset(odom_now.value_or(Pose2()));
  std::optional<Pose2> delta;
  if (odom_now && odom_prev_) delta = odom_prev_->Inverse() * *odom_now;
  if (odom_now) odom_prev_ = odom_now;
  auto t0 = Clock::now();
  const ScanMatchResult r = odometry_.AddScan(scan, delta);
  RegisterSubmaps();
  const std::size_t node = nodes_.size();
  nodes_.push_back({scan.stamp, r.T_map_base, graph_.AddVertex(correction_ * r.T_map_base, node == 0)});
  if (r.inserted) {
    for (const auto& [id, origin] : odometry_.active_submaps()) AddLocalEdge(id, node);
  } else if (odometry_.matching_submap_id() != 0) {
    AddLocalEdge(odometry_.matching_submap_id(), node);
  }
  TakeFinishedSubmaps();
  result_.front_end_s += Since(t0);
  t0 = Clock::now();
  if (node % static_cast<std::size_t>(config_.loop.every_n_nodes) == 0) {
    ScanToPoints(scan, config_.front_end.max_range_m, &points_);
    Thin(config_.loop.max_points, &points_);
    if (static_cast<int>(points_.size()) >= config_.loop.min_points) SearchLoops(node);
  }
  result_.loop_closure_s += Since(t0);
  if (loops_since_optimize_ >= static_cast<std::size_t>(config_.optimize_every)) Optimize();
}

void SlamBuilder::RegisterSubmaps() {
  for (const auto& [id, origin] : odometry_.active_submaps()) {
    if (submaps_.count(id) != 0) continue;
    Submap s;
    s.origin = origin;
    s.vertex = graph_.AddVertex(correction_ * origin);
    submaps_.emplace(id, std::move(s));
  }
}

void SlamBuilder::AddLocalEdge(std::size_t submap_id, std::size_t node) {
  Submap& s = submaps_.at(submap_id);
  PoseGraphEdge e;
  e.from = s.vertex;
  e.to = nodes_[node].vertex;
  e.measurement = s.origin.Inverse() * nodes_[node].local;
  e.sqrt_information = SqrtInformationFromSigmas(config_.local_sigma_xy_m, config_.local_sigma_yaw_rad);
  graph_.AddEdge(e);
  if (s.nodes.empty() || s.nodes.back() != node) s.nodes.push_back(node);
}

void SlamBuilder::TakeFinishedSubmaps() {
  for (FinishedSubmap& f : odometry_.TakeFinishedSubmaps()) {
    auto it = submaps_.find(f.id);
    LS_CHECK(it != submaps_.end());
    it->second.finished = true;
    closer_.AddSubmap(f.id, f.grid);
  }
}

double SlamBuilder::NearestDistance(const Submap& submap, const Eigen::Vector2d& p) const {
  double best = std::numeric_limits<double>::infinity();
  for (std::size_t n : submap.nodes) best = std::min(best, (graph_.pose(nodes_[n].vertex).translation() - p).norm());
  return best;
}

void SlamBuilder::SearchLoops(std::size_t node) {
  const Pose2 global = graph_.pose(nodes_[node].vertex);
  // The eligible submaps by the distance of their nearest scan.
  std::vector<std::pair<double, std::size_t>> near;
  for (const auto& [id, s] : submaps_) {
    if (!s.finished || s.nodes.empty()) continue;
    if (s.nodes.back() + static_cast<std::size_t>(config_.loop.min_node_gap) > node) continue;
    const double d = NearestDistance(s, global.translation());
    if (d <= config_.loop.max_distance_m) near.emplace_back(d, id);
  }
  std::sort(near.begin(), near.end());
  if (near.size() > static_cast<std::size_t>(config_.loop.max_submaps_per_node)) {
    near.resize(static_cast<std::size_t>(config_.loop.max_submaps_per_node));
  }
  for (const auto& [distance, id] : near) {
    const Submap& s = submaps_.at(id);
    // The node's pose in the submap's grid frame, from the current estimate.
    const Pose2 predicted = s.origin * graph_.pose(s.vertex).Inverse() * global;
    const std::optional<LoopMatch> match = closer_.Match(id, points_, predicted);
    if (!match) continue;
    PoseGraphEdge e;
    e.from = s.vertex;
    e.to = nodes_[node].vertex;
    e.measurement = s.origin.Inverse() * match->T_submap_base;
    e.sqrt_information = SqrtInformationFromSigmas(config_.loop_sigma_xy_m, config_.loop_sigma_yaw_rad);
    e.robust = true;
    graph_.AddEdge(e);
    ++result_.loop_closures;
    ++loops_since_optimize_;
  }
}

void SlamBuilder::Optimize() {
  loops_since_optimize_ = 0;
  if (nodes_.empty()) return;
  PoseGraphSolveOptions options;
  options.loss = config_.robust_loss;
  options.loss_scale = config_.robust_loss_scale;
  options.max_iterations = config_.max_iterations;
  const PoseGraphSolveSummary summary = graph_.Optimize(options);
  result_.optimization_s += summary.seconds;
  result_.final_cost = summary.final_cost;
  ++result_.optimizations;
  const Node& last = nodes_.back();
  correction_ = graph_.pose(last.vertex) * last.local.Inverse();
}

SlamResult SlamBuilder::Finish() {
  TakeFinishedSubmaps();
  Optimize();
  for (const Node& n : nodes_) result_.trajectory.Add(n.stamp, graph_.pose(n.vertex));
  result_.scans = nodes_.size();
  result_.submaps = submaps_.size();
  result_.loop_attempts = closer_.attempts();
  if (nodes_.size() > 1) result_.log_duration_s = 1e-9 * static_cast<double>(nodes_.back().stamp - nodes_[0].stamp);
  return std::move(result_);
}

}  // namespace

Expected<SlamResult> RunSlam(const LogSource& log, const SlamConfig& config, const ProgressFn& progress) {
  LS_RETURN_IF_ERROR(ValidateConfig(config, "slam"));
  const auto t0 = Clock::now();
  LS_ASSIGN_OR_RETURN(std::unique_ptr<SensorStream> stream, log.Open());
  SlamBuilder builder(config);
  std::optional<Pose2> latest_odom;
  std::size_t scans = 0;
  while (const SensorEvent* e = stream->Next()) {
    if (const auto* odom = std::get_if<Odometry>(e)) {
      latest_odom = odom->T_odom_base;
    } else if (const auto* scan = std::get_if<LaserScan>(e)) {
      if (!config.laser.empty() && scan->sensor != config.laser) continue;
      builder.AddScan(*scan, latest_odom);
      if (++scans % 16 == 0) ReportProgress(progress, stream->Fraction(), "SLAM");
    }
  }
  LS_RETURN_IF_ERROR(stream->status());
  if (scans == 0)
    return NotFound(log.info().source + ": no laser scan" +
                    (config.laser.empty() ? "" : " of sensor '" + config.laser + "'"));
  SlamResult result = builder.Finish();
  result.total_s = Since(t0);
  ReportProgress(progress, 1.0, "SLAM");
  return result;
}

}  // namespace locstudio
