// C++ port of shading/wgsl/pbr.wgsl; function names match the WGSL.
#include "shading/shaders/pbr.hpp"

#include "shading/brdf.hpp"
#include "shading/lighting.hpp"
#include "shading/shaders/fullscreen_vs.hpp"
#include "shading/texture_builtins.hpp"

namespace tessera::shaders {

using namespace wgsl;

namespace {

// @vertex fn vs_main
void vs_main(VertexInvocation& v) {
  const auto& frame = v.bindings->uniform<FrameUniforms>(0, 0);
  const auto& obj = v.bindings->uniform<ObjectUniforms>(1, 0);
  auto& a = v.attributes;
  vec4f world = obj.model * vec4f(a[0][0], a[0][1], a[0][2], 1.0f);
  vec4f clip = frame.viewProj * world;
  vec4f n = obj.normalMatrix * vec4f(a[1][0], a[1][1], a[1][2], 0.0f);
  vec4f t = obj.model * vec4f(a[3][0], a[3][1], a[3][2], 0.0f);
  v.position = {clip.x, clip.y, clip.z, clip.w};
  v.outputs[0] = {world.x, world.y, world.z, 0.0f};
  v.outputs[1] = {n.x, n.y, n.z, 0.0f};
  v.outputs[2] = {a[2][0], a[2][1], 0.0f, 0.0f};
  v.outputs[3] = {t.x, t.y, t.z, a[3][3]};
}

// fn perturb_normal: tangent-space normal map (green = +Y), scaled per glTF normalTexture.scale.
// Degenerate inputs (zero normal, zero tangent, a (0,0,0) texel) fall back to the geometric
// normal rather than producing NaN.
template <class T>
Vec3<T> perturb_normal(const Vec3<T>& nGeom, const Vec4<T>& tangent, const Vec3<T>& texel, float scale) {
  T nlen2 = dot(nGeom, nGeom);
  Vec3<T> n = nGeom * inverseSqrt(max(nlen2, T(1e-20f)));
  Vec3<T> t3(tangent.x, tangent.y, tangent.z);
  // Gram-Schmidt so the basis stays orthonormal after interpolation.
  Vec3<T> t = t3 - n * dot(n, t3);
  T tlen2 = dot(t, t);
  t = t * inverseSqrt(max(tlen2, T(1e-20f)));
  Vec3<T> b = cross(n, t) * tangent.w;
  Vec3<T> m(texel.x * T(2.0f) - T(1.0f), texel.y * T(2.0f) - T(1.0f), texel.z * T(2.0f) - T(1.0f));
  m.x = m.x * T(scale);
  m.y = m.y * T(scale);
  Vec3<T> p = t * m.x + b * m.y + n * m.z;
  T plen2 = dot(p, p);
  Vec3<T> pn = p * inverseSqrt(max(plen2, T(1e-20f)));
  // Lanes whose normal, tangent or texel is degenerate keep the geometric normal.
  Vec3<T> result;
  for (int i = 0; i < int(sizeof(T) / sizeof(float)); ++i) {
    auto lane = [&](const T& v) -> float { if constexpr (std::is_same_v<T, float>) return v; else return v[i]; };
    bool ok = lane(tlen2) > 1e-12f && lane(plen2) > 1e-12f && lane(nlen2) > 1e-20f;
    float rx = ok ? lane(pn.x) : (lane(nlen2) > 1e-20f ? lane(n.x) : 0.0f);
    float ry = ok ? lane(pn.y) : (lane(nlen2) > 1e-20f ? lane(n.y) : 0.0f);
    float rz = ok ? lane(pn.z) : (lane(nlen2) > 1e-20f ? lane(n.z) : 1.0f);
    if constexpr (std::is_same_v<T, float>) result = {rx, ry, rz};
    else result.x[i] = rx, result.y[i] = ry, result.z[i] = rz;
  }
  return result;
}

// Material inputs shared by fs_main and fs_gbuffer.
template <int Lanes>
struct SurfaceSample {
  Vec3<F32<Lanes>> baseColor, N;
  F32<Lanes> alpha, roughness, metallic, occlusion;
};

template <int Lanes>
SurfaceSample<Lanes> sample_surface(FragmentInvocation<Lanes>& f) {
  using L = F32<Lanes>;
  const auto& mat = f.bindings->template uniform<MaterialUniforms>(0, 1);
  const Sampler& samp = f.bindings->sampler(0, 5);
  Vec3<L> nGeom(f.inputs[1][0], f.inputs[1][1], f.inputs[1][2]);
  Vec2<L> uv(f.inputs[2][0], f.inputs[2][1]);
  Vec4<L> tangent(f.inputs[3][0], f.inputs[3][1], f.inputs[3][2], f.inputs[3][3]);
  if (!f.frontFacing) nGeom = -nGeom;
  Vec4<L> albedo = textureSample(f.bindings->texture(0, 2), samp, uv);
  Vec4<L> nTexel = textureSample(f.bindings->texture(0, 3), samp, uv);
  Vec4<L> mr = textureSample(f.bindings->texture(0, 4), samp, uv);
  SurfaceSample<Lanes> s;
  s.baseColor = Vec3<L>(albedo.x * L(mat.baseColorFactor.x), albedo.y * L(mat.baseColorFactor.y),
                        albedo.z * L(mat.baseColorFactor.z));
  s.alpha = albedo.w * L(mat.baseColorFactor.w);
  s.roughness = clamp(mr.y * L(mat.roughness), L(0.0f), L(1.0f));
  s.metallic = clamp(mr.z * L(mat.metallic), L(0.0f), L(1.0f));
  s.occlusion = L(1.0f) + L(mat.occlusionStrength) * (mr.x - L(1.0f));
  s.N = perturb_normal(nGeom, tangent, Vec3<L>(nTexel.x, nTexel.y, nTexel.z), mat.normalScale);
  return s;
}

// @fragment fn fs_main (forward)
struct FsMain {
  template <int Lanes>
  static void run(FragmentInvocation<Lanes>& f) {
    using L = F32<Lanes>;
    const auto& frame = f.bindings->template uniform<FrameUniforms>(0, 0);
    const auto& mat = f.bindings->template uniform<MaterialUniforms>(0, 1);
    SurfaceSample<Lanes> s = sample_surface(f);
    Vec3<L> worldPos(f.inputs[0][0], f.inputs[0][1], f.inputs[0][2]);
    Vec3<L> toCam = Vec3<L>(L(frame.cameraPos.x), L(frame.cameraPos.y), L(frame.cameraPos.z)) - worldPos;
    Vec3<L> V = toCam * inverseSqrt(max(dot(toCam, toCam), L(1e-20f)));
    Vec3<L> color = shade_lights(frame, s.baseColor, s.metallic, s.roughness, s.N, V, worldPos);
    // The guide's ambient term: ambient * albedo * occlusion.
    color = color + Vec3<L>(L(frame.ambient.x), L(frame.ambient.y), L(frame.ambient.z)) * s.baseColor * s.occlusion;
    color = color + Vec3<L>(L(mat.emissive.x), L(mat.emissive.y), L(mat.emissive.z));
    f.color[0][0] = color.x, f.color[0][1] = color.y, f.color[0][2] = color.z, f.color[0][3] = s.alpha;
  }
};

// @fragment fn fs_gbuffer
struct FsGBuffer {
  template <int Lanes>
  static void run(FragmentInvocation<Lanes>& f) {
    using L = F32<Lanes>;
    const auto& frame = f.bindings->template uniform<FrameUniforms>(0, 0);
    const auto& mat = f.bindings->template uniform<MaterialUniforms>(0, 1);
    SurfaceSample<Lanes> s = sample_surface(f);
    Vec4<L> nv = frame.view * Vec4<L>(s.N, L(0.0f));
    Vec3<L> n = normalize(Vec3<L>(nv.x, nv.y, nv.z));
    f.color[0][0] = n.x, f.color[0][1] = n.y, f.color[0][2] = n.z, f.color[0][3] = L(1.0f);
    f.color[1][0] = s.baseColor.x, f.color[1][1] = s.baseColor.y, f.color[1][2] = s.baseColor.z, f.color[1][3] = L(1.0f);
    f.color[2][0] = s.occlusion, f.color[2][1] = s.roughness, f.color[2][2] = s.metallic, f.color[2][3] = L(1.0f);
    f.color[3][0] = L(mat.emissive.x), f.color[3][1] = L(mat.emissive.y), f.color[3][2] = L(mat.emissive.z);
    f.color[3][3] = L(1.0f);
  }
};

// @fragment fn fs_deferred: lights the G-buffer; world position rebuilt from depth.
struct FsDeferred {
  template <int Lanes>
  static void run(FragmentInvocation<Lanes>& f) {
    const auto& frame = f.bindings->template uniform<FrameUniforms>(0, 0);
    const auto& du = f.bindings->template uniform<DeferredUniforms>(2, 6);
    const BindingTable& b = *f.bindings;
    for (int i = 0; i < Lanes; ++i) {
      int px = int(f.position[0][i]), py = int(f.position[1][i]);
      float depth = loadTexel(b.texture(2, 4), px, py, 0, 0).x;
      auto out = [&](vec3f c) {
        f.color[0][0][i] = c.x, f.color[0][1][i] = c.y, f.color[0][2][i] = c.z, f.color[0][3][i] = 1.0f;
      };
      if (depth >= 1.0f) {
        out({0, 0, 0});
        continue;
      }
      float u = f.inputs[0][0][i], v = f.inputs[0][1][i];
      vec4f wh = du.invViewProj * vec4f(u * 2.0f - 1.0f, 1.0f - v * 2.0f, depth, 1.0f);
      vec3f worldPos = vec3f(wh.x, wh.y, wh.z) / wh.w;
      vec3f nView = loadTexel(b.texture(2, 0), px, py, 0, 0).xyz();
      vec4f nw = du.invView * vec4f(nView, 0.0f);
      vec3f N = normalize(vec3f(nw.x, nw.y, nw.z));
      vec3f baseColor = loadTexel(b.texture(2, 1), px, py, 0, 0).xyz();
      vec4f m = loadTexel(b.texture(2, 2), px, py, 0, 0);
      vec3f toCam = vec3f(frame.cameraPos.x, frame.cameraPos.y, frame.cameraPos.z) - worldPos;
      vec3f V = toCam * inverseSqrt(max(dot(toCam, toCam), 1e-20f));
      vec3f color = shade_lights(frame, baseColor, m.z, m.y, N, V, worldPos);
      float ao = du.useAo > 0.5f ? loadTexel(b.texture(2, 5), px, py, 0, 0).x : 1.0f;
      color = color + vec3f(frame.ambient.x, frame.ambient.y, frame.ambient.z) * baseColor * (m.x * ao);
      color = color + loadTexel(b.texture(2, 3), px, py, 0, 0).xyz();
      out(color);
    }
  }
};

} // namespace

ShaderModuleDescriptor pbrShaderModule() {
  using K = BindingReflection::Kind;
  ShaderModuleDescriptor m{"pbr", "pbr.wgsl", {}};
  EntryPoint vs;
  vs.name = "vs_main";
  vs.stage = ShaderStageKind::Vertex;
  vs.vertex = &vs_main;
  vs.bindings = {{0, 0, K::UniformBuffer, {}, {}, sizeof(FrameUniforms)},
                 {1, 0, K::UniformBuffer, {}, {}, sizeof(ObjectUniforms)}};
  vs.inputs = {{0, ShaderBaseType::F32, 3}, {1, ShaderBaseType::F32, 3}, {2, ShaderBaseType::F32, 2},
               {3, ShaderBaseType::F32, 4}};
  vs.outputs = {{0, ShaderBaseType::F32, 3}, {1, ShaderBaseType::F32, 3}, {2, ShaderBaseType::F32, 2},
                {3, ShaderBaseType::F32, 4}};
  EntryPoint fs = fragmentEntry<FsMain>("fs_main");
  fs.bindings = {{0, 0, K::UniformBuffer, {}, {}, sizeof(FrameUniforms)},
                 {0, 1, K::UniformBuffer, {}, {}, sizeof(MaterialUniforms)},
                 {0, 2, K::Texture, TextureViewDimension::D2, TextureSampleType::Float, 0},
                 {0, 3, K::Texture, TextureViewDimension::D2, TextureSampleType::Float, 0},
                 {0, 4, K::Texture, TextureViewDimension::D2, TextureSampleType::Float, 0},
                 {0, 5, K::Sampler, {}, {}, 0}};
  fs.textureSamplerPairs = {{0, 2, 0, 5}, {0, 3, 0, 5}, {0, 4, 0, 5}};
  fs.inputs = vs.outputs;
  fs.outputs = {{0, ShaderBaseType::F32, 4}};
  EntryPoint gb = fragmentEntry<FsGBuffer>("fs_gbuffer");
  gb.bindings = fs.bindings;
  gb.textureSamplerPairs = fs.textureSamplerPairs;
  gb.inputs = fs.inputs;
  gb.outputs = {{0, ShaderBaseType::F32, 4}, {1, ShaderBaseType::F32, 4}, {2, ShaderBaseType::F32, 4}, {3, ShaderBaseType::F32, 4}};
  EntryPoint def = fragmentEntry<FsDeferred>("fs_deferred");
  auto tex = [](uint32_t b, BindingReflection::Kind k = BindingReflection::Kind::Texture) {
    return BindingReflection{2, b, k, TextureViewDimension::D2, TextureSampleType::Float, 0};
  };
  def.bindings = {{0, 0, K::UniformBuffer, {}, {}, sizeof(FrameUniforms)}, tex(0), tex(1), tex(2), tex(3),
                  tex(4, K::DepthTexture), tex(5), {2, 6, K::UniformBuffer, {}, {}, sizeof(DeferredUniforms)}};
  def.inputs = {{0, ShaderBaseType::F32, 2}};
  def.outputs = {{0, ShaderBaseType::F32, 4}};
  m.entryPoints = {vs, fs, gb, fullscreenVertexEntry(), def};
  return m;
}

} // namespace tessera::shaders
