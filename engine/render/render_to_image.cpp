#include "engine/render/render_to_image.h"

#include "engine/render/offscreen_context.h"

namespace locstudio {

Expected<Image> RenderToImage(const RenderScene& scene, int width_px, int height_px, const RendererOptions& options) {
  LS_ASSIGN_OR_RETURN(auto context, OffscreenContext::Create(width_px, height_px));
  LS_ASSIGN_OR_RETURN(auto renderer, Renderer::Create(OffscreenContext::GetProcFn(), options));
  LS_RETURN_IF_ERROR(renderer->Render(scene, width_px, height_px));
  auto image = context->ReadPixels();
  renderer.reset();  // GL objects go while the context is current
  return image;
}

}  // namespace locstudio
