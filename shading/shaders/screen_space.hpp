// SSAO (ssao.wgsl: fs_ssao, fs_ssao_blur) and SSR (ssr.wgsl: fs_ssr). Uniform structs match the
// WGSL layouts; kernels are generated on the CPU by ssaoKernel().
#pragma once
#include "core/shader.hpp"
#include "shading/wgsl_math.hpp"

#include <vector>

namespace tessera::shaders {

// The kernel array has 64 entries: the largest sample count the accuracy knob offers.
constexpr uint32_t kMaxSsaoSamples = 64;

struct SsaoUniforms {
  wgsl::mat4x4f projection, inverseProjection;
  wgsl::vec4f kernel[kMaxSsaoSamples];
  float radius, bias;
  uint32_t sampleCount, blurRadius;
  float width, height, pad[2];
};
struct SsrUniforms {
  wgsl::mat4x4f projection, inverseProjection;
  uint32_t steps;
  float thickness, maxDistance, width, height, pad[3];
};
static_assert(sizeof(SsaoUniforms) == 128 + 1024 + 32);
static_assert(sizeof(SsrUniforms) == 160);

// A deterministic hemisphere kernel (z >= 0), denser near the origin (scale lerp(0.1, 1, t^2)).
std::vector<wgsl::vec4f> ssaoKernel(uint32_t count);

// fs_ssao's test and texel for one kernel sample, across lanes: the lanes whose sample is in
// front of the camera (clip w > 0) and on screen (suv in [0, 1)^2), and for those lanes the
// texel load_depth reads, clamp(vec2i(suv * size), 0, size - 1), as floats (0 elsewhere).
// Exposed for tests/shading/ssao_test.cpp.
template <int N>
LaneMask ssaoSampleTexels(const F32<N>& w, const F32<N>& su, const F32<N>& sv, float width,
                          float height, F32<N>& qx, F32<N>& qy);

ShaderModuleDescriptor ssaoShaderModule();
ShaderModuleDescriptor ssrShaderModule();

} // namespace tessera::shaders
