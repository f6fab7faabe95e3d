// WebGPU's default limits (the spec's "Limits" table), which Tessera enforces as a WebGPU device
// without requested limits does, plus Tessera's own resource limit for allocations.
#pragma once
#include <cstdint>

namespace tessera {

struct Limits {
  uint32_t maxTextureDimension2D = 16384; // spec default; 16384x16384 targets are a tested case
  uint32_t maxTextureArrayLayers = 256;
  uint32_t maxBindGroups = 4;
  uint32_t maxBindingsPerBindGroup = 1000;
  uint32_t maxVertexBuffers = 8;
  uint32_t maxVertexAttributes = 16;
  uint32_t maxVertexBufferArrayStride = 2048;
  uint32_t maxInterStageShaderVariables = 16;
  uint32_t maxColorAttachments = 8;
  uint64_t maxBufferSize = 268435456; // 256 MiB, the spec default
  uint64_t maxUniformBufferBindingSize = 65536;
  uint32_t minUniformBufferOffsetAlignment = 256;
  // Not a WebGPU limit: the most memory one texture may take, checked before allocating so a
  // huge request is a clear OutOfMemory error rather than a kill. 16384^2 rgba32float is 4 GiB.
  uint64_t maxTextureBytes = uint64_t(4) << 30;
};

// Fixed array sizes in the shader interface; they equal the default limits above.
constexpr int kMaxColorAttachments = 8;
constexpr int kMaxInterStageLocations = 16;
constexpr int kMaxVertexAttributes = 16;
constexpr int kMaxVertexBuffers = 8;
constexpr int kMaxBindGroups = 4;

} // namespace tessera
