// C++ ports of shading/wgsl/bloom.wgsl, grade.wgsl and fxaa.wgsl (same function names).
#include "shading/shaders/effects.hpp"

#include "shading/shaders/fullscreen_vs.hpp"
#include "shading/texture_builtins.hpp"

#include <algorithm>
#include <cmath>

namespace tessera::shaders {

using namespace wgsl;

namespace {

// finite() of bloom.wgsl: NaN to 0, then clamped to [0, 65504] (the largest rgba16float value).
float finite(float v) { return std::isnan(v) ? 0.0f : std::clamp(v, 0.0f, 65504.0f); }
template <int N>
Vec3<F32<N>> finite(const Vec3<F32<N>>& c) {
  const auto f = [](float v) { return finite(v); };
  return {F32<N>::map(c.x, f), F32<N>::map(c.y, f), F32<N>::map(c.z, f)};
}

// textureSampleLevel(t, s, uv, 0.0) for every lane: one lane call per tap, not one scalar lookup
// per pixel (which resolved the view and sampler again for each: FXAA measured 445 ms at 1080p
// that way). The same values as the scalar lookup, lane for lane (tests/shading checks it).
template <int N>
Vec4<F32<N>> tapLevel0(const TextureView& t, const Sampler& s, const F32<N>& u, const F32<N>& v) {
  return textureSampleLevel(t, s, Vec2<F32<N>>(u, v), F32<N>(0.0f));
}

template <int N>
Vec3<F32<N>> box4(const TextureView& t, const Sampler& s, const BloomUniforms& p, const F32<N>& u,
                  const F32<N>& v) {
  using L = F32<N>;
  const L ox(p.texelX), oy(p.texelY);
  Vec3<L> c = finite(tapLevel0(t, s, u - ox, v - oy).xyz());
  c = c + finite(tapLevel0(t, s, u + ox, v - oy).xyz());
  c = c + finite(tapLevel0(t, s, u - ox, v + oy).xyz());
  c = c + finite(tapLevel0(t, s, u + ox, v + oy).xyz());
  return c * L(0.25f);
}

// The uv input and the colour output of the post entry points.
template <int N>
void writeColor(FragmentInvocation<N>& f, const Vec4<F32<N>>& c) {
  f.color[0][0] = c.x, f.color[0][1] = c.y, f.color[0][2] = c.z, f.color[0][3] = c.w;
}

struct FsBloomPrefilter {
  template <int N>
  static void run(FragmentInvocation<N>& f) {
    using L = F32<N>;
    const auto& p = f.bindings->template uniform<BloomUniforms>(0, 2);
    const Vec3<L> c = box4(f.bindings->texture(0, 0), f.bindings->sampler(0, 1), p, f.inputs[0][0],
                           f.inputs[0][1]);
    const L th(p.threshold), zero(0.0f);
    writeColor(f,
               {maxNum(c.x - th, zero), maxNum(c.y - th, zero), maxNum(c.z - th, zero), L(1.0f)});
  }
};
struct FsBloomDown {
  template <int N>
  static void run(FragmentInvocation<N>& f) {
    const auto& p = f.bindings->template uniform<BloomUniforms>(0, 2);
    writeColor(f, Vec4<F32<N>>(box4(f.bindings->texture(0, 0), f.bindings->sampler(0, 1), p,
                                    f.inputs[0][0], f.inputs[0][1]),
                               F32<N>(1.0f)));
  }
};
struct FsBloomUp {
  template <int N>
  static void run(FragmentInvocation<N>& f) {
    const Sampler& s = f.bindings->sampler(0, 1);
    const F32<N>&u = f.inputs[0][0], &v = f.inputs[0][1];
    const Vec3<F32<N>> here = tapLevel0(f.bindings->texture(0, 0), s, u, v).xyz();
    const Vec3<F32<N>> coarse = tapLevel0(f.bindings->texture(0, 3), s, u, v).xyz();
    writeColor(f, Vec4<F32<N>>(finite(here + coarse), F32<N>(1.0f)));
  }
};
struct FsBloomComposite {
  template <int N>
  static void run(FragmentInvocation<N>& f) {
    const auto& p = f.bindings->template uniform<BloomUniforms>(0, 2);
    const Sampler& s = f.bindings->sampler(0, 1);
    const F32<N>&u = f.inputs[0][0], &v = f.inputs[0][1];
    const Vec4<F32<N>> base = tapLevel0(f.bindings->texture(0, 0), s, u, v);
    const Vec3<F32<N>> bloom = tapLevel0(f.bindings->texture(0, 3), s, u, v).xyz();
    writeColor(f, Vec4<F32<N>>(finite(base.xyz() + bloom * F32<N>(p.intensity)), base.w));
  }
};

// x^e by libm, lane by lane for lanes (pow has no lane form with the same bits).
float powBy(float x, float e) { return std::pow(x, e); }
template <int N>
F32<N> powBy(const F32<N>& x, float e) {
  return F32<N>::map(x, [e](float v) { return std::pow(v, e); });
}

// grade() of grade.wgsl for one pixel (T = float) or across lanes (T = F32<N>): the same
// operations in the same order, so both give the same bits.
template <class T>
void gradeCurve(const GradeUniforms& p, T c[3]) {
  const T zero(0.0f);
  for (int i = 0; i < 3; ++i) {
    T x = maxNum(c[i], zero);
    x = T(p.gain[i]) * (x + T(p.lift[i]) * (T(1.0f) - x));
    // A gamma of 1 (the default) makes the exponent exactly 1, and x^1 is x: skipped, since pow
    // was most of the pass. glibc's powf returns x itself for every non-negative float
    // (tests/shading/grade_test.cpp checks a sweep).
    const float e = 1.0f / maxNum(p.gamma[i], 1e-4f);
    x = maxNum(x, zero);
    c[i] = e == 1.0f ? x : powBy(x, e);
  }
  const T l = c[0] * T(0.2126f) + c[1] * T(0.7152f) + c[2] * T(0.0722f);
  for (int i = 0; i < 3; ++i) {
    T x = l * T(1.0f - p.saturation) + c[i] * T(p.saturation);
    x = (x - T(0.5f)) * T(p.contrast) + T(0.5f);
    c[i] = maxNum(x, zero);
  }
}

struct FsGrade {
  template <int N>
  static void run(FragmentInvocation<N>& f) {
    const auto& p = f.bindings->template uniform<GradeUniforms>(0, 2);
    const Vec4<F32<N>> c = inputAtPixel(f);
    F32<N> rgb[3] = {c.x, c.y, c.z};
    gradeCurve(p, rgb);
    writeColor(f, Vec4<F32<N>>(rgb[0], rgb[1], rgb[2], c.w));
  }
};

// FXAA constants (Lottes' FXAA 3.11 console defaults).
constexpr float kEdgeThresholdMin = 0.0312f, kEdgeThreshold = 0.125f, kSpanMax = 8.0f;
constexpr float kReduceMul = 0.125f, kReduceMin = 0.0078125f;

float luma(vec3f c) { return c.x * 0.299f + c.y * 0.587f + c.z * 0.114f; }
template <int N>
vec3f laneOf(const Vec4<F32<N>>& c, int i) {
  return {c.x[i], c.y[i], c.z[i]};
}

// fs_fxaa in two steps, each across lanes for its taps and lane by lane for its branches: the
// centre and four corner taps decide which pixels are edges and their blur direction; only if
// some lane is an edge are the four taps along the direction taken (lanes that are not read
// them at their own uv, and keep the centre). The same arithmetic as the WGSL, per pixel.
struct FsFxaa {
  template <int N>
  static void run(FragmentInvocation<N>& f) {
    using L = F32<N>;
    const auto& p = f.bindings->template uniform<FxaaUniforms>(0, 2);
    const TextureView& t = f.bindings->texture(0, 0);
    const Sampler& s = f.bindings->sampler(0, 1);
    const L &u = f.inputs[0][0], &v = f.inputs[0][1];
    const L tx(p.texelX), ty(p.texelY);
    const Vec4<L> center = tapLevel0(t, s, u, v);
    const Vec4<L> nw = tapLevel0(t, s, u - tx, v - ty), ne = tapLevel0(t, s, u + tx, v - ty);
    const Vec4<L> sw = tapLevel0(t, s, u - tx, v + ty), se = tapLevel0(t, s, u + tx, v + ty);
    L dx(0.0f), dy(0.0f), lMin, lMax;
    LaneMask edge = 0;
    for (int i = 0; i < N; ++i) {
      const float lM = luma(laneOf(center, i));
      const float lNW = luma(laneOf(nw, i)), lNE = luma(laneOf(ne, i));
      const float lSW = luma(laneOf(sw, i)), lSE = luma(laneOf(se, i));
      lMin[i] = minNum(lM, minNum(minNum(lNW, lNE), minNum(lSW, lSE)));
      lMax[i] = maxNum(lM, maxNum(maxNum(lNW, lNE), maxNum(lSW, lSE)));
      if (lMax[i] - lMin[i] < maxNum(kEdgeThresholdMin, lMax[i] * kEdgeThreshold)) continue;
      edge |= LaneMask(1) << i;
      float x = -((lNW + lNE) - (lSW + lSE)), y = (lNW + lSW) - (lNE + lSE);
      const float reduce = maxNum((lNW + lNE + lSW + lSE) * 0.25f * kReduceMul, kReduceMin);
      const float rcpMin = 1.0f / (minNum(std::fabs(x), std::fabs(y)) + reduce);
      dx[i] = std::clamp(x * rcpMin, -kSpanMax, kSpanMax) * p.texelX;
      dy[i] = std::clamp(y * rcpMin, -kSpanMax, kSpanMax) * p.texelY;
    }
    Vec4<L> out = center;
    if (edge) {
      const auto along = [&](float k) { return tapLevel0(t, s, u + dx * L(k), v + dy * L(k)); };
      const Vec4<L> t1 = along(1.0f / 3.0f - 0.5f), t2 = along(2.0f / 3.0f - 0.5f);
      const Vec4<L> t3 = along(-0.5f), t4 = along(0.5f);
      for (int i = 0; i < N; ++i) {
        if (!((edge >> i) & 1u)) continue;
        const vec3f a = (laneOf(t1, i) + laneOf(t2, i)) * 0.5f;
        const vec3f b = a * 0.5f + (laneOf(t3, i) + laneOf(t4, i)) * 0.25f;
        const float lB = luma(b);
        const vec3f r = lB < lMin[i] || lB > lMax[i] ? a : b;
        out.x[i] = r.x, out.y[i] = r.y, out.z[i] = r.z;
      }
    }
    writeColor(f, out);
  }
};

} // namespace

void gradeColor(const GradeUniforms& p, float c[3]) { gradeCurve(p, c); }

ShaderModuleDescriptor bloomShaderModule() {
  uint64_t u = sizeof(BloomUniforms);
  return {"bloom",
          "bloom.wgsl",
          {fullscreenVertexEntry(),
           postFragmentEntry(blockFragmentEntry<FsBloomPrefilter>("fs_bloom_prefilter"), u),
           postFragmentEntry(blockFragmentEntry<FsBloomDown>("fs_bloom_down"), u),
           postFragmentEntry(blockFragmentEntry<FsBloomUp>("fs_bloom_up"), 0, {3}),
           postFragmentEntry(blockFragmentEntry<FsBloomComposite>("fs_bloom_composite"), u, {3})}};
}
ShaderModuleDescriptor gradeShaderModule() {
  return {"grade",
          "grade.wgsl",
          {fullscreenVertexEntry(),
           pixelLoadFragmentEntry(blockFragmentEntry<FsGrade>("fs_grade"), sizeof(GradeUniforms))}};
}
ShaderModuleDescriptor fxaaShaderModule() {
  return {"fxaa",
          "fxaa.wgsl",
          {fullscreenVertexEntry(),
           postFragmentEntry(fragmentEntry<FsFxaa>("fs_fxaa"), sizeof(FxaaUniforms))}};
}

} // namespace tessera::shaders
