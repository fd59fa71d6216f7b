#include "engine/reloc/relocalizer.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <limits>
#include <span>

#include "engine/vision/gist_index.h"

namespace locstudio {

const FieldTable<RelocScanSearchConfig>& RelocScanSearchConfig::Fields() {
  using C = RelocScanSearchConfig;
  static const auto table =
      FieldTable<C>()
          .Double("linear_window", &C::linear_window_m, "m", 0.0, 5.0,
                  "the LiDAR refinement searches x and y within +- this around the visual pose (0: no search)")
          .Double("linear_step", &C::linear_step_m, "m", 0.005, 1.0, "its grid step in x and y")
          .Double("angular_window", &C::angular_window_rad, "rad", 0.0, M_PI, "and the heading within +- this")
          .Double("angular_step", &C::angular_step_rad, "rad", 0.001, 1.0, "its grid step in heading");
  return table;
}

Status RelocScanSearchConfig::Validate() const {
  if (linear_window_m / linear_step_m > 50.0 || angular_window_rad / angular_step_rad > 50.0) {
    return InvalidArgument("linear_window: a window of more than 50 steps each way is too large a search");
  }
  return Status::Ok();
}

const FieldTable<RelocalizerConfig>& RelocalizerConfig::Fields() {
  using C = RelocalizerConfig;
  static const auto table =
      FieldTable<C>()
          .Int("top_n", &C::top_n, "keyframes", 1, 1000, "n of Sec. 6.1: keyframes retrieved per query frame")
          .Int("confirm_observations", &C::confirm_observations, "frames", 1, 1000,
               "the best retrieval cluster in the range of the one before for this many query frames in a row is "
               "a stable place (Sec. 6, first strategy)")
          .Double("min_scan_score", &C::min_scan_score, "", 0.0, 1.0,
                  "a relocalization needs this mean sparse Scan2Map score (Eq. 4 per checked beam) at its pose")
          .Double("score_tolerance", &C::score_tolerance, "", 0.0, 1.0,
                  "and, judged against a current pose, a mean score at least the current pose's less this")
          .Double("clear_margin", &C::clear_margin, "", 0.0, 1.0,
                  "a candidate whose mean score beats the current pose's by this is accepted without Eq. 5 (0: "
                  "always judge)")
          .Double("clear_min_score", &C::clear_min_score, "", 0.0, 1.0,
                  "... when its mean score is at least this (the scan fits it as at a true pose)")
          .Double("tie_margin", &C::tie_margin, "", 0.0, 1.0,
                  "candidates whose mean score is within this of the best are ranked by their visual similarity "
                  "d_nrs (0: by the score alone)")
          .Double("min_image_std", &C::min_image_std, "", 0.0, 255.0,
                  "a query frame whose grey levels (0-255) vary less than this (std) is blind: nothing is "
                  "retrieved (0: every frame is queried)")
          .Double("ambiguous_jump_m", &C::ambiguous_jump_m, "m", 0.0, 1000.0,
                  "a move longer than this from a current pose the scan fits as well (at min_scan_score) is "
                  "refused unless the view is distinct (distinct_ratio)")
          .Double("distinct_ratio", &C::distinct_ratio, "", 0.0, 10.0,
                  "a view is distinct when its keyframe's d_rs is at most this times the best d_rs outside its "
                  "cluster (a ratio test; 10: every view passes)")
          .Int("persist_attempts", &C::persist_attempts, "attempts", 0, 1000,
               "a place refused by Eq. 5's distance test this many attempts in a row, the scan fitting it better "
               "than the current pose each time, is accepted (0: never)")
          .Double("persist_margin", &C::persist_margin, "", 0.0, 1.0, "... better by at least this mean Scan2Map score")
          .Double("persist_radius_m", &C::persist_radius_m, "m", 0.0, 100.0,
                  "... each attempt's candidate this close to the one before")
          .Int("recognize_inliers", &C::recognize_inliers, "inliers", 0, 10000,
               "a candidate whose PnP refinement has this many RANSAC inliers is a recognized view, accepted when "
               "the scan fits it at least as well as the current pose (0: off)")
          .Double("pin_shift", &C::pin_shift_m, "m", 0.0, 10.0,
                  "a candidate whose view is not recognized is refused when its pose slid this far along the walls "
                  "explains fewer than pin_min_beams beams less: the LiDAR cannot place it (0: off)")
          .Int("pin_min_beams", &C::pin_min_beams, "beams", 1, 100000,
               "... the beams (with a return) the pose must explain beyond the slid pose, either way")
          .Int("orb_features", &C::orb_features, "keypoints", 10, 10000,
               "ORB keypoints of the query frame for the PnP refinement (Sec. 5.3)")
          .Nested("clusters", &C::clusters)
          .Nested("scan2map", &C::scan2map)
          .Nested("search", &C::search)
          .Nested("pnp", &C::pnp)
          .Nested("judgement", &C::judgement)
          .Nested("gist", &C::gist);
  return table;
}

Status RelocalizerConfig::Validate() const { return Status::Ok(); }

namespace {

double MsSince(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
}

// The planar pose of a base whose camera is at T_map_camera.
Pose2 BaseOf(const Pose3& T_map_base) { return T_map_base.ToPose2(); }

}  // namespace

double RelocViewRatio(const RelocObservation& obs, const RelocCandidate& c) {
  const std::vector<std::size_t>& members = obs.clusters[c.cluster].members;
  double other = std::numeric_limits<double>::infinity();
  for (std::size_t i = 0; i < obs.top.size(); ++i) {
    if (std::find(members.begin(), members.end(), i) == members.end()) other = std::min(other, obs.top[i].distance);
  }
  return std::isfinite(other) && other > 0.0 ? c.keyframe.distance / other : 0.0;
}

bool RelocRecognized(const RelocalizerConfig& config, int pnp_inliers) {
  return config.recognize_inliers > 0 && pnp_inliers >= config.recognize_inliers;
}

bool RelocUnpinned(const RelocalizerConfig& config, const RelocEvidence& e) {
  return config.pin_shift_m > 0.0 && e.slide_lost_beams && !RelocRecognized(config, e.pnp_inliers) &&
         *e.slide_lost_beams < config.pin_min_beams;
}

namespace {

std::optional<double> WallDirection(const ScanEndpoints& endpoints) {
  constexpr double kMaxGapM = 0.5;  // neighbouring returns farther apart are not one wall
  double sxx = 0.0, sxy = 0.0, syy = 0.0;
  int segments = 0;
  for (std::size_t k = 1; k < endpoints.p_laser.size(); ++k) {
    if (!endpoints.has_return[k] || !endpoints.has_return[k - 1]) continue;
    const Eigen::Vector2d d = endpoints.p_laser[k] - endpoints.p_laser[k - 1];
    const double n = d.norm();
    if (n <= 0.0 || n > kMaxGapM) continue;
    sxx += d.x() * d.x(), sxy += d.x() * d.y(), syy += d.y() * d.y();
    ++segments;
  }
  if (segments == 0) return std::nullopt;
  // The structure tensor's principal axis, turned from the laser into the base frame.
  double a = 0.5 * std::atan2(2.0 * sxy, sxx - syy) + endpoints.T_base_laser.yaw();
  a = std::fmod(a, M_PI);
  return a < 0.0 ? a + M_PI : a;
}

}  // namespace

std::optional<double> ScanWallDirection(const LaserScan& scan) { return WallDirection(ScanEndpointsOf(scan)); }

RelocVerdict DecideRelocalization(const RelocalizerConfig& config, const RelocEvidence& e) {
  const std::optional<double>& current_fit = e.current_fit;
  const double best_fit = e.best_fit;
  const PoseJudgement& judgement = e.judgement;
  const bool distinct = e.view_ratio <= config.distinct_ratio;
  const bool clearly_better = current_fit && config.clear_margin > 0.0 && best_fit >= config.clear_min_score &&
                              best_fit >= *current_fit + config.clear_margin;
  const bool ambiguous_jump = current_fit && !clearly_better && *current_fit >= config.min_scan_score &&
                              judgement.d_pose_m > config.ambiguous_jump_m && !distinct;
  const bool same_place = current_fit && judgement.judged && judgement.d_pose_m <= e.place_range_m &&
                          *current_fit >= best_fit - config.tie_margin;
  const bool rival_place = e.rival_fit && *e.rival_fit >= best_fit - config.tie_margin && !distinct;
  RelocVerdict v;
  char buf[240];
  if (best_fit < config.min_scan_score) {
    std::snprintf(buf, sizeof buf, "refused: the scan fits the best candidate at %.2f, below min_scan_score %.2f",
                  best_fit, config.min_scan_score);
  } else if (current_fit && best_fit < *current_fit - config.score_tolerance) {
    std::snprintf(buf, sizeof buf, "refused: the scan fits the current pose better (%.2f against %.2f)", *current_fit,
                  best_fit);
  } else if (RelocRecognized(config, e.pnp_inliers) && (!current_fit || best_fit >= *current_fit)) {
    v.accepted = true;
    if (current_fit) {
      std::snprintf(buf, sizeof buf,
                    "accepted: the view is recognized (%d PnP inliers) and the scan fits it as well or better (%.2f "
                    "over %.2f)",
                    e.pnp_inliers, best_fit, *current_fit);
    } else {
      std::snprintf(buf, sizeof buf, "accepted: the view is recognized (%d PnP inliers); scan fit %.2f", e.pnp_inliers,
                    best_fit);
    }
  } else if (RelocUnpinned(config, e)) {
    std::snprintf(buf, sizeof buf,
                  "refused: the pose slid %.2f m along the walls explains %d beams less (pin_min_beams %d) and the "
                  "view is not recognized (%d PnP inliers): the LiDAR cannot place it along them",
                  config.pin_shift_m, *e.slide_lost_beams, config.pin_min_beams, e.pnp_inliers);
  } else if (judgement.below_least) {
    std::snprintf(buf, sizeof buf, "refused: d_nrs %.3f is not above l_nrs %.2f (Eq. 5)", e.d_nrs,
                  config.judgement.least_similarity);
  } else if (same_place) {
    std::snprintf(buf, sizeof buf,
                  "refused: the current pose is within the place's range (%.2f m <= %.2f m, Eq. 2) and the scan fits "
                  "it as well (%.2f against %.2f): nothing to correct",
                  judgement.d_pose_m, e.place_range_m, *current_fit, best_fit);
  } else if (rival_place) {
    std::snprintf(buf, sizeof buf,
                  "refused: the scan fits another place more than %.2f m away as well (%.2f there, %.2f here) and the "
                  "view is not distinct (d_rs ratio %.2f > %.2f)",
                  config.ambiguous_jump_m, *e.rival_fit, best_fit, e.view_ratio, config.distinct_ratio);
  } else if (clearly_better) {
    v.accepted = true;
    std::snprintf(buf, sizeof buf, "accepted: the scan fits it clearly better than the current pose (%.2f over %.2f)",
                  best_fit, *current_fit);
  } else if (ambiguous_jump) {
    std::snprintf(buf, sizeof buf,
                  "refused: a %.2f m move the scan cannot judge (%.2f there, %.2f here) and the view is not distinct "
                  "(d_rs ratio %.2f > %.2f)",
                  judgement.d_pose_m, best_fit, *current_fit, e.view_ratio, config.distinct_ratio);
  } else if (!judgement.accepted) {
    std::snprintf(buf, sizeof buf, "refused: d_pose %.2f m >= T_pose %.2f m (Eq. 5, d_nrs %.3f)", judgement.d_pose_m,
                  judgement.t_pose_m, e.d_nrs);
  } else {
    v.accepted = true;
    if (!current_fit) {
      std::snprintf(buf, sizeof buf, "accepted: tracker lost, nothing to judge; scan fit %.2f", best_fit);
    } else {
      std::snprintf(buf, sizeof buf, "accepted: d_pose %.2f m < T_pose %.2f m (d_nrs %.3f); scan fit %.2f over %.2f",
                    judgement.d_pose_m, judgement.t_pose_m, e.d_nrs, best_fit, *current_fit);
    }
  }
  v.reason = buf;
  return v;
}

Relocalizer::Relocalizer(std::shared_ptr<const HybridMap> map, std::shared_ptr<const OccupancyGrid> grid,
                         const RelocalizerConfig& config, GistExtractor gist)
    : map_(std::move(map)),
      grid_(std::move(grid)),
      config_(config),
      gist_(std::move(gist)),
      index_(std::make_unique<GistIndex>(static_cast<int>(kKeyframeGistSize))),
      tracker_(config.clusters) {
  const double w = grid_->width() * grid_->resolution(), h = grid_->height() * grid_->resolution();
  map_diagonal_m_ = std::hypot(w, h);
}

Relocalizer::~Relocalizer() = default;

std::size_t Relocalizer::keyframe_count() const { return map_->keyframes.size(); }

Expected<std::unique_ptr<Relocalizer>> Relocalizer::Create(std::shared_ptr<const HybridMap> map,
                                                           std::shared_ptr<const OccupancyGrid> grid,
                                                           const RelocalizerConfig& config) {
  LS_RETURN_IF_ERROR(ValidateConfig(config, "relocalization"));
  if (map == nullptr || map->keyframes.empty()) {
    return InvalidArgument("relocalization: the hybrid map has no keyframes to retrieve from");
  }
  if (grid == nullptr) return InvalidArgument("relocalization: no grid to score the scan against");
  LS_ASSIGN_OR_RETURN(GistExtractor gist, GistExtractor::Create(config.gist));
  std::unique_ptr<Relocalizer> r(new Relocalizer(std::move(map), std::move(grid), config, std::move(gist)));
  r->index_->Reserve(r->map_->keyframes.size());
  for (std::size_t i = 0; i < r->map_->keyframes.size(); ++i) {
    const Keyframe& kf = r->map_->keyframes[i];
    Status s = r->index_->Add(std::span<const float>(kf.gist), static_cast<std::int64_t>(i));
    if (!s.ok()) return InvalidArgument("relocalization: keyframe " + std::to_string(kf.id) + ": " + s.message());
  }
  return r;
}

Expected<RelocObservation> Relocalizer::Observe(const Image& rgb, Timestamp stamp) {
  RelocObservation obs;
  obs.stamp = stamp;
  auto t0 = std::chrono::steady_clock::now();
  obs.image_std = GreyLevelStd(rgb);
  if (obs.image_std < config_.min_image_std) {  // blind (the header): no place, the run of stable places restarts
    obs.blind = true;
    last_best_.reset();
    streak_ = 0;
    obs.gist_ms = MsSince(t0);
    return obs;
  }
  LS_ASSIGN_OR_RETURN(GistDescriptor g, gist_.Compute(rgb));
  obs.gist_ms = MsSince(t0);

  // Eq. 1 over the library; d_nrs needs the query's worst distance too.
  t0 = std::chrono::steady_clock::now();
  const std::span<const float> q(g.values);
  LS_ASSIGN_OR_RETURN(std::vector<GistMatch> top, index_->TopN(q, config_.top_n));
  LS_ASSIGN_OR_RETURN(obs.worst_distance, index_->Farthest(q));
  obs.retrieval_ms = MsSince(t0);
  for (const GistMatch& m : top) {
    const auto i = static_cast<std::size_t>(m.id);
    const Keyframe& kf = map_->keyframes[i];
    const double d_nrs = obs.worst_distance > 0.0 ? 1.0 - static_cast<double>(m.distance) / obs.worst_distance : 0.0;
    obs.top.push_back({i, kf.id, static_cast<double>(m.distance), std::clamp(d_nrs, 0.0, 1.0), BaseOf(kf.T_map_base)});
  }

  // Sec. 6.1: cluster this observation's candidates, merge into the tracked ones.
  t0 = std::chrono::steady_clock::now();
  std::vector<KeyframeCandidate> candidates;
  for (std::size_t i = 0; i < obs.top.size(); ++i) candidates.push_back({i, obs.top[i].pose, obs.top[i].distance});
  obs.clusters = ClusterCandidates(candidates, config_.clusters);
  obs.new_clusters = tracker_.Update(candidates);
  if (obs.clusters.empty()) {
    last_best_.reset();
    streak_ = 0;
  } else {
    const KeyframeCluster& best = obs.clusters.front();
    const bool continues =
        last_best_ &&
        (best.centre_pose.translation() - last_best_->centre_pose.translation()).norm() <= last_best_->range_m;
    streak_ = continues ? streak_ + 1 : 1;
    last_best_ = best;
    obs.stable_observations = streak_;
    if (streak_ >= config_.confirm_observations) obs.stable_place = best.centre_pose;
  }
  obs.cluster_ms = MsSince(t0);
  return obs;
}

double Relocalizer::ScanFit(const LaserScan& scan, const Pose2& pose) const {
  return SparseScan2MapScore(scan, pose, *grid_, config_.scan2map).mean();
}

Pose2 Relocalizer::RefineByScan(const LaserScan& scan, const Pose2& rough, int first_level, Scan2MapScore* best) const {
  const RelocScanSearchConfig& s = config_.search;
  Pose2 at = rough;
  const ScanEndpoints endpoints = ScanEndpointsOf(scan);  // the beams' trigonometry once for the whole search
  *best = SparseScan2MapScore(endpoints, rough, *grid_, config_.scan2map);
  // Two levels: the configured grid, then half its steps within one step of the best.
  for (int level = first_level; level < 2; ++level) {
    const double lin_step = level == 0 ? s.linear_step_m : s.linear_step_m / 2;
    const double ang_step = level == 0 ? s.angular_step_rad : s.angular_step_rad / 2;
    const int nl = s.linear_window_m <= 0.0 ? 0
                   : level == 0             ? static_cast<int>(s.linear_window_m / lin_step + 1e-9)
                                            : 2;
    const int na = s.angular_window_rad <= 0.0 ? 0
                   : level == 0                ? static_cast<int>(s.angular_window_rad / ang_step + 1e-9)
                                               : 2;
    const Pose2 centre = at;
    for (int ia = -na; ia <= na; ++ia) {
      for (int ix = -nl; ix <= nl; ++ix) {
        for (int iy = -nl; iy <= nl; ++iy) {
          if (ia == 0 && ix == 0 && iy == 0) continue;
          const Pose2 p(centre.x() + ix * lin_step, centre.y() + iy * lin_step, centre.yaw() + ia * ang_step);
          const Scan2MapScore sc = SparseScan2MapScore(endpoints, p, *grid_, config_.scan2map);
          if (sc.mean() > best->mean()) *best = sc, at = p;
        }
      }
    }
  }
  return at;
}

std::optional<int> Relocalizer::SlideLostBeams(const LaserScan& scan, const Pose2& pose, double* direction_rad) const {
  const ScanEndpoints endpoints = ScanEndpointsOf(scan);
  const std::optional<double> walls = WallDirection(endpoints);
  if (!walls) return std::nullopt;
  const double a = pose.yaw() + *walls;
  *direction_rad = a;
  SparseScan2MapConfig dense = config_.scan2map;  // every beam checked (header, the pinned-pose rule)
  dense.beam_interval = 1;
  const auto hits = [&](const Pose2& p) {
    return static_cast<int>(SparseScan2MapScore(endpoints, p, *grid_, dense).hits);
  };
  const int here = hits(pose);
  int lost = std::numeric_limits<int>::max();
  for (const double side : {-1.0, 1.0}) {
    const double s = side * config_.pin_shift_m;
    lost = std::min(lost, here - hits(Pose2(pose.x() + s * std::cos(a), pose.y() + s * std::sin(a), pose.yaw())));
  }
  return lost;
}

RelocCandidate Relocalizer::Candidate(const RelocObservation& observation, std::size_t cluster,
                                      const OrbFeatures& query, const CameraInfo& camera, const Pose3& T_base_camera,
                                      const LaserScan& scan, RelocAttempt* attempt) const {
  RelocCandidate c;
  c.cluster = cluster;
  c.keyframe = observation.top[observation.clusters[cluster].centre];
  const Keyframe& kf = map_->keyframes[c.keyframe.keyframe];
  auto t0 = std::chrono::steady_clock::now();
  auto pnp = RefineAgainstKeyframe(query, camera, T_base_camera, kf, config_.pnp);
  attempt->pnp_ms += MsSince(t0);
  if (pnp.ok()) {
    c.pnp_matches = pnp->matches;
    c.pnp_inliers = pnp->inliers;
    c.pnp_refined = pnp->refined;
  }
  // Without a PnP pose the keyframe's is the rough pose (Sec. 5.3).
  c.rough = c.pnp_refined ? pnp->T_map_base.ToPose2() : c.keyframe.pose;
  t0 = std::chrono::steady_clock::now();
  c.pose = RefineByScan(scan, c.rough, 0, &c.scan);
  // A recognized view's pose is its PnP pose searched at the fine level only;
  // the place's evidence stays the full search's fit (header, step 2).
  if (c.pnp_refined && RelocRecognized(config_, c.pnp_inliers)) {
    Scan2MapScore near;
    c.pose = RefineByScan(scan, c.rough, 1, &near);
  }
  attempt->scan_ms += MsSince(t0);
  return c;
}

void Relocalizer::ApplyPersistence(const RelocCandidate& best, std::optional<double> current_fit, bool pinned,
                                   RelocAttempt& a) {
  const PoseJudgement& j = a.judgement;
  const bool distinct = a.view_ratio <= config_.distinct_ratio || j.d_pose_m <= config_.ambiguous_jump_m;
  const bool counts = config_.persist_attempts > 0 && pinned && !a.accepted && current_fit && j.judged && !j.accepted &&
                      !j.below_least && distinct && best.scan.mean() >= config_.min_scan_score &&
                      best.scan.mean() >= *current_fit + config_.persist_margin;
  if (!persistence_.Step(counts, best.pose, a.stamp, config_)) return;
  a.accepted = true;
  char buf[200];
  std::snprintf(buf, sizeof buf,
                "accepted: the same place %d attempts in a row, the scan fitting it better each time (%.2f over %.2f; "
                "Eq. 5 alone: d_pose %.2f m >= T_pose %.2f m)",
                config_.persist_attempts, best.scan.mean(), *current_fit, j.d_pose_m, j.t_pose_m);
  a.reason = buf;
}

bool RelocPersistence::Step(bool counts, const Pose2& pose, Timestamp stamp, const RelocalizerConfig& config) {
  if (!counts || config.persist_attempts <= 0) {
    Reset();
    return false;
  }
  const bool continues = last_ && stamp - stamp_ <= SecondsToStamp(1.0) &&
                         (pose.translation() - last_->translation()).norm() <= config.persist_radius_m;
  count_ = continues ? count_ + 1 : 1;
  last_ = pose;
  stamp_ = stamp;
  if (count_ < config.persist_attempts) return false;
  Reset();
  return true;
}

RelocAttempt Relocalizer::Attempt(const RelocObservation& observation, const Image& rgb, const CameraInfo& camera,
                                  const Pose3& T_base_camera, const LaserScan& scan, const Pose2* current,
                                  const std::string& trigger) {
  const auto t_start = std::chrono::steady_clock::now();
  RelocAttempt a;
  a.stamp = observation.stamp;
  a.trigger = trigger;
  a.observation = observation;
  if (current != nullptr) a.current = *current;
  auto t0 = std::chrono::steady_clock::now();
  KeyframeBuilderConfig orb;
  orb.orb_features = config_.orb_features;
  const OrbFeatures query = DetectOrbFeatures(rgb, orb);
  a.orb_ms = MsSince(t0);
  for (std::size_t i = 0; i < observation.clusters.size(); ++i) {
    a.candidates.push_back(Candidate(observation, i, query, camera, T_base_camera, scan, &a));
  }
  // Sec. 6.2: re-ranked by the Scan2Map score; ties keep the retrieval order.
  std::stable_sort(a.candidates.begin(), a.candidates.end(),
                   [](const RelocCandidate& x, const RelocCandidate& y) { return x.scan.mean() > y.scan.mean(); });
  // The tie rule (header): among the candidates the scan fits as well as the
  // best, within tie_margin, the most similar view first.
  if (!a.candidates.empty() && config_.tie_margin > 0.0) {
    const double floor = a.candidates.front().scan.mean() - config_.tie_margin;
    const auto tied = std::find_if(a.candidates.begin(), a.candidates.end(),
                                   [&](const RelocCandidate& c) { return c.scan.mean() < floor; });
    std::stable_sort(a.candidates.begin(), tied, [](const RelocCandidate& x, const RelocCandidate& y) {
      return x.keyframe.d_nrs > y.keyframe.d_nrs;
    });
  }
  // The recognized-view rule (header): a recognized candidate the scan fits
  // within score_tolerance of the best goes first.
  if (!a.candidates.empty() && config_.recognize_inliers > 0) {
    double top = 0.0;
    for (const RelocCandidate& c : a.candidates) top = std::max(top, c.scan.mean());
    std::stable_partition(a.candidates.begin(), a.candidates.end(), [&](const RelocCandidate& c) {
      return RelocRecognized(config_, c.pnp_inliers) && c.scan.mean() >= top - config_.score_tolerance;
    });
  }
  const double observe_ms = observation.gist_ms + observation.retrieval_ms + observation.cluster_ms;
  if (a.candidates.empty()) {
    a.reason = "no keyframe retrieved";
    a.total_ms = observe_ms + MsSince(t_start);
    return a;
  }
  const RelocCandidate& best = a.candidates.front();
  a.pose = best.pose;
  a.judgement = JudgePoseUpdate(best.pose, current, best.keyframe.d_nrs, map_diagonal_m_, config_.judgement);
  if (current != nullptr) a.current_scan = SparseScan2MapScore(scan, *current, *grid_, config_.scan2map);
  a.view_ratio = RelocViewRatio(observation, best);
  const std::optional<double> current_fit =
      a.current_scan ? std::optional<double>(a.current_scan->mean()) : std::nullopt;
  if (config_.pin_shift_m > 0.0 && !RelocRecognized(config_, best.pnp_inliers)) {
    const auto t_slide = std::chrono::steady_clock::now();
    a.slide_lost_beams = SlideLostBeams(scan, best.pose, &a.slide_direction_rad);
    a.scan_ms += MsSince(t_slide);
  }
  RelocEvidence evidence{
      best.scan.mean(),  best.keyframe.d_nrs, current_fit,  a.judgement,
      a.view_ratio,      best.pnp_inliers,    std::nullopt, observation.clusters[best.cluster].range_m,
      a.slide_lost_beams};
  for (std::size_t i = 1; i < a.candidates.size(); ++i) {
    const RelocCandidate& c = a.candidates[i];
    if ((c.pose.translation() - best.pose.translation()).norm() <= config_.ambiguous_jump_m) continue;
    evidence.rival_fit = std::max(evidence.rival_fit.value_or(0.0), c.scan.mean());
  }
  const RelocVerdict verdict = DecideRelocalization(config_, evidence);
  a.accepted = verdict.accepted;
  a.reason = verdict.reason;
  ApplyPersistence(best, current_fit, !RelocUnpinned(config_, evidence), a);
  a.total_ms = observe_ms + MsSince(t_start);
  return a;
}

}  // namespace locstudio
