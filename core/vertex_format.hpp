// Vertex formats: sizes, shader base types and the conversion vertex fetch applies (WebGPU spec
// "Vertex Formats"; unorm/snorm as in the spec's conversion rules, missing components 0, 0, 0, 1).
#pragma once
#include "core/enums.hpp"
#include "core/shader.hpp"

#include <cstddef>

namespace tessera {

struct VertexFormatInfo {
  uint8_t byteSize;
  uint8_t components;
  ShaderBaseType baseType;
};
const VertexFormatInfo& vertexFormatInfo(VertexFormat f);
// Writes 4 components; integer formats store their bits (u32/i32) in the float slots.
void fetchVertexAttribute(VertexFormat f, const std::byte* src, float out[4]);

} // namespace tessera
