// C++ ports of shading/wgsl/bloom.wgsl, grade.wgsl and fxaa.wgsl (same function names).
#include "shading/shaders/effects.hpp"

#include "shading/shaders/fullscreen_vs.hpp"
#include "shading/texture_builtins.hpp"

#include <algorithm>
#include <cmath>

namespace tessera::shaders {

using namespace wgsl;

namespace {

vec3f finite(vec3f c) {
  auto f = [](float v) { return std::isnan(v) ? 0.0f : std::clamp(v, 0.0f, 65504.0f); };
  return {f(c.x), f(c.y), f(c.z)};
}

vec4f tapLevel0(const TextureView& t, const Sampler& s, float u, float v) {
  return sampleLevel(t, s, {u, v, 0}, 0.0f);
}

vec3f box4(const TextureView& t, const Sampler& s, const BloomUniforms& p, float u, float v) {
  vec3f c = finite(tapLevel0(t, s, u - p.texelX, v - p.texelY).xyz());
  c = c + finite(tapLevel0(t, s, u + p.texelX, v - p.texelY).xyz());
  c = c + finite(tapLevel0(t, s, u - p.texelX, v + p.texelY).xyz());
  c = c + finite(tapLevel0(t, s, u + p.texelX, v + p.texelY).xyz());
  return c * 0.25f;
}

template <class Body>
struct PerLane {
  template <int N>
  static void run(FragmentInvocation<N>& f) {
    for (int i = 0; i < N; ++i) {
      vec4f c = Body::shade(*f.bindings, f.inputs[0][0][i], f.inputs[0][1][i]);
      f.color[0][0][i] = c.x, f.color[0][1][i] = c.y, f.color[0][2][i] = c.z,
      f.color[0][3][i] = c.w;
    }
  }
};

struct BloomPrefilter {
  static vec4f shade(const BindingTable& b, float u, float v) {
    const auto& p = b.uniform<BloomUniforms>(0, 2);
    vec3f c = box4(b.texture(0, 0), b.sampler(0, 1), p, u, v);
    return {maxNum(c.x - p.threshold, 0.0f), maxNum(c.y - p.threshold, 0.0f),
            maxNum(c.z - p.threshold, 0.0f), 1.0f};
  }
};
struct BloomDown {
  static vec4f shade(const BindingTable& b, float u, float v) {
    return vec4f(box4(b.texture(0, 0), b.sampler(0, 1), b.uniform<BloomUniforms>(0, 2), u, v),
                 1.0f);
  }
};
struct BloomUp {
  static vec4f shade(const BindingTable& b, float u, float v) {
    vec3f here = tapLevel0(b.texture(0, 0), b.sampler(0, 1), u, v).xyz();
    vec3f coarse = tapLevel0(b.texture(0, 3), b.sampler(0, 1), u, v).xyz();
    return vec4f(finite(here + coarse), 1.0f);
  }
};
struct BloomComposite {
  static vec4f shade(const BindingTable& b, float u, float v) {
    const auto& p = b.uniform<BloomUniforms>(0, 2);
    vec4f base = tapLevel0(b.texture(0, 0), b.sampler(0, 1), u, v);
    vec3f bloom = tapLevel0(b.texture(0, 3), b.sampler(0, 1), u, v).xyz();
    return vec4f(finite(base.xyz() + bloom * p.intensity), base.w);
  }
};

struct Grade {
  static vec4f shade(const BindingTable& b, float u, float v) {
    vec4f c = tapLevel0(b.texture(0, 0), b.sampler(0, 1), u, v);
    float rgb[3] = {c.x, c.y, c.z};
    gradeColor(b.uniform<GradeUniforms>(0, 2), rgb);
    return {rgb[0], rgb[1], rgb[2], c.w};
  }
};

// FXAA constants (Lottes' FXAA 3.11 console defaults).
constexpr float kEdgeThresholdMin = 0.0312f, kEdgeThreshold = 0.125f, kSpanMax = 8.0f;
constexpr float kReduceMul = 0.125f, kReduceMin = 0.0078125f;

float luma(vec3f c) { return c.x * 0.299f + c.y * 0.587f + c.z * 0.114f; }

struct Fxaa {
  static vec4f shade(const BindingTable& b, float u, float v) {
    const auto& p = b.uniform<FxaaUniforms>(0, 2);
    const TextureView& t = b.texture(0, 0);
    const Sampler& s = b.sampler(0, 1);
    auto tap = [&](float du, float dv) { return tapLevel0(t, s, u + du, v + dv).xyz(); };
    vec4f center = tapLevel0(t, s, u, v);
    float lM = luma(center.xyz());
    float lNW = luma(tap(-p.texelX, -p.texelY)), lNE = luma(tap(p.texelX, -p.texelY));
    float lSW = luma(tap(-p.texelX, p.texelY)), lSE = luma(tap(p.texelX, p.texelY));
    float lMin = minNum(lM, minNum(minNum(lNW, lNE), minNum(lSW, lSE)));
    float lMax = maxNum(lM, maxNum(maxNum(lNW, lNE), maxNum(lSW, lSE)));
    if (lMax - lMin < maxNum(kEdgeThresholdMin, lMax * kEdgeThreshold)) return center;
    float dx = -((lNW + lNE) - (lSW + lSE)), dy = (lNW + lSW) - (lNE + lSE);
    float reduce = maxNum((lNW + lNE + lSW + lSE) * 0.25f * kReduceMul, kReduceMin);
    float rcpMin = 1.0f / (minNum(std::fabs(dx), std::fabs(dy)) + reduce);
    dx = std::clamp(dx * rcpMin, -kSpanMax, kSpanMax) * p.texelX;
    dy = std::clamp(dy * rcpMin, -kSpanMax, kSpanMax) * p.texelY;
    vec3f a = (tap(dx * (1.0f / 3.0f - 0.5f), dy * (1.0f / 3.0f - 0.5f)) +
               tap(dx * (2.0f / 3.0f - 0.5f), dy * (2.0f / 3.0f - 0.5f))) *
              0.5f;
    vec3f bb = a * 0.5f + (tap(dx * -0.5f, dy * -0.5f) + tap(dx * 0.5f, dy * 0.5f)) * 0.25f;
    float lB = luma(bb);
    if (lB < lMin || lB > lMax) return vec4f(a, center.w);
    return vec4f(bb, center.w);
  }
};

} // namespace

void gradeColor(const GradeUniforms& p, float c[3]) {
  for (int i = 0; i < 3; ++i) {
    float x = maxNum(c[i], 0.0f);
    x = p.gain[i] * (x + p.lift[i] * (1.0f - x));
    x = std::pow(maxNum(x, 0.0f), 1.0f / maxNum(p.gamma[i], 1e-4f));
    c[i] = x;
  }
  float l = c[0] * 0.2126f + c[1] * 0.7152f + c[2] * 0.0722f;
  for (int i = 0; i < 3; ++i) {
    float x = l * (1.0f - p.saturation) + c[i] * p.saturation;
    x = (x - 0.5f) * p.contrast + 0.5f;
    c[i] = maxNum(x, 0.0f);
  }
}

ShaderModuleDescriptor bloomShaderModule() {
  uint64_t u = sizeof(BloomUniforms);
  return {
      "bloom",
      "bloom.wgsl",
      {fullscreenVertexEntry(),
       postFragmentEntry(fragmentEntry<PerLane<BloomPrefilter>>("fs_bloom_prefilter"), u),
       postFragmentEntry(fragmentEntry<PerLane<BloomDown>>("fs_bloom_down"), u),
       postFragmentEntry(fragmentEntry<PerLane<BloomUp>>("fs_bloom_up"), 0, {3}),
       postFragmentEntry(fragmentEntry<PerLane<BloomComposite>>("fs_bloom_composite"), u, {3})}};
}
ShaderModuleDescriptor gradeShaderModule() {
  return {"grade",
          "grade.wgsl",
          {fullscreenVertexEntry(),
           postFragmentEntry(fragmentEntry<PerLane<Grade>>("fs_grade"), sizeof(GradeUniforms))}};
}
ShaderModuleDescriptor fxaaShaderModule() {
  return {"fxaa",
          "fxaa.wgsl",
          {fullscreenVertexEntry(),
           postFragmentEntry(fragmentEntry<PerLane<Fxaa>>("fs_fxaa"), sizeof(FxaaUniforms))}};
}

} // namespace tessera::shaders
