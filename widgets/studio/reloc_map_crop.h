#pragma once
// The explainer dialog's map crop (widgets/studio/reloc_explainer.h): the
// grid around the poses an attempt involves, the cluster centres' keyframes
// as green discs numbered by their candidate's Scan2Map rank (Eq. 4 of Chen
// et al., Sec. 6.2) with a red line to the LiDAR-refined candidate pose, the
// best candidate (blue), the current pose (orange) and the ground truth
// (black), in the colours of the report's figure (engine/report/
// reloc_explain.h). Drawn with QPainter: the dialog needs no GL context.

#include <optional>

#include <QImage>
#include <QSize>

#include "engine/core/pose.h"
#include "engine/reloc/reloc_attempt.h"
#include "maps/occupancy_grid.h"

namespace locstudio {

// `context_m`: the margin around the shown poses. A null image when the
// grid is empty.
QImage RelocMapCrop(const OccupancyGrid& grid, const RelocAttempt& attempt, const std::optional<Pose2>& truth,
                    QSize size, double context_m = 3.0);

}  // namespace locstudio
