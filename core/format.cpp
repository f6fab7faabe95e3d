#include "core/format.hpp"

#include "core/half.hpp"

#include <array>
#include <bit>
#include <cmath>
#include <cstring>

namespace tessera {

namespace {
using ST = TextureSampleType;
// Rows follow the WebGPU spec's "Texture Format Capabilities" tables for core (no optional
// features): 32-bit float formats are unfilterable and unblendable, rg11b10ufloat is not
// renderable, depth formats sample as "depth".
constexpr FormatInfo kFormats[] = {
    /* Undefined       */ {0, 0, false, false, false, false, false, false, ST::Float},
    /* R8Unorm         */ {1, 1, false, false, false, true, true, true, ST::Float},
    /* RG8Unorm        */ {2, 2, false, false, false, true, true, true, ST::Float},
    /* RGBA8Unorm      */ {4, 4, false, false, false, true, true, true, ST::Float},
    /* RGBA8UnormSrgb  */ {4, 4, false, false, true, true, true, true, ST::Float},
    /* BGRA8Unorm      */ {4, 4, false, false, false, true, true, true, ST::Float},
    /* BGRA8UnormSrgb  */ {4, 4, false, false, true, true, true, true, ST::Float},
    /* RGB10A2Unorm    */ {4, 4, false, false, false, true, true, true, ST::Float},
    /* R16Float        */ {2, 1, false, false, false, true, true, true, ST::Float},
    /* RG16Float       */ {4, 2, false, false, false, true, true, true, ST::Float},
    /* RGBA16Float     */ {8, 4, false, false, false, true, true, true, ST::Float},
    /* R32Float        */ {4, 1, false, false, false, true, false, true, ST::UnfilterableFloat},
    /* RG32Float       */ {8, 2, false, false, false, true, false, false, ST::UnfilterableFloat},
    /* RGBA32Float     */ {16, 4, false, false, false, true, false, false, ST::UnfilterableFloat},
    /* RG11B10Ufloat   */ {4, 3, false, false, false, false, false, false, ST::Float},
    /* Depth16Unorm    */ {2, 1, true, false, false, true, false, true, ST::Depth},
    /* Depth24Plus     */ {4, 1, true, false, false, true, false, true, ST::Depth},
    /* Depth24PlusSt8  */ {4, 1, true, true, false, true, false, true, ST::Depth},
    /* Depth32Float    */ {4, 1, true, false, false, true, false, true, ST::Depth},
};

// Depth24Plus is stored as 24-bit unorm in the low bits of a 32-bit word; the stencil of
// depth24plus-stencil8 takes the high byte.
constexpr uint32_t kDepth24Mask = 0x00ffffffu;

template <class T>
T load(const std::byte* p) {
  T v;
  std::memcpy(&v, p, sizeof v);
  return v;
}
template <class T>
void store(std::byte* p, T v) {
  std::memcpy(p, &v, sizeof v);
}
} // namespace

const FormatInfo& formatInfo(TextureFormat f) { return kFormats[size_t(f)]; }

float srgbToLinear(float c) {
  return c <= 0.04045f ? c / 12.92f : std::pow((c + 0.055f) / 1.055f, 2.4f);
}
float linearToSrgb(float l) {
  if (!(l > 0.0f)) return 0.0f;
  if (l >= 1.0f) return 1.0f;
  return l <= 0.0031308f ? l * 12.92f : 1.055f * std::pow(l, 1.0f / 2.4f) - 0.055f;
}

namespace {
struct SrgbTables {
  float decode[256];
  float
      encodeThreshold[256]; // [k]: the smallest float l with floatToUnorm(linearToSrgb(l), 8) >= k
  alignas(64) uint8_t decodeBytes[4][256]; // [b][i]: byte b (little-endian) of decode[i]
  SrgbTables() {
    for (int i = 0; i < 256; ++i) decode[i] = srgbToLinear(unormToFloat(uint32_t(i), 8));
    for (int i = 0; i < 256; ++i)
      for (int b = 0; b < 4; ++b)
        decodeBytes[b][i] = uint8_t(std::bit_cast<uint32_t>(decode[i]) >> (8 * b));
    encodeThreshold[0] = 0.0f;
    for (int k = 1; k < 256; ++k) {
      // Bisection over the bit patterns of positive floats, which are ordered like the values.
      uint32_t lo = 0, hi = std::bit_cast<uint32_t>(1.0f);
      while (lo < hi) {
        uint32_t mid = lo + (hi - lo) / 2;
        if (floatToUnorm(linearToSrgb(std::bit_cast<float>(mid)), 8) >= uint32_t(k))
          hi = mid;
        else
          lo = mid + 1;
      }
      encodeThreshold[k] = std::bit_cast<float>(lo);
    }
  }
};
const SrgbTables& srgbTables() {
  static const SrgbTables t;
  return t;
}
} // namespace

float srgb8ToLinear(uint8_t v) { return srgbTables().decode[v]; }
const float* srgb8DecodeTable() { return srgbTables().decode; }
const uint8_t (*srgb8DecodeBytePlanes())[256] { return srgbTables().decodeBytes; }
const float* unorm8DecodeTable() {
  static const auto table = [] {
    std::array<float, 256> t{};
    for (int i = 0; i < 256; ++i) t[i] = unormToFloat(uint32_t(i), 8);
    return t;
  }();
  return table.data();
}

const float* srgb8EncodeThresholds() { return srgbTables().encodeThreshold; }
const uint8_t* srgb8EncodeBuckets() {
  static const auto buckets = [] {
    // 0x3f80 buckets: every float in (0, 1) has top 16 bits below 1.0f's 0x3f80.
    std::array<uint8_t, kSrgb8EncodeBuckets + kSrgb8EncodeBucketPadding> b{};
    const float* t = srgbTables().encodeThreshold;
    int k = 0;
    for (uint32_t i = 0; i < kSrgb8EncodeBuckets; ++i) {
      float first = std::bit_cast<float>(i << 16);
      while (k < 255 && t[k + 1] <= first) ++k;
      b[i] = uint8_t(k);
    }
    return b;
  }();
  return buckets.data();
}

void encodeTexel(TextureFormat f, const float rgba[4], std::byte* dst) {
  auto u8 = [&](int c) { return uint8_t(floatToUnorm(rgba[c], 8)); };
  auto s8 = [&](int c) { return linearToSrgb8(rgba[c]); };
  switch (f) {
  case TextureFormat::R8Unorm:
    store(dst, u8(0));
    break;
  case TextureFormat::RG8Unorm:
    store(dst, u8(0)), store(dst + 1, u8(1));
    break;
  case TextureFormat::RGBA8Unorm:
    for (int c = 0; c < 4; ++c) store(dst + c, u8(c));
    break;
  case TextureFormat::RGBA8UnormSrgb:
    for (int c = 0; c < 3; ++c) store(dst + c, s8(c));
    store(dst + 3, u8(3));
    break;
  case TextureFormat::BGRA8Unorm:
    store(dst, u8(2)), store(dst + 1, u8(1)), store(dst + 2, u8(0)), store(dst + 3, u8(3));
    break;
  case TextureFormat::BGRA8UnormSrgb:
    store(dst, s8(2)), store(dst + 1, s8(1)), store(dst + 2, s8(0)), store(dst + 3, u8(3));
    break;
  case TextureFormat::RGB10A2Unorm:
    store<uint32_t>(dst, floatToUnorm(rgba[0], 10) | floatToUnorm(rgba[1], 10) << 10 |
                             floatToUnorm(rgba[2], 10) << 20 | floatToUnorm(rgba[3], 2) << 30);
    break;
  case TextureFormat::R16Float:
    store(dst, floatToHalf(rgba[0]));
    break;
  case TextureFormat::RG16Float:
    for (int c = 0; c < 2; ++c) store(dst + 2 * c, floatToHalf(rgba[c]));
    break;
  case TextureFormat::RGBA16Float:
    for (int c = 0; c < 4; ++c) store(dst + 2 * c, floatToHalf(rgba[c]));
    break;
  case TextureFormat::R32Float:
    store(dst, rgba[0]);
    break;
  case TextureFormat::RG32Float:
    std::memcpy(dst, rgba, 8);
    break;
  case TextureFormat::RGBA32Float:
    std::memcpy(dst, rgba, 16);
    break;
  case TextureFormat::RG11B10Ufloat:
    store<uint32_t>(dst, floatToUfloat(rgba[0], 6) | floatToUfloat(rgba[1], 6) << 11 |
                             floatToUfloat(rgba[2], 5) << 22);
    break;
  case TextureFormat::Depth16Unorm:
    store(dst, uint16_t(floatToUnorm(rgba[0], 16)));
    break;
  case TextureFormat::Depth24Plus:
    store<uint32_t>(dst, floatToUnorm(rgba[0], 24));
    break;
  case TextureFormat::Depth24PlusStencil8: {
    uint32_t old = load<uint32_t>(dst);
    store<uint32_t>(dst, (old & ~kDepth24Mask) | floatToUnorm(rgba[0], 24));
    break;
  }
  case TextureFormat::Depth32Float:
    store(dst, rgba[0]);
    break;
  case TextureFormat::Undefined:
    break;
  }
}

void decodeTexel(TextureFormat f, const std::byte* src, float rgba[4]) {
  rgba[0] = rgba[1] = rgba[2] = 0.0f;
  rgba[3] = 1.0f;
  auto u8 = [&](int i) { return unormToFloat(uint8_t(src[i]), 8); };
  auto s8 = [&](int i) { return srgb8ToLinear(uint8_t(src[i])); };
  switch (f) {
  case TextureFormat::R8Unorm:
    rgba[0] = u8(0);
    break;
  case TextureFormat::RG8Unorm:
    rgba[0] = u8(0), rgba[1] = u8(1);
    break;
  case TextureFormat::RGBA8Unorm:
    for (int c = 0; c < 4; ++c) rgba[c] = u8(c);
    break;
  case TextureFormat::RGBA8UnormSrgb:
    for (int c = 0; c < 3; ++c) rgba[c] = s8(c);
    rgba[3] = u8(3);
    break;
  case TextureFormat::BGRA8Unorm:
    rgba[0] = u8(2), rgba[1] = u8(1), rgba[2] = u8(0), rgba[3] = u8(3);
    break;
  case TextureFormat::BGRA8UnormSrgb:
    rgba[0] = s8(2), rgba[1] = s8(1), rgba[2] = s8(0), rgba[3] = u8(3);
    break;
  case TextureFormat::RGB10A2Unorm: {
    uint32_t v = load<uint32_t>(src);
    rgba[0] = unormToFloat(v & 1023u, 10), rgba[1] = unormToFloat((v >> 10) & 1023u, 10);
    rgba[2] = unormToFloat((v >> 20) & 1023u, 10), rgba[3] = unormToFloat(v >> 30, 2);
    break;
  }
  case TextureFormat::R16Float:
    rgba[0] = halfToFloat(load<uint16_t>(src));
    break;
  case TextureFormat::RG16Float:
    for (int c = 0; c < 2; ++c) rgba[c] = halfToFloat(load<uint16_t>(src + 2 * c));
    break;
  case TextureFormat::RGBA16Float:
    for (int c = 0; c < 4; ++c) rgba[c] = halfToFloat(load<uint16_t>(src + 2 * c));
    break;
  case TextureFormat::R32Float:
    rgba[0] = load<float>(src);
    break;
  case TextureFormat::RG32Float:
    std::memcpy(rgba, src, 8);
    break;
  case TextureFormat::RGBA32Float:
    std::memcpy(rgba, src, 16);
    break;
  case TextureFormat::RG11B10Ufloat: {
    uint32_t v = load<uint32_t>(src);
    rgba[0] = ufloatToFloat(v & 0x7ffu, 6), rgba[1] = ufloatToFloat((v >> 11) & 0x7ffu, 6);
    rgba[2] = ufloatToFloat(v >> 22, 5);
    break;
  }
  case TextureFormat::Depth16Unorm:
    rgba[0] = unormToFloat(load<uint16_t>(src), 16);
    break;
  case TextureFormat::Depth24Plus:
  case TextureFormat::Depth24PlusStencil8:
    rgba[0] = unormToFloat(load<uint32_t>(src) & kDepth24Mask, 24);
    break;
  case TextureFormat::Depth32Float:
    rgba[0] = load<float>(src);
    break;
  case TextureFormat::Undefined:
    break;
  }
}

uint8_t decodeStencil(TextureFormat f, const std::byte* src) {
  return f == TextureFormat::Depth24PlusStencil8 ? uint8_t(load<uint32_t>(src) >> 24) : 0;
}
void encodeStencil(TextureFormat f, uint8_t stencil, std::byte* dst) {
  if (f != TextureFormat::Depth24PlusStencil8) return;
  uint32_t old = load<uint32_t>(dst);
  store<uint32_t>(dst, (old & kDepth24Mask) | uint32_t(stencil) << 24);
}

std::string_view toString(TextureFormat f) {
  constexpr std::string_view names[] = {
      "undefined",       "r8unorm",         "rg8unorm",
      "rgba8unorm",      "rgba8unorm-srgb", "bgra8unorm",
      "bgra8unorm-srgb", "rgb10a2unorm",    "r16float",
      "rg16float",       "rgba16float",     "r32float",
      "rg32float",       "rgba32float",     "rg11b10ufloat",
      "depth16unorm",    "depth24plus",     "depth24plus-stencil8",
      "depth32float"};
  return names[size_t(f)];
}

std::string_view toString(CompareFunction f) {
  constexpr std::string_view names[] = {"undefined", "never",         "less",
                                        "equal",     "less-equal",    "greater",
                                        "not-equal", "greater-equal", "always"};
  return names[size_t(f)];
}

} // namespace tessera
