// C++ ports of shading/wgsl/fullscreen.wgsl and tonemap.wgsl.
#include "shading/shaders/post.hpp"

#include "shading/shaders/fullscreen_vs.hpp"
#include "shading/texture_builtins.hpp"

#include <algorithm>
#include <cmath>
#include <utility>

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

// Non-finite HDR input (Inf, NaN) maps to the operator's white / black so output stays finite:
// NaN to 0 (maxNum returns the other operand), +Inf to 65504, the largest rgba16float value.
template <class T>
T sanitize(T x) {
  return min(max(x, T(0.0f)), T(65504.0f));
}

// Krzysztof Narkowicz's ACES filmic fit (2015): x(2.51x + 0.03) / (x(2.43x + 0.59) + 0.14).
template <class T>
T acesFit(T x) {
  T v = (x * (T(2.51f) * x + T(0.03f))) / (x * (T(2.43f) * x + T(0.59f)) + T(0.14f));
  return min(max(v, T(0.0f)), T(1.0f));
}

// @fragment fn fs_tonemap: across lanes; the Khronos PBR Neutral curve, whose branches depend on
// each pixel's channels, runs lane by lane.
struct FsToneMap {
  template <int N>
  static void run(FragmentInvocation<N>& f) {
    using L = F32<N>;
    const auto& u = f.bindings->template uniform<ToneMapUniforms>(0, 2);
    Vec4<L> c = inputAtPixel(f);
    L r = sanitize(c.x) * L(u.exposure), g = sanitize(c.y) * L(u.exposure),
      b = sanitize(c.z) * L(u.exposure);
    switch (ToneMapOperator(u.op)) {
    case ToneMapOperator::AcesFit:
      r = acesFit(r), g = acesFit(g), b = acesFit(b);
      break;
    case ToneMapOperator::KhronosPbrNeutral:
      for (int i = 0; i < N; ++i) {
        float rgb[3] = {r[i], g[i], b[i]};
        pbrNeutral(rgb);
        r[i] = rgb[0], g[i] = rgb[1], b[i] = rgb[2];
      }
      break;
    case ToneMapOperator::None:
      break;
    }
    f.color[0][0] = r, f.color[0][1] = g, f.color[0][2] = b, f.color[0][3] = L(1.0f);
  }
};

using K = BindingReflection::Kind;
// What every post entry point has: the input texture at binding 0, the uniforms at binding 2
// (if uniformSize > 0), one vec4f output; no inter-stage input (@builtin(position) only).
EntryPoint postEntryBase(EntryPoint e, uint64_t uniformSize) {
  e.bindings = {{0, 0, K::Texture, TextureViewDimension::D2, TextureSampleType::Float, 0}};
  if (uniformSize) e.bindings.push_back({0, 2, K::UniformBuffer, {}, {}, uniformSize});
  e.inputs = {};
  e.outputs = {{0, ShaderBaseType::F32, 4}};
  return e;
}
} // namespace

EntryPoint postFragmentEntry(EntryPoint e, uint64_t uniformSize,
                             std::vector<uint32_t> extraTextures) {
  e = postEntryBase(std::move(e), uniformSize);
  e.bindings.insert(e.bindings.begin() + 1, {0, 1, K::Sampler, {}, {}, 0}); // binding order
  e.textureSamplerPairs = {{0, 0, 0, 1}};
  for (uint32_t b : extraTextures) {
    e.bindings.push_back({0, b, K::Texture, TextureViewDimension::D2, TextureSampleType::Float, 0});
    e.textureSamplerPairs.push_back({0, b, 0, 1});
  }
  e.inputs = {{0, ShaderBaseType::F32, 2}}; // uv
  return e;
}

EntryPoint pixelLoadFragmentEntry(EntryPoint e, uint64_t uniformSize) {
  return postEntryBase(std::move(e), uniformSize);
}

float acesFit(float x) { return acesFit<float>(x); }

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
  return {"fullscreen",
          "fullscreen.wgsl",
          {fullscreenVertexEntry(), postFragmentEntry(blockFragmentEntry<FsBlit>("fs_blit"), 0)}};
}

ShaderModuleDescriptor toneMapShaderModule() {
  return {
      "tonemap",
      "tonemap.wgsl",
      {fullscreenVertexEntry(), pixelLoadFragmentEntry(blockFragmentEntry<FsToneMap>("fs_tonemap"),
                                                       sizeof(ToneMapUniforms))}};
}

} // namespace tessera::shaders
