#include "shading/texture_builtins.hpp"
#include "shading/texel_decode.hpp"

#include "core/cpu_features.hpp"
#include "core/format.hpp"

#include "core/half.hpp"
#include <algorithm>
#include <array>
#include <bit>
#include <cmath>
#include <cstring>
#include <limits>
#if defined(__GNUC__) && !defined(__clang__)
#include <immintrin.h>
#endif

namespace tessera::wgsl {

namespace {

// Coordinates that are NaN or infinite have no texel; the spec leaves the result undefined, and
// Tessera maps them to 0 so output stays finite and deterministic.
float finiteOr0(float v) { return std::fabs(v) <= std::numeric_limits<float>::max() ? v : 0.0f; }

// K lanes of src, of which the first n are real: src itself when n == K, else a copy in pad with
// lane 0 repeated, so every lane's arithmetic in a fixed-count loop stays defined.
template <int K>
const float* padLanes(const float* src, int n, float* pad) {
  if (n >= K) return src;
  for (int l = 0; l < K; ++l) pad[l] = src[l < n ? l : 0];
  return pad;
}

// Whether 64 bytes are all zero: an or-reduction of one vector.
using Bytes64 = VectorOf<uint64_t, 8>::type;
inline bool allZero(Bytes64 d) {
  d |= __builtin_shufflevector(d, d, 4, 5, 6, 7, 0, 1, 2, 3);
  d |= __builtin_shufflevector(d, d, 2, 3, 0, 1, 6, 7, 4, 5);
  d |= __builtin_shufflevector(d, d, 1, 0, 3, 2, 5, 4, 7, 6);
  return d[0] == 0;
}
// Whether two runs of 16 four-byte lanes hold the same bits (a NaN matches itself, -0 does not
// match +0, as memcmp compares): one xor and an or-reduction, where a memcmp call was part of
// every batch's texture lookup.
inline bool sameBits16(const void* a, const void* b) {
  Bytes64 x, y;
  std::memcpy(&x, a, sizeof x), std::memcpy(&y, b, sizeof y);
  return allZero(x ^ y);
}
// Whether 16 level keys are all key[0].
inline bool oneKey16(const uint32_t* key) {
  using Keys = VectorOf<uint32_t, 16>::type;
  Keys k;
  std::memcpy(&k, key, sizeof k);
  return allZero(Bytes64(k ^ (Keys{} + key[0])));
}

// Texel indices are int64: u = 1e6 with repeat on a 4096-texel texture is 4e9, past int32.
int64_t wrapIndex(int64_t i, int64_t size, AddressMode mode) {
  switch (mode) {
  case AddressMode::Repeat: {
    int64_t m = i % size;
    return m < 0 ? m + size : m;
  }
  case AddressMode::MirrorRepeat: {
    int64_t period = 2 * size;
    int64_t m = i % period;
    if (m < 0) m += period;
    return m < size ? m : period - 1 - m;
  }
  case AddressMode::ClampToEdge:
    return std::clamp<int64_t>(i, 0, size - 1);
  }
  return 0;
}

// Converts a normalized coordinate to a texel-space float without overflowing int64 later.
// Written without branches (a non-finite coordinate is 0, the product is clamped so it converts
// to int64) so the lane loops that call it vectorize.
inline double texelSpace(float u, int64_t size) {
  const double x = double(finiteOr0(u)) * double(size);
  return x < -4.0e15 ? -4.0e15 : (x > 4.0e15 ? 4.0e15 : x);
}

// A bilinear footprint's texel-space coordinate x = u size - 0.5 as the filter splits it into
// its first tap floor(x) and weight x - floor(x): rounded to the nearest multiple of 1/256 (8
// sub-texel bits, ties up; see RasterOptions::exactTexelWeights), or left as is where exact.
// The rounding is exact in double for |x| < 2^44 (x 256 + 0.5 then fits 53 bits); beyond that,
// where texelSpace's clamp may also act, it rounds but stays finite. Written as a select so the
// lane loops vectorize.
inline double subtexel(double x, bool exact) {
  const double q = std::floor(x * 256.0 + 0.5) * (1.0 / 256.0);
  return exact ? x : q;
}

// One axis of a scalar bilinear footprint: the first tap floor(x) (before the address mode) and
// its neighbour's weight, for x = u size - 0.5 after subtexel. The lane loops of filterLanes
// compute the same values across lanes.
struct BilinearAxis {
  int64_t i0;
  float a;
};
inline BilinearAxis bilinearAxis(float u, int64_t size, bool exact) {
  const double x = subtexel(texelSpace(u, size) - 0.5, exact), f = std::floor(x);
  return {int64_t(f), float(x - f)};
}

// The 8-byte texel word at a linear index (rgba16float decodes read one per lane).
inline uint64_t word64(const std::byte* base, int64_t index) {
  uint64_t w;
  std::memcpy(&w, base + size_t(index) * 8, 8);
  return w;
}

vec4f lerp4(const vec4f& a, const vec4f& b, float t) {
  return {a.x + (b.x - a.x) * t, a.y + (b.y - a.y) * t, a.z + (b.z - a.z) * t,
          a.w + (b.w - a.w) * t};
}

#if defined(__GNUC__) && !defined(__clang__)
// A 256-entry float table looked up for 16 lanes in registers: 8 two-register permutes (32
// entries each, chosen by the index's low 5 bits; vpermt2ps on AVX-512), then a tree of selects
// on bits 5, 6 and 7. Only worth it where the permute is one instruction, so its callers take it
// only on CPUs with AVX-512 (x86-64-v4), where the v4 clone runs; Clang has no variable
// __builtin_shuffle and keeps the table loads. Same values as table[idx], bit for bit.
using Floats16 = VectorOf<float, 16>::type;
using Ints16 = VectorOf<int32_t, 16>::type;
[[gnu::always_inline]] inline void lookup256(const float* table, const Ints16& idx, float* out) {
  Floats16 part[8];
  const Ints16 low = idx & 31;
  for (int k = 0; k < 8; ++k) {
    Floats16 a, b;
    std::memcpy(&a, table + 32 * k, 64), std::memcpy(&b, table + 32 * k + 16, 64);
    part[k] = __builtin_shuffle(a, b, low);
  }
  const Ints16 b5 = (idx & 32) != 0, b6 = (idx & 64) != 0, b7 = (idx & 128) != 0;
  const Floats16 s0 = b5 ? part[1] : part[0], s1 = b5 ? part[3] : part[2];
  const Floats16 s2 = b5 ? part[5] : part[4], s3 = b5 ? part[7] : part[6];
  const Floats16 u0 = b6 ? s1 : s0, u1 = b6 ? s3 : s2;
  const Floats16 r = b7 ? u1 : u0;
  std::memcpy(out, &r, 64);
}
// 16 rgba16float texels, texels 0-7 in lo and 8-15 in hi (one per qword), as floats
// o[channel][lane] by vcvtph2ps (exact, NaNs quieted as halfToFloat quiets them): word j of
// each permute (vpermt2w) is channel c (j < 16) or c + 1 (j >= 16) of texel j % 16, two channels
// per permute. Only called where kCpuIsV4 holds.
[[gnu::target("avx512f,avx512bw"), gnu::always_inline]] inline void
halvesToFloats16(__m512i lo, __m512i hi, float (*o)[16]) {
  alignas(64) static constexpr auto kChannelPairs = [] {
    std::array<std::array<uint16_t, 32>, 2> ix{};
    for (int p = 0; p < 2; ++p)
      for (int j = 0; j < 32; ++j) ix[p][j] = uint16_t(4 * (j % 16) + 2 * p + j / 16);
    return ix;
  }();
  const __m512i w0 = _mm512_permutex2var_epi16(lo, _mm512_load_si512(kChannelPairs[0].data()), hi);
  const __m512i w1 = _mm512_permutex2var_epi16(lo, _mm512_load_si512(kChannelPairs[1].data()), hi);
  _mm512_storeu_ps(o[0], _mm512_cvtph_ps(_mm512_castsi512_si256(w0)));
  _mm512_storeu_ps(o[1], _mm512_cvtph_ps(_mm512_extracti64x4_epi64(w0, 1)));
  _mm512_storeu_ps(o[2], _mm512_cvtph_ps(_mm512_castsi512_si256(w1)));
  _mm512_storeu_ps(o[3], _mm512_cvtph_ps(_mm512_extracti64x4_epi64(w1, 1)));
}
// 16 rgba16float texels (linear indices idx) decoded into o[channel][lane]: the words go from
// their loads into two vectors of 8, then halvesToFloats16. GCC's form of the per-channel split
// built each channel's 16 halves one element at a time (about 50 instructions per channel and
// tap; deferred lighting measured 22.2 ms that way, 20.7 ms with the vectors). Only called where
// kCpuIsV4 holds, inlined into the x86-64-v4 clones.
[[gnu::target("avx512f,avx512bw")]] inline void
rgba16fToFloats16(const std::byte* base, const int64_t* idx, float (*o)[16]) {
  const __m512i lo = _mm512_set_epi64(
      word64(base, idx[7]), word64(base, idx[6]), word64(base, idx[5]), word64(base, idx[4]),
      word64(base, idx[3]), word64(base, idx[2]), word64(base, idx[1]), word64(base, idx[0]));
  const __m512i hi = _mm512_set_epi64(
      word64(base, idx[15]), word64(base, idx[14]), word64(base, idx[13]), word64(base, idx[12]),
      word64(base, idx[11]), word64(base, idx[10]), word64(base, idx[9]), word64(base, idx[8]));
  halvesToFloats16(lo, hi, o);
}
// 16 pairs of adjacent 4-byte texels, pair l at linear index idx[l] (its first texel) and
// idx[l] + 1: the first texels' words into first, the second ones' into second (lane l each).
// The 8-byte words go from their loads into two vectors of 8; two permutes take the even and the
// odd halves. Only called where kCpuIsV4 holds.
template <class Index>
[[gnu::target("avx512f")]] inline void pairsToWords16(const std::byte* base, const Index* idx,
                                                      Ints16& first, Ints16& second) {
  const auto pair = [&](int l) {
    int64_t w;
    std::memcpy(&w, base + size_t(idx[l]) * 4, 8);
    return w;
  };
  const __m512i lo =
      _mm512_set_epi64(pair(7), pair(6), pair(5), pair(4), pair(3), pair(2), pair(1), pair(0));
  const __m512i hi = _mm512_set_epi64(pair(15), pair(14), pair(13), pair(12), pair(11), pair(10),
                                      pair(9), pair(8));
  const __m512i even = _mm512_set_epi32(30, 28, 26, 24, 22, 20, 18, 16, 14, 12, 10, 8, 6, 4, 2, 0);
  const __m512i a = _mm512_permutex2var_epi32(lo, even, hi);
  const __m512i b = _mm512_permutex2var_epi32(lo, _mm512_add_epi32(even, _mm512_set1_epi32(1)), hi);
  std::memcpy(&first, &a, 64), std::memcpy(&second, &b, 64);
}
// unorm8ToFloat of 16 bytes (each in the low 8 bits of its lane) without a division: the
// product with 1/255 is within an ulp, and one FMA step corrects it to the IEEE quotient
// (q + (v - 255 q) / 255, the residual exact by the FMA). The test of all 256 values in every
// channel (tests/shading/sampling_test.cpp) checks it against the quotient. Only called where
// kCpuIsV4 holds.
[[gnu::target("avx512f,fma")]] inline void unorm8ToFloats16(const Ints16& bytes, float* out) {
  __m512i b;
  std::memcpy(&b, &bytes, 64);
  const __m512 v = _mm512_cvtepi32_ps(b), r = _mm512_set1_ps(1.0f / 255.0f);
  const __m512 q = _mm512_mul_ps(v, r);
  _mm512_storeu_ps(out, _mm512_fmadd_ps(_mm512_fnmadd_ps(q, _mm512_set1_ps(255.0f), v), r, q));
}
// One axis of 16 bilinear footprints in float arithmetic: each lane's first tap floor(x) (in
// i0) and its weight float(x - floor(x)) (in a) for x = u size - 0.5, the values filterLanes
// computes in double, where x is exact. p = fl(u size) and its rounding error e (exact, by the
// FMA) split x into q + e with q = p - 0.5. For 0.5 <= p < 2^22, q is exact (no larger than p,
// and 0.5 a multiple of p's ulp) and so is r = q - floor(q) (Sterbenz), and r + e rounds once,
// to the float of x - floor(x), where it lies in [0, 1). An integer q with e < 0 (a texel centre
// one rounding below it, as full-screen uvs are) has floor(x) = q - 1 and weight fl(1 + e),
// again one rounding of the exact value. Any other lane (p below 0.5, where q - 0.5 can round,
// huge or non-finite, or r + e rounding onto 1) returns false: the caller then runs the double
// form. Only called where kCpuIsV4 holds.
[[gnu::target("avx512f,avx512dq,fma"), gnu::always_inline]] inline bool
tapAxis16(const float* u, float size, __m512i& i0, __m512& a) {
  const __m512 c = _mm512_loadu_ps(u), s = _mm512_set1_ps(size), zero = _mm512_setzero_ps();
  const __m512 p = _mm512_mul_ps(c, s), e = _mm512_fmsub_ps(c, s, p);
  const __m512 q = _mm512_sub_ps(p, _mm512_set1_ps(0.5f));
  const __m512 f = _mm512_roundscale_ps(q, _MM_FROUND_TO_NEG_INF | _MM_FROUND_NO_EXC);
  const __m512 r = _mm512_sub_ps(q, f), sum = _mm512_add_ps(r, e);
  // Below 2^22, p's ulp is at most 1/4, so 0.5 is a multiple of it.
  const __mmask16 plain = _mm512_cmp_ps_mask(p, _mm512_set1_ps(0.5f), _CMP_GE_OQ) &
                          _mm512_cmp_ps_mask(p, _mm512_set1_ps(4194304.0f), _CMP_LT_OQ);
  const __mmask16 inUnit = _mm512_cmp_ps_mask(sum, zero, _CMP_GE_OQ) &
                           _mm512_cmp_ps_mask(sum, _mm512_set1_ps(1.0f), _CMP_LT_OQ);
  const __mmask16 under =
      _mm512_cmp_ps_mask(sum, zero, _CMP_LT_OQ) & _mm512_cmp_ps_mask(r, zero, _CMP_EQ_OQ);
  if ((plain & (inUnit | under)) != 0xFFFF) return false;
  a = _mm512_mask_add_ps(sum, under, _mm512_set1_ps(1.0f), e);
  const __m512i fi = _mm512_cvttps_epi32(f);
  i0 = _mm512_mask_sub_epi32(fi, under, fi, _mm512_set1_epi32(1));
  return true;
}
// tapAxis16 at 8 sub-texel bits (subtexel): each lane's k = floor(256 x + 0.5) for
// x = u size - 0.5, worked out as u (256 size) - 127.5 in double, where every step is exact (the
// product has at most 24 + 24 significant bits, and it is below 2^30 here), so k is the value
// subtexel gives filterLanes times 256. First tap k >> 8 (floor(k / 256)) and weight (k & 255) /
// 256, both exact. zero: the lanes whose weight is 0. False where some |u size| >= 2^22 (k might
// then leave int32) or some u is not finite (texelSpace makes it 0): the caller then runs the
// loops. Only called where kCpuIsV4 holds.
[[gnu::target("avx512f,avx512dq"), gnu::always_inline]] inline bool
tapAxisQuantized16(const float* u, float size, __m512i& i0, __m512& a, __mmask16& zero) {
  const __m512 c = _mm512_loadu_ps(u);
  const __m512 p = _mm512_mul_ps(c, _mm512_set1_ps(size)); // the range test only
  const __m512 absP = _mm512_abs_ps(p);
  if (_mm512_cmp_ps_mask(absP, _mm512_set1_ps(4194304.0f), _CMP_LT_OQ) != 0xFFFF) return false;
  const __m512d scale = _mm512_set1_pd(double(size) * 256.0), off = _mm512_set1_pd(127.5);
  __m256i k8[2];
  for (int h = 0; h < 2; ++h) {
    const __m512d uh =
        _mm512_cvtps_pd(h ? _mm512_extractf32x8_ps(c, 1) : _mm512_castps512_ps256(c));
    const __m512d y = _mm512_sub_pd(_mm512_mul_pd(uh, scale), off);
    k8[h] = _mm512_cvtpd_epi32(_mm512_roundscale_pd(y, _MM_FROUND_TO_NEG_INF | _MM_FROUND_NO_EXC));
  }
  const __m512i k = _mm512_inserti64x4(_mm512_castsi256_si512(k8[0]), k8[1], 1);
  const __m512i frac = _mm512_and_si512(k, _mm512_set1_epi32(255));
  i0 = _mm512_srai_epi32(k, 8);
  a = _mm512_mul_ps(_mm512_cvtepi32_ps(frac), _mm512_set1_ps(1.0f / 256.0f));
  zero = _mm512_cmp_epi32_mask(frac, _mm512_setzero_si512(), _MM_CMPINT_EQ);
  return true;
}
// vpermt2b (AVX-512 VBMI): byte j of the result is byte idx[j] & 127 of the 128-byte table
// lo:hi. Written as inline assembly so that the functions using it can stay x86-64-v4 code and
// inline into the kernels' v4 clones (a function with the VBMI target cannot inline there, and
// the call spilled the caller's vector registers: PBR measured 1.5% slower through it). Executed
// only where kCpuHasVbmi holds.
[[gnu::target("avx512f,avx512bw"), gnu::always_inline]] inline __m512i
permuteBytes(__m512i lo, __m512i idx, __m512i hi) {
  __asm__("vpermt2b %[hi], %[idx], %[lo]" : [lo] "+v"(lo) : [idx] "v"(idx), [hi] "v"(hi));
  return lo;
}
// srgb8ToFloats16's permute index for channel c: output byte j is byte j & 3 of lane j / 4's
// float, so it takes byte (j & ~3) + c of plane j & 3. Bit 6 of the index picks the odd plane of
// a pair (j & 1); the blend on the mask `high` picks the pair (j & 2).
alignas(64) constexpr auto kSrgbReassembly = [] {
  std::array<std::array<uint8_t, 64>, 3> t{};
  for (int c = 0; c < 3; ++c)
    for (int j = 0; j < 64; ++j) t[c][j] = uint8_t((j & ~3) + c + ((j & 1) << 6));
  return t;
}();
// The sRGB decode of channels 0-2 of 16 rgba8 texels (texel l in lane l, byte c its channel c)
// by byte permutes, on CPUs with AVX-512 VBMI (kCpuHasVbmi). The table's floats are split into
// four byte planes (srgb8DecodeBytePlanes); each plane is looked up for all 64 bytes of the
// texels at once (two 128-entry permutes and a select on bit 7), and each channel's floats are
// then put together from the planes' bytes (two permutes and a select). About 40 instructions
// for the three channels, where lookup256 takes about 30 per channel. Same bits as the table.
[[gnu::target("avx512f,avx512bw")]] inline void
srgb8ToFloats16(const uint8_t (*planes)[256], const Ints16& texels, float (*o)[16]) {
  __m512i words;
  std::memcpy(&words, &texels, 64);
  const __mmask64 upper = _mm512_movepi8_mask(words); // bit 7: the plane's upper 128 entries
  __m512i plane[4];
  for (int b = 0; b < 4; ++b) {
    const __m512i* t = reinterpret_cast<const __m512i*>(planes[b]);
    const __m512i lo = permuteBytes(_mm512_load_si512(t), words, _mm512_load_si512(t + 1));
    const __m512i hi = permuteBytes(_mm512_load_si512(t + 2), words, _mm512_load_si512(t + 3));
    plane[b] = _mm512_mask_blend_epi8(upper, lo, hi);
  }
  // Each channel from the planes by kSrgbReassembly: two permutes and a select.
  const __mmask64 high = 0xCCCCCCCCCCCCCCCCull;
  for (int c = 0; c < 3; ++c) {
    const __m512i ix = _mm512_load_si512(kSrgbReassembly[c].data());
    const __m512i a = permuteBytes(plane[0], ix, plane[1]);
    const __m512i b = permuteBytes(plane[2], ix, plane[3]);
    _mm512_storeu_si512(o[c], _mm512_mask_blend_epi8(high, a, b));
  }
}
#endif

// The sRGB decode table, fetched once: each built-in call builds a Lookup, and a call per Lookup
// measured slower in full-screen passes (10.6 -> 11.3 ms). Lookup falls back to the call if a
// static initializer elsewhere samples before this one has run.
const float* const kSrgb8Decode = srgb8DecodeTable();
const uint8_t (*const kSrgb8Planes)[256] = srgb8DecodeBytePlanes();

// Mip levels a view can have: log2(16384) + 1 for the largest 2D size the device allows.
constexpr uint32_t kMaxViewLevels = 15;

// What one built-in call needs of its view and sampler, resolved once for all of the call's
// lanes: each level's base pointer and size, the format's decoder and (for sRGB) its table. Each
// tap is then an index and a decode (the same values as decodeTexel: unorm as the quotient
// v / 255, sRGB through its table, half by bits).
class Lookup {
public:
  // s: the sampler (null for textureLoad, which filters nothing).
  Lookup(const TextureView& t, const Sampler* s, uint32_t layer)
      : d_(s ? &s->descriptor() : nullptr), exactWeights_(s && s->exactTexelWeights()),
        levelCount_(std::min(t.mipLevelCount(), kMaxViewLevels)),
        texelBytes_(t.texture().texelBytes()), format_(t.format()),
        srgb8_(kSrgb8Decode ? kSrgb8Decode : srgb8DecodeTable()),
        srgbPlanes_(kSrgb8Planes ? kSrgb8Planes : srgb8DecodeBytePlanes()), view_(&t),
        layer_(layer) {}
  uint32_t levelCount() const { return levelCount_; }
  // Whether every LOD makes the same level choice: one level, and one filter for magnification
  // and minification (full-screen and post-processing passes), so the LOD need not be computed.
  bool choiceIgnoresLod() const { return levelCount_ == 1 && d_->magFilter == d_->minFilter; }
  // Prefetches the texel row data `bytes` past texel `index` of a level (into L1): where a tile's
  // later batches will read along the row, since the hardware prefetchers miss the short runs a
  // tile reads per row (a 64-pixel tile reads 256 bytes of a 1:1 rgba8 row). The address is
  // formed as an integer: it may point past the level, where a prefetch has no effect.
  void prefetchAhead(uint32_t level, int64_t index, size_t bytes) const {
    __builtin_prefetch(reinterpret_cast<const void*>(
        reinterpret_cast<uintptr_t>(levelRef(level).base) + size_t(index) * texelBytes_ + bytes));
  }
  int64_t width(uint32_t level) const { return levelRef(level).w; }
  int64_t height(uint32_t level) const { return levelRef(level).h; }

  vec4f texel(uint32_t level, int64_t x, int64_t y) const {
    const LevelRef& lv = levelRef(level);
    return decodeTexelInline(format_,
                             lv.base + (size_t(y) * size_t(lv.w) + size_t(x)) * texelBytes_);
  }

  // One level, one filter: nearest or bilinear.
  vec4f sampleOneLevel(SampleCoord c, uint32_t level, FilterMode filter) const {
    const int64_t w = width(level), h = height(level);
    if (filter == FilterMode::Nearest) {
      int64_t i = int64_t(std::floor(texelSpace(c.u, w)));
      int64_t j = int64_t(std::floor(texelSpace(c.v, h)));
      return texel(level, wrap(i, w, d_->addressModeU), wrap(j, h, d_->addressModeV));
    }
    const auto [i0, ax] = bilinearAxis(c.u, w, exactWeights_);
    const auto [j0, ay] = bilinearAxis(c.v, h, exactWeights_);
    int64_t x0 = wrap(i0, w, d_->addressModeU), x1 = wrap(i0 + 1, w, d_->addressModeU);
    int64_t y0 = wrap(j0, h, d_->addressModeV), y1 = wrap(j0 + 1, h, d_->addressModeV);
    vec4f t00 = texel(level, x0, y0), t10 = texel(level, x1, y0);
    vec4f t01 = texel(level, x0, y1), t11 = texel(level, x1, y1);
    return lerp4(lerp4(t00, t10, ax), lerp4(t01, t11, ax), ay);
  }

  // What a LOD (already biased and clamped) selects: the filter, the level or two levels and
  // the blend between them. Lanes whose LODs select the same filter and levels are filtered
  // together, each with its own blend weight.
  struct LevelChoice {
    FilterMode filter;
    uint32_t l0, l1; // l1 == l0: one level
    float f;         // weight of l1
    bool operator==(const LevelChoice&) const = default;
  };
  LevelChoice chooseLevels(float lod) const {
    uint32_t key;
    float f;
    chooseLevelsLanes<1>(&lod, &key, &f);
    return choiceOf(key, f);
  }
  // chooseLevels for K lanes, across lanes: each lane's filter and levels packed in one key
  // (lanes with equal keys filter together) and its weight of the second level.
  template <int K>
  void chooseLevelsLanes(const float* lod, uint32_t* key, float* f) const {
    const uint32_t last = levelCount_ - 1;
    const float lastF = float(last);
    const uint32_t mag = uint32_t(d_->magFilter), min = uint32_t(d_->minFilter);
    if (d_->mipmapFilter == MipmapFilterMode::Nearest || levelCount_ == 1) {
      for (int l = 0; l < K; ++l) {
        // LOD <= 0 magnifies (magFilter), otherwise minifies (minFilter).
        const uint32_t filter = lod[l] <= 0.0f ? mag : min;
        const float lodc = lod[l] < 0.0f ? 0.0f : (lod[l] > lastF ? lastF : lod[l]);
        // Vulkan's nearest mip rule: level = ceil(lod + 0.5) - 1 for lod > 0.5, else 0.
        const uint32_t up = uint32_t(int32_t(std::ceil(lodc + 0.5f))) - 1u;
        const uint32_t level = std::min(lodc <= 0.5f ? 0u : up, last);
        key[l] = level | level << 8 | filter << 16, f[l] = 0.0f;
      }
      return;
    }
    for (int l = 0; l < K; ++l) {
      const uint32_t filter = lod[l] <= 0.0f ? mag : min;
      const float lodc = lod[l] < 0.0f ? 0.0f : (lod[l] > lastF ? lastF : lod[l]);
      const uint32_t l0 = uint32_t(int32_t(std::floor(lodc)));
      const uint32_t l1 = std::min(l0 + 1, last);
      const float w = lodc - float(l0);
      const bool one = w == 0.0f || l1 == l0;
      key[l] = l0 | (one ? l0 : l1) << 8 | filter << 16, f[l] = one ? 0.0f : w;
    }
  }
  static LevelChoice choiceOf(uint32_t key, float f) {
    return {FilterMode(key >> 16), key & 255u, (key >> 8) & 255u, f};
  }

  // Mip selection and filtering at a given LOD (already biased and clamped).
  vec4f sampleAtLod(SampleCoord c, float lod) const {
    const LevelChoice ch = chooseLevels(lod);
    const vec4f a = sampleOneLevel(c, ch.l0, ch.filter);
    if (ch.l1 == ch.l0) return a;
    return lerp4(a, sampleOneLevel(c, ch.l1, ch.filter), ch.f);
  }

  // The lane forms of sampleOneLevel / sampleAtLod: the same arithmetic, as loops across lanes
  // (coordinates, then each tap's index, then its decode), so they vectorize. n <= kMaxLanes.
  static constexpr int kMaxLanes = 16; // the SIMD path's lane count
  using LaneBlock = float[4][kMaxLanes];

  // The lane loops below run over K lanes, K = 4 (one quad: implicit derivatives differ per
  // quad, so that is the usual run) or 16 (whole batches with one footprint, as in full-screen
  // passes); a fixed trip count is what lets them vectorize. Runs shorter than K repeat lane 0.
  template <int K>
  static void texelSpaceLanes(int n, const float* u, int64_t size, double offset, double* x) {
    float pad[K];
    const float* p = padLanes<K>(u, n, pad);
    for (int l = 0; l < K; ++l) x[l] = texelSpace(p[l], size) - offset;
  }

  template <int K>
  void filterLanes(uint32_t level, FilterMode filter, int n, const float* u, const float* v,
                   LaneBlock& o) const {
    const int64_t w = width(level), h = height(level);
    double x[K], y[K];
    int64_t idx[4][K];
    if (filter == FilterMode::Nearest) {
      texelSpaceLanes<K>(n, u, w, 0.0, x), texelSpaceLanes<K>(n, v, h, 0.0, y);
      int64_t i[K], j[K];
      for (int l = 0; l < K; ++l)
        i[l] = int64_t(std::floor(x[l])), j[l] = int64_t(std::floor(y[l]));
      wrapLanes<K>(i, w, d_->addressModeU), wrapLanes<K>(j, h, d_->addressModeV);
      for (int l = 0; l < K; ++l) idx[0][l] = j[l] * w + i[l];
      decodeLanes<K>(level, idx[0], o);
      return;
    }
#if defined(__GNUC__) && !defined(__clang__)
    if constexpr (K == 16)
      if (kCpuIsV4 && n == K &&
          (format_ == TextureFormat::RGBA16Float ? bilinear16<true>(level, u, v, o)
                                                 : bilinear16<false>(level, u, v, o)))
        return;
#endif
    texelSpaceLanes<K>(n, u, w, 0.5, x), texelSpaceLanes<K>(n, v, h, 0.5, y);
    for (int l = 0; l < K; ++l)
      x[l] = subtexel(x[l], exactWeights_), y[l] = subtexel(y[l], exactWeights_);
    float ax[K], ay[K];
    int64_t x0[K], x1[K], y0[K], y1[K];
    for (int l = 0; l < K; ++l) {
      const double fx = std::floor(x[l]), fy = std::floor(y[l]);
      ax[l] = float(x[l] - fx), ay[l] = float(y[l] - fy);
      x0[l] = int64_t(fx), y0[l] = int64_t(fy);
      x1[l] = x0[l] + 1, y1[l] = y0[l] + 1;
    }
    wrapLanes<K>(x0, w, d_->addressModeU), wrapLanes<K>(x1, w, d_->addressModeU);
    wrapLanes<K>(y0, h, d_->addressModeV), wrapLanes<K>(y1, h, d_->addressModeV);
    for (int l = 0; l < K; ++l) {
      idx[0][l] = y0[l] * w + x0[l], idx[1][l] = y0[l] * w + x1[l];
      idx[2][l] = y1[l] * w + x0[l], idx[3][l] = y1[l] * w + x1[l];
    }
    LaneBlock t[4];
    if (!decodePairs<K>(level, idx[0], idx[2], x0, x1, t))
      for (int k = 0; k < 4; ++k) decodeLanes<K>(level, idx[k], t[k]);
    lerpTaps<K>(t, ax, ay, o);
  }

  // The bilinear blend of four taps (x0y0, x1y0, x0y1, x1y1) by each lane's weights.
  template <int K>
  static void lerpTaps(const LaneBlock* t, const float* ax, const float* ay, LaneBlock& o) {
    for (int c = 0; c < 4; ++c)
      for (int l = 0; l < K; ++l) {
        const float top = t[0][c][l] + (t[1][c][l] - t[0][c][l]) * ax[l];
        const float bottom = t[2][c][l] + (t[3][c][l] - t[2][c][l]) * ax[l];
        o[c][l] = top + (bottom - top) * ay[l];
      }
  }

  // A bilinear footprint's four taps (t: x0y0, x1y0, x0y1, x1y1) of 16 rgba8 lanes whose x1 is
  // x0 + 1 on every lane (nearly always: not at a clamped right edge or a repeat seam): each
  // row's two taps are one 8-byte load, split into the two texels' words by two permutes, half
  // the loads of one 4-byte load per tap. False, having decoded nothing, where that does not
  // hold (other formats, lane counts or CPUs). row0 / row1: each lane's index of x0 in row y0 /
  // y1. The words decode as decodeLanes decodes them: the same values.
  template <int K>
  bool decodePairs(uint32_t level, const int64_t* row0, const int64_t* row1, const int64_t* x0,
                   const int64_t* x1, LaneBlock* t) const {
#if defined(__GNUC__) && !defined(__clang__)
    if constexpr (K == 16) {
      if (!kCpuIsV4 ||
          (format_ != TextureFormat::RGBA8Unorm && format_ != TextureFormat::RGBA8UnormSrgb))
        return false;
      bool adjacent = true;
      for (int l = 0; l < K; ++l) adjacent &= x1[l] == x0[l] + 1;
      if (!adjacent) return false;
      pairTaps16(levelRef(level).base, row0, row1, t);
      return true;
    }
#endif
    (void)level, (void)row0, (void)row1, (void)x0, (void)x1, (void)t;
    return false;
  }

  // Texels at linear indices of one level (K lanes), decoded into o: the same values as
  // decodeTexelInline. Unorm channels convert across lanes (unorm8ToFloat, the decode table's
  // values without a lookup; on x86-64-v4 CPUs, 16 lanes as the FMA-corrected product). sRGB
  // channels and halves of 16 lanes use the register table and the hardware conversion on
  // x86-64-v4 CPUs (kCpuIsV4); otherwise sRGB goes through its table lane by lane (the
  // vectorizer's emulated gathers were slower than plain loads here).
  template <int K>
  void decodeLanes(uint32_t level, const int64_t* idx, LaneBlock& o) const {
    const std::byte* base = levelRef(level).base;
    switch (format_) {
    case TextureFormat::RGBA8Unorm:
    case TextureFormat::RGBA8UnormSrgb: {
      const bool srgb = format_ == TextureFormat::RGBA8UnormSrgb;
#if defined(__GNUC__) && !defined(__clang__)
      if constexpr (K == 16)
        if (kCpuIsV4) {
          // Plain loads: AVX-512 gathers measured slower here (fullscreen 15.7 -> 19.8 ms). The
          // loads are repeated in each branch on purpose: hoisted above it, full-screen measured
          // 10.5 -> 11.4 ms (GCC then spilled the words instead of building the vector directly).
          uint32_t loaded[K];
          for (int l = 0; l < K; ++l) std::memcpy(&loaded[l], base + size_t(idx[l]) * 4, 4);
          Ints16 words;
          std::memcpy(&words, loaded, 64);
          rgba8ToFloats16(words, o);
          return;
        }
#endif
      uint32_t word[K];
      for (int l = 0; l < K; ++l) std::memcpy(&word[l], base + size_t(idx[l]) * 4, 4);
      for (int c = srgb ? 3 : 0; c < 4; ++c)
        for (int l = 0; l < K; ++l) o[c][l] = unorm8ToFloat((word[l] >> (8 * c)) & 0xffu);
      if (!srgb) return;
      for (int l = 0; l < K; ++l) {
        const std::byte* p = base + size_t(idx[l]) * 4;
        for (int c = 0; c < 3; ++c) o[c][l] = srgb8_[uint8_t(p[c])];
      }
      return;
    }
    case TextureFormat::RGBA16Float: {
#if defined(__GNUC__) && !defined(__clang__)
      if constexpr (K == 16)
        if (kCpuIsV4) { // x86-64-v4: the hardware conversion, 16 lanes per instruction
          rgba16fToFloats16(base, idx, o);
          return;
        }
#endif
      uint64_t word[K];
      for (int l = 0; l < K; ++l) word[l] = word64(base, idx[l]);
      for (int c = 0; c < 4; ++c)
        for (int l = 0; l < K; ++l) o[c][l] = halfToFloat(uint16_t(word[l] >> (16 * c)));
      return;
    }
    case TextureFormat::R8Unorm: {
      bool done = false;
#if defined(__GNUC__) && !defined(__clang__)
      if constexpr (K == 16)
        if (kCpuIsV4) {
          Ints16 bytes;
          for (int l = 0; l < K; ++l) bytes[l] = int32_t(uint8_t(base[size_t(idx[l])]));
          unorm8ToFloats16(bytes, o[0]);
          done = true;
        }
#endif
      if (!done)
        for (int l = 0; l < K; ++l) o[0][l] = unorm8ToFloat(uint8_t(base[size_t(idx[l])]));
      for (int l = 0; l < K; ++l) o[1][l] = 0.0f, o[2][l] = 0.0f, o[3][l] = 1.0f;
      return;
    }
    case TextureFormat::R32Float:
    case TextureFormat::Depth32Float: {
      for (int l = 0; l < K; ++l) std::memcpy(&o[0][l], base + size_t(idx[l]) * 4, 4);
      for (int l = 0; l < K; ++l) o[1][l] = 0.0f, o[2][l] = 0.0f, o[3][l] = 1.0f;
      return;
    }
    default:
      for (int l = 0; l < K; ++l) {
        float v[4];
        decodeTexel(format_, base + size_t(idx[l]) * texelBytes_, v);
        for (int c = 0; c < 4; ++c) o[c][l] = v[c];
      }
    }
  }

private:
#if defined(__GNUC__) && !defined(__clang__)
  // The bilinear filter of 16 rgba8 or rgba16float lanes on one level with the footprints in
  // registers, where every lane's footprint is plain: tapAxis16 holds on both axes, and after the
  // address modes (clamp-to-edge or repeat on a power-of-two size; y may also mirror) each lane's
  // x1 is its x0 + 1, so each row's two taps are adjacent texels. The same taps, decodes and
  // lerps as filterLanes' loops, so the same values; false (nothing written) where those loops
  // must run. Only called where kCpuIsV4 holds. The loops keep every step in lane arrays in
  // memory, and the footprint in double: the 1080p full-screen pass measured 2.5-11% slower
  // through them (alternated runs' medians). Half: the view is rgba16float (one instance per
  // format family: with one function for both, the PBR frame measured 3% slower).
  template <bool Half>
  [[gnu::target("avx512f,avx512bw,avx512dq,fma")]] bool
  bilinear16(uint32_t level, const float* u, const float* v, LaneBlock& o) const {
    if (!Half && format_ != TextureFormat::RGBA8Unorm && format_ != TextureFormat::RGBA8UnormSrgb)
      return false;
    const LevelRef& lv = levelRef(level);
    const int64_t w = lv.w, h = lv.h;
    // Sizes float holds exactly (tapAxis16) and linear indices int32 holds: always within the
    // default limits (16384 x 16384 = 2^28 texels), not if a device requires larger ones.
    if (w > (int64_t(1) << 24) || h > (int64_t(1) << 24) ||
        w * h > std::numeric_limits<int32_t>::max())
      return false;
    const bool powU = (w & (w - 1)) == 0, powV = (h & (h - 1)) == 0;
    const AddressMode mu = d_->addressModeU, mv = d_->addressModeV;
    if (!(mu == AddressMode::ClampToEdge || (mu == AddressMode::Repeat && powU))) return false;
    if (!(mv == AddressMode::ClampToEdge || powV)) return false;
    __m512i x0, y0;
    __m512 ax, ay;
    __mmask16 zeroX = 0, zeroY = 0; // lanes whose weight is 0 (quantized weights only)
    if (exactWeights_ ? !tapAxis16(u, float(w), x0, ax) || !tapAxis16(v, float(h), y0, ay)
                      : !tapAxisQuantized16(u, float(w), x0, ax, zeroX) ||
                            !tapAxisQuantized16(v, float(h), y0, ay, zeroY))
      return false;
    const __m512i one = _mm512_set1_epi32(1), zero = _mm512_setzero_si512();
    const __m512i wLast = _mm512_set1_epi32(int32_t(w - 1)),
                  hLast = _mm512_set1_epi32(int32_t(h - 1));
    // x: x1 = x0 + 1 after the mode, lane by lane (clamp: 0 <= x0 <= w - 2; repeat: the
    // wrapped x0 is not the last column).
    if (mu == AddressMode::Repeat) x0 = _mm512_and_si512(x0, wLast);
    if (_mm512_cmp_epi32_mask(x0, zero, _MM_CMPINT_LT) |
        _mm512_cmp_epi32_mask(x0, wLast, _MM_CMPINT_NLT))
      return false;
    // y: each row wrapped as wrapLanes wraps it.
    __m512i y1 = _mm512_add_epi32(y0, one);
    if (mv == AddressMode::ClampToEdge) {
      y0 = _mm512_max_epi32(zero, _mm512_min_epi32(y0, hLast));
      y1 = _mm512_max_epi32(zero, _mm512_min_epi32(y1, hLast));
    } else if (mv == AddressMode::Repeat) {
      y0 = _mm512_and_si512(y0, hLast), y1 = _mm512_and_si512(y1, hLast);
    } else {
      const __m512i period = _mm512_set1_epi32(int32_t(2 * h - 1));
      const __m512i m0 = _mm512_and_si512(y0, period), m1 = _mm512_and_si512(y1, period);
      y0 = _mm512_mask_sub_epi32(m0, _mm512_cmp_epi32_mask(m0, hLast, _MM_CMPINT_NLE), period, m0);
      y1 = _mm512_mask_sub_epi32(m1, _mm512_cmp_epi32_mask(m1, hLast, _MM_CMPINT_NLE), period, m1);
    }
    // Linear indices in int32 (the size test above).
    const __m512i wv = _mm512_set1_epi32(int32_t(w));
    alignas(64) int32_t rows[2][16];
    const __m512i row0 = _mm512_add_epi32(_mm512_mullo_epi32(y0, wv), x0);
    _mm512_store_si512(rows[0], row0);
    _mm512_store_si512(rows[1], _mm512_add_epi32(_mm512_mullo_epi32(y1, wv), x0));
    // Ahead along the three texel rows this batch reads (lane 0's two rows, and lane 2's
    // second: a batch of two pixel rows reads three), where quads further right read next.
    for (const int32_t* r : {&rows[0][0], &rows[0][2], &rows[1][2]})
      prefetchAhead(level, *r, kPrefetchAhead);
    if constexpr (!Half)
      if ((zeroX & zeroY) == 0xFFFF) {
        // Every weight 0, as at one texel per pixel: the lerps below would return tap x0y0
        // exactly (t + (t' - t) 0 is t for the finite, non-negative values rgba8 decodes to),
        // so it alone is read. (A half float texel may be infinite or -0, where they do not.)
        // Four quads side by side at one texel per pixel (full-screen passes): lane 4 q + 2 r + c
        // reads texel 2 q + c of a run of 8 in row r, two runs of adjacent texels, read by two
        // 32-byte loads and put in lane order by one permute, where the indices show it.
        const int32_t first = rows[0][0], stride = rows[0][2] - first;
        const __m512i column = _mm512_setr_epi32(0, 1, 0, 1, 2, 3, 2, 3, 4, 5, 4, 5, 6, 7, 6, 7);
        const __m512i runs = _mm512_add_epi32(_mm512_set1_epi32(first), column);
        constexpr __mmask16 kSecondRow = 0xCCCC; // lanes 2, 3, 6, 7, ... (r = 1)
        const __m512i expected =
            _mm512_mask_add_epi32(runs, kSecondRow, runs, _mm512_set1_epi32(stride));
        Ints16 words;
        if (_mm512_cmpeq_epi32_mask(expected, row0) == 0xFFFF) {
          const __m256i a =
              _mm256_loadu_si256(reinterpret_cast<const __m256i*>(lv.base + size_t(first) * 4));
          const __m256i b = _mm256_loadu_si256(
              reinterpret_cast<const __m256i*>(lv.base + size_t(first + stride) * 4));
          const __m512i both = _mm512_inserti64x4(_mm512_castsi256_si512(a), b, 1);
          const __m512i order =
              _mm512_setr_epi32(0, 1, 8, 9, 2, 3, 10, 11, 4, 5, 12, 13, 6, 7, 14, 15);
          const __m512i texels = _mm512_permutexvar_epi32(order, both);
          std::memcpy(&words, &texels, sizeof words);
        } else {
          uint32_t loaded[16];
          for (int l = 0; l < 16; ++l) std::memcpy(&loaded[l], lv.base + size_t(rows[0][l]) * 4, 4);
          std::memcpy(&words, loaded, 64);
        }
        rgba8ToFloats16(words, o);
        return true;
      }
    LaneBlock t[4];
    if constexpr (Half)
      halfPairTaps16(lv.base, rows[0], rows[1], t);
    else
      pairTaps16(lv.base, rows[0], rows[1], t);
    alignas(64) float wx[16], wy[16];
    _mm512_store_ps(wx, ax), _mm512_store_ps(wy, ay);
    lerpTaps<16>(t, wx, wy, o);
    return true;
  }
  // How far ahead bilinear16 prefetches: 32 texels of rgba8, half a tile's width at one texel
  // per pixel (16 of rgba16float: 256 bytes there, the same 32 texels, measured the 1080p bloom
  // and FXAA passes 1.00-1.04 against 128). Measured against no prefetch (B/A, medians of
  // alternated runs): 128 bytes gave the 1080p full-screen pass 0.949 and the PBR frame 0.988. 256 bytes gave the PBR frame
  // 1.03, and the full-screen pass 0.93 against 128 in one sitting but 1.01 in another (noise);
  // 192 against 128, PBR 1.06. The PBR textures (256 x 256) stay in L2, so there the prefetch
  // can only cost; a test of the level's size before it measured the full-screen pass 1.07.
  static constexpr size_t kPrefetchAhead = 128;
  // The four taps of 16 rgba8 lanes whose x1 is x0 + 1 on every lane (see decodePairs): each
  // row's pairs, lane l's at linear index row[l], loaded and decoded into t (x0y0, x1y0, x0y1,
  // x1y1). Only called where kCpuIsV4 holds.
  template <class Index>
  [[gnu::always_inline]] void pairTaps16(const std::byte* base, const Index* row0,
                                         const Index* row1, LaneBlock* t) const {
    Ints16 first, second;
    pairsToWords16(base, row0, first, second);
    rgba8ToFloats16(first, t[0]), rgba8ToFloats16(second, t[1]);
    pairsToWords16(base, row1, first, second);
    rgba8ToFloats16(first, t[2]), rgba8ToFloats16(second, t[3]);
  }
  // pairTaps16 for rgba16float: each lane's two texels of a row are one 16-byte load, four
  // lanes to a vector; the pairs' first and second texels are split out by qword permutes and
  // then decoded by halvesToFloats16, as rgba16fToFloats16 decodes. Only called where kCpuIsV4
  // holds.
  [[gnu::target("avx512f,avx512bw,avx512dq"), gnu::always_inline]] static void
  halfPairTaps16(const std::byte* base, const int32_t* row0, const int32_t* row1, LaneBlock* t) {
    // Qword q of the result is qword 2q (first texels) or 2q + 1 (second) of the pair a:b.
    const __m512i evenQ = _mm512_set_epi64(14, 12, 10, 8, 6, 4, 2, 0);
    const __m512i oddQ = _mm512_set_epi64(15, 13, 11, 9, 7, 5, 3, 1);
    const int32_t* rows[2] = {row0, row1};
    for (int r = 0; r < 2; ++r) {
      const __m512i a = halfPairs4(base, rows[r]), b = halfPairs4(base, rows[r] + 4);
      const __m512i c = halfPairs4(base, rows[r] + 8), d = halfPairs4(base, rows[r] + 12);
      halvesToFloats16(_mm512_permutex2var_epi64(a, evenQ, b),
                       _mm512_permutex2var_epi64(c, evenQ, d), t[2 * r]);
      halvesToFloats16(_mm512_permutex2var_epi64(a, oddQ, b), _mm512_permutex2var_epi64(c, oddQ, d),
                       t[2 * r + 1]);
    }
  }
  // Four lanes' pairs of rgba16float texels (lane l's first at linear index r[l]), 16 bytes each.
  [[gnu::target("avx512f,avx512dq"), gnu::always_inline]] static __m512i
  halfPairs4(const std::byte* base, const int32_t* r) {
    const auto* p0 = reinterpret_cast<const __m128i*>(base + size_t(r[0]) * 8);
    const auto* p1 = reinterpret_cast<const __m128i*>(base + size_t(r[1]) * 8);
    const auto* p2 = reinterpret_cast<const __m128i*>(base + size_t(r[2]) * 8);
    const auto* p3 = reinterpret_cast<const __m128i*>(base + size_t(r[3]) * 8);
    __m512i q = _mm512_castsi128_si512(_mm_loadu_si128(p0));
    q = _mm512_inserti64x2(q, _mm_loadu_si128(p1), 1);
    q = _mm512_inserti64x2(q, _mm_loadu_si128(p2), 2);
    return _mm512_inserti64x2(q, _mm_loadu_si128(p3), 3);
  }
  // 16 rgba8 texels (texel l in word l) decoded into o, in the view's format (rgba8unorm or its
  // sRGB form). Only called where kCpuIsV4 holds.
  [[gnu::always_inline]] void rgba8ToFloats16(const Ints16& words, LaneBlock& o) const {
    const bool srgb = format_ == TextureFormat::RGBA8UnormSrgb;
    for (int c = srgb ? 3 : 0; c < 4; ++c) unorm8ToFloats16((words >> (8 * c)) & 0xff, o[c]);
    if (srgb && kCpuHasVbmi)
      srgb8ToFloats16(srgbPlanes_, words, o);
    else if (srgb)
      for (int c = 0; c < 3; ++c) lookup256(srgb8_, (words >> (8 * c)) & 0xff, o[c]);
  }
#endif
  // Wraps K indices in place, as wrapIndex does. Clamping, and repeat or mirror on power-of-two
  // sizes (a mask: two's complement makes it the non-negative modulo), run across the lanes
  // without branches; other sizes check the range across the lanes and take the modulo only for
  // lanes outside (tiled UVs on such textures pay a division per tap).
  template <int K>
  static void wrapLanes(int64_t* i, int64_t size, AddressMode mode) {
    if (mode == AddressMode::ClampToEdge) {
      for (int l = 0; l < K; ++l)
        i[l] = std::max<int64_t>(0, std::min(i[l], size - 1)); // min/max: no branch to convert
      return;
    }
    if ((size & (size - 1)) == 0) {
      if (mode == AddressMode::Repeat)
        for (int l = 0; l < K; ++l) i[l] &= size - 1;
      else
        for (int l = 0; l < K; ++l) {
          const int64_t m = i[l] & (2 * size - 1);
          i[l] = m < size ? m : 2 * size - 1 - m;
        }
      return;
    }
    bool inside = true;
    for (int l = 0; l < K; ++l) inside &= uint64_t(i[l]) < uint64_t(size);
    if (inside) return;
    for (int l = 0; l < K; ++l) i[l] = wrap(i[l], size, mode);
  }
  struct LevelRef {
    const std::byte* base;
    int64_t w, h;
  };
  // In-range indices (nearly every tap) skip the modulo of wrapIndex.
  static int64_t wrap(int64_t i, int64_t size, AddressMode mode) {
    return uint64_t(i) < uint64_t(size) ? i : wrapIndex(i, size, mode);
  }
  // A level's base and size, resolved on first use: a call usually touches one or two of a
  // mipmapped view's levels, and resolving all of them in the constructor (11 for a 1080p view)
  // was a measurable part of each call.
  const LevelRef& levelRef(uint32_t level) const {
    if (!((resolved_ >> level) & 1u)) {
      const TextureView& t = *view_;
      levels_[level] = {
          t.texture().texel(t.baseMipLevel() + level, t.baseArrayLayer() + layer_, 0, 0),
          int64_t(t.width(level)), int64_t(t.height(level))};
      resolved_ |= 1u << level;
    }
    return levels_[level];
  }
  const SamplerDescriptor* d_;
  bool exactWeights_; // the sampler's exactTexelWeights: bilinear weights not rounded (subtexel)
  uint32_t levelCount_, texelBytes_;
  TextureFormat format_;
  const float* srgb8_;
  const uint8_t (*srgbPlanes_)[256];
  const TextureView* view_;
  uint32_t layer_;
  mutable uint32_t resolved_ = 0; // bit l: levels_[l] is set (kMaxViewLevels <= 32)
  mutable LevelRef levels_[kMaxViewLevels];
};

// One level's filter for a run of lanes, each lane count its own function compiled per ISA. Not
// inlined into the sampling entry points on purpose: inside those (already large, flattened)
// functions GCC's vectorization of these loops varied with unrelated edits (full-screen 22 to
// 28 ms); as functions of their own they compile the same way every time.
#if !defined(__clang__)
[[gnu::target_clones("arch=x86-64-v4", "arch=x86-64-v3", "default")]]
#endif
[[gnu::noinline, gnu::flatten]] void
filterRun4(const Lookup& lk, uint32_t level, FilterMode filter, int n, const float* u,
           const float* v, Lookup::LaneBlock& o) {
  lk.filterLanes<4>(level, filter, n, u, v, o);
}
#if !defined(__clang__)
[[gnu::target_clones("arch=x86-64-v4", "arch=x86-64-v3", "default")]]
#endif
[[gnu::noinline, gnu::flatten]] void
filterRun16(const Lookup& lk, uint32_t level, FilterMode filter, int n, const float* u,
            const float* v, Lookup::LaneBlock& o) {
  lk.filterLanes<Lookup::kMaxLanes>(level, filter, n, u, v, o);
}

// filterRun16 over n lanes, a multiple of 16, on one level with one filter, each run's result
// stored straight to the call's outputs: a view whose level choice ignores the LOD
// (filterWholeRuns). One call for a block invocation's 64 lanes instead of a chain of calls per
// run, each filling a LaneBlock that scatter then copies out: the 1080p full-screen pass
// measured 0.810 (5 alternated rounds, 4.2 -> 3.4 ms); calling this once per run of 16 gave
// 3.6 ms against 3.5 in a prototype.
#if !defined(__clang__)
[[gnu::target_clones("arch=x86-64-v4", "arch=x86-64-v3", "default")]]
#endif
[[gnu::noinline, gnu::flatten]] void
filterRuns16(const Lookup& lk, uint32_t level, FilterMode filter, int n, const float* u,
             const float* v, LaneOut out) {
  constexpr int K = Lookup::kMaxLanes;
  for (int base = 0; base < n; base += K) {
    Lookup::LaneBlock o;
    lk.filterLanes<K>(level, filter, K, u + base, v + base, o);
    std::memcpy(out.x + base, o[0], sizeof o[0]), std::memcpy(out.y + base, o[1], sizeof o[1]);
    std::memcpy(out.z + base, o[2], sizeof o[2]), std::memcpy(out.w + base, o[3], sizeof o[3]);
  }
}

// n lanes that share one filter and levels (ch); f holds each lane's weight of ch.l1 (all of them
// ch.f where f is null).
template <int K>
void sampleLanes(const Lookup& lk, int n, const float* u, const float* v,
                 const Lookup::LevelChoice& ch, const float* f, Lookup::LaneBlock& o) {
  auto run = K == 4 ? filterRun4 : filterRun16;
  run(lk, ch.l0, ch.filter, n, u, v, o);
  if (ch.l1 == ch.l0) return;
  Lookup::LaneBlock b;
  run(lk, ch.l1, ch.filter, n, u, v, b);
  float w[K];
  for (int l = 0; l < K; ++l) w[l] = f && l < n ? f[l] : ch.f;
  for (int c = 0; c < 4; ++c)
    for (int l = 0; l < K; ++l) o[c][l] = o[c][l] + (b[c][l] - o[c][l]) * w[l];
}
void sampleLanes(const Lookup& lk, int n, const float* u, const float* v,
                 const Lookup::LevelChoice& ch, const float* f, Lookup::LaneBlock& o) {
  if (n <= 4)
    sampleLanes<4>(lk, n, u, v, ch, f, o);
  else
    sampleLanes<Lookup::kMaxLanes>(lk, n, u, v, ch, f, o);
}

// Anisotropy and LOD from a footprint: probes along the major axis (the spec leaves the
// anisotropic filter to the implementation; this is the usual EWA-free "N probes" scheme).
struct LodPlan {
  float lod;
  int probes;
  float du, dv; // major axis in normalized coordinates
};

// The LOD of a footprint whose larger axis spans pmax texels (before anisotropy's division),
// biased and clamped. log2(0) = -inf: a zero footprint magnifies; the clamps keep it finite.
// Written without branches so the lane loop of lodLanes vectorizes; planLod (the scalar path)
// calls the same function, so both give the same LOD bit for bit.
inline float lodOfScale(float pmax, float bias, float lodMin, float lodMax) {
  const float lg = lodLog2(pmax > 0.0f ? pmax : 1.0f); // evaluated for every lane, then selected
  float lod = pmax > 0.0f ? lg : -1000.0f;
  lod = lod <= std::numeric_limits<float>::max() ? lod : 1000.0f;
  lod += bias;
  return lod < lodMin ? lodMin : (lod > lodMax ? lodMax : lod);
}

// A footprint's two axes (along x and along y) in texels of a w x h level 0, and the larger.
struct FootprintAxes {
  float px, py;
  float major() const { return px < py ? py : px; }
};
inline FootprintAxes footprintAxes(float dudx, float dvdx, float dudy, float dvdy, float w,
                                   float h) {
  const float dxu = finiteOr0(dudx) * w, dxv = finiteOr0(dvdx) * h;
  const float dyu = finiteOr0(dudy) * w, dyv = finiteOr0(dvdy) * h;
  return {std::sqrt(dxu * dxu + dxv * dxv), std::sqrt(dyu * dyu + dyv * dyv)};
}

LodPlan planLod(const Lookup& lk, const SamplerDescriptor& d, const Footprint& fp, float bias) {
  const FootprintAxes axes =
      footprintAxes(fp.dudx, fp.dvdx, fp.dudy, fp.dvdy, float(lk.width(0)), float(lk.height(0)));
  const float px = axes.px, py = axes.py;
  float pmax = axes.major(), pmin = std::min(px, py);
  LodPlan plan{0.0f, 1, 0.0f, 0.0f};
  int maxAniso = std::max<int>(1, d.maxAnisotropy);
  if (maxAniso > 1 && pmax > 0.0f) {
    float ratio = pmin > 0.0f ? pmax / pmin : float(maxAniso);
    plan.probes = std::clamp(int(std::ceil(ratio)), 1, maxAniso);
    bool xMajor = px >= py;
    plan.du = xMajor ? fp.dudx : fp.dudy;
    plan.dv = xMajor ? fp.dvdx : fp.dvdy;
    pmax /= float(plan.probes);
  }
  plan.lod = lodOfScale(pmax, bias, d.lodMinClamp, d.lodMaxClamp);
  return plan;
}

// planLod's LOD for 16 lanes without anisotropy (maxAnisotropy 1), across lanes.
void lodLanes(const Lookup& lk, const SamplerDescriptor& d, const float* dudx, const float* dvdx,
              const float* dudy, const float* dvdy, float bias, float* lod) {
  const float w = float(lk.width(0)), h = float(lk.height(0));
  for (int l = 0; l < Lookup::kMaxLanes; ++l)
    lod[l] = lodOfScale(footprintAxes(dudx[l], dvdx[l], dudy[l], dvdy[l], w, h).major(), bias,
                        d.lodMinClamp, d.lodMaxClamp);
}

vec4f sampleWithPlan(const Lookup& lk, SampleCoord c, const LodPlan& plan) {
  if (plan.probes == 1) return lk.sampleAtLod(c, plan.lod);
  vec4f sum{0, 0, 0, 0};
  for (int i = 0; i < plan.probes; ++i) {
    float o = (float(i) + 0.5f) / float(plan.probes) - 0.5f;
    vec4f v = lk.sampleAtLod({c.u + plan.du * o, c.v + plan.dv * o, c.layer}, plan.lod);
    sum = {sum.x + v.x, sum.y + v.y, sum.z + v.z, sum.w + v.w};
  }
  float k = 1.0f / float(plan.probes);
  return {sum.x * k, sum.y * k, sum.z * k, sum.w * k};
}

bool sameFootprint(const Footprint& a, const Footprint& b) {
  return std::memcmp(&a, &b, sizeof a) == 0;
}

} // namespace

float computeLod(const TextureView& t, const Footprint& fp) {
  const float w = float(t.width()), h = float(t.height());
  float px = std::hypot(fp.dudx * w, fp.dvdx * h), py = std::hypot(fp.dudy * w, fp.dvdy * h);
  return std::log2(std::max(px, py));
}

vec4f sampleLevel(const TextureView& t, const Sampler& s, SampleCoord c, float lod) {
  lod = std::clamp(finiteOr0(lod), s.descriptor().lodMinClamp, s.descriptor().lodMaxClamp);
  return Lookup(t, &s, c.layer).sampleAtLod(c, lod);
}

vec4f sampleGradScalar(const TextureView& t, const Sampler& s, SampleCoord c, const Footprint& fp,
                       float bias) {
  Lookup lk(t, &s, c.layer);
  return sampleWithPlan(lk, c, planLod(lk, s.descriptor(), fp, bias));
}

namespace {
// A run's results (lanes [first, first + n)) into the first `channels` output components: one
// copy per component (a whole batch is a fixed 64-byte move).
// (Each destination pointer is read on its own. Built as an array, GCC read the four as one
// 32-byte load of the LaneOut argument, the hottest spot of sampleGradLanes in the full-screen
// pass; the caller writes those pointers shortly before, presumably as 8-byte words, which a
// wider load cannot take forwarded. Full-screen pass 0.970 and 0.985 with this form.)
void scatter(const Lookup::LaneBlock& b, int first, int n, const LaneOut& out, int channels = 4) {
  const auto copy = [&](float* dst, const float* src) {
    if (n == Lookup::kMaxLanes)
      std::memcpy(dst + first, src, sizeof(float) * Lookup::kMaxLanes);
    else
      std::memcpy(dst + first, src, sizeof(float) * size_t(n));
  };
  copy(out.x, b[0]);
  if (channels > 1) copy(out.y, b[1]);
  if (channels > 2) copy(out.z, b[2]);
  if (channels > 3) copy(out.w, b[3]);
}
} // namespace

namespace {
// A 1x1 texture of one level (glTF's default white, a flat normal map): every tap of either
// filter reads its one texel t, and blending equal texels gives t exactly (t + (t - t) w = t for
// the weights, always in [0, 1): texelSpace makes a non-finite coordinate 0), so every lane gets
// t without filtering. Not where that identity fails: a non-finite or -0 channel (Inf - Inf is
// NaN; -0 + 0 is +0). Anisotropy is left out too: its probe average (k t) / k may round.
bool sampleOneTexel(const Lookup& lk, const SamplerDescriptor& d, int n, LaneOut out) {
  if (lk.levelCount() != 1 || lk.width(0) != 1 || lk.height(0) != 1 || d.maxAnisotropy > 1)
    return false;
  const vec4f t = lk.texel(0, 0, 0);
  for (float c : {t.x, t.y, t.z, t.w})
    if (!std::isfinite(c) || std::signbit(c)) return false;
  // Channel by channel, so a batch's 16 lanes are one vector store each, which the shader's
  // vector loads then forward from (lane by lane, they were 64 scalar stores).
  const auto fill = [n](float* dst, float value) {
    if (n == Lookup::kMaxLanes)
      for (int l = 0; l < Lookup::kMaxLanes; ++l) dst[l] = value;
    else
      std::fill_n(dst, n, value);
  };
  fill(out.x, t.x), fill(out.y, t.y), fill(out.z, t.z), fill(out.w, t.w);
  return true;
}

// A whole batch whose lanes choose different levels (Lookup::chooseLevelsLanes' keys differ) but
// one filter, and at most six levels in all (quads whose LODs straddle a level, or differ more
// at the PBR spheres' silhouettes): each level filtered once over all 16 lanes, then each lane
// takes its own level or two and blends them as sampleLanes does, with the same operations, so
// the same values (a lane's filter result depends on its own coordinates only). Runs of equal
// keys, as filterByLevels forms otherwise, are four lanes long on average there (alternating
// quads), a filter call per run and level. False where this does not apply.
bool filterLevelsTogether(const Lookup& lk, int base, const float* u, const float* v,
                          const uint32_t* key, const float* f, LaneOut out) {
  constexpr int K = Lookup::kMaxLanes;
  const uint32_t filter = key[0] >> 16;
  uint32_t used = 0; // bit l: some lane reads level l
  static_assert(kMaxViewLevels <= 32, "a level's bit in `used` and its entry in `slot`");
  for (int l = 0; l < K; ++l) {
    if ((key[l] >> 16) != filter) return false;
    used |= 1u << (key[l] & 255u) | 1u << ((key[l] >> 8) & 255u);
  }
  // Six filter calls are still fewer than the runs' (about four runs of two levels each);
  // batches with more levels are rare (a few hundred per PBR frame).
  constexpr int kMaxLevels = 6;
  const int count = std::popcount(used);
  if (count > kMaxLevels) return false;
  Lookup::LaneBlock level[kMaxLevels];
  int slot[kMaxViewLevels]; // a level's index in `level`
  for (int i = 0; i < count; ++i, used &= used - 1) {
    const uint32_t lv = uint32_t(std::countr_zero(used));
    slot[lv] = i;
    filterRun16(lk, lv, FilterMode(filter), K, u + base, v + base, level[i]);
  }
  using VF = VectorOf<float, K>::type;
  using VI = VectorOf<int32_t, K>::type;
  VI first, second; // each lane's levels, as indices into `level`
  for (int l = 0; l < K; ++l)
    first[l] = slot[key[l] & 255u], second[l] = slot[(key[l] >> 8) & 255u];
  // Vector selects: written as lane loops, GCC made each lane's select a compare and a branch
  // (mispredicted at random), 2.4% of the PBR spheres' frame.
  VF weight;
  std::memcpy(&weight, f, sizeof weight);
  const VI oneLevel = first == second;
  Lookup::LaneBlock b;
  for (int c = 0; c < 4; ++c) {
    VF a, n; // each lane's first and second level's result
    std::memcpy(&a, level[0][c], sizeof a);
    n = a;
    for (int i = 1; i < count; ++i) {
      VF r;
      std::memcpy(&r, level[i][c], sizeof r);
      a = first == i ? r : a, n = second == i ? r : n;
    }
    const VF blend = oneLevel ? a : a + (n - a) * weight;
    std::memcpy(b[c], &blend, sizeof blend);
  }
  scatter(b, base, K, out);
  return true;
}

// Lanes [base, base + m) filtered in runs of equal level keys (Lookup::chooseLevelsLanes), each
// lane with its own weight of the second level; with oneRun every lane shares key[0].
void filterByLevels(const Lookup& lk, int base, int m, const float* u, const float* v,
                    const uint32_t* key, const float* f, bool oneRun, LaneOut out) {
  // A whole batch of one key (the usual case: a batch's quads mostly choose the same levels) is
  // one run, found by one vector compare instead of the lane loop below.
  if (!oneRun && m == Lookup::kMaxLanes) {
    oneRun = oneKey16(key);
    if (!oneRun && filterLevelsTogether(lk, base, u, v, key, f, out)) return;
  }
  if (oneRun) {
    Lookup::LaneBlock b;
    sampleLanes(lk, m, u + base, v + base, Lookup::choiceOf(key[0], f[0]), f, b);
    scatter(b, base, m, out);
    return;
  }
  int first = 0;
  for (int i = 1; i <= m; ++i) {
    if (i < m && key[i] == key[first]) continue;
    Lookup::LaneBlock b;
    sampleLanes(lk, i - first, u + base + first, v + base + first,
                Lookup::choiceOf(key[first], f[first]), f + first, b);
    scatter(b, base + first, i - first, out);
    first = i;
  }
}
// Lanes [base, base + m) of a view whose level choice cannot depend on the LOD
// (Lookup::choiceIgnoresLod): the choice of LOD 0, made once for all of them.
void filterOneChoice(const Lookup& lk, int base, int m, const float* u, const float* v,
                     LaneOut out) {
  const float lod[Lookup::kMaxLanes] = {};
  uint32_t key[Lookup::kMaxLanes];
  float f[Lookup::kMaxLanes];
  lk.chooseLevelsLanes<1>(lod, key, f); // one choice for every lane
  filterByLevels(lk, base, m, u, v, key, f, true, out);
}
// Lanes [0, n) of such a view: its one level filtered in whole runs of 16 by one call
// (filterRuns16), then the lanes past the last whole run as filterOneChoice does.
void filterWholeRuns(const Lookup& lk, int n, const float* u, const float* v, LaneOut out) {
  constexpr int K = Lookup::kMaxLanes;
  const int whole = n - n % K;
  // One level (choiceIgnoresLod), so the choice of LOD 0 has l1 == l0 and no blend.
  const Lookup::LevelChoice ch = lk.chooseLevels(0.0f);
  if (whole) filterRuns16(lk, ch.l0, ch.filter, whole, u, v, out);
  if (whole < n) filterOneChoice(lk, whole, n - whole, u, v, out);
}
} // namespace

namespace {
// sampleGradLanes' last level choice on this thread (see there), with everything it depends on:
// the sampler's filters and LOD clamps by value (a sampler created where a freed one was must
// not match), the level-0 size and level count, the bias and the derivatives' bits.
struct LevelChoiceCache {
  FilterMode mag = FilterMode::Nearest, min = FilterMode::Nearest;
  MipmapFilterMode mip = MipmapFilterMode::Nearest;
  float lodMin = -1, lodMax = -1; // never a sampler's: no match before the first choice
  int64_t width = 0, height = 0;
  uint32_t levels = 0;
  float bias = 0;
  float deriv[4][Lookup::kMaxLanes] = {};
  uint32_t key[Lookup::kMaxLanes] = {};
  float f[Lookup::kMaxLanes] = {};

  // lanes: the four derivatives' 16 lanes (dudx, dvdx, dudy, dvdy).
  bool holds(const Lookup& lk, const SamplerDescriptor& d, float b,
             const float* const (&lanes)[4]) const {
    return mag == d.magFilter && min == d.minFilter && mip == d.mipmapFilter &&
           std::memcmp(&lodMin, &d.lodMinClamp, sizeof lodMin) == 0 &&
           std::memcmp(&lodMax, &d.lodMaxClamp, sizeof lodMax) == 0 && width == lk.width(0) &&
           height == lk.height(0) && levels == lk.levelCount() &&
           std::memcmp(&bias, &b, sizeof b) == 0 && sameBits16(deriv[0], lanes[0]) &&
           sameBits16(deriv[1], lanes[1]) && sameBits16(deriv[2], lanes[2]) &&
           sameBits16(deriv[3], lanes[3]);
  }
  // Chooses the levels of these lanes and remembers what the choice depended on.
  void choose(const Lookup& lk, const SamplerDescriptor& d, float b,
              const float* const (&lanes)[4]) {
    float lod[Lookup::kMaxLanes];
    lodLanes(lk, d, lanes[0], lanes[1], lanes[2], lanes[3], b, lod);
    lk.chooseLevelsLanes<Lookup::kMaxLanes>(lod, key, f);
    mag = d.magFilter, min = d.minFilter, mip = d.mipmapFilter, lodMin = d.lodMinClamp,
    lodMax = d.lodMaxClamp;
    width = lk.width(0), height = lk.height(0), levels = lk.levelCount(), bias = b;
    for (int k = 0; k < 4; ++k) std::memcpy(deriv[k], lanes[k], sizeof deriv[k]);
  }
};
thread_local LevelChoiceCache levelChoiceCache;
} // namespace

// The lane batches are compiled per ISA like the SIMD shaders (see runFragmentSimd in
// core/shader.hpp; Clang, the fuzzing build, gets one baseline copy).
#if !defined(__clang__)
[[gnu::target_clones("arch=x86-64-v4", "arch=x86-64-v3", "default"), gnu::flatten]]
#endif
void sampleGradLanes(const TextureView& t, const Sampler& s, uint32_t layer, int n, const float* u, const float* v,
                     const float* dudx, const float* dvdx, const float* dudy, const float* dvdy, float bias, LaneOut out) {
  const Lookup lk(t, &s, layer);
  const SamplerDescriptor& d = s.descriptor();
  if (sampleOneTexel(lk, d, n, out)) return;
  if (d.maxAnisotropy <= 1) {
    // Lanes are filtered in runs that share a level choice, since each lane's result depends only
    // on its coordinates and that choice. Where the choice cannot depend on the LOD
    // (choiceIgnoresLod) it is made once; otherwise the LODs of 16 lanes and their level choices
    // are computed across lanes.
    if (lk.choiceIgnoresLod()) {
      filterWholeRuns(lk, n, u, v, out);
      return;
    }
    for (int base = 0; base < n; base += Lookup::kMaxLanes) {
      const int m = std::min(n - base, Lookup::kMaxLanes);
      // The level choice depends only on the derivatives, the bias, the sampler and the level
      // sizes; the last one made on this thread is reused when they are the same, as when a
      // material samples its albedo and normal maps (one size) with one sampler at one uv.
      LevelChoiceCache& c = levelChoiceCache;
      const float* deriv[4] = {dudx + base, dvdx + base, dudy + base, dvdy + base};
      // A whole batch is read in place; a short one is padded (padLanes).
      float pad[4][Lookup::kMaxLanes];
      const float* lanes[4];
      for (int k = 0; k < 4; ++k) lanes[k] = padLanes<Lookup::kMaxLanes>(deriv[k], m, pad[k]);
      if (!c.holds(lk, d, bias, lanes)) c.choose(lk, d, bias, lanes);
      filterByLevels(lk, base, m, u, v, c.key, c.f, false, out);
    }
    return;
  }
  // Anisotropic footprints: the plan (probes along the major axis) per footprint, computed once
  // per run of equal footprints; one-probe plans that choose the same levels are filtered as one
  // run, as above.
  int first = 0;
  LodPlan plan{};
  Lookup::LevelChoice choice{};
  auto flush = [&](int end) {
    if (end == first) return;
    if (plan.probes == 1) {
      Lookup::LaneBlock b;
      sampleLanes(lk, end - first, u + first, v + first, choice, nullptr, b);
      scatter(b, first, end - first, out);
    } else {
      for (int i = first; i < end; ++i) out.store(i, sampleWithPlan(lk, {u[i], v[i], layer}, plan));
    }
    first = end;
  };
  for (int i = 0; i < n;) {
    const Footprint fp{dudx[i], dvdx[i], dudy[i], dvdy[i]};
    const LodPlan p = planLod(lk, d, fp, bias);
    const Lookup::LevelChoice c = lk.chooseLevels(p.lod);
    // A run never exceeds kMaxLanes lanes from its first (a call may have more: block
    // invocations have 64): one that has them all is flushed before it takes more.
    if (!(i > first && i - first < Lookup::kMaxLanes && plan.probes == 1 && p.probes == 1 &&
          c == choice))
      flush(i), plan = p, choice = c;
    int end = i + 1;
    while (end < n && end - first < Lookup::kMaxLanes &&
           sameFootprint(fp, {dudx[end], dvdx[end], dudy[end], dvdy[end]}))
      ++end;
    i = end;
  }
  flush(n);
}

#if !defined(__clang__)
[[gnu::target_clones("arch=x86-64-v4", "arch=x86-64-v3", "default"), gnu::flatten]]
#endif
void sampleLevelLanes(const TextureView& t, const Sampler& s, uint32_t layer, int n, const float* u, const float* v,
                      const float* lod, LaneOut out) {
  const Lookup lk(t, &s, layer);
  const auto& d = s.descriptor();
  if (sampleOneTexel(lk, d, n, out)) return;
  if (lk.choiceIgnoresLod()) {
    filterWholeRuns(lk, n, u, v, out);
    return;
  }
  constexpr int K = Lookup::kMaxLanes;
  for (int base = 0; base < n; base += K) {
    const int m = std::min(n - base, K);
    float pad[K], lodc[K];
    const float* raw = padLanes<K>(lod + base, m, pad);
    for (int l = 0; l < K; ++l)
      lodc[l] = std::clamp(finiteOr0(raw[l]), d.lodMinClamp, d.lodMaxClamp);
    uint32_t key[K];
    float f[K];
    lk.chooseLevelsLanes<K>(lodc, key, f);
    filterByLevels(lk, base, m, u, v, key, f, false, out);
  }
}

// How far ahead loadLanes prefetches: 256 bytes (64 texels of depth32float or rgba8, 32 of
// rgba16float). Measured against no prefetch (medians of 3 runs each, one sitting): the SSAO
// frame 146.4 -> 136.8 ms (deferred lighting 22.4 -> 16.9, tone map 7.6 -> 6.5, SSAO 26.6 ->
// 25.5); 512 bytes gave 139.7.
constexpr size_t kLoadPrefetchAhead = 256;

#if !defined(__clang__)
[[gnu::target_clones("arch=x86-64-v4", "arch=x86-64-v3", "default"), gnu::flatten]]
#endif
void loadLanes(const TextureView& t, uint32_t layer, uint32_t level, int n, const float* x, const float* y, LaneOut out) {
  if (level >= t.mipLevelCount() || level >= kMaxViewLevels || layer >= t.arrayLayerCount()) {
    for (int i = 0; i < n; ++i) out.y ? out.store(i, {0, 0, 0, 0}) : void(out.x[i] = 0.0f);
    return;
  }
  const Lookup lk(t, nullptr, layer);
  const float w = float(lk.width(level)),
              h = float(lk.height(level)); // exact: sizes are far below 2^24
  const int64_t rowTexels = lk.width(level);
  const int channels = out.y ? 4 : 1; // LaneOut's x-only form (see there)
  constexpr int K = Lookup::kMaxLanes;
  for (int base = 0; base < n; base += K) {
    const int m = std::min(n - base, K);
    // Out-of-bounds loads return 0 (one of the results the spec allows), never a stray read; such
    // lanes (and a short batch's padding) read texel 0 and are then zeroed.
    float padX[K], padY[K];
    const float *px = padLanes<K>(x + base, m, padX), *py = padLanes<K>(y + base, m, padY);
    int32_t
        in[K]; // 0 or 1 (an int per lane, the width of the float compares, so the loop vectorizes)
    int64_t idx[K];
    for (int l = 0; l < K; ++l) {
      const float fx = std::floor(px[l]), fy = std::floor(py[l]);
      in[l] = fx >= 0.0f && fy >= 0.0f && fx < w && fy < h; // false for NaN
      const int32_t ix = in[l] ? int32_t(fx) : 0, iy = in[l] ? int32_t(fy) : 0;
      idx[l] = int64_t(iy) * rowTexels + ix;
    }
    // Ahead along the rows of lanes 0 and 2 (a batch's two pixel rows, where post-processing
    // and deferred passes read at their own pixel).
    for (int l : {0, 2}) lk.prefetchAhead(level, idx[l], kLoadPrefetchAhead);
    Lookup::LaneBlock b;
    lk.decodeLanes<K>(level, idx, b);
    for (int c = 0; c < channels; ++c)
      for (int l = 0; l < K; ++l) b[c][l] = in[l] ? b[c][l] : 0.0f;
    scatter(b, base, m, out, channels);
  }
}

float sampleCompareLevel(const TextureView& t, const Sampler& s, SampleCoord c, float ref,
                         float lod) {
  const auto& d = s.descriptor();
  // textureSampleCompareLevel passes 0 (level 0); textureSampleCompare passes the implicit LOD,
  // which picks the nearest level of the view.
  lod = std::clamp(finiteOr0(lod), d.lodMinClamp, d.lodMaxClamp);
  const uint32_t levels = t.mipLevelCount();
  const uint32_t level =
      std::min(levels - 1, lod <= 0.5f ? 0u : uint32_t(std::ceil(lod + 0.5f)) - 1u);
  const Lookup lk(t, &s, c.layer);
  auto cmp = [&](int64_t x, int64_t y) {
    float v = lk.texel(level, x, y).x;
    float r = std::clamp(ref, 0.0f, 1.0f); // depth formats hold [0, 1]; the reference is clamped
    switch (d.compare) {
    case CompareFunction::Never:
      return 0.0f;
    case CompareFunction::Less:
      return r < v ? 1.0f : 0.0f;
    case CompareFunction::Equal:
      return r == v ? 1.0f : 0.0f;
    case CompareFunction::LessEqual:
      return r <= v ? 1.0f : 0.0f;
    case CompareFunction::Greater:
      return r > v ? 1.0f : 0.0f;
    case CompareFunction::NotEqual:
      return r != v ? 1.0f : 0.0f;
    case CompareFunction::GreaterEqual:
      return r >= v ? 1.0f : 0.0f;
    default:
      return 1.0f;
    }
  };
  const int64_t w = t.width(level), h = t.height(level);
  if ((lod <= 0.0f ? d.magFilter : d.minFilter) == FilterMode::Nearest) {
    int64_t i = int64_t(std::floor(texelSpace(c.u, w))),
            j = int64_t(std::floor(texelSpace(c.v, h)));
    return cmp(wrapIndex(i, w, d.addressModeU), wrapIndex(j, h, d.addressModeV));
  }
  const auto [i0, ax] = bilinearAxis(c.u, w, s.exactTexelWeights());
  const auto [j0, ay] = bilinearAxis(c.v, h, s.exactTexelWeights());
  int64_t x0 = wrapIndex(i0, w, d.addressModeU), x1 = wrapIndex(i0 + 1, w, d.addressModeU);
  int64_t y0 = wrapIndex(j0, h, d.addressModeV), y1 = wrapIndex(j0 + 1, h, d.addressModeV);
  float top = cmp(x0, y0) * (1 - ax) + cmp(x1, y0) * ax;
  float bottom = cmp(x0, y1) * (1 - ax) + cmp(x1, y1) * ax;
  return top * (1 - ay) + bottom * ay;
}

SampleCoord cubeCoord(float x, float y, float z) {
  float ax = std::fabs(x), ay = std::fabs(y), az = std::fabs(z);
  uint32_t face;
  float sc, tc, ma;
  // Ties prefer z, then y, then x.
  if (az >= ax && az >= ay)
    face = z >= 0 ? 4 : 5, sc = z >= 0 ? x : -x, tc = -y, ma = az;
  else if (ay >= ax)
    face = y >= 0 ? 2 : 3, sc = x, tc = y >= 0 ? z : -z, ma = ay;
  else
    face = x >= 0 ? 0 : 1, sc = x >= 0 ? -z : z, tc = -y, ma = ax;
  if (!(ma > 0)) return {0.5f, 0.5f, 4};
  return {0.5f * (sc / ma + 1.0f), 0.5f * (tc / ma + 1.0f), face};
}

} // namespace tessera::wgsl
