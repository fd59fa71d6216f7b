#pragma once
// INTERNAL to engine/render: turns a RenderScene into draw lists (no GL).
//  * world layers, in map coordinates (markers sized in pixels through
//    `m_per_px`, the size of one pixel in metres at the content);
//  * the overlay, in pixel coordinates: GT labels, title, legend, scale
//    bar and north arrow, the last three in the corners the data leaves
//    free (overlay_placement.h).

#include <functional>
#include <string>
#include <vector>

#include <Eigen/Geometry>

#include "engine/render/draw_list.h"
#include "engine/render/render_scene.h"
#include "engine/render/text.h"

namespace locstudio {

using MeasureTextFn = std::function<TextExtent(const std::string& text, float px)>;

// Colours shared by the layers and the legend.
namespace scene_colors {
inline constexpr Rgba kGt = Rgba::Hex(kGroundTruthRgb);
inline constexpr Rgba kError = Rgba::Hex(kErrorRgb);
inline constexpr Rgba kParticle = Rgba::Hex(0x9467bd);
inline constexpr Rgba kKeyframe = Rgba::Hex(0xff7f0e);
inline constexpr Rgba kPerson = Rgba::Hex(0xe377c2);
inline constexpr Rgba kInk = Rgba::Hex(0x202020);
}  // namespace scene_colors

void BuildWorldLayers(const RenderScene& scene, double m_per_px, double z, DrawList* out);

struct OverlayView {
  Eigen::Matrix4d view_projection;  // map -> clip, for label positions
  int width_px = 0;
  int height_px = 0;
  double m_per_px = 0.0;  // > 0: 2-D view (scale bar and north arrow drawn)
  double z = 0.0;         // height of the layers in 3-D
};

// Where the overlay's boxes went (pixels; empty when not drawn). The legend,
// scale bar and north arrow each take the corner covering the least data
// (overlay_placement.h), so they never hide a GT point or its label while
// a free corner is left.
struct OverlayLayout {
  Eigen::AlignedBox2d title, legend, scale_bar, north_arrow;
  std::vector<Eigen::AlignedBox2d> gt_labels;
};

OverlayLayout BuildOverlay(const RenderScene& scene, const OverlayView& view, const MeasureTextFn& measure,
                           DrawList* out);

// 1, 2 or 5 times a power of ten, the largest not above `max_m`.
double NiceLength(double max_m);
// "0.5 m", "20 m", "2 km".
std::string FormatLength(double metres);

}  // namespace locstudio
