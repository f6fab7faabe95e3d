// WGSL's texture built-ins with the WebGPU/Vulkan sampling rules: implicit LOD from quad
// derivatives, bias and LOD clamps, address modes per axis, nearest/linear filters and mip filter,
// anisotropic footprints, comparison sampling, cube face selection, format decode on read.
// Scalar functions do one texel lookup; the lane versions take derivatives from the 2x2 quad.
#pragma once
#include "core/resources.hpp"
#include "shading/derivatives.hpp"
#include "shading/texel_decode.hpp"
#include "shading/wgsl_math.hpp"
#include <algorithm>
#include <bit>
#include <cstdint>
#include <limits>

namespace tessera::wgsl {

struct SampleCoord {
  float u, v;
  uint32_t layer;
};

// Footprint of one lane: the UV derivatives used for LOD (already scaled to texels).
struct Footprint {
  float dudx, dvdx, dudy, dvdy; // in normalized coordinates (per pixel)
};

// --- scalar core ------------------------------------------------------------------------------
vec4f sampleLevel(const TextureView& t, const Sampler& s, SampleCoord c, float lod);
// Implicit-LOD sampling with an explicit footprint (applies bias, clamps and anisotropy).
vec4f sampleGradScalar(const TextureView& t, const Sampler& s, SampleCoord c, const Footprint& fp,
                       float bias);
// log2 for the sampler's LOD, x > 0 (+inf gives +inf): within one ulp of the exact log2 (tests/
// shading/sampling_test.cpp checks it against double precision), exact at powers of two. Its own
// function, not std::log2, so the LOD runs across lanes without a libm call and the lane and
// scalar paths share it bit for bit. The exponent comes from the bits; ln of the mantissa, moved
// into [sqrt(1/2), sqrt(2)), is the atanh series 2 (t + t^3/3 + ... + t^11/11), t = (m-1)/(m+1),
// in double: |t| <= 0.172, so the first omitted term is below 2e-11.
inline float lodLog2(float x) {
  const bool tiny = x < 0x1p-126f; // subnormals: scaled into the normal range first
  const float xs = tiny ? x * 0x1p24f : x;
  const uint32_t bits = std::bit_cast<uint32_t>(xs);
  float m = std::bit_cast<float>((bits & 0x007fffffu) | 0x3f800000u); // mantissa, in [1, 2)
  int32_t e = int32_t(bits >> 23) - 127 - (tiny ? 24 : 0);
  const bool high = m > 1.41421356f;
  m = high ? m * 0.5f : m;
  e += high ? 1 : 0;
  const double t = (double(m) - 1.0) / (double(m) + 1.0), t2 = t * t;
  const double lnM =
      t *
      (2.0 + t2 * (2.0 / 3 + t2 * (2.0 / 5 + t2 * (2.0 / 7 + t2 * (2.0 / 9 + t2 * (2.0 / 11))))));
  const float r = float(double(e) + lnM * 1.4426950408889634); // 1 / ln 2
  return xs <= std::numeric_limits<float>::max() ? r : xs;
}
// The LOD the spec's implicit rule gives for a footprint (before bias and clamps, no anisotropy).
float computeLod(const TextureView& t, const Footprint& fp);
inline vec4f loadTexel(const TextureView& t, int x, int y, uint32_t layer, uint32_t level) {
  // Out-of-bounds loads return 0 (one of the results the spec allows), never a stray read.
  if (level >= t.mipLevelCount() || layer >= t.arrayLayerCount() || x < 0 || y < 0 ||
      uint32_t(x) >= t.width(level) || uint32_t(y) >= t.height(level))
    return {0, 0, 0, 0};
  return decodeTexelInline(t.format(),
                           t.texture().texel(t.baseMipLevel() + level, t.baseArrayLayer() + layer,
                                             uint32_t(x), uint32_t(y)));
}
// Depth comparison: depthRef compared against each texel, then filtered (0 or 1 per texel).
float sampleCompareLevel(const TextureView& t, const Sampler& s, SampleCoord c, float depthRef,
                         float lod);
// Cube direction to (face, u, v) per the Vulkan/WebGPU cube map face selection table.
SampleCoord cubeCoord(float x, float y, float z);

// --- lane batches ------------------------------------------------------------------------------
// Where a batch writes its results: one array per component. loadLanes also takes an x-only
// form (y, z and w null) and then writes only x.
struct LaneOut {
  float *x, *y, *z, *w;
  void store(int i, const vec4f& v) const { x[i] = v.x, y[i] = v.y, z[i] = v.z, w[i] = v.w; }
};
template <int N>
LaneOut laneOut(Vec4<F32<N>>& r) {
  return {r.x.v, r.y.v, r.z.v, r.w.v};
}
// n lanes of one call on one layer: the view and sampler are resolved once for all of them.
void sampleGradLanes(const TextureView& t, const Sampler& s, uint32_t layer, int n, const float* u,
                     const float* v, const float* dudx, const float* dvdx, const float* dudy,
                     const float* dvdy, float bias, LaneOut out);
void sampleLevelLanes(const TextureView& t, const Sampler& s, uint32_t layer, int n, const float* u,
                      const float* v, const float* lod, LaneOut out);
void loadLanes(const TextureView& t, uint32_t layer, uint32_t level, int n, const float* x,
               const float* y, LaneOut out);

// --- WGSL built-ins over lanes ----------------------------------------------------------------
// Writes one lane of a lane vector from a scalar lookup result.
template <int N>
void storeLane(Vec4<F32<N>>& r, int i, const vec4f& v) {
  r.x[i] = v.x, r.y[i] = v.y, r.z[i] = v.z, r.w[i] = v.w;
}

template <int N>
Vec4<F32<N>> textureSampleGrad(const TextureView& t, const Sampler& s, const Vec2<F32<N>>& uv,
                               const Vec2<F32<N>>& ddx, const Vec2<F32<N>>& ddy,
                               float bias = 0.0f) {
  Vec4<F32<N>> r;
  sampleGradLanes(t, s, 0, N, uv.x.v, uv.y.v, ddx.x.v, ddx.y.v, ddy.x.v, ddy.y.v, bias, laneOut(r));
  return r;
}

// textureSample: derivatives from the quad (coarse: one per quad, as most GPUs and
// SwiftShader compute implicit derivatives).
template <int N>
Vec4<F32<N>> textureSample(const TextureView& t, const Sampler& s, const Vec2<F32<N>>& uv) {
  return textureSampleGrad(t, s, uv, Vec2<F32<N>>{dpdx(uv.x), dpdx(uv.y)},
                           Vec2<F32<N>>{dpdy(uv.x), dpdy(uv.y)});
}
// textureSample(t, s, uv) where uv is the @location(location) input's x and y, unchanged: the
// same result, its implicit derivatives read through dpdxInput / dpdyInput, so that it also
// runs on packed lanes (location must be the entry point's EntryPoint::derivativeInput).
template <int N>
Vec4<F32<N>> textureSampleAtInput(const TextureView& t, const Sampler& s,
                                  const FragmentInvocation<N>& f, uint32_t location) {
  return textureSampleGrad(t, s, Vec2<F32<N>>{f.inputs[location][0], f.inputs[location][1]},
                           Vec2<F32<N>>{dpdxInput(f, location, 0), dpdxInput(f, location, 1)},
                           Vec2<F32<N>>{dpdyInput(f, location, 0), dpdyInput(f, location, 1)});
}
template <int N>
Vec4<F32<N>> textureSampleBias(const TextureView& t, const Sampler& s, const Vec2<F32<N>>& uv,
                               float bias) {
  return textureSampleGrad(t, s, uv, Vec2<F32<N>>{dpdx(uv.x), dpdx(uv.y)},
                           Vec2<F32<N>>{dpdy(uv.x), dpdy(uv.y)}, bias);
}
template <int N>
Vec4<F32<N>> textureSampleLevel(const TextureView& t, const Sampler& s, const Vec2<F32<N>>& uv,
                                const F32<N>& lod) {
  Vec4<F32<N>> r;
  sampleLevelLanes(t, s, 0, N, uv.x.v, uv.y.v, lod.v, laneOut(r));
  return r;
}
template <int N>
F32<N> textureSampleCompareLevel(const TextureView& t, const Sampler& s, const Vec2<F32<N>>& uv,
                                 const F32<N>& ref) {
  F32<N> r;
  for (int i = 0; i < N; ++i) r[i] = sampleCompareLevel(t, s, {uv.x[i], uv.y[i], 0}, ref[i], 0.0f);
  return r;
}
// textureLoad on texture_2d<f32> / texture_depth_2d: integer coords per lane, level 0 unless given.
template <int N>
Vec4<F32<N>> textureLoad(const TextureView& t, const F32<N>& x, const F32<N>& y,
                         uint32_t level = 0) {
  Vec4<F32<N>> r;
  loadLanes(t, 0, level, N, x.v, y.v, laneOut(r));
  return r;
}
// textureLoad(t, x[k], y[k]).x for the first count (<= K) sets of lanes at once (a kernel's
// taps), level 0: one call for all of them, so the view is resolved once, not once per tap. The
// same values as count loads. The sets are read as one run of count * N floats.
template <int N, int K>
void textureLoadTapsX(const TextureView& t, const F32<N> (&x)[K], const F32<N> (&y)[K],
                      F32<N> (&out)[K], int count = K) {
  static_assert(sizeof(F32<N>[K]) == sizeof(float) * N * K, "lane sets must be contiguous floats");
  loadLanes(t, 0, 0, N * count, x[0].v, y[0].v, LaneOut{out[0].v, nullptr, nullptr, nullptr});
}
// texture_2d_array<f32>: textureSample(t, s, uv, arrayIndex).
template <int N>
Vec4<F32<N>> textureSample(const TextureView& t, const Sampler& s, const Vec2<F32<N>>& uv,
                           uint32_t arrayIndex) {
  Vec2<F32<N>> ddx{dpdx(uv.x), dpdx(uv.y)}, ddy{dpdy(uv.x), dpdy(uv.y)};
  Vec4<F32<N>> r;
  // An index past the last layer samples the last layer (Vulkan clamps the array coordinate).
  const uint32_t layer = std::min(arrayIndex, t.arrayLayerCount() - 1);
  sampleGradLanes(t, s, layer, N, uv.x.v, uv.y.v, ddx.x.v, ddx.y.v, ddy.x.v, ddy.y.v, 0.0f,
                  laneOut(r));
  return r;
}

// texture_cube<f32> (and cube arrays via baseArrayLayer): face per lane by the major axis; the
// LOD comes from the direction's quad derivatives projected onto the face (|d dir| / |major|,
// times half the face size), so it is continuous across face seams.
template <int N>
Vec4<F32<N>> textureSample(const TextureView& t, const Sampler& s, const Vec3<F32<N>>& dir) {
  Vec3<F32<N>> dx{dpdx(dir.x), dpdx(dir.y), dpdx(dir.z)}, dy{dpdy(dir.x), dpdy(dir.y), dpdy(dir.z)};
  Vec4<F32<N>> r;
  for (int i = 0; i < N; ++i) {
    SampleCoord c = cubeCoord(dir.x[i], dir.y[i], dir.z[i]);
    float ma = maxNum(std::fabs(dir.x[i]), maxNum(std::fabs(dir.y[i]), std::fabs(dir.z[i])));
    float gx = std::sqrt(dx.x[i] * dx.x[i] + dx.y[i] * dx.y[i] + dx.z[i] * dx.z[i]);
    float gy = std::sqrt(dy.x[i] * dy.x[i] + dy.y[i] * dy.y[i] + dy.z[i] * dy.z[i]);
    // In normalized face coordinates a direction change of g moves uv by g / (2 |major|).
    float k = ma > 0 ? 0.5f / ma : 0.0f;
    storeLane(r, i, sampleGradScalar(t, s, c, {gx * k, 0.0f, 0.0f, gy * k}, 0.0f));
  }
  return r;
}

// textureSampleCompare on texture_depth_2d: implicit LOD from the quad, nearest level.
template <int N>
F32<N> textureSampleCompare(const TextureView& t, const Sampler& s, const Vec2<F32<N>>& uv,
                            const F32<N>& ref) {
  F32<N> ddxu = dpdx(uv.x), ddxv = dpdx(uv.y), ddyu = dpdy(uv.x), ddyv = dpdy(uv.y);
  F32<N> r;
  for (int i = 0; i < N; ++i) {
    float lod = computeLod(t, {ddxu[i], ddxv[i], ddyu[i], ddyv[i]});
    r[i] = sampleCompareLevel(t, s, {uv.x[i], uv.y[i], 0}, ref[i], lod);
  }
  return r;
}
// texture_depth_2d sampled with a non-filtering sampler: the depth value.
template <int N>
F32<N> textureSampleDepth(const TextureView& t, const Sampler& s, const Vec2<F32<N>>& uv) {
  return textureSample(t, s, uv).x;
}

// texture_2d_array / texture_depth_2d_array: textureLoad with an array index.
template <int N>
Vec4<F32<N>> textureLoad(const TextureView& t, const F32<N>& x, const F32<N>& y,
                         uint32_t arrayIndex, uint32_t level) {
  Vec4<F32<N>> r;
  loadLanes(t, arrayIndex, level, N, x.v, y.v, laneOut(r));
  return r;
}
// texture_depth_2d_array: comparison at level 0 of a layer.
template <int N>
F32<N> textureSampleCompareLevel(const TextureView& t, const Sampler& s, const Vec2<F32<N>>& uv,
                                 uint32_t arrayIndex, const F32<N>& ref) {
  F32<N> r;
  const uint32_t layer =
      std::min(arrayIndex, t.arrayLayerCount() - 1); // as textureSample clamps it
  for (int i = 0; i < N; ++i)
    r[i] = sampleCompareLevel(t, s, {uv.x[i], uv.y[i], layer}, ref[i], 0.0f);
  return r;
}
// texture_depth_cube: comparison at level 0 of the face the direction selects.
template <int N>
F32<N> textureSampleCompareLevel(const TextureView& t, const Sampler& s, const Vec3<F32<N>>& dir,
                                 const F32<N>& ref) {
  F32<N> r;
  for (int i = 0; i < N; ++i)
    r[i] = sampleCompareLevel(t, s, cubeCoord(dir.x[i], dir.y[i], dir.z[i]), ref[i], 0.0f);
  return r;
}

inline Vec2<float> textureDimensions(const TextureView& t, uint32_t level = 0) {
  return {float(t.width(level)), float(t.height(level))};
}
inline uint32_t textureNumLevels(const TextureView& t) { return t.mipLevelCount(); }

} // namespace tessera::wgsl
