#pragma once
// INTERNAL to engine/render: where the overlay's boxes (legend, scale bar,
// north arrow) go so that they do not cover the data.
//
// The choice: each box takes the corner of the image that covers the least
// data, tried in its preferred order (the legend top-right, the scale bar
// bottom-left, the north arrow bottom-right, as before) and kept there
// while that corner is free. "Data" is what BuildWorldLayers draws in
// pixels — GT points, their labels and error vectors (weighted most),
// trajectories, then particles, keyframes and people — rasterised into a
// coarse cost grid; boxes already placed (the title, an earlier box) are
// never covered. It works the same in the studio's map view (re-chosen each
// frame, so a box moves to another corner when panning brings data under
// it) and in the batch tool's offscreen render/report images, and needs no
// margin reserved by the view. When every corner holds data, the box goes
// where it covers the least.

#include <vector>

#include <Eigen/Geometry>

#include "engine/render/render_scene.h"

namespace locstudio {

using PixelBox = Eigen::AlignedBox2d;  // pixel coordinates, y down

class OverlayPlacement {
 public:
  // `label_boxes`: the GT labels' boxes as drawn (pixels).
  OverlayPlacement(const RenderScene& scene, const Eigen::Matrix4d& view_projection, double z, int width_px,
                   int height_px, const std::vector<PixelBox>& label_boxes);

  enum class Corner { kTopLeft, kTopRight, kBottomLeft, kBottomRight };
  // The box of `size` at the first corner of `preference` covering the
  // least data (`margin_px` from the image edges; at the top, below boxes
  // already placed there when that frees it), then remembered as taken.
  PixelBox Place(const Eigen::Vector2d& size, const std::vector<Corner>& preference, double margin_px);
  void Reserve(const PixelBox& box) { taken_.push_back(box); }
  // The data cost under `box` (0: no data drawn there).
  double Cost(const PixelBox& box) const;

 private:
  void AddPoint(const Eigen::Vector2d& p, double weight);
  void AddBox(const PixelBox& b, double weight);
  void AddSegment(Eigen::Vector2d a, Eigen::Vector2d b, double weight);

  int width_px_, height_px_, cols_, rows_;
  std::vector<double> cost_;  // per kCell x kCell pixel cell
  std::vector<PixelBox> taken_;
};

}  // namespace locstudio
