// Shaders for the raster tests and the focused conformance cases. Each is the C++ port of an entry point in
// shading/wgsl/test_shaders.wgsl, so the conformance suite can replay the same frames on Dawn.
//   vs_color:    @location(0) position vec4f, @location(1) color vec4f -> @location(0) color
//   vs_color_instanced: as vs_color plus @location(2) per-instance offset vec4f
//   fs_color:    returns @location(0) color
//   fs_color_flat / fs_color_linear: the same input with @interpolate(flat) / (linear)
//   fs_discard:  discards where color.a < 0.5, else returns color
//   fs_depth:    returns color and writes @builtin(frag_depth) = color.a
//   fs_front:    returns (1,0,0,1) for front faces and (0,0,1,1) for back faces
//   vs_fullscreen + fs_ones: full-screen triangle writing (1,1,1,1)
//   fs_sample_texture: @group(0) @binding(0) texture_2d<f32>, @binding(1) sampler, samples at color.xy
//   fs_sample_depth:   @group(0) @binding(0) texture_depth_2d, @binding(1) sampler (misuse tests)
#pragma once
#include "core/shader.hpp"

namespace tessera::test {

ShaderModuleDescriptor testShaderModule();

} // namespace tessera::test
