// WebGPU enums and flag sets with the specification's names (GPUTextureFormat "rgba8unorm" is
// TextureFormat::RGBA8Unorm, as in webgpu.h) so a WebGPU program ports line by line.
#pragma once
#include <cstdint>
#include <string_view>

namespace tessera {

enum class TextureFormat : uint8_t {
  Undefined,
  R8Unorm,
  RG8Unorm,
  RGBA8Unorm,
  RGBA8UnormSrgb,
  BGRA8Unorm,
  BGRA8UnormSrgb,
  RGB10A2Unorm,
  R16Float,
  RG16Float,
  RGBA16Float,
  R32Float,
  RG32Float,
  RGBA32Float,
  RG11B10Ufloat,
  Depth16Unorm,
  Depth24Plus,
  Depth24PlusStencil8,
  Depth32Float,
};

enum class TextureDimension : uint8_t { D1, D2, D3 };
enum class TextureViewDimension : uint8_t { Undefined, D1, D2, D2Array, Cube, CubeArray, D3 };
enum class TextureAspect : uint8_t { All, StencilOnly, DepthOnly };
enum class TextureSampleType : uint8_t { Float, UnfilterableFloat, Depth, Sint, Uint };

enum class AddressMode : uint8_t { ClampToEdge, Repeat, MirrorRepeat };
enum class FilterMode : uint8_t { Nearest, Linear };
enum class MipmapFilterMode : uint8_t { Nearest, Linear };
enum class SamplerBindingType : uint8_t { Filtering, NonFiltering, Comparison };
enum class BufferBindingType : uint8_t { Uniform, Storage, ReadOnlyStorage };

enum class CompareFunction : uint8_t {
  Undefined,
  Never,
  Less,
  Equal,
  LessEqual,
  Greater,
  NotEqual,
  GreaterEqual,
  Always
};

enum class PrimitiveTopology : uint8_t {
  PointList,
  LineList,
  LineStrip,
  TriangleList,
  TriangleStrip
};
enum class IndexFormat : uint8_t { Undefined, Uint16, Uint32 };
enum class FrontFace : uint8_t { CCW, CW };
enum class CullMode : uint8_t { None, Front, Back };

enum class StencilOperation : uint8_t {
  Keep,
  Zero,
  Replace,
  Invert,
  IncrementClamp,
  DecrementClamp,
  IncrementWrap,
  DecrementWrap
};

enum class BlendOperation : uint8_t { Add, Subtract, ReverseSubtract, Min, Max };
enum class BlendFactor : uint8_t {
  Zero,
  One,
  Src,
  OneMinusSrc,
  SrcAlpha,
  OneMinusSrcAlpha,
  Dst,
  OneMinusDst,
  DstAlpha,
  OneMinusDstAlpha,
  SrcAlphaSaturated,
  Constant,
  OneMinusConstant
};

enum class LoadOp : uint8_t { Undefined, Clear, Load };
enum class StoreOp : uint8_t { Undefined, Store, Discard };

enum class VertexStepMode : uint8_t { Vertex, Instance };
enum class VertexFormat : uint8_t {
  Uint8x2,
  Uint8x4,
  Sint8x2,
  Sint8x4,
  Unorm8x2,
  Unorm8x4,
  Snorm8x2,
  Snorm8x4,
  Uint16x2,
  Uint16x4,
  Sint16x2,
  Sint16x4,
  Unorm16x2,
  Unorm16x4,
  Snorm16x2,
  Snorm16x4,
  Float16x2,
  Float16x4,
  Float32,
  Float32x2,
  Float32x3,
  Float32x4,
  Uint32,
  Uint32x2,
  Uint32x3,
  Uint32x4,
  Sint32,
  Sint32x2,
  Sint32x3,
  Sint32x4,
};

enum class MapMode : uint32_t { None = 0, Read = 1, Write = 2 };

// GPUBufferUsage / GPUTextureUsage / GPUShaderStage / GPUColorWrite bit values from the spec.
namespace BufferUsage {
constexpr uint32_t MapRead = 0x0001, MapWrite = 0x0002, CopySrc = 0x0004, CopyDst = 0x0008,
                   Index = 0x0010, Vertex = 0x0020, Uniform = 0x0040, Storage = 0x0080,
                   Indirect = 0x0100, QueryResolve = 0x0200;
}
namespace TextureUsage {
constexpr uint32_t CopySrc = 0x01, CopyDst = 0x02, TextureBinding = 0x04, StorageBinding = 0x08,
                   RenderAttachment = 0x10;
}
namespace ShaderStage {
constexpr uint32_t Vertex = 0x1, Fragment = 0x2, Compute = 0x4;
}
namespace ColorWrite {
constexpr uint32_t Red = 0x1, Green = 0x2, Blue = 0x4, Alpha = 0x8, All = 0xF;
}

std::string_view toString(TextureFormat f);
std::string_view toString(CompareFunction f);

} // namespace tessera
