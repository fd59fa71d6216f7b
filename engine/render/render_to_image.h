#pragma once
// One-call offscreen rendering for the batch tool: an OSMesa context of the
// image's size, a Renderer, one frame, read back as an RGB Image (top row
// first). Save it with engine/io's WritePng. For many frames, keep an
// OffscreenContext and a Renderer instead (the grid is uploaded once).

#include "engine/core/status.h"
#include "engine/render/render_scene.h"
#include "engine/render/renderer.h"
#include "engine/sensors/image.h"

namespace locstudio {

Expected<Image> RenderToImage(const RenderScene& scene, int width_px, int height_px,
                              const RendererOptions& options = {});

}  // namespace locstudio
