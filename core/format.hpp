// Texture formats: the facts WebGPU's format tables give (size, renderability, blendability, the
// sample type a binding sees) and exact texel encode/decode.
#pragma once
#include "core/enums.hpp"

#include <bit>
#include <cmath>
#include <cstddef>
#include <cstdint>

namespace tessera {

struct FormatInfo {
  uint8_t bytesPerTexel;
  uint8_t components;           // colour channels stored (1..4); 1 for depth
  bool isDepth;                 // has a depth aspect
  bool hasStencil;              // has a stencil aspect
  bool isSrgb;                  // encodes linear values with the sRGB transfer function
  bool renderable;              // usable as a RENDER_ATTACHMENT in core WebGPU
  bool blendable;               // colour blending allowed
  bool multisample;             // supports sampleCount 4
  TextureSampleType sampleType; // what a texture binding of it sees (Float = filterable)
};

const FormatInfo& formatInfo(TextureFormat f);
inline bool isDepthStencilFormat(TextureFormat f) {
  return formatInfo(f).isDepth || formatInfo(f).hasStencil;
}

// Encodes a linear RGBA value (or depth in rgba[0]) into one texel of `f`, as a render target
// write or writeTexture round trip does: clamped, sRGB-encoded if -srgb, rounded to nearest.
void encodeTexel(TextureFormat f, const float rgba[4], std::byte* dst);
// Decodes a texel to linear RGBA (missing channels read as 0, alpha as 1); depth in rgba[0].
void decodeTexel(TextureFormat f, const std::byte* src, float rgba[4]);

// Stencil of depth24plus-stencil8 (the only stencil format in the supported list).
uint8_t decodeStencil(TextureFormat f, const std::byte* src);
void encodeStencil(TextureFormat f, uint8_t stencil, std::byte* dst);

// The sRGB transfer functions of IEC 61966-2-1, as the WebGPU/Vulkan -srgb formats define them.
float srgbToLinear(float c);
float linearToSrgb(float l);

// 8-bit sRGB through tables: bit-identical to srgbToLinear(v / 255) and to
// floatToUnorm(linearToSrgb(l), 8), without a pow per channel (the tables are built from those
// functions; tests/core/format_test.cpp checks the equivalence).
float srgb8ToLinear(uint8_t v);
// The decode tables themselves (256 floats each: sRGB byte -> linear, unorm byte -> v / 255), for
// loops that hoist the lookup of the table out of the per-texel work.
const float* srgb8DecodeTable();
const float* unorm8DecodeTable();
// The sRGB decode table as four 256-byte planes, [b][v]: byte b (little-endian) of
// srgb8DecodeTable()[v]. Byte permutes look up 64 lanes of one plane at once (AVX-512 VBMI).
const uint8_t (*srgb8DecodeBytePlanes())[256];
// [k]: the smallest float l that encodes to at least k (256 entries).
const float* srgb8EncodeThresholds();
// [b]: the code of the smallest float whose top 16 bits are b, for 0 < l < 1 (b < 0x3f80).
// Every such bucket spans less than one code step, so one threshold compare finishes the encode.
// kSrgb8EncodeBucketPadding zero bytes follow the last bucket: a 4-byte gather at any bucket
// stays inside the table (vector code keeps the first byte).
constexpr uint32_t kSrgb8EncodeBuckets = 0x3f80, kSrgb8EncodeBucketPadding = 3;
const uint8_t* srgb8EncodeBuckets();
// linearToSrgb8 with the tables passed in, without branches (so loops of it across lanes
// vectorize): the bucket's first code, plus one if the next code's threshold is reached. One
// step always suffices (checked over every float in (0, 1); the threshold test in
// tests/core/format_test.cpp would catch a bucket holding two thresholds).
inline uint8_t linearToSrgb8(float l, const float* thresholds, const uint8_t* buckets) {
  const bool inside = l > 0.0f && l < 1.0f; // false for NaN
  const uint32_t k = buckets[inside ? std::bit_cast<uint32_t>(l) >> 16 : 0u];
  const uint32_t next = k < 255u ? k + 1u : 255u;
  const uint32_t code =
      k + uint32_t(k < 255u && thresholds[next] <= l); // the largest k with t[k] <= l
  return uint8_t(inside ? code : (l >= 1.0f ? 255u : 0u));
}
inline uint8_t linearToSrgb8(float l) {
  static const float* const t = srgb8EncodeThresholds();
  static const uint8_t* const buckets = srgb8EncodeBuckets();
  return linearToSrgb8(l, t, buckets);
}

// Unorm conversion of the spec (round to nearest after clamping to [0,1]; NaN converts to 0).
// Without branches, so loops of it across lanes vectorize: the clamped value times 2^bits - 1 is
// exact in double for bits <= 24, and truncating the non-negative sum with 0.5 rounds it. The
// truncation is to int32 (at most 2^24, so it fits), which every x86 vector ISA converts to.
inline uint32_t floatToUnorm(float v, int bits) {
  const float c = v > 0.0f ? (v < 1.0f ? v : 1.0f) : 0.0f; // NaN and negatives to 0
  return uint32_t(int32_t(double(c) * double((1u << bits) - 1u) + 0.5));
}
inline float unormToFloat(uint32_t v, int bits) { return float(v) / float((1u << bits) - 1u); }
// unormToFloat(v, 8) for v <= 255 in a form lane loops vectorize well: the IEEE quotient of two
// exact floats is the correctly rounded v / 255 (tests/core/format_test.cpp checks all 256
// values). A vector division measured 1.8x faster here than the double product with its
// conversions that this replaced (same values).
inline float unorm8ToFloat(uint32_t v) { return float(int32_t(v)) / 255.0f; }

} // namespace tessera
