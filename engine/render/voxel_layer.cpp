#include "engine/render/voxel_layer.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "engine/render/shaders.h"

namespace locstudio {
namespace {

std::vector<float> CubeMesh() {
  std::vector<float> v;
  // For each axis and sign: a face of two triangles, normal outward.
  for (int axis = 0; axis < 3; ++axis) {
    for (float sign : {-1.0f, 1.0f}) {
      const int u = (axis + 1) % 3, w = (axis + 2) % 3;
      const float corners[6][2] = {{-1, -1}, {1, -1}, {1, 1}, {-1, -1}, {1, 1}, {-1, 1}};
      for (int k = 0; k < 6; ++k) {
        const int kk = sign > 0 ? k : 5 - k;  // keep the winding outward (unused: no culling)
        float p[3] = {0, 0, 0}, n[3] = {0, 0, 0};
        p[axis] = 0.5f * sign;
        p[u] = 0.5f * corners[kk][0];
        p[w] = 0.5f * corners[kk][1];
        n[axis] = sign;
        v.insert(v.end(), {p[0], p[1], p[2], n[0], n[1], n[2]});
      }
    }
  }
  return v;
}

}  // namespace

Status VoxelLayer::Init(const GlFunctions& gl) {
  LS_ASSIGN_OR_RETURN(program_, GlProgram::Create(gl, "voxels", Shader("voxel.vert"), Shader("voxel.frag")));
  stream_.Init(gl, {{0, 3, 0}, {1, 3, 3}, {2, 4, 0, true}}, 6, 4);
  const std::vector<float> cube = CubeMesh();
  stream_.UploadVertices(gl, cube.data(), cube.size() * sizeof(float), GL_STATIC_DRAW);
  return gl.CheckError("voxel layer setup");
}

void VoxelLayer::Destroy(const GlFunctions& gl) {
  program_.Destroy(gl);
  stream_.Destroy(gl);
}

void VoxelLayer::Draw(const GlFunctions& gl, const std::vector<RenderScene::Voxel>& voxels, const Eigen::Matrix4f& vp) {
  instances_.clear();
  float zmin = std::numeric_limits<float>::max(), zmax = std::numeric_limits<float>::lowest();
  for (const auto& v : voxels) {
    if (!v.center.allFinite() || !(v.size_m > 0.0f) || !std::isfinite(v.size_m)) continue;
    instances_.insert(instances_.end(), {v.center.x(), v.center.y(), v.center.z(), v.size_m});
    zmin = std::min(zmin, v.center.z());
    zmax = std::max(zmax, v.center.z());
  }
  if (instances_.empty()) return;
  stream_.UploadInstances(gl, instances_.data(), instances_.size() * sizeof(float));
  gl.UseProgram(program_.id());
  gl.UniformMatrix4fv(program_.Uniform(gl, "u_mvp"), 1, GL_FALSE, vp.data());
  gl.Uniform2f(program_.Uniform(gl, "u_zrange"), zmin, zmax);
  stream_.Bind(gl);
  gl.DrawArraysInstanced(GL_TRIANGLES, 0, 36, static_cast<GLsizei>(instances_.size() / 4));
  gl.BindVertexArray(0);
}

}  // namespace locstudio
