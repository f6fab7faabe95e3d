// The deferred path, built only when SSAO or SSR is asked for: G-buffer (view-space normal, base
// colour, material, emissive, depth32float), SSAO + depth-aware blur, deferred lighting, SSR.
#pragma once
#include "passes/frame_renderer.hpp"
#include "passes/fullscreen_pass.hpp"

namespace tessera {

class ScreenSpacePasses {
public:
  explicit ScreenSpacePasses(Device& device);
  void addDeferred(FrameGraph& g, const GpuScene& scene, const FrameSettings& s,
                   const AovRequest& aovs, ResourceId lit, FrameOutput& out);
  // The PBR module for an arithmetic, created on first use; the forward pipelines share it.
  std::shared_ptr<ShaderModule> pbrModule(shaders::ShadingArithmetic a);

private:
  Device& device_;
  FullscreenPipelines pipelines_;
  std::shared_ptr<ShaderModule> pbr_[3], ssao_, ssr_; // pbr_ per ShadingArithmetic, on first use
  std::shared_ptr<RenderPipeline> gbuffer_[3];
  // By lit target format and arithmetic.
  std::map<std::pair<TextureFormat, shaders::ShadingArithmetic>, std::shared_ptr<RenderPipeline>>
      deferred_;
  std::shared_ptr<RenderPipeline> deferredPipeline(TextureFormat format,
                                                   shaders::ShadingArithmetic a);
  std::shared_ptr<BindGroup> empty_;
  std::shared_ptr<PipelineLayout> gbufferLayout_;
};

// Texture formats of the G-buffer targets.
constexpr TextureFormat kGBufferNormal = TextureFormat::RGBA16Float;
constexpr TextureFormat kGBufferAlbedo = TextureFormat::RGBA8UnormSrgb;
constexpr TextureFormat kGBufferMaterial = TextureFormat::RGBA8Unorm;
constexpr TextureFormat kGBufferEmissive = TextureFormat::RGBA16Float;
constexpr TextureFormat kAoFormat = TextureFormat::R8Unorm;

} // namespace tessera
