// Output merge: stencil test, depth test, stencil ops, blending and write masks for one sample,
// as the WebGPU spec's "output merging" steps define them.
#pragma once
#include "core/commands.hpp"
#include "core/cpu_features.hpp"
#include "core/format.hpp"
#include "core/half.hpp"
#include "core/lanes.hpp"
#include "core/pipeline.hpp"

#include <array>
#include <cstring>

#include <cmath>
#if defined(__GNUC__) && !defined(__clang__) && defined(__x86_64__)
#include <immintrin.h>
#endif

namespace tessera::raster {

// "a op b" (fragment vs stored) for floats (a bool) or vectors of them (each lane all ones or
// zero): one switch for the scalar and the vector form, so they cannot disagree.
template <class T>
[[gnu::always_inline]] inline auto compareOp(CompareFunction f, const T& a, const T& b)
    -> decltype(a < b) {
  switch (f) {
  case CompareFunction::Never:
    return decltype(a < b){};
  case CompareFunction::Less:
    return a < b;
  case CompareFunction::Equal:
    return a == b;
  case CompareFunction::LessEqual:
    return a <= b;
  case CompareFunction::Greater:
    return a > b;
  case CompareFunction::NotEqual:
    return a != b;
  case CompareFunction::GreaterEqual:
    return a >= b;
  case CompareFunction::Always:
  case CompareFunction::Undefined:
    break;
  }
  return (a == a) | (a != a); // true (NaN included)
}
inline bool compare(CompareFunction f, float a, float b) { return compareOp(f, a, b); }

// compare for the lanes of two float vectors, as a mask (bit l: lane l passes), with the
// function's switch once for all of them.
template <class VF>
[[gnu::always_inline]] inline uint32_t compareMask(CompareFunction f, const VF& a, const VF& b) {
  const auto r = compareOp(f, a, b);
#if defined(__x86_64__) && defined(__GNUC__)
  if constexpr (sizeof(VF) == 16) { // four lanes: their sign bits by one movmskps (SSE)
    typedef float V4SF __attribute__((vector_size(16)));
    return uint32_t(__builtin_ia32_movmskps(reinterpret_cast<V4SF>(r)));
  }
#endif
  uint32_t m = 0;
  for (int l = 0; l < int(sizeof(VF) / sizeof(float)); ++l) m |= uint32_t(r[l] != 0) << l;
  return m;
}

inline bool compareU(CompareFunction f, uint32_t a, uint32_t b) {
  return compare(f, float(a), float(b)); // 8-bit values are exact in float
}

inline uint8_t stencilOp(StencilOperation op, uint8_t cur, uint8_t ref) {
  switch (op) {
  case StencilOperation::Keep:
    return cur;
  case StencilOperation::Zero:
    return 0;
  case StencilOperation::Replace:
    return ref;
  case StencilOperation::Invert:
    return uint8_t(~cur);
  case StencilOperation::IncrementClamp:
    return cur == 255 ? 255 : uint8_t(cur + 1);
  case StencilOperation::DecrementClamp:
    return cur == 0 ? 0 : uint8_t(cur - 1);
  case StencilOperation::IncrementWrap:
    return uint8_t(cur + 1);
  case StencilOperation::DecrementWrap:
    return uint8_t(cur - 1);
  }
  return cur;
}

// Blend factor for channel c (3 = alpha) per the spec's GPUBlendFactor table.
inline float blendFactor(BlendFactor f, const float* src, const float* dst, const float* k, int c) {
  switch (f) {
  case BlendFactor::Zero:
    return 0.0f;
  case BlendFactor::One:
    return 1.0f;
  case BlendFactor::Src:
    return src[c];
  case BlendFactor::OneMinusSrc:
    return 1.0f - src[c];
  case BlendFactor::SrcAlpha:
    return src[3];
  case BlendFactor::OneMinusSrcAlpha:
    return 1.0f - src[3];
  case BlendFactor::Dst:
    return dst[c];
  case BlendFactor::OneMinusDst:
    return 1.0f - dst[c];
  case BlendFactor::DstAlpha:
    return dst[3];
  case BlendFactor::OneMinusDstAlpha:
    return 1.0f - dst[3];
  case BlendFactor::SrcAlphaSaturated:
    return c == 3 ? 1.0f : minNum(src[3], 1.0f - dst[3]);
  case BlendFactor::Constant:
    return k[c];
  case BlendFactor::OneMinusConstant:
    return 1.0f - k[c];
  }
  return 0.0f;
}

inline float blendOp(BlendOperation op, float s, float fs, float d, float fd) {
  switch (op) {
  case BlendOperation::Add:
    return s * fs + d * fd;
  case BlendOperation::Subtract:
    return s * fs - d * fd;
  case BlendOperation::ReverseSubtract:
    return d * fd - s * fs;
  case BlendOperation::Min:
    return minNum(s, d); // min/max ignore the factors
  case BlendOperation::Max:
    return maxNum(s, d);
  }
  return s;
}

// Blends src onto dst in place (linear values). For unorm targets the source and constant are
// clamped to [0, 1] first, as Vulkan requires for fixed-point attachments.
inline void blend(const BlendState& b, bool unorm, const float* srcIn, float* dst,
                  const float* kIn) {
  float src[4], k[4];
  for (int c = 0; c < 4; ++c) {
    src[c] = unorm ? minNum(maxNum(srcIn[c], 0.0f), 1.0f) : srcIn[c];
    k[c] = unorm ? minNum(maxNum(kIn[c], 0.0f), 1.0f) : kIn[c];
  }
  float out[4];
  for (int c = 0; c < 4; ++c) {
    const BlendComponent& comp = c < 3 ? b.color : b.alpha;
    out[c] = blendOp(comp.operation, src[c], blendFactor(comp.srcFactor, src, dst, k, c), dst[c],
                     blendFactor(comp.dstFactor, src, dst, k, c));
  }
  for (int c = 0; c < 4; ++c) dst[c] = out[c];
}

// The attachment formats the standard passes use, encoded and decoded inline with the same
// arithmetic as encodeTexel / decodeTexel (which handle every other format).
inline void storeTexel(TextureFormat f, const float* v, std::byte* dst) {
  switch (f) {
  case TextureFormat::R8Unorm:
    dst[0] = std::byte(floatToUnorm(v[0], 8));
    return;
  case TextureFormat::RGBA8Unorm:
    for (int c = 0; c < 4; ++c) dst[c] = std::byte(floatToUnorm(v[c], 8));
    return;
  case TextureFormat::RGBA8UnormSrgb:
    for (int c = 0; c < 3; ++c) dst[c] = std::byte(linearToSrgb8(v[c]));
    dst[3] = std::byte(floatToUnorm(v[3], 8));
    return;
  case TextureFormat::RGBA16Float: {
    uint16_t h[4] = {floatToHalf(v[0]), floatToHalf(v[1]), floatToHalf(v[2]), floatToHalf(v[3])};
    std::memcpy(dst, h, 8);
    return;
  }
  case TextureFormat::R32Float:
  case TextureFormat::Depth32Float:
    std::memcpy(dst, v, 4);
    return;
  case TextureFormat::RGBA32Float:
    std::memcpy(dst, v, 16);
    return;
  default:
    encodeTexel(f, v, dst);
  }
}
#if defined(__GNUC__) && !defined(__clang__) && defined(__x86_64__)
// floatToHalf of 16 floats by vcvtps2ph: both round to nearest even (normal, subnormal and
// overflow to Inf alike); the instruction keeps a NaN's payload bits, so NaNs are then made the
// one quiet NaN floatToHalf gives. Only called where kCpuIsV4 holds; inlined into the
// x86-64-v4 clones of the tile kernel. tests/raster/output_merge_test.cpp checks it against
// floatToHalf.
[[gnu::target("avx512f,avx512bw,avx512vl")]] inline __m256i floatsToHalves16(const float* in) {
  const __m512 v = _mm512_loadu_ps(in);
  const __m256i h = _mm512_cvtps_ph(v, _MM_FROUND_TO_NEAREST_INT);
  const __m256i nan = _mm256_or_si256(
      _mm512_cvtepi32_epi16(_mm512_and_si512(_mm512_srli_epi32(_mm512_castps_si512(v), 16),
                                             _mm512_set1_epi32(0x8000))),
      _mm256_set1_epi16(0x7e00));
  return _mm256_mask_blend_epi16(_mm512_cmp_ps_mask(v, v, _CMP_UNORD_Q), h, nan);
}
// The 16 packed rgba16float texels of encodeLanes: each channel's halves (floatsToHalves16),
// then texel l's four words put together by two word permutes over the four channels (as
// rgba8x16 does for rgba8; packed lane by lane, GCC spent about 60 instructions per batch on it).
// Only called where kCpuIsV4 holds.
[[gnu::target("avx512f,avx512bw,avx512vl")]] inline void rgba16fx16(const F32<16>* color,
                                                                    std::byte* out) {
  // Word j of a permute's result is channel j % 4 of texel j / 4 (+ 8 for the second): from
  // a = channels 0 | 1 (indices 0-31) or b = channels 2 | 3 (32-63).
  alignas(64) static constexpr auto kTexelWords = [] {
    std::array<std::array<uint16_t, 32>, 2> ix{};
    for (int half = 0; half < 2; ++half)
      for (int j = 0; j < 32; ++j) ix[half][j] = uint16_t(16 * (j % 4) + 8 * half + j / 4);
    return ix;
  }();
  const __m512i a = _mm512_inserti64x4(_mm512_castsi256_si512(floatsToHalves16(color[0].v)),
                                       floatsToHalves16(color[1].v), 1);
  const __m512i b = _mm512_inserti64x4(_mm512_castsi256_si512(floatsToHalves16(color[2].v)),
                                       floatsToHalves16(color[3].v), 1);
  _mm512_storeu_si512(out,
                      _mm512_permutex2var_epi16(a, _mm512_load_si512(kTexelWords[0].data()), b));
  _mm512_storeu_si512(out + 64,
                      _mm512_permutex2var_epi16(a, _mm512_load_si512(kTexelWords[1].data()), b));
}
// linearToSrgb8 of 16 floats: the bucket and the threshold are gathered (a 4-byte gather from
// the byte table, kept to its first byte), then the same compares and selects.
[[gnu::target("avx512f,avx512bw,avx512vl")]] inline __m512i
linearsToSrgb8x16(__m512 l, const float* thresholds, const uint8_t* buckets) {
  const __m512 one = _mm512_set1_ps(1.0f);
  const __m512i one32 = _mm512_set1_epi32(1), top = _mm512_set1_epi32(255);
  // Ordered compares: false for NaN, as in linearToSrgb8.
  const __mmask16 inside = _mm512_cmp_ps_mask(l, _mm512_setzero_ps(), _CMP_GT_OQ) &
                           _mm512_cmp_ps_mask(l, one, _CMP_LT_OQ);
  const __m512i bucket = _mm512_maskz_srli_epi32(inside, _mm512_castps_si512(l), 16); // 0 outside
  const __m512i k = _mm512_and_si512(_mm512_i32gather_epi32(bucket, buckets, 1), top);
  const __mmask16 belowTop = _mm512_cmplt_epu32_mask(k, top);
  const __m512 next =
      _mm512_i32gather_ps(_mm512_min_epu32(_mm512_add_epi32(k, one32), top), thresholds, 4);
  const __m512i code =
      _mm512_mask_add_epi32(k, belowTop & _mm512_cmp_ps_mask(next, l, _CMP_LE_OQ), k, one32);
  const __m512i outside = _mm512_maskz_mov_epi32(_mm512_cmp_ps_mask(l, one, _CMP_GE_OQ), top);
  return _mm512_mask_blend_epi32(inside, outside, code);
}
// floatToUnorm(v, 8) of 16 floats in integer arithmetic, exactly: after the clamp (maxps gives
// its second operand, 0, for NaN), c = m 2^(e - 150) with m the significand and its implicit
// bit, so c 255 = (256 m - m) 2^-s for s = 150 - e (>= 23), an integer below 2^32 scaled.
// Rounding half up, floor(x 2^-s + 1/2), is ((x >> (s - 1)) + 1) >> 1; shifts of 32 or more give
// 0, which is right there (c < 2^-9: c 255 < 1/2). c = 0 and subnormals shift out to 0 too. The
// double product it replaces converted 8 lanes at a time and was a tenth of the full-screen
// kernel's time.
[[gnu::target("avx512f")]] inline __m512i floatsToUnorm8x16(__m512 v) {
  const __m512 c = _mm512_min_ps(_mm512_max_ps(v, _mm512_setzero_ps()), _mm512_set1_ps(1.0f));
  const __m512i bits = _mm512_castps_si512(c), one = _mm512_set1_epi32(1);
  const __m512i m = _mm512_or_si512(_mm512_and_si512(bits, _mm512_set1_epi32(0x7fffff)),
                                    _mm512_set1_epi32(0x800000));
  const __m512i shift =
      _mm512_sub_epi32(_mm512_set1_epi32(150 - 1), _mm512_srli_epi32(bits, 23)); // s - 1
  const __m512i x = _mm512_sub_epi32(_mm512_slli_epi32(m, 8), m);
  return _mm512_srli_epi32(_mm512_add_epi32(_mm512_srlv_epi32(x, shift), one), 1);
}
// The 16 r8unorm texels of encodeLanes (the same conversion, narrowed to bytes). Only called
// where kCpuIsV4 holds.
[[gnu::target("avx512f")]] inline void r8x16(const F32<16>& red, std::byte* out) {
  _mm_storeu_si128(reinterpret_cast<__m128i*>(out),
                   _mm512_cvtepi32_epi8(floatsToUnorm8x16(_mm512_loadu_ps(red.v))));
}
// The 16 packed rgba8unorm(-srgb) texels of encodeLanes, built in registers and stored once.
// Only called where kCpuIsV4 holds; tests/raster/output_merge_test.cpp checks both formats
// against floatToUnorm and linearToSrgb8 lane by lane.
[[gnu::target("avx512f,avx512bw,avx512vl")]] inline void rgba8x16(const F32<16>* color, bool srgb,
                                                                  std::byte* out) {
  const float* thresholds = srgb ? srgb8EncodeThresholds() : nullptr;
  const uint8_t* buckets = srgb ? srgb8EncodeBuckets() : nullptr;
  __m512i word = _mm512_slli_epi32(floatsToUnorm8x16(_mm512_loadu_ps(color[3].v)), 24);
  for (int c = 0; c < 3; ++c) {
    const __m512 v = _mm512_loadu_ps(color[c].v);
    const __m512i code = srgb ? linearsToSrgb8x16(v, thresholds, buckets) : floatsToUnorm8x16(v);
    word = _mm512_or_si512(word, _mm512_slli_epi32(code, 8 * c));
  }
  _mm512_storeu_si512(out, word); // little-endian: byte c is channel c
}
#endif

// N lanes of one fragment output encoded into N consecutive texels (the bytes storeTexel writes
// per lane). The formats the standard passes write are loops across lanes: each channel is
// encoded for every lane, then the channels are packed into each lane's texel.
template <int N>
[[gnu::always_inline]] inline void encodeLanes(TextureFormat f, const F32<N>* color,
                                               std::byte* out) {
  switch (f) {
  case TextureFormat::RGBA8Unorm:
  case TextureFormat::RGBA8UnormSrgb: {
    const bool srgb = f == TextureFormat::RGBA8UnormSrgb;
#if defined(__GNUC__) && !defined(__clang__) && defined(__x86_64__)
    if constexpr (N == 16)
      if (kCpuIsV4) { // GCC left the sRGB loop scalar and the unorm one 8 lanes wide, via memory
        rgba8x16(color, srgb, out);
        return;
      }
#endif
    uint32_t ch[4][N];
    for (int c = srgb ? 3 : 0; c < 4; ++c)
      for (int l = 0; l < N; ++l) ch[c][l] = floatToUnorm(color[c][l], 8);
    if (srgb) {
      const float* thresholds = srgb8EncodeThresholds();
      const uint8_t* buckets = srgb8EncodeBuckets();
      for (int c = 0; c < 3; ++c)
        for (int l = 0; l < N; ++l) ch[c][l] = linearToSrgb8(color[c][l], thresholds, buckets);
    }
    uint32_t word[N];
    for (int l = 0; l < N; ++l)
      word[l] = ch[0][l] | ch[1][l] << 8 | ch[2][l] << 16 | ch[3][l] << 24;
    std::memcpy(out, word, sizeof word); // little-endian: byte c is channel c
    return;
  }
  case TextureFormat::RGBA16Float: {
#if defined(__GNUC__) && !defined(__clang__) && defined(__x86_64__)
    if constexpr (N == 16)
      if (kCpuIsV4) { // the hardware conversion, 16 lanes per instruction
        rgba16fx16(color, out);
        return;
      }
#endif
    uint16_t h[4][N];
    for (int c = 0; c < 4; ++c)
      for (int l = 0; l < N; ++l) h[c][l] = floatToHalf(color[c][l]);
    uint64_t word[N];
    for (int l = 0; l < N; ++l)
      word[l] = uint64_t(h[0][l]) | uint64_t(h[1][l]) << 16 | uint64_t(h[2][l]) << 32 |
                uint64_t(h[3][l]) << 48;
    std::memcpy(out, word, sizeof word);
    return;
  }
  case TextureFormat::R8Unorm: { // SSAO and its blur
#if defined(__GNUC__) && !defined(__clang__) && defined(__x86_64__)
    if constexpr (N == 16)
      if (kCpuIsV4) {
        r8x16(color[0], out);
        return;
      }
#endif
    uint8_t bytes[N];
    for (int l = 0; l < N; ++l) bytes[l] = uint8_t(floatToUnorm(color[0][l], 8));
    std::memcpy(out, bytes, sizeof bytes);
    return;
  }
  case TextureFormat::R32Float:
    std::memcpy(out, color[0].v, sizeof color[0].v);
    return;
  default: {
    const size_t texelBytes = formatInfo(f).bytesPerTexel;
    for (int l = 0; l < N; ++l) {
      const float v[4] = {color[0][l], color[1][l], color[2][l], color[3][l]};
      storeTexel(f, v, out + size_t(l) * texelBytes);
    }
  }
  }
}

inline void loadTexel(TextureFormat f, const std::byte* src, float* v) {
  switch (f) {
  case TextureFormat::RGBA16Float: {
    uint16_t h[4];
    std::memcpy(h, src, 8);
    for (int c = 0; c < 4; ++c) v[c] = halfToFloat(h[c]);
    return;
  }
  case TextureFormat::R32Float:
  case TextureFormat::Depth32Float:
    std::memcpy(v, src, 4), v[1] = v[2] = 0.0f, v[3] = 1.0f;
    return;
  default:
    decodeTexel(f, src, v);
  }
}

} // namespace tessera::raster
