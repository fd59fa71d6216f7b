#pragma once
// INTERNAL to engine/render: OctoMap voxels as instanced, lit cubes coloured
// by height (blue low .. red high), for the 3-D view.

#include <vector>

#include <Eigen/Core>

#include "engine/render/gl_program.h"
#include "engine/render/render_scene.h"

namespace locstudio {

class VoxelLayer {
 public:
  Status Init(const GlFunctions& gl);
  void Destroy(const GlFunctions& gl);
  void Draw(const GlFunctions& gl, const std::vector<RenderScene::Voxel>& voxels, const Eigen::Matrix4f& vp);

 private:
  GlProgram program_;
  VertexStream stream_;
  std::vector<float> instances_;
};

}  // namespace locstudio
