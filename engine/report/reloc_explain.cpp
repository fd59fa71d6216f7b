// The relocalization explainer: table rows, query images and the figure.

#include "engine/report/reloc_explain.h"

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "engine/render/image_canvas.h"
#include "engine/render/render_to_image.h"

namespace locstudio {

namespace {

std::string Fix(double v, int decimals) {
  if (!std::isfinite(v)) return "";
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.*f", decimals, v);
  return buf;
}

std::string G6(double v) {
  if (!std::isfinite(v)) return "";
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.6g", v);
  return buf;
}

// A CSV field: quoted when it holds a comma, a quote or a line break.
std::string CsvField(const std::string& s) {
  if (s.find_first_of(",\"\n") == std::string::npos) return s;
  std::string out = "\"";
  for (char c : s) out += c == '"' ? std::string("\"\"") : std::string(1, c);
  return out + "\"";
}

constexpr Rgb8 kWhite{255, 255, 255}, kInkRgb{32, 32, 32}, kGreyRgb{110, 110, 110}, kPanelRgb{238, 241, 244};
constexpr Rgb8 kAcceptedRgb{26, 127, 55}, kRefusedRgb{150, 150, 150};
constexpr std::uint32_t kCurrentHex = 0xff7f0e, kBestHex = 0x1f77b4, kTruthHex = 0x202020;

Rgb8 ToRgb8(std::uint32_t hex) {
  return {static_cast<std::uint8_t>(hex >> 16), static_cast<std::uint8_t>(hex >> 8), static_cast<std::uint8_t>(hex)};
}

// A pose as a closed arrowhead outline, `size_m` long.
RenderScene::TrajectoryLayer PoseGlyph(const std::string& name, const Pose2& pose, std::uint32_t hex, double size_m) {
  RenderScene::TrajectoryLayer layer;
  layer.name = name;
  layer.color = Rgba::Hex(hex);
  layer.width_px = 3.0f;
  for (const Eigen::Vector2d& p :
       {Eigen::Vector2d(size_m, 0.0), Eigen::Vector2d(-0.5 * size_m, 0.4 * size_m), Eigen::Vector2d(-0.2 * size_m, 0.0),
        Eigen::Vector2d(-0.5 * size_m, -0.4 * size_m), Eigen::Vector2d(size_m, 0.0)}) {
    layer.points.push_back(pose * p);
  }
  return layer;
}

std::optional<Pose2> TruthAt(const Session& session, Timestamp stamp) {
  const Trajectory& gt = session.ground_truth();
  if (gt.empty() || stamp < gt[0].stamp || stamp > gt[gt.size() - 1].stamp) return std::nullopt;
  const std::optional<Pose3> p = gt.At(stamp);
  if (!p) return std::nullopt;
  return p->ToPose2();
}

// The map crop's scene: the grid, the cluster centres (green discs numbered
// by their candidate's Scan2Map rank, a red line to the LiDAR-refined
// candidate pose), the best candidate, the current pose and the ground truth.
RenderScene RelocScene(const Session& session, const RelocAttempt& a, int width_px, int height_px, double context_m) {
  RenderScene scene;
  scene.grid = session.map().get();
  scene.legend = false;
  scene.north_arrow = false;
  std::vector<Eigen::Vector2d> shown;
  for (std::size_t r = 0; r < a.candidates.size(); ++r) {
    const RelocCandidate& c = a.candidates[r];
    RenderScene::GtPointLayer mark;
    mark.label = std::to_string(r + 1);
    mark.gt = Eigen::Vector2d(c.keyframe.pose.x(), c.keyframe.pose.y());
    mark.yaw = c.keyframe.pose.yaw();
    mark.estimate = Eigen::Vector2d(c.pose.x(), c.pose.y());
    scene.gt_points.push_back(mark);
    shown.push_back(mark.gt), shown.push_back(*mark.estimate);
  }
  for (const KeyframeCluster& k : a.observation.clusters) {
    shown.emplace_back(k.centre_pose.x(), k.centre_pose.y());
  }
  const double glyph_m = 0.6;
  if (const std::optional<Pose2> truth = TruthAt(session, a.stamp)) {
    scene.trajectories.push_back(PoseGlyph("ground truth", *truth, kTruthHex, glyph_m));
    shown.emplace_back(truth->x(), truth->y());
  }
  if (a.current) {
    scene.trajectories.push_back(PoseGlyph("current", *a.current, kCurrentHex, glyph_m));
    shown.emplace_back(a.current->x(), a.current->y());
  }
  if (!a.candidates.empty()) {
    scene.trajectories.push_back(PoseGlyph("best candidate", a.candidates.front().pose, kBestHex, glyph_m));
  }
  Eigen::Vector2d lo(0, 0), hi(0, 0);
  if (!shown.empty()) lo = hi = shown.front();
  for (const Eigen::Vector2d& p : shown) lo = lo.cwiseMin(p), hi = hi.cwiseMax(p);
  lo -= Eigen::Vector2d::Constant(context_m), hi += Eigen::Vector2d::Constant(context_m);
  scene.view_2d.center = 0.5 * (lo + hi);
  scene.view_2d.m_per_px = std::max((hi.x() - lo.x()) / width_px, (hi.y() - lo.y()) / height_px);
  scene.fit_view = false;
  return scene;
}

// The top row: the query image and the top-k keyframes with their d_rs.
void DrawImagesRow(Image& fig, TextPainter& text, const RelocAttempt& a, const HybridMap* map,
                   const std::optional<Image>& query, const RelocFigureOptions& o, int y) {
  const int qw = 320, qh = 240, tw = (o.width_px - qw - 40) / static_cast<int>(std::max<std::size_t>(o.top_k, 1)) - 10;
  const int th = tw * 3 / 4;
  FillRect(fig, 10, y, qw, qh, kPanelRgb);
  if (query) {
    DrawImageFitted(fig, *query, 10, y, qw, qh);
  } else {
    text.Draw(fig, 20, y + qh / 2, "no camera frame at this stamp", 13, kGreyRgb);
  }
  FrameRect(fig, 10, y, qw, qh, kInkRgb, 2);
  text.Draw(fig, 10, y + qh + 18, "query: the camera at the attempt", 13, kInkRgb);
  const std::size_t n = std::min(o.top_k, a.observation.top.size());
  for (std::size_t i = 0; i < n; ++i) {
    const RelocMatch& m = a.observation.top[i];
    const int x = 10 + qw + 20 + static_cast<int>(i) * (tw + 10);
    FillRect(fig, x, y, tw, th, kPanelRgb);
    if (map != nullptr && m.keyframe < map->keyframes.size()) {
      if (auto rgb = DecodeRgb(map->keyframes[m.keyframe]); rgb.ok()) DrawImageFitted(fig, *rgb, x, y, tw, th);
    }
    FrameRect(fig, x, y, tw, th, kGreyRgb);
    text.Draw(fig, x, y + th + 18, "#" + std::to_string(i + 1) + "  keyframe " + std::to_string(m.id), 13, kInkRgb);
    text.Draw(fig, x, y + th + 36, "d_rs " + Fix(m.distance, 3) + "  d_nrs " + Fix(m.d_nrs, 2), 13, kInkRgb);
  }
  if (n == 0) text.Draw(fig, 10 + qw + 20, y + 20, "no keyframe retrieved", 13, kGreyRgb);
}

// The right panel: the Scan2Map ranks, the current pose's score, Eq. 5 and the legend.
void DrawRanksPanel(Image& fig, TextPainter& text, const RelocAttempt& a, int x, int y) {
  int line = y + 16;
  const auto put = [&](const std::string& s, Rgb8 c = kInkRgb, int px = 13) {
    text.Draw(fig, x, line, s, px, c);
    line += px + 6;
  };
  put("Scan2Map ranks (Eq. 4), best first", kInkRgb, 14);
  put("rank  keyframe  PnP inliers  score (mean)");
  for (std::size_t r = 0; r < a.candidates.size() && r < 8; ++r) {
    const RelocCandidate& c = a.candidates[r];
    put(std::to_string(r + 1) + "      " + std::to_string(c.keyframe.id) + "      " + std::to_string(c.pnp_inliers) +
        "/" + std::to_string(c.pnp_matches) + (c.pnp_refined ? " PnP" : " kf") + "    " + Fix(c.scan.score, 1) + " (" +
        Fix(c.scan.mean(), 2) + ")");
  }
  if (a.candidates.empty()) put("no candidate", kGreyRgb);
  put(a.current_scan ? "current pose: " + Fix(a.current_scan->score, 1) + " (" + Fix(a.current_scan->mean(), 2) + ")"
                     : "current pose: none (the tracker was lost)");
  if (a.slide_lost_beams) {
    put("slid along the walls (" + Fix(a.slide_direction_rad * 180.0 / M_PI, 0) +
        " deg): " + std::to_string(*a.slide_lost_beams) + " beams fewer hit");
  }
  line += 6;
  put("Pose judgement (Eq. 5)", kInkRgb, 14);
  if (a.judgement.judged) {
    put("d_pose " + Fix(a.judgement.d_pose_m, 2) + " m  vs  T_pose " + Fix(a.judgement.t_pose_m, 2) + " m");
  } else if (a.judgement.below_least) {
    put("refused before the distance test: d_nrs at or below l_nrs (T_pose 0)");
  } else {
    put("not judged: no current pose (T_pose " + Fix(a.judgement.t_pose_m, 2) + " m)");
  }
  line += 6;
  // The verdict, wrapped at words to the figure's right edge.
  const int room = fig.width - x - 10;
  std::string row;
  const std::string verdict = RelocVerdict(a);
  for (std::size_t at = 0; at <= verdict.size();) {
    std::size_t end = verdict.find(' ', at);
    if (end == std::string::npos) end = verdict.size();
    const std::string word = verdict.substr(at, end - at);
    const std::string longer = row.empty() ? word : row + " " + word;
    if (!row.empty() && text.Width(longer, 14) > room) {
      put(row, a.accepted ? kAcceptedRgb : kRefusedRgb, 14);
      row = word;
    } else {
      row = longer;
    }
    at = end + 1;
  }
  if (!row.empty()) put(row, a.accepted ? kAcceptedRgb : kRefusedRgb, 14);
  line += 10;
  const auto key = [&](Rgb8 c, const std::string& s) {
    FillRect(fig, x, line - 10, 22, 4, c);
    text.Draw(fig, x + 30, line, s, 13, kInkRgb);
    line += 19;
  };
  key({44, 160, 44}, "cluster centre n: keyframe of the rank-n candidate");
  key({214, 39, 40}, "line to its LiDAR-refined pose");
  key(ToRgb8(kBestHex), "best candidate (accepted pose if accepted)");
  key(ToRgb8(kCurrentHex), "current pose");
  key(ToRgb8(kTruthHex), "ground truth at the stamp");
}

}  // namespace

std::string RelocVerdict(const RelocAttempt& a) {
  const std::string verdict = a.accepted ? "accepted" : "refused";
  if (a.reason.rfind(verdict, 0) == 0) return a.reason;  // the relocalizer's reasons say it first
  return verdict + (a.reason.empty() ? "" : ": " + a.reason);
}

std::string RelocAttemptsCsv(const std::vector<RelocAttempt>& attempts, Timestamp log_start) {
  std::string csv =
      "t_s,trigger,best_keyframe_id,best_d_rs,best_d_nrs,clusters,candidates,best_scan2map,best_scan2map_mean,"
      "current_scan2map,current_scan2map_mean,d_pose_m,t_pose_m,judged,below_least,accepted,x_m,y_m,yaw_rad,"
      "view_ratio,pnp_inliers,pnp_refined,slide_lost_beams,total_ms,reason\n";
  for (const RelocAttempt& a : attempts) {
    const RelocMatch* best = a.observation.top.empty() ? nullptr : &a.observation.top.front();
    const RelocCandidate* cand = a.candidates.empty() ? nullptr : &a.candidates.front();
    csv += Fix(StampToSeconds(a.stamp - log_start), 3) + "," + CsvField(a.trigger) + "," +
           (best ? std::to_string(best->id) : "") + "," + (best ? G6(best->distance) : "") + "," +
           (best ? G6(best->d_nrs) : "") + "," + std::to_string(a.observation.clusters.size()) + "," +
           std::to_string(a.candidates.size()) + "," + (cand ? G6(cand->scan.score) : "") + "," +
           (cand ? G6(cand->scan.mean()) : "") + "," + (a.current_scan ? G6(a.current_scan->score) : "") + "," +
           (a.current_scan ? G6(a.current_scan->mean()) : "") + "," +
           (a.judgement.judged ? G6(a.judgement.d_pose_m) : "") + "," + G6(a.judgement.t_pose_m) + "," +
           (a.judgement.judged ? "1" : "0") + "," + (a.judgement.below_least ? "1" : "0") + "," +
           (a.accepted ? "1" : "0") + "," + (a.accepted ? Fix(a.pose.x(), 4) : "") + "," +
           (a.accepted ? Fix(a.pose.y(), 4) : "") + "," + (a.accepted ? Fix(a.pose.yaw(), 5) : "") + "," +
           G6(a.view_ratio) + "," + (cand ? std::to_string(cand->pnp_inliers) : "") + "," +
           (cand ? (cand->pnp_refined ? "1" : "0") : "") + "," +
           (a.slide_lost_beams ? std::to_string(*a.slide_lost_beams) : "") + "," + Fix(a.total_ms, 3) + "," +
           CsvField(a.reason) + "\n";
  }
  return csv;
}

std::vector<std::size_t> ExplainedAttempts(const std::vector<RelocAttempt>& attempts, std::size_t cap) {
  std::vector<std::size_t> picked;
  for (std::size_t i = 0; i < attempts.size() && picked.size() < cap; ++i) {
    if (attempts[i].accepted) picked.push_back(i);
  }
  for (std::size_t i = 0; i < attempts.size() && picked.size() < cap; ++i) {
    if (!attempts[i].accepted) picked.push_back(i);
  }
  std::sort(picked.begin(), picked.end());
  return picked;
}

Expected<std::vector<std::optional<Image>>> CameraImagesAt(const LogSource& log, const std::vector<Timestamp>& stamps,
                                                           double tolerance_s) {
  std::vector<std::optional<RgbdFrame>> best(stamps.size());
  LS_ASSIGN_OR_RETURN(auto stream, log.Open());
  LS_RETURN_IF_ERROR(ForEachEvent<RgbdFrame>(*stream, [&](const RgbdFrame& f) {
    for (std::size_t i = 0; i < stamps.size(); ++i) {
      if (!best[i] || std::llabs(f.stamp - stamps[i]) < std::llabs(best[i]->stamp - stamps[i])) best[i] = f;
    }
  }));
  std::vector<std::optional<Image>> images(stamps.size());
  for (std::size_t i = 0; i < stamps.size(); ++i) {
    if (!best[i] || std::llabs(best[i]->stamp - stamps[i]) > SecondsToStamp(tolerance_s)) continue;
    auto rgb = best[i]->Rgb();
    if (rgb.ok() && *rgb != nullptr) images[i] = **rgb;
  }
  return images;
}

Expected<Image> RenderRelocFigure(const Session& session, const RelocAttempt& a, const HybridMap* map,
                                  const std::optional<Image>& query, const RelocFigureOptions& o) {
  LS_ASSIGN_OR_RETURN(const std::unique_ptr<TextPainter> text, TextPainter::Create());
  const int map_w = o.width_px * 3 / 5, map_h = 420, top = 40, row_h = 300;
  Image fig = FilledImage(o.width_px, top + row_h + map_h + 20, kWhite);
  const std::string head = "t = " + FormatSeconds(a.stamp - session.info().log_start, 2) +
                           " s · trigger: " + a.trigger + " · " + std::to_string(a.observation.clusters.size()) +
                           " clusters, " + std::to_string(a.candidates.size()) + " candidates";
  text->Draw(fig, 10, 26, head, 16, kInkRgb);
  DrawImagesRow(fig, *text, a, map, query, o, top);
  const int map_y = top + row_h;
  if (session.map()) {
    const RenderScene scene = RelocScene(session, a, map_w, map_h, o.context_m);
    LS_ASSIGN_OR_RETURN(const Image crop, RenderToImage(scene, map_w, map_h));
    DrawImageFitted(fig, crop, 10, map_y, map_w, map_h);
  } else {
    FillRect(fig, 10, map_y, map_w, map_h, kPanelRgb);
    text->Draw(fig, 20, map_y + 30, "no map grid", 13, kGreyRgb);
  }
  FrameRect(fig, 10, map_y, map_w, map_h, kGreyRgb);
  DrawRanksPanel(fig, *text, a, 10 + map_w + 20, map_y);
  return fig;
}

}  // namespace locstudio
