#include "core/vertex_format.hpp"

#include "core/half.hpp"

#include <algorithm>
#include <bit>
#include <cstring>

namespace tessera {

namespace {
using BT = ShaderBaseType;
constexpr VertexFormatInfo kInfo[] = {
    {2, 2, BT::U32}, {4, 4, BT::U32}, {2, 2, BT::I32},  {4, 4, BT::I32},  // u8x2 u8x4 s8x2 s8x4
    {2, 2, BT::F32}, {4, 4, BT::F32}, {2, 2, BT::F32},  {4, 4, BT::F32},  // unorm8 snorm8
    {4, 2, BT::U32}, {8, 4, BT::U32}, {4, 2, BT::I32},  {8, 4, BT::I32},  // u16 s16
    {4, 2, BT::F32}, {8, 4, BT::F32}, {4, 2, BT::F32},  {8, 4, BT::F32},  // unorm16 snorm16
    {4, 2, BT::F32}, {8, 4, BT::F32},                                     // float16
    {4, 1, BT::F32}, {8, 2, BT::F32}, {12, 3, BT::F32}, {16, 4, BT::F32}, // float32
    {4, 1, BT::U32}, {8, 2, BT::U32}, {12, 3, BT::U32}, {16, 4, BT::U32}, // uint32
    {4, 1, BT::I32}, {8, 2, BT::I32}, {12, 3, BT::I32}, {16, 4, BT::I32}, // sint32
};

template <class T>
T load(const std::byte* p, int i) {
  T v;
  std::memcpy(&v, p + i * sizeof(T), sizeof v);
  return v;
}
} // namespace

const VertexFormatInfo& vertexFormatInfo(VertexFormat f) { return kInfo[size_t(f)]; }

void fetchVertexAttribute(VertexFormat f, const std::byte* src, float out[4]) {
  const auto& info = vertexFormatInfo(f);
  bool integer = info.baseType != BT::F32;
  // Defaults (0,0,0,1): for integer types the 1 is an integer 1.
  out[0] = out[1] = out[2] = 0.0f;
  out[3] = integer ? std::bit_cast<float>(1u) : 1.0f;
  auto u = [&](int c, uint32_t v) { out[c] = std::bit_cast<float>(v); };
  auto s = [&](int c, int32_t v) { out[c] = std::bit_cast<float>(v); };
  for (int c = 0; c < info.components; ++c) {
    switch (f) {
    case VertexFormat::Uint8x2:
    case VertexFormat::Uint8x4:
      u(c, load<uint8_t>(src, c));
      break;
    case VertexFormat::Sint8x2:
    case VertexFormat::Sint8x4:
      s(c, load<int8_t>(src, c));
      break;
    case VertexFormat::Unorm8x2:
    case VertexFormat::Unorm8x4:
      out[c] = float(load<uint8_t>(src, c)) / 255.0f;
      break;
    case VertexFormat::Snorm8x2:
    case VertexFormat::Snorm8x4:
      out[c] = std::max(-1.0f, float(load<int8_t>(src, c)) / 127.0f);
      break;
    case VertexFormat::Uint16x2:
    case VertexFormat::Uint16x4:
      u(c, load<uint16_t>(src, c));
      break;
    case VertexFormat::Sint16x2:
    case VertexFormat::Sint16x4:
      s(c, load<int16_t>(src, c));
      break;
    case VertexFormat::Unorm16x2:
    case VertexFormat::Unorm16x4:
      out[c] = float(load<uint16_t>(src, c)) / 65535.0f;
      break;
    case VertexFormat::Snorm16x2:
    case VertexFormat::Snorm16x4:
      out[c] = std::max(-1.0f, float(load<int16_t>(src, c)) / 32767.0f);
      break;
    case VertexFormat::Float16x2:
    case VertexFormat::Float16x4:
      out[c] = halfToFloat(load<uint16_t>(src, c));
      break;
    case VertexFormat::Float32:
    case VertexFormat::Float32x2:
    case VertexFormat::Float32x3:
    case VertexFormat::Float32x4:
      out[c] = load<float>(src, c);
      break;
    case VertexFormat::Uint32:
    case VertexFormat::Uint32x2:
    case VertexFormat::Uint32x3:
    case VertexFormat::Uint32x4:
      u(c, load<uint32_t>(src, c));
      break;
    case VertexFormat::Sint32:
    case VertexFormat::Sint32x2:
    case VertexFormat::Sint32x3:
    case VertexFormat::Sint32x4:
      s(c, load<int32_t>(src, c));
      break;
    }
  }
}

} // namespace tessera
