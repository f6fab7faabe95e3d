// The PBR material shader (shading/wgsl/pbr.wgsl ported function by function). Bind group 0:
// 0 frame uniforms (camera/transform matrices, lights; vertex + fragment), 1 material uniforms,
// 2 albedo (rgba8unorm-srgb), 3 normal map (rgba8unorm), 4 metallic-roughness (rgba8unorm:
// R occlusion, G roughness, B metallic), 5 a filtering sampler; group 1 binding 0 the object's
// model matrices. Vertex buffer 0: position f32x3, normal f32x3, uv f32x2, tangent f32x4.
#pragma once
#include "core/shader.hpp"
#include "shading/wgsl_math.hpp"
#include <optional>
#include <string_view>

namespace tessera::shaders {

using wgsl::mat4x4f;
using wgsl::vec4f;

// Punctual light (KHR_lights_punctual): type 0 directional (intensity in lux), 1 point and
// 2 spot (candela). range 0 means infinite.
struct GpuLight {
  vec4f positionType;   // xyz position (world), w type
  vec4f directionRange; // xyz direction the light points in, w range
  vec4f colorIntensity; // rgb colour (linear), w intensity
  vec4f cone;           // x cos(innerConeAngle), y cos(outerConeAngle)
};

// kMaxLights bounds the uniform array; 4 lights cover every sample scene and keep the frame
// uniform buffer at 400 bytes.
constexpr int kMaxLights = 4;

struct FrameUniforms { // @group(0) @binding(0)
  mat4x4f viewProj;
  mat4x4f view;
  vec4f cameraPos; // xyz world position
  vec4f ambient;   // rgb ambient radiance, w = light count
  GpuLight lights[kMaxLights];
};

struct MaterialUniforms { // @group(0) @binding(1)
  vec4f baseColorFactor;
  vec4f emissive; // rgb emissive (linear), w unused
  float metallic, roughness, normalScale, occlusionStrength;
};

struct ObjectUniforms { // @group(1) @binding(0)
  mat4x4f model;
  mat4x4f normalMatrix; // inverse transpose of model (upper 3x3 used)
};

static_assert(sizeof(FrameUniforms) == 416);
static_assert(sizeof(MaterialUniforms) == 48);

// Uniforms of fs_deferred (@group(2) @binding(6)).
struct DeferredUniforms {
  mat4x4f invViewProj;
  mat4x4f invView;
  float width, height, useAo, pad;
};

// Entry points: vs_main, fs_main (forward), fs_gbuffer (4 targets: view normal rgba16float,
// albedo rgba8unorm-srgb, material rgba8unorm, emissive rgba16float), vs_fullscreen + fs_deferred.
// The arithmetic the PBR fragment entry points (fs_main, fs_gbuffer, fs_deferred) run in, the
// shading-arithmetic accuracy knob: Exact is IEEE float with libm (the WGSL's meaning), Fast the
// approximations of shading/fast_math.hpp, Reference double precision throughout the shading
// (texture filtering and the attachments stay as the formats define them).
enum class ShadingArithmetic : uint8_t { Exact, Fast, Reference };
std::string_view toString(ShadingArithmetic a);
std::optional<ShadingArithmetic> parseShadingArithmetic(std::string_view s);

ShaderModuleDescriptor pbrShaderModule(ShadingArithmetic arithmetic = ShadingArithmetic::Exact);

} // namespace tessera::shaders
