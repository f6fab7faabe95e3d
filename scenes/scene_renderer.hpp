// Uploads a Scene to a device (vertex/index buffers, textures with mip chains, bind groups) and
// renders it through the frame graph.
#pragma once
#include "passes/frame_renderer.hpp"
#include "scenes/scene.hpp"

#include <memory>

namespace tessera {

class SceneRenderer {
public:
  explicit SceneRenderer(Device& device);
  // Uploads `scene` for output size settings.width x settings.height.
  GpuScene upload(const Scene& scene, const FrameSettings& settings);
  FrameOutput render(const GpuScene& gpu, const FrameSettings& settings,
                     const AovRequest& aovs = {});
  FrameRenderer& frameRenderer() { return renderer_; }

private:
  Device& device_;
  FrameRenderer renderer_;
};

} // namespace tessera
