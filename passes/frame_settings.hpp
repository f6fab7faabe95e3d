// What one frame asks for: size, sample count, the effect list and each effect's parameters.
// The effect list alone decides which passes and targets the frame graph contains.
#pragma once
#include "shading/shaders/pbr.hpp"
#include "shading/shaders/post.hpp"

#include <cstdint>
#include <string>
#include <vector>

namespace tessera {

struct Effects {
  bool ssao = false, ssr = false, bloom = false, tonemap = false, grade = false, fxaa = false;
  bool any() const { return ssao || ssr || bloom || tonemap || grade || fxaa; }
  bool post() const { return bloom || tonemap || grade || fxaa; }
};
// Parses "ssao,bloom,tonemap" or "none"; throws std::invalid_argument naming a bad entry.
Effects parseEffects(const std::string& list);
std::string toString(const Effects& e);

struct SsaoParams {
  uint32_t samples = 16;   // hemisphere kernel size (4..64)
  float radius = 0.5f;     // world units
  float bias = 0.025f;     // depth bias against self-occlusion
  uint32_t blurRadius = 2; // 4x4 box blur (depth-aware) around each pixel
};
struct SsrParams {
  uint32_t steps = 64;
  float thickness = 0.2f;
  float maxDistance = 8.0f;
};
struct BloomParams {
  float threshold = 1.0f;
  float intensity = 0.6f;
  uint32_t levels = 5;
};
struct GradeParams {
  float contrast = 1.0f, saturation = 1.0f;
  float lift[3] = {0, 0, 0}, gamma[3] = {1, 1, 1}, gain[3] = {1, 1, 1};
};

struct FrameSettings {
  uint32_t width = 640, height = 360;
  uint32_t msaa = 1;
  Effects effects;
  float exposure = 1.0f;
  shaders::ToneMapOperator toneMap = shaders::ToneMapOperator::AcesFit;
  SsaoParams ssao;
  SsrParams ssr;
  BloomParams bloom;
  GradeParams grade;
  // Arithmetic of the PBR shading (accuracy knob): exact IEEE float, fast approximations or the
  // double-precision reference.
  shaders::ShadingArithmetic arithmetic = shaders::ShadingArithmetic::Exact;
  // Output colour format: rgba16float for EXR (linear), rgba8unorm-srgb for PNG.
  TextureFormat outputFormat = TextureFormat::RGBA16Float;
};

} // namespace tessera

namespace tessera {

// Frame size limits, checked before any allocation (tessera render --size 100000x100000 is an
// error, not an out-of-memory kill). Width and height follow WebGPU's maxTextureDimension2D; the
// pixel cap bounds the render targets of the heaviest graph (G-buffer, SSAO, post chain, about
// 60 bytes per pixel) to about 4 GiB.
struct FrameLimits {
  uint32_t maxDimension = 16384;
  uint64_t maxPixels = uint64_t(8192) * 8192;
};
// Throws std::invalid_argument naming the limit broken.
void checkFrameLimits(const FrameSettings& s, const FrameLimits& limits = {});

} // namespace tessera
