// Texel decode for the sampled formats, inline: the same arithmetic as decodeTexel (unorm through
// the v / 255 table, sRGB through its table, half by bits), which handles every other format.
// textureLoad and every filter tap end here, so the per-format switch must not be a call.
#pragma once
#include "core/format.hpp"
#include "core/half.hpp"
#include "shading/wgsl_math.hpp"

#include <cstring>

namespace tessera::wgsl {

inline vec4f decodeTexelInline(TextureFormat format, const std::byte* p) {
  static const float* const unorm8 = unorm8DecodeTable();
  static const float* const srgb8 = srgb8DecodeTable();
  switch (format) {
  case TextureFormat::R8Unorm:
    return {unorm8[uint8_t(p[0])], 0.0f, 0.0f, 1.0f};
  case TextureFormat::RGBA8Unorm:
    return {unorm8[uint8_t(p[0])], unorm8[uint8_t(p[1])], unorm8[uint8_t(p[2])],
            unorm8[uint8_t(p[3])]};
  case TextureFormat::RGBA8UnormSrgb:
    return {srgb8[uint8_t(p[0])], srgb8[uint8_t(p[1])], srgb8[uint8_t(p[2])],
            unorm8[uint8_t(p[3])]};
  case TextureFormat::RGBA16Float: {
    uint16_t h[4];
    std::memcpy(h, p, 8);
    return {halfToFloat(h[0]), halfToFloat(h[1]), halfToFloat(h[2]), halfToFloat(h[3])};
  }
  case TextureFormat::R32Float:
  case TextureFormat::Depth32Float: {
    float v;
    std::memcpy(&v, p, 4);
    return {v, 0.0f, 0.0f, 1.0f};
  }
  case TextureFormat::RGBA32Float: {
    float v[4];
    std::memcpy(v, p, 16);
    return {v[0], v[1], v[2], v[3]};
  }
  default: {
    float v[4];
    decodeTexel(format, p, v);
    return {v[0], v[1], v[2], v[3]};
  }
  }
}

} // namespace tessera::wgsl
