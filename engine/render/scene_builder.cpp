#include "engine/render/scene_builder.h"

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "engine/render/overlay_placement.h"

namespace locstudio {
namespace {

using Eigen::Vector2d;
using Eigen::Vector3d;

Vector3d At(const Vector2d& p, double z) { return {p.x(), p.y(), z}; }
Rgba WithAlpha(Rgba c, float a) {
  c.a = a;
  return c;
}
struct Extent {
  double width, ascent, descent;
  double height() const { return ascent + descent; }
};
Extent MeasureD(const MeasureTextFn& measure, const std::string& text, float px) {
  const TextExtent e = measure(text, px);
  return {e.width, e.ascent, e.descent};
}

const Rgba kWhite = Rgba::Hex(0xffffff);
const Rgba kPanel = Rgba::Hex(0xffffff, 0.85f);

void AddGtPoints(const RenderScene& scene, double s, double z, DrawList* out) {
  for (const auto& g : scene.gt_points) {
    if (!g.gt.allFinite()) continue;
    if (g.estimate && g.estimate->allFinite()) {
      out->Line(At(g.gt, z), At(*g.estimate, z), 2.0f, scene_colors::kError);
      out->Disc(At(*g.estimate, z), 3.0 * s, scene_colors::kError, 12);
    }
    if (g.yaw && std::isfinite(*g.yaw)) {
      const Vector2d tip = g.gt + 18.0 * s * Vector2d(std::cos(*g.yaw), std::sin(*g.yaw));
      out->Line(At(g.gt, z), At(tip, z), 4.5f, scene_colors::kInk);
      out->Line(At(g.gt, z), At(tip, z), 2.0f, scene_colors::kGt);
    }
    out->Disc(At(g.gt, z), 6.0 * s, scene_colors::kInk, 20);
    out->Disc(At(g.gt, z), 4.5 * s, scene_colors::kGt, 20);
  }
}

void AddParticles(const RenderScene& scene, double s, double z, DrawList* out) {
  float max_w = 0.0f;
  for (const auto& p : scene.particles) max_w = std::max(max_w, p.weight);
  for (const auto& p : scene.particles) {
    const float rel = max_w > 0.0f && std::isfinite(p.weight) ? std::clamp(p.weight / max_w, 0.0f, 1.0f) : 1.0f;
    const Pose2& q = p.pose;
    out->Triangle(At(q * Vector2d(7.0 * s, 0), z), At(q * Vector2d(-3.0 * s, 3.5 * s), z),
                  At(q * Vector2d(-3.0 * s, -3.5 * s), z), WithAlpha(scene_colors::kParticle, 0.25f + 0.75f * rel));
  }
}

void AddKeyframes(const RenderScene& scene, double s, double z, DrawList* out) {
  for (const Pose2& k : scene.keyframes) {
    const Vector3d apex = At(k.translation(), z);
    const Vector3d l = At(k * Vector2d(14.0 * s, 8.0 * s), z);
    const Vector3d r = At(k * Vector2d(14.0 * s, -8.0 * s), z);
    out->Triangle(apex, l, r, WithAlpha(scene_colors::kKeyframe, 0.35f));
    out->Line(apex, l, 1.5f, scene_colors::kKeyframe);
    out->Line(l, r, 1.5f, scene_colors::kKeyframe);
    out->Line(r, apex, 1.5f, scene_colors::kKeyframe);
  }
}

void AddCellLayers(const RenderScene& scene, double m_per_px, double z, DrawList* out) {
  for (const auto& layer : scene.cell_layers) {
    const double d = layer.cell_m;
    const double h = 0.5 * std::max(d, static_cast<double>(layer.min_px) * m_per_px);  // drawn half side
    const Pose2& T = layer.T_map_cells;
    for (const auto& c : layer.cells) {
      const double cx = (c.ix + 0.5) * d, cy = (c.iy + 0.5) * d;
      out->Quad(At(T * Vector2d(cx - h, cy - h), z), At(T * Vector2d(cx + h, cy - h), z),
                At(T * Vector2d(cx + h, cy + h), z), At(T * Vector2d(cx - h, cy + h), z), c.color);
    }
  }
}

// Legend entries: a swatch drawer and a text.
struct LegendEntry {
  std::string text;
  std::function<void(double x, double y_mid, DrawList*)> swatch;
};

std::vector<LegendEntry> LegendEntries(const RenderScene& scene) {
  std::vector<LegendEntry> e;
  for (const auto& layer : scene.cell_layers) {
    for (const auto& item : layer.legend) {
      if (item.swatch.empty()) continue;
      const std::vector<Rgba> colors = item.swatch;
      // A patch, or the ramp's colours side by side over the swatch's 22 px.
      e.push_back({item.text, [colors](double x, double y, DrawList* d) {
                     const double w = 22.0 / static_cast<double>(colors.size());
                     for (std::size_t i = 0; i < colors.size(); ++i) {
                       d->Rect(x + w * static_cast<double>(i), y - 6, x + w * static_cast<double>(i + 1), y + 6,
                               colors[i]);
                     }
                   }});
    }
  }
  for (std::size_t i = 0; i < scene.trajectories.size(); ++i) {
    const auto& t = scene.trajectories[i];
    // Layers that share a name (outlines drawn as several pieces) share one entry.
    const auto same = [&t](const RenderScene::TrajectoryLayer& o) { return !t.name.empty() && o.name == t.name; };
    if (std::any_of(scene.trajectories.begin(), scene.trajectories.begin() + static_cast<std::ptrdiff_t>(i), same)) {
      continue;
    }
    const Rgba c = t.color;
    const float w = std::clamp(t.width_px, 1.5f, 4.0f);
    e.push_back({t.name.empty() ? "trajectory" : t.name, [c, w](double x, double y, DrawList* d) {
                   d->Line({x, y, 0}, {x + 22, y, 0}, w, c);
                 }});
  }
  if (!scene.gt_points.empty()) {
    e.push_back({"ground-truth point", [](double x, double y, DrawList* d) {
                   d->Disc({x + 11, y, 0}, 6.0, scene_colors::kInk);
                   d->Disc({x + 11, y, 0}, 4.5, scene_colors::kGt);
                 }});
    const bool any_est = std::any_of(scene.gt_points.begin(), scene.gt_points.end(),
                                     [](const auto& g) { return g.estimate.has_value(); });
    if (any_est) {
      e.push_back({"error to estimate", [](double x, double y, DrawList* d) {
                     d->Line({x, y, 0}, {x + 20, y, 0}, 2.0f, scene_colors::kError);
                     d->Disc({x + 20, y, 0}, 3.0, scene_colors::kError, 12);
                   }});
    }
  }
  if (!scene.particles.empty()) {
    e.push_back({"particles", [](double x, double y, DrawList* d) {
                   d->Triangle({x + 18, y, 0}, {x + 4, y - 5, 0}, {x + 4, y + 5, 0}, scene_colors::kParticle);
                 }});
  }
  if (scene.scan) {
    const Rgba c = scene.scan->color;
    e.push_back({"laser scan", [c](double x, double y, DrawList* d) {
                   for (int i = 0; i < 4; ++i) d->Rect(x + 2 + 5 * i, y - 1.5, x + 5 + 5 * i, y + 1.5, c);
                 }});
  }
  if (!scene.keyframes.empty()) {
    e.push_back(
        {"keyframes", [](double x, double y, DrawList* d) {
           d->Triangle({x + 4, y, 0}, {x + 18, y - 6, 0}, {x + 18, y + 6, 0}, WithAlpha(scene_colors::kKeyframe, 0.6f));
         }});
  }
  if (!scene.people.empty()) {
    e.push_back({"people", [](double x, double y, DrawList* d) {
                   d->Disc({x + 11, y, 0}, 6.0, WithAlpha(scene_colors::kPerson, 0.6f));
                 }});
  }
  return e;
}

// Text sizes shrink on small images (down to 10 px labels, 12 px titles).
float SizeScale(const OverlayView& v) {
  return std::clamp(static_cast<float>(std::min(v.width_px, v.height_px)) / 500.0f, 0.0f, 1.0f);
}
float LabelPx(const RenderScene& scene, const OverlayView& v) {
  return std::min(scene.label_px, std::max(10.0f, scene.label_px * SizeScale(v)));
}
float TitlePx(const RenderScene& scene, const OverlayView& v) {
  return std::min(scene.title_px, std::max(12.0f, scene.title_px * SizeScale(v)));
}

// The legend box: a swatch and a text per layer kind.
PixelBox AddLegend(const RenderScene& scene, const OverlayView& v, const MeasureTextFn& measure,
                   OverlayPlacement* place, DrawList* out) {
  const std::vector<LegendEntry> entries = LegendEntries(scene);
  if (entries.empty()) return {};
  const float px = LabelPx(scene, v);
  const double row_h = std::ceil(static_cast<double>(px) * 1.5);
  double text_w = 0.0;
  for (const auto& e : entries) text_w = std::max(text_w, static_cast<double>(measure(e.text, px).width));
  const double pad = 8.0, swatch_w = 24.0, gap = 6.0;
  const double box_w = pad + swatch_w + gap + text_w + pad;
  const double box_h =
      pad + row_h * static_cast<double>(entries.size()) + pad - (row_h - static_cast<double>(px) * 1.2);
  using C = OverlayPlacement::Corner;
  const PixelBox box = place->Place({box_w, box_h}, {C::kTopRight, C::kTopLeft, C::kBottomRight, C::kBottomLeft}, 10.0);
  const double x0 = box.min().x(), y0 = box.min().y();
  out->Rect(x0, y0, x0 + box_w, y0 + box_h, kPanel);
  out->Line({x0, y0, 0}, {x0 + box_w, y0, 0}, 1.0f, WithAlpha(scene_colors::kInk, 0.5f));
  out->Line({x0 + box_w, y0, 0}, {x0 + box_w, y0 + box_h, 0}, 1.0f, WithAlpha(scene_colors::kInk, 0.5f));
  out->Line({x0 + box_w, y0 + box_h, 0}, {x0, y0 + box_h, 0}, 1.0f, WithAlpha(scene_colors::kInk, 0.5f));
  out->Line({x0, y0 + box_h, 0}, {x0, y0, 0}, 1.0f, WithAlpha(scene_colors::kInk, 0.5f));
  for (std::size_t i = 0; i < entries.size(); ++i) {
    const double top = y0 + pad + row_h * static_cast<double>(i);
    const Extent ext = MeasureD(measure, entries[i].text, px);
    entries[i].swatch(x0 + pad, top + 0.5 * ext.height(), out);
    out->texts.push_back({entries[i].text,
                          Eigen::Vector2f(static_cast<float>(x0 + pad + swatch_w + gap), static_cast<float>(top)), px,
                          scene_colors::kInk});
  }
  return box;
}

PixelBox AddScaleBar(const RenderScene& scene, const OverlayView& v, const MeasureTextFn& measure,
                     OverlayPlacement* place, DrawList* out) {
  const double max_px = std::clamp(0.25 * v.width_px, 40.0, 220.0);
  const double len_m = NiceLength(max_px * v.m_per_px);
  const double len_px = len_m / v.m_per_px;
  const std::string label = FormatLength(len_m);
  const float px = LabelPx(scene, v);
  const Extent ext = MeasureD(measure, label, px);
  const double bar_h = 6.0;
  // The panel: 6 px around the bar and its label (4 px above the bar).
  const Eigen::Vector2d size(std::max(len_px, ext.width) + 12.0, 4.0 + ext.height() + 4.0 + bar_h + 5.0);
  using C = OverlayPlacement::Corner;
  const PixelBox box = place->Place(size, {C::kBottomLeft, C::kTopLeft, C::kBottomRight, C::kTopRight}, 8.0);
  const double x0 = box.min().x() + 6.0, top = box.min().y() + 4.0;
  const double y_bar = top + ext.height() + 4.0;
  out->Rect(box.min().x(), box.min().y(), box.max().x(), box.max().y(), kPanel);
  out->Rect(x0, y_bar, x0 + len_px, y_bar + bar_h, scene_colors::kInk);
  out->Rect(x0 + 0.5 * len_px, y_bar + 1, x0 + len_px - 1, y_bar + bar_h - 1, kWhite);
  out->texts.push_back(
      {label, Eigen::Vector2f(static_cast<float>(x0), static_cast<float>(top)), px, scene_colors::kInk});
  return box;
}

PixelBox AddNorthArrow(const RenderScene& scene, const OverlayView& v, const MeasureTextFn& measure,
                       OverlayPlacement* place, DrawList* out) {
  const float px = LabelPx(scene, v);
  const Extent ext = MeasureD(measure, "N", px);
  const Eigen::Vector2d size(28.0, ext.height() + 6.0 + 34.0 + 4.0);
  using C = OverlayPlacement::Corner;
  const PixelBox box = place->Place(size, {C::kBottomRight, C::kTopRight, C::kBottomLeft, C::kTopLeft}, 10.0);
  const double cx = box.center().x();
  const double bottom = box.max().y() - 4.0;
  const double tip = bottom - 34.0;
  out->Rect(box.min().x(), box.min().y(), box.max().x(), box.max().y(), kPanel);
  out->Triangle({cx, tip, 0}, {cx - 8, bottom, 0}, {cx, bottom - 8, 0}, scene_colors::kInk);
  out->Triangle({cx, tip, 0}, {cx, bottom - 8, 0}, {cx + 8, bottom, 0}, Rgba::Hex(0x909090));
  out->texts.push_back(
      {"N", Eigen::Vector2f(static_cast<float>(cx - 0.5 * ext.width), static_cast<float>(tip - ext.height() - 2)), px,
       scene_colors::kInk});
  return box;
}

}  // namespace

double NiceLength(double max_m) {
  if (!(max_m > 0.0) || !std::isfinite(max_m)) return 1.0;
  const double p = std::pow(10.0, std::floor(std::log10(max_m)));
  for (double f : {5.0, 2.0, 1.0}) {
    if (f * p <= max_m * (1.0 + 1e-9)) return f * p;
  }
  return p;
}

std::string FormatLength(double metres) {
  char buf[32];
  if (metres >= 1000.0) {
    std::snprintf(buf, sizeof(buf), "%g km", metres / 1000.0);
  } else if (metres < 0.01) {
    std::snprintf(buf, sizeof(buf), "%g mm", metres * 1000.0);
  } else if (metres < 1.0) {
    std::snprintf(buf, sizeof(buf), "%g cm", metres * 100.0);
  } else {
    std::snprintf(buf, sizeof(buf), "%g m", metres);
  }
  return buf;
}

void BuildWorldLayers(const RenderScene& scene, double m_per_px, double z, DrawList* out) {
  const double s = m_per_px;
  AddCellLayers(scene, s, z, out);
  for (const auto& p : scene.people) {
    if (!p.center.allFinite()) continue;
    out->Disc(At(p.center, z), p.radius_m, WithAlpha(scene_colors::kPerson, 0.45f), 28);
    out->Circle(At(p.center, z), p.radius_m, 1.5f, scene_colors::kPerson, 28);
  }
  AddKeyframes(scene, s, z, out);
  if (scene.scan) {
    const Rgba c = scene.scan->color;
    for (const Eigen::Vector2f& q : scene.scan->points_laser) {
      if (!q.allFinite()) continue;
      const Vector2d p = scene.scan->T_map_laser * q.cast<double>();
      const double h = 1.5 * s;
      out->Quad(At(p + Vector2d(-h, -h), z), At(p + Vector2d(h, -h), z), At(p + Vector2d(h, h), z),
                At(p + Vector2d(-h, h), z), c);
    }
  }
  AddParticles(scene, s, z, out);
  for (const auto& t : scene.trajectories) out->Polyline(t.points, z, t.width_px, t.color, 0.75 * s);
  AddGtPoints(scene, s, z, out);
}

OverlayLayout BuildOverlay(const RenderScene& scene, const OverlayView& v, const MeasureTextFn& measure,
                           DrawList* out) {
  OverlayLayout layout;
  const float px = LabelPx(scene, v);
  for (const auto& g : scene.gt_points) {
    if (g.label.empty() || !g.gt.allFinite()) continue;
    const auto pix = ProjectToPixel(v.view_projection, At(g.gt, v.z), v.width_px, v.height_px);
    if (!pix) continue;
    const Extent ext = MeasureD(measure, g.label, px);
    const double x = std::round(pix->x() + 8.0), y = std::round(pix->y() - 8.0 - ext.height());
    out->Rect(x - 2, y - 1, x + ext.width + 2, y + ext.height() + 1, WithAlpha(kWhite, 0.8f));
    out->texts.push_back(
        {g.label, Eigen::Vector2f(static_cast<float>(x), static_cast<float>(y)), px, scene_colors::kInk});
    layout.gt_labels.emplace_back(Vector2d(x - 2, y - 1), Vector2d(x + ext.width + 2, y + ext.height() + 1));
  }
  OverlayPlacement place(scene, v.view_projection, v.z, v.width_px, v.height_px, layout.gt_labels);
  if (!scene.title.empty()) {
    const float title_px = TitlePx(scene, v);
    const Extent ext = MeasureD(measure, scene.title, title_px);
    const double x = std::round(0.5 * (v.width_px - ext.width));
    const double y = 8.0;
    out->Rect(x - 6, y - 3, x + ext.width + 6, y + ext.height() + 3, kPanel);
    out->texts.push_back(
        {scene.title, Eigen::Vector2f(static_cast<float>(x), static_cast<float>(y)), title_px, scene_colors::kInk});
    layout.title = PixelBox(Vector2d(x - 6, y - 3), Vector2d(x + ext.width + 6, y + ext.height() + 3));
    place.Reserve(layout.title);
  }
  if (scene.legend) layout.legend = AddLegend(scene, v, measure, &place, out);
  if (v.m_per_px > 0.0 && scene.scale_bar) layout.scale_bar = AddScaleBar(scene, v, measure, &place, out);
  if (v.m_per_px > 0.0 && scene.north_arrow) layout.north_arrow = AddNorthArrow(scene, v, measure, &place, out);
  return layout;
}

}  // namespace locstudio
