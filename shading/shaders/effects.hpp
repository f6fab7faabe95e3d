// Post effects other than tone mapping: bloom (bloom.wgsl), colour grading (grade.wgsl) and FXAA
// (fxaa.wgsl). Uniform structs match the WGSL layouts byte for byte.
#pragma once
#include "core/shader.hpp"

namespace tessera::shaders {

struct BloomUniforms {
  float threshold, intensity, texelX, texelY;
};
struct GradeUniforms {
  float lift[4], gamma[4], gain[4];
  float contrast, saturation, pad[2];
};
struct FxaaUniforms {
  float texelX, texelY, pad[2];
};
static_assert(sizeof(GradeUniforms) == 64);

ShaderModuleDescriptor
bloomShaderModule(); // fs_bloom_prefilter, fs_bloom_down, fs_bloom_up, fs_bloom_composite
ShaderModuleDescriptor gradeShaderModule(); // fs_grade
ShaderModuleDescriptor fxaaShaderModule();  // fs_fxaa

// Scalar reference of the grade curve (tests compare against an independent evaluation).
void gradeColor(const GradeUniforms& u, float rgb[3]);

} // namespace tessera::shaders
