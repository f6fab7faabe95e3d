// C++ ports of shading/wgsl/fullscreen.wgsl and tonemap.wgsl.
#include "shading/shaders/post.hpp"

#include "shading/shaders/fullscreen_vs.hpp"
#include "shading/texture_builtins.hpp"

#include <algorithm>
#include <cmath>

namespace tessera::shaders {

using namespace wgsl;

namespace {

// @vertex fn vs_fullscreen: vertex_index 0,1,2 -> clip (-1,-1), (3,-1), (-1,3); the triangle
// covers the screen with no seam. uv flips Y because clip space is Y-up and textures Y-down.
void vs_fullscreen(VertexInvocation& v) {
  float x = float((v.vertexIndex << 1) & 2u) * 2.0f - 1.0f;
  float y = float(v.vertexIndex & 2u) * 2.0f - 1.0f;
  v.position = {x, y, 0.0f, 1.0f};
  v.outputs[0] = {x * 0.5f + 0.5f, 0.5f - y * 0.5f, 0.0f, 0.0f};
}

} // namespace

EntryPoint fullscreenVertexEntry() {
  EntryPoint vs;
  vs.name = "vs_fullscreen";
  vs.stage = ShaderStageKind::Vertex;
  vs.vertex = &vs_fullscreen;
  vs.outputs = {{0, ShaderBaseType::F32, 2}};
  return vs;
}

namespace {

// @fragment fn fs_blit: copies the input, resampled with the bound sampler.
struct FsBlit {
  template <int N>
  static void run(FragmentInvocation<N>& f) {
    Vec2<F32<N>> uv(f.inputs[0][0], f.inputs[0][1]);
    Vec4<F32<N>> c = textureSample(f.bindings->texture(0, 0), f.bindings->sampler(0, 1), uv);
    f.color[0][0] = c.x, f.color[0][1] = c.y, f.color[0][2] = c.z, f.color[0][3] = c.w;
  }
};

// Non-finite HDR input (Inf, NaN) maps to the operator's white / black so output stays finite.
float sanitize(float x) {
  if (std::isnan(x)) return 0.0f;
  return std::min(std::max(x, 0.0f), 65504.0f); // the largest rgba16float value
}

// @fragment fn fs_tonemap
struct FsToneMap {
  template <int N>
  static void run(FragmentInvocation<N>& f) {
    const auto& u = f.bindings->template uniform<ToneMapUniforms>(0, 2);
    Vec2<F32<N>> uv(f.inputs[0][0], f.inputs[0][1]);
    Vec4<F32<N>> c = textureSample(f.bindings->texture(0, 0), f.bindings->sampler(0, 1), uv);
    for (int i = 0; i < N; ++i) {
      float rgb[3] = {sanitize(c.x[i]) * u.exposure, sanitize(c.y[i]) * u.exposure, sanitize(c.z[i]) * u.exposure};
      switch (ToneMapOperator(u.op)) {
      case ToneMapOperator::AcesFit:
        for (float& v : rgb) v = acesFit(v);
        break;
      case ToneMapOperator::KhronosPbrNeutral: pbrNeutral(rgb); break;
      case ToneMapOperator::None: break;
      }
      f.color[0][0][i] = rgb[0], f.color[0][1][i] = rgb[1], f.color[0][2][i] = rgb[2], f.color[0][3][i] = 1.0f;
    }
  }
};

} // namespace

EntryPoint postFragmentEntry(EntryPoint e, uint64_t uniformSize, std::vector<uint32_t> extraTextures) {
  using K = BindingReflection::Kind;
  e.bindings = {{0, 0, K::Texture, TextureViewDimension::D2, TextureSampleType::Float, 0}, {0, 1, K::Sampler, {}, {}, 0}};
  if (uniformSize) e.bindings.push_back({0, 2, K::UniformBuffer, {}, {}, uniformSize});
  e.textureSamplerPairs = {{0, 0, 0, 1}};
  for (uint32_t b : extraTextures) {
    e.bindings.push_back({0, b, K::Texture, TextureViewDimension::D2, TextureSampleType::Float, 0});
    e.textureSamplerPairs.push_back({0, b, 0, 1});
  }
  e.inputs = {{0, ShaderBaseType::F32, 2}};
  e.outputs = {{0, ShaderBaseType::F32, 4}};
  return e;
}

// Krzysztof Narkowicz's ACES filmic fit (2015): x(2.51x + 0.03) / (x(2.43x + 0.59) + 0.14).
float acesFit(float x) {
  float v = (x * (2.51f * x + 0.03f)) / (x * (2.43f * x + 0.59f) + 0.14f);
  return std::min(std::max(v, 0.0f), 1.0f);
}

// Khronos PBR Neutral tone mapper (Khronos 3D Commerce, 2024 reference implementation).
void pbrNeutral(float c[3]) {
  const float startCompression = 0.8f - 0.04f;
  const float desaturation = 0.15f;
  float x = std::min(c[0], std::min(c[1], c[2]));
  float offset = x < 0.08f ? x - 6.25f * x * x : 0.04f;
  for (int i = 0; i < 3; ++i) c[i] -= offset;
  float peak = std::max(c[0], std::max(c[1], c[2]));
  if (peak < startCompression) return;
  const float d = 1.0f - startCompression;
  float newPeak = 1.0f - d * d / (peak + d - startCompression);
  for (int i = 0; i < 3; ++i) c[i] *= newPeak / peak;
  float g = 1.0f - 1.0f / (desaturation * (peak - newPeak) + 1.0f);
  for (int i = 0; i < 3; ++i) c[i] = c[i] * (1.0f - g) + newPeak * g;
}

ShaderModuleDescriptor fullscreenShaderModule() {
  return {"fullscreen", "fullscreen.wgsl", {fullscreenVertexEntry(), postFragmentEntry(fragmentEntry<FsBlit>("fs_blit"), 0)}};
}

ShaderModuleDescriptor toneMapShaderModule() {
  return {"tonemap", "tonemap.wgsl",
          {fullscreenVertexEntry(), postFragmentEntry(fragmentEntry<FsToneMap>("fs_tonemap"), sizeof(ToneMapUniforms))}};
}

} // namespace tessera::shaders
