// The GPU side of a scene as the passes consume it: one frame uniform buffer, and per draw a mesh
// (vertex + index buffer) with its material and object bind groups.
#pragma once
#include "core/device.hpp"
#include "shading/shaders/pbr.hpp"

#include <memory>
#include <vector>

namespace tessera {

struct GpuDraw {
  std::shared_ptr<Buffer> vertexBuffer; // position f32x3, normal f32x3, uv f32x2, tangent f32x4
  std::shared_ptr<Buffer> indexBuffer;  // uint32
  uint32_t indexCount = 0;
  std::shared_ptr<BindGroup> material; // @group(0): frame, material, 3 textures, sampler
  std::shared_ptr<BindGroup> object;   // @group(1): model matrices
  std::string label;
};

struct GpuScene {
  std::shared_ptr<Buffer> frameUniforms;
  shaders::FrameUniforms frame; // CPU copy (matrices for screen-space passes)
  float projection[16];         // column-major view->clip, [0,1] depth
  float inverseProjection[16];  // clip->view, to rebuild view position from depth
  float inverseViewProj[16];    // clip->world (deferred lighting)
  float inverseView[16];        // view->world (normals)
  std::vector<GpuDraw> draws;
};

// Vertex layout of every mesh the scene path uploads: 12 floats (48 bytes) per vertex.
constexpr uint32_t kVertexFloats = 12;

// The vertex buffer layout of that format (position, normal, uv, tangent at locations 0..3).
VertexBufferLayout sceneVertexLayout();
// A depth attachment cleared to 1 (far) and stored, as every scene pass uses it.
RenderPassDepthStencilAttachment clearedDepth(std::shared_ptr<TextureView> view);
// Records every draw of the scene with its material and object bind groups.
void drawScene(RenderPassEncoder& pass, const GpuScene& scene);

} // namespace tessera
