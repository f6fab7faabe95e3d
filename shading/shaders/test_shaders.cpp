#include "shading/shaders/test_shaders.hpp"

#include "shading/shaders/fullscreen_vs.hpp"
#include "shading/texture_builtins.hpp"

#include <cmath>

namespace tessera::test {

namespace {

void vs_color(VertexInvocation& v) {
  v.position = v.attributes[0];
  v.outputs[0] = v.attributes[1];
}
void vs_color_instanced(VertexInvocation& v) {
  for (int c = 0; c < 4; ++c) v.position[c] = v.attributes[0][c] + v.attributes[2][c];
  v.outputs[0] = v.attributes[1];
}

struct FsColor {
  template <int N>
  static void run(FragmentInvocation<N>& f) {
    for (int c = 0; c < 4; ++c) f.color[0][c] = f.inputs[0][c];
  }
};
struct FsDiscard {
  template <int N>
  static void run(FragmentInvocation<N>& f) {
    for (int c = 0; c < 4; ++c) f.color[0][c] = f.inputs[0][c];
    for (int i = 0; i < N; ++i)
      if (f.inputs[0][3][i] < 0.5f) f.discardMask |= 1u << i;
  }
};
struct FsDepth {
  template <int N>
  static void run(FragmentInvocation<N>& f) {
    for (int c = 0; c < 4; ++c) f.color[0][c] = f.inputs[0][c];
    f.fragDepth = f.inputs[0][3];
  }
};
struct FsFront {
  template <int N>
  static void run(FragmentInvocation<N>& f) {
    f.color[0][0] = F32<N>(f.frontFacing ? 1.0f : 0.0f);
    f.color[0][1] = F32<N>(0.0f);
    f.color[0][2] = F32<N>(f.frontFacing ? 0.0f : 1.0f);
    f.color[0][3] = F32<N>(1.0f);
  }
};
struct FsOnes {
  template <int N>
  static void run(FragmentInvocation<N>& f) {
    for (int c = 0; c < 4; ++c) f.color[0][c] = F32<N>(1.0f);
  }
};
struct FsSampleTexture {
  template <int N>
  static void run(FragmentInvocation<N>& f) {
    // textureSample(t, s, in.uv.xy) at the input as it arrives (it can run on packed lanes).
    auto c = wgsl::textureSampleAtInput(f.bindings->texture(0, 0), f.bindings->sampler(0, 1), f, 0);
    f.color[0][0] = c.x, f.color[0][1] = c.y, f.color[0][2] = c.z, f.color[0][3] = c.w;
  }
};

struct FsLoadTexture {
  template <int N>
  static void run(FragmentInvocation<N>& f) {
    const TextureView& t = f.bindings->texture(0, 0);
    float w = float(t.width()), h = float(t.height());
    F32<N> x, y;
    for (int i = 0; i < N; ++i) {
      x[i] = minNum(maxNum(f.inputs[0][0][i] * w, 0.0f), w - 1.0f);
      y[i] = minNum(maxNum(f.inputs[0][1][i] * h, 0.0f), h - 1.0f);
    }
    auto c = wgsl::textureLoad(t, x, y);
    f.color[0][0] = c.x, f.color[0][1] = c.y, f.color[0][2] = c.z, f.color[0][3] = c.w;
  }
};

// The entry points without derivatives, or with those of input 0 alone, allow packed lanes
// (EntryPoint::packsLanes), so the raster tests run that path (fs_load_texture keeps the quads').
EntryPoint colorFs(EntryPoint e, InterpolationType interp = InterpolationType::Perspective) {
  e.inputs = {{0, ShaderBaseType::F32, 4, interp}};
  e.outputs = {{0, ShaderBaseType::F32, 4}};
  e.packsLanes = true;
  return e;
}

} // namespace

ShaderModuleDescriptor testShaderModule() {
  using K = BindingReflection::Kind;
  EntryPoint vs{"vs_color", ShaderStageKind::Vertex};
  vs.vertex = &vs_color;
  vs.inputs = {{0, ShaderBaseType::F32, 4}, {1, ShaderBaseType::F32, 4}};
  vs.outputs = {{0, ShaderBaseType::F32, 4}};
  EntryPoint vsFlat = vs;
  vsFlat.name = "vs_color_flat";
  vsFlat.outputs = {{0, ShaderBaseType::F32, 4, InterpolationType::Flat}};
  EntryPoint vsLinear = vs;
  vsLinear.name = "vs_color_linear";
  vsLinear.outputs = {{0, ShaderBaseType::F32, 4, InterpolationType::Linear}};
  EntryPoint vsi{"vs_color_instanced", ShaderStageKind::Vertex};
  vsi.vertex = &vs_color_instanced;
  vsi.inputs = {
      {0, ShaderBaseType::F32, 4}, {1, ShaderBaseType::F32, 4}, {2, ShaderBaseType::F32, 4}};
  vsi.outputs = {{0, ShaderBaseType::F32, 4}};
  EntryPoint ones = fragmentEntry<FsOnes>("fs_ones");
  ones.outputs = {{0, ShaderBaseType::F32, 4}};
  EntryPoint tex = colorFs(blockFragmentEntry<FsSampleTexture>("fs_sample_texture"));
  tex.bindings = {{0, 0, K::Texture, TextureViewDimension::D2, TextureSampleType::Float, 0},
                  {0, 1, K::Sampler, {}, {}, 0}};
  tex.textureSamplerPairs = {{0, 0, 0, 1}};
  tex.derivativeInput = 0;
  EntryPoint depthTex = colorFs(fragmentEntry<FsSampleTexture>("fs_sample_depth"));
  depthTex.bindings = {
      {0, 0, K::DepthTexture, TextureViewDimension::D2, TextureSampleType::Depth, 0},
      {0, 1, K::Sampler, {}, {}, 0}};
  depthTex.textureSamplerPairs = {{0, 0, 0, 1}};
  depthTex.derivativeInput = 0;
  EntryPoint load = colorFs(fragmentEntry<FsLoadTexture>("fs_load_texture"));
  load.packsLanes = false;
  load.bindings = {
      {0, 0, K::Texture, TextureViewDimension::D2, TextureSampleType::UnfilterableFloat, 0}};
  EntryPoint fsDepth = colorFs(fragmentEntry<FsDepth>("fs_depth"));
  fsDepth.writesFragDepth = true;
  EntryPoint fsDiscard = colorFs(fragmentEntry<FsDiscard>("fs_discard"));
  fsDiscard.usesDiscard = true;
  EntryPoint front = fragmentEntry<FsFront>("fs_front");
  front.outputs = {{0, ShaderBaseType::F32, 4}};
  ones.packsLanes = front.packsLanes = true;
  return {"test shaders",
          "test_shaders.wgsl",
          {vs, vsFlat, vsLinear, vsi, shaders::fullscreenVertexEntry(),
           colorFs(blockFragmentEntry<FsColor>("fs_color")),
           colorFs(blockFragmentEntry<FsColor>("fs_color_flat"), InterpolationType::Flat),
           colorFs(blockFragmentEntry<FsColor>("fs_color_linear"), InterpolationType::Linear),
           fsDiscard, fsDepth, front, ones, tex, depthTex, load}};
}

} // namespace tessera::test
