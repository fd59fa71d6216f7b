#pragma once
// The relocalization explainer's parts, shared by the report (report_reloc.cpp)
// and the studio's explainer dialog: for each attempt of a relocalizing run
// (engine/reloc/reloc_attempt.h; Chen et al., "A Study of Sensor-Fusion
// Mechanism for Mobile Robot Global Localization", Secs. 5-6) the table row,
// the query image (the log's camera frame at the attempt's stamp), and a
// figure: the query, the top-k retrieved keyframes with their d_rs (Eq. 1),
// and a crop of the map with the cluster centres numbered by their Scan2Map
// rank (Eq. 4), the LiDAR-refined candidate poses, the current pose, the
// accepted pose and the ground truth, beside the ranks and Eq. 5's
// judgement (d_pose against T_pose) in words.

#include <optional>
#include <string>
#include <vector>

#include "engine/core/status.h"
#include "engine/project/session.h"
#include "engine/reloc/reloc_attempt.h"
#include "engine/sensors/image.h"
#include "engine/sensors/sensor_stream.h"

namespace locstudio {

// relocalizations_<run>.csv (columns in docs/formats.md), one row per attempt.
std::string RelocAttemptsCsv(const std::vector<RelocAttempt>& attempts, Timestamp log_start);

// The attempts a report explains with a figure: every accepted one, then the
// first refused ones, at most `cap` in all, in the run's order.
std::vector<std::size_t> ExplainedAttempts(const std::vector<RelocAttempt>& attempts, std::size_t cap);

// The colour image of the log's camera frame closest to each stamp (within
// tolerance_s; nullopt where there is none or it does not load), in one pass
// over the log.
Expected<std::vector<std::optional<Image>>> CameraImagesAt(const LogSource& log, const std::vector<Timestamp>& stamps,
                                                           double tolerance_s = 0.25);

// "accepted: <reason>" or "refused: <reason>" (the reason as it is when it
// already starts with its verdict, as the relocalizer's do).
std::string RelocVerdict(const RelocAttempt& attempt);

struct RelocFigureOptions {
  std::size_t top_k = 5;  // keyframe thumbnails
  int width_px = 1200;
  double context_m = 3.0;  // the map crop's margin around the poses it shows
};

// The explainer figure of `attempt` (OSMesa for the map crop). `map` gives
// the keyframe thumbnails (null: boxes without images), `query` the query
// image (nullopt: a box saying so).
Expected<Image> RenderRelocFigure(const Session& session, const RelocAttempt& attempt, const HybridMap* map,
                                  const std::optional<Image>& query, const RelocFigureOptions& options = {});

}  // namespace locstudio
