// The post chain: bloom -> tone map -> grade -> FXAA, each a full-screen pass reading the previous
// result and writing a new graph texture (ping-pong through the pool); the last writes the output.
#pragma once
#include "passes/frame_settings.hpp"
#include "passes/fullscreen_pass.hpp"

namespace tessera {

class PostPasses {
public:
  explicit PostPasses(Device& device);
  // `hdr` is the lit image (kNone when the lighting pass wrote the output directly).
  void addChain(FrameGraph& g, const FrameSettings& s, ResourceId hdr, ResourceId output);
  FullscreenPipelines& pipelines() { return pipelines_; }

private:
  Device& device_;
  FullscreenPipelines pipelines_;
  std::shared_ptr<ShaderModule> toneMap_, bloom_, grade_, fxaa_, blit_;
};

} // namespace tessera
