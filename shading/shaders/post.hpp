// Full-screen passes (shading/wgsl/fullscreen.wgsl, tonemap.wgsl): a vertex shader that builds
// one oversized triangle from vertex_index (no vertex buffer, draw(3)), and the post fragment
// shaders. Bindings: @group(0) @binding(0) the input texture, @binding(1) its sampler (fs_blit;
// fs_tonemap reads its pixel with textureLoad and has none), @binding(2) the effect's uniforms.
#pragma once
#include "core/shader.hpp"

namespace tessera::shaders {

enum class ToneMapOperator : uint32_t { None = 0, AcesFit = 1, KhronosPbrNeutral = 2 };

struct ToneMapUniforms {
  float exposure = 1.0f; // linear multiplier applied before the operator
  uint32_t op = uint32_t(ToneMapOperator::AcesFit);
  float pad[2]{};
};
static_assert(sizeof(ToneMapUniforms) == 16);

ShaderModuleDescriptor fullscreenShaderModule(); // vs_fullscreen + fs_blit
ShaderModuleDescriptor toneMapShaderModule();    // vs_fullscreen + fs_tonemap

// The tone-mapping curves, shared with tests (scalar).
float acesFit(float x);
void pbrNeutral(float rgb[3]);

} // namespace tessera::shaders
