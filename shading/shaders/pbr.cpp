// C++ port of shading/wgsl/pbr.wgsl; function names match the WGSL.
#include "shading/shaders/pbr.hpp"

#include "shading/brdf.hpp"
#include "shading/lighting.hpp"
#include "shading/shaders/fullscreen_vs.hpp"
#include "shading/texture_builtins.hpp"

namespace tessera::shaders {

using namespace wgsl;

namespace {

// @vertex fn vs_main, for one vertex (T = float, VertexInvocation) or a lane batch of them
// (T = F32<N>, VertexLanes<N>).
struct VsMain {
  template <class T, class Invocation>
  static void run(Invocation& v) {
    const auto& frame = v.bindings->template uniform<FrameUniforms>(0, 0);
    const auto& obj = v.bindings->template uniform<ObjectUniforms>(1, 0);
    auto& a = v.attributes;
    Vec4<T> world = obj.model * Vec4<T>(a[0][0], a[0][1], a[0][2], T(1.0f));
    Vec4<T> clip = frame.viewProj * world;
    Vec4<T> n = obj.normalMatrix * Vec4<T>(a[1][0], a[1][1], a[1][2], T(0.0f));
    Vec4<T> t = obj.model * Vec4<T>(a[3][0], a[3][1], a[3][2], T(0.0f));
    v.setPosition(clip.x, clip.y, clip.z, clip.w);
    v.setOutput(0, world.x, world.y, world.z, T(0.0f));
    v.setOutput(1, n.x, n.y, n.z, T(0.0f));
    v.setOutput(2, a[2][0], a[2][1], T(0.0f), T(0.0f));
    v.setOutput(3, t.x, t.y, t.z, a[3][3]);
  }
};
void vs_main(VertexInvocation& v) { VsMain::run<float>(v); }

// fn perturb_normal: tangent-space normal map (green = +Y), scaled per glTF normalTexture.scale.
// Degenerate inputs (zero normal, zero tangent, a (0,0,0) texel) fall back to the geometric
// normal rather than producing NaN.
template <class T>
Vec3<T> perturb_normal(const Vec3<T>& nGeom, const Vec4<T>& tangent, const Vec3<T>& texel,
                       float scale) {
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
  for (int i = 0; i < laneCount<T>(); ++i) {
    auto lane = [&](const T& v) {
      if constexpr (laneCount<T>() == 1)
        return v;
      else
        return v[i];
    };
    bool ok = lane(tlen2) > 1e-12f && lane(plen2) > 1e-12f && lane(nlen2) > 1e-20f;
    auto rx = ok ? lane(pn.x) : (lane(nlen2) > 1e-20f ? lane(n.x) : 0.0f);
    auto ry = ok ? lane(pn.y) : (lane(nlen2) > 1e-20f ? lane(n.y) : 0.0f);
    auto rz = ok ? lane(pn.z) : (lane(nlen2) > 1e-20f ? lane(n.z) : 1.0f);
    if constexpr (laneCount<T>() == 1)
      result = {rx, ry, rz};
    else
      result.x[i] = rx, result.y[i] = ry, result.z[i] = rz;
  }
  return result;
}

// The arithmetic an entry point is instantiated with (ShadingArithmetic): the lane type L its
// math runs in. Inputs, texture results and outputs are float lanes and are converted at the
// edges; for Exact the conversions are copies.
template <class T, class M>
struct Arithmetic {
  template <int N>
  using L = Lanes<T, N, M>;
};
using ExactArithmetic = Arithmetic<float, ExactMath>;
using FastArithmetic = Arithmetic<float, FastMath>;
using ReferenceArithmetic = Arithmetic<double, ExactMath>;

template <class L, int N>
L in(const F32<N>& x) {
  return convertLanes<L>(x);
}
template <class L, int N>
Vec3<L> in3(const Vec4<F32<N>>& v) {
  return {in<L>(v.x), in<L>(v.y), in<L>(v.z)};
}
template <int N, class L>
F32<N> out(const L& x) {
  return convertLanes<F32<N>>(x);
}
template <int N, class L>
void write(FragmentInvocation<N>& f, int target, const Vec3<L>& c, const L& a) {
  f.color[target][0] = out<N>(c.x), f.color[target][1] = out<N>(c.y),
  f.color[target][2] = out<N>(c.z);
  f.color[target][3] = out<N>(a);
}

// Material inputs shared by fs_main and fs_gbuffer.
template <class L>
struct SurfaceSample {
  Vec3<L> baseColor, N;
  L alpha, roughness, metallic, occlusion;
};

template <class L, int Lanes>
SurfaceSample<L> sample_surface(FragmentInvocation<Lanes>& f) {
  using F = F32<Lanes>;
  const auto& mat = f.bindings->template uniform<MaterialUniforms>(0, 1);
  const Sampler& samp = f.bindings->sampler(0, 5);
  Vec3<L> nGeom(in<L>(f.inputs[1][0]), in<L>(f.inputs[1][1]), in<L>(f.inputs[1][2]));
  Vec4<L> tangent(in<L>(f.inputs[3][0]), in<L>(f.inputs[3][1]), in<L>(f.inputs[3][2]),
                  in<L>(f.inputs[3][3]));
  if (!f.frontFacing) nGeom = -nGeom;
  // textureSample(t, samp, in.uv) at the uv input (location 2) as it arrives, which lets the
  // entry points run on packed lanes (EntryPoint::packsLanes).
  Vec4<F> albedo = textureSampleAtInput(f.bindings->texture(0, 2), samp, f, 2);
  Vec4<F> nTexel = textureSampleAtInput(f.bindings->texture(0, 3), samp, f, 2);
  Vec4<F> mr = textureSampleAtInput(f.bindings->texture(0, 4), samp, f, 2);
  SurfaceSample<L> s;
  s.baseColor = Vec3<L>(in<L>(albedo.x) * L(mat.baseColorFactor.x),
                        in<L>(albedo.y) * L(mat.baseColorFactor.y),
                        in<L>(albedo.z) * L(mat.baseColorFactor.z));
  s.alpha = in<L>(albedo.w) * L(mat.baseColorFactor.w);
  s.roughness = clamp(in<L>(mr.y) * L(mat.roughness), L(0.0f), L(1.0f));
  s.metallic = clamp(in<L>(mr.z) * L(mat.metallic), L(0.0f), L(1.0f));
  s.occlusion = L(1.0f) + L(mat.occlusionStrength) * (in<L>(mr.x) - L(1.0f));
  s.N = perturb_normal(nGeom, tangent, in3<L>(nTexel), mat.normalScale);
  return s;
}

// @fragment fn fs_main (forward)
template <class A>
struct FsMain {
  template <int Lanes>
  static void run(FragmentInvocation<Lanes>& f) {
    using L = typename A::template L<Lanes>;
    const auto& frame = f.bindings->template uniform<FrameUniforms>(0, 0);
    const auto& mat = f.bindings->template uniform<MaterialUniforms>(0, 1);
    SurfaceSample<L> s = sample_surface<L>(f);
    Vec3<L> worldPos(in<L>(f.inputs[0][0]), in<L>(f.inputs[0][1]), in<L>(f.inputs[0][2]));
    Vec3<L> toCam =
        Vec3<L>(L(frame.cameraPos.x), L(frame.cameraPos.y), L(frame.cameraPos.z)) - worldPos;
    Vec3<L> V = toCam * inverseSqrt(max(dot(toCam, toCam), L(1e-20f)));
    Vec3<L> color = shade_lights(frame, s.baseColor, s.metallic, s.roughness, s.N, V, worldPos);
    // The guide's ambient term: ambient * albedo * occlusion.
    color = color + Vec3<L>(L(frame.ambient.x), L(frame.ambient.y), L(frame.ambient.z)) *
                        s.baseColor * s.occlusion;
    color = color + Vec3<L>(L(mat.emissive.x), L(mat.emissive.y), L(mat.emissive.z));
    write(f, 0, color, s.alpha);
  }
};

// @fragment fn fs_gbuffer
template <class A>
struct FsGBuffer {
  template <int Lanes>
  static void run(FragmentInvocation<Lanes>& f) {
    using L = typename A::template L<Lanes>;
    const auto& frame = f.bindings->template uniform<FrameUniforms>(0, 0);
    const auto& mat = f.bindings->template uniform<MaterialUniforms>(0, 1);
    SurfaceSample<L> s = sample_surface<L>(f);
    Vec4<L> nv = frame.view * Vec4<L>(s.N, L(0.0f));
    Vec3<L> n = normalize(Vec3<L>(nv.x, nv.y, nv.z));
    write(f, 0, n, L(1.0f));
    write(f, 1, s.baseColor, L(1.0f));
    write(f, 2, Vec3<L>(s.occlusion, s.roughness, s.metallic), L(1.0f));
    write(f, 3, Vec3<L>(L(mat.emissive.x), L(mat.emissive.y), L(mat.emissive.z)), L(1.0f));
  }
};

// @fragment fn fs_deferred: lights the G-buffer; world position rebuilt from depth. Runs across
// lanes; sky lanes (depth 1) write black, as the WGSL's early return does.
template <class A>
struct FsDeferred {
  template <int Lanes>
  static void run(FragmentInvocation<Lanes>& f) {
    using L = typename A::template L<Lanes>;
    using F = F32<Lanes>;
    const auto& frame = f.bindings->template uniform<FrameUniforms>(0, 0);
    const auto& du = f.bindings->template uniform<DeferredUniforms>(2, 6);
    const BindingTable& b = *f.bindings;
    const F& px = f.position[0];
    const F& py = f.position[1];
    const F depthF = textureLoad(b.texture(2, 4), px, py).x;
    const LaneMask sky = ~lessThan(depthF, F(1.0f));
    if ((f.activeMask & ~sky) == 0) return write(f, 0, Vec3<L>(L(0.0f)), L(1.0f));
    const L depth = in<L>(depthF), u = in<L>(f.inputs[0][0]), v = in<L>(f.inputs[0][1]);
    Vec4<L> wh =
        du.invViewProj * Vec4<L>(u * L(2.0f) - L(1.0f), L(1.0f) - v * L(2.0f), depth, L(1.0f));
    Vec3<L> worldPos = Vec3<L>(wh.x, wh.y, wh.z) / wh.w;
    Vec4<L> nw = du.invView * Vec4<L>(in3<L>(textureLoad(b.texture(2, 0), px, py)), L(0.0f));
    Vec3<L> N = normalize(Vec3<L>(nw.x, nw.y, nw.z));
    Vec3<L> baseColor = in3<L>(textureLoad(b.texture(2, 1), px, py));
    Vec4<F> mF = textureLoad(b.texture(2, 2), px, py);
    Vec3<L> m = in3<L>(mF); // occlusion, roughness, metallic
    Vec3<L> toCam =
        Vec3<L>(L(frame.cameraPos.x), L(frame.cameraPos.y), L(frame.cameraPos.z)) - worldPos;
    Vec3<L> V = toCam * inverseSqrt(max(dot(toCam, toCam), L(1e-20f)));
    Vec3<L> color = shade_lights(frame, baseColor, m.z, m.y, N, V, worldPos);
    L ao = du.useAo > 0.5f ? in<L>(textureLoad(b.texture(2, 5), px, py).x) : L(1.0f);
    color = color + Vec3<L>(L(frame.ambient.x), L(frame.ambient.y), L(frame.ambient.z)) *
                        baseColor * (m.x * ao);
    color = color + in3<L>(textureLoad(b.texture(2, 3), px, py));
    const L zero(0.0f);
    write(
        f, 0,
        Vec3<L>(select(color.x, zero, sky), select(color.y, zero, sky), select(color.z, zero, sky)),
        L(1.0f));
  }
};

template <class A>
void addFragmentEntries(ShaderModuleDescriptor& m, const EntryPoint& fsTemplate,
                        const EntryPoint& gbTemplate, const EntryPoint& defTemplate) {
  EntryPoint fs = fragmentEntry<FsMain<A>>("fs_main"),
             gb = fragmentEntry<FsGBuffer<A>>("fs_gbuffer"),
             def = fragmentEntry<FsDeferred<A>>("fs_deferred");
  for (auto [e, t] : {std::pair{&fs, &fsTemplate}, {&gb, &gbTemplate}, {&def, &defTemplate}}) {
    e->bindings = t->bindings, e->textureSamplerPairs = t->textureSamplerPairs;
    e->inputs = t->inputs, e->outputs = t->outputs;
  }
  // fs_main and fs_gbuffer take derivatives only of the uv input (their textureSample calls);
  // fs_deferred runs full-screen, where no quad has a helper lane.
  for (EntryPoint* e : {&fs, &gb}) e->packsLanes = true, e->derivativeInput = 2;
  m.entryPoints.insert(m.entryPoints.end(), {fs, gb, def});
}

} // namespace

std::string_view toString(ShadingArithmetic a) {
  switch (a) {
  case ShadingArithmetic::Exact:
    return "exact";
  case ShadingArithmetic::Fast:
    return "fast";
  case ShadingArithmetic::Reference:
    return "reference";
  }
  return "exact";
}

std::optional<ShadingArithmetic> parseShadingArithmetic(std::string_view s) {
  for (ShadingArithmetic a :
       {ShadingArithmetic::Exact, ShadingArithmetic::Fast, ShadingArithmetic::Reference})
    if (s == toString(a)) return a;
  return std::nullopt;
}

ShaderModuleDescriptor pbrShaderModule(ShadingArithmetic arithmetic) {
  using K = BindingReflection::Kind;
  ShaderModuleDescriptor m{"pbr", "pbr.wgsl", {}};
  EntryPoint vs;
  vs.name = "vs_main";
  vs.stage = ShaderStageKind::Vertex;
  vs.vertex = &vs_main;
  vs.vertexSimd = &runVertexSimd<VsMain>;
  vs.bindings = {{0, 0, K::UniformBuffer, {}, {}, sizeof(FrameUniforms)},
                 {1, 0, K::UniformBuffer, {}, {}, sizeof(ObjectUniforms)}};
  vs.inputs = {{0, ShaderBaseType::F32, 3},
               {1, ShaderBaseType::F32, 3},
               {2, ShaderBaseType::F32, 2},
               {3, ShaderBaseType::F32, 4}};
  vs.outputs = {{0, ShaderBaseType::F32, 3},
                {1, ShaderBaseType::F32, 3},
                {2, ShaderBaseType::F32, 2},
                {3, ShaderBaseType::F32, 4}};
  // Reflection of the three fragment entry points (the same for every arithmetic).
  EntryPoint fs;
  fs.bindings = {{0, 0, K::UniformBuffer, {}, {}, sizeof(FrameUniforms)},
                 {0, 1, K::UniformBuffer, {}, {}, sizeof(MaterialUniforms)},
                 {0, 2, K::Texture, TextureViewDimension::D2, TextureSampleType::Float, 0},
                 {0, 3, K::Texture, TextureViewDimension::D2, TextureSampleType::Float, 0},
                 {0, 4, K::Texture, TextureViewDimension::D2, TextureSampleType::Float, 0},
                 {0, 5, K::Sampler, {}, {}, 0}};
  fs.textureSamplerPairs = {{0, 2, 0, 5}, {0, 3, 0, 5}, {0, 4, 0, 5}};
  fs.inputs = vs.outputs;
  fs.outputs = {{0, ShaderBaseType::F32, 4}};
  EntryPoint gb;
  gb.bindings = fs.bindings;
  gb.textureSamplerPairs = fs.textureSamplerPairs;
  gb.inputs = fs.inputs;
  gb.outputs = {{0, ShaderBaseType::F32, 4},
                {1, ShaderBaseType::F32, 4},
                {2, ShaderBaseType::F32, 4},
                {3, ShaderBaseType::F32, 4}};
  EntryPoint def;
  auto tex = [](uint32_t b, BindingReflection::Kind k = BindingReflection::Kind::Texture) {
    return BindingReflection{2, b, k, TextureViewDimension::D2, TextureSampleType::Float, 0};
  };
  def.bindings = {{0, 0, K::UniformBuffer, {}, {}, sizeof(FrameUniforms)},
                  tex(0),
                  tex(1),
                  tex(2),
                  tex(3),
                  tex(4, K::DepthTexture),
                  tex(5),
                  {2, 6, K::UniformBuffer, {}, {}, sizeof(DeferredUniforms)}};
  def.inputs = {{0, ShaderBaseType::F32, 2}};
  def.outputs = {{0, ShaderBaseType::F32, 4}};
  m.entryPoints = {vs, fullscreenVertexEntry()};
  switch (arithmetic) {
  case ShadingArithmetic::Exact:
    addFragmentEntries<ExactArithmetic>(m, fs, gb, def);
    break;
  case ShadingArithmetic::Fast:
    addFragmentEntries<FastArithmetic>(m, fs, gb, def);
    break;
  case ShadingArithmetic::Reference:
    addFragmentEntries<ReferenceArithmetic>(m, fs, gb, def);
    break;
  }
  return m;
}

} // namespace tessera::shaders
