#include "passes/gpu_scene.hpp"

namespace tessera {

VertexBufferLayout sceneVertexLayout() {
  VertexBufferLayout l;
  l.arrayStride = kVertexFloats * 4;
  l.attributes = {{VertexFormat::Float32x3, 0, 0},
                  {VertexFormat::Float32x3, 12, 1},
                  {VertexFormat::Float32x2, 24, 2},
                  {VertexFormat::Float32x4, 32, 3}};
  return l;
}

RenderPassDepthStencilAttachment clearedDepth(std::shared_ptr<TextureView> view) {
  RenderPassDepthStencilAttachment da;
  da.view = std::move(view);
  da.depthClearValue = 1.0f, da.depthLoadOp = LoadOp::Clear, da.depthStoreOp = StoreOp::Store;
  return da;
}

void drawScene(RenderPassEncoder& pass, const GpuScene& scene) {
  for (auto& d : scene.draws) {
    pass.insertDebugMarker(d.label);
    pass.setBindGroup(0, d.material);
    pass.setBindGroup(1, d.object);
    pass.setVertexBuffer(0, d.vertexBuffer);
    pass.setIndexBuffer(d.indexBuffer, IndexFormat::Uint32);
    pass.drawIndexed(d.indexCount);
  }
}

} // namespace tessera
