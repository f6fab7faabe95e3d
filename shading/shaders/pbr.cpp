// C++ port of shading/wgsl/pbr.wgsl; function names match the WGSL.
#include "shading/shaders/pbr.hpp"

#include "shading/brdf.hpp"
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

// fn light_radiance: radiance arriving from light i and the direction towards it.
template <class T>
Vec3<T> light_radiance(const GpuLight& light, const Vec3<T>& worldPos, Vec3<T>& L) {
  Vec3<T> color(T(light.colorIntensity.x * light.colorIntensity.w), T(light.colorIntensity.y * light.colorIntensity.w),
                T(light.colorIntensity.z * light.colorIntensity.w));
  if (light.positionType.w == 0.0f) {
    L = -Vec3<T>(T(light.directionRange.x), T(light.directionRange.y), T(light.directionRange.z));
    L = normalize(L);
    return color;
  }
  Vec3<T> toLight = Vec3<T>(T(light.positionType.x), T(light.positionType.y), T(light.positionType.z)) - worldPos;
  T dist2 = max(dot(toLight, toLight), T(1e-8f));
  L = toLight * inverseSqrt(dist2);
  // KHR_lights_punctual range window: clamp(1 - (d/range)^4, 0, 1)^2 / d^2
  T attenuation = T(1.0f) / dist2;
  if (light.directionRange.w > 0.0f) {
    T r = dist2 / T(light.directionRange.w * light.directionRange.w);
    T win = clamp(T(1.0f) - r * r, T(0.0f), T(1.0f));
    attenuation = attenuation * win * win;
  }
  if (light.positionType.w == 2.0f) {
    Vec3<T> dir = normalize(Vec3<T>(T(light.directionRange.x), T(light.directionRange.y), T(light.directionRange.z)));
    T cd = dot(dir, -L);
    T spot = smoothstep(T(light.cone.y), T(light.cone.x), cd);
    attenuation = attenuation * spot;
  }
  return color * attenuation;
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

// @fragment fn fs_main
struct FsMain {
  template <int Lanes>
  static void run(FragmentInvocation<Lanes>& f) {
    using L = F32<Lanes>;
    const auto& frame = f.bindings->template uniform<FrameUniforms>(0, 0);
    const auto& mat = f.bindings->template uniform<MaterialUniforms>(0, 1);
    const TextureView& albedoTex = f.bindings->texture(0, 2);
    const TextureView& normalTex = f.bindings->texture(0, 3);
    const TextureView& mrTex = f.bindings->texture(0, 4);
    const Sampler& samp = f.bindings->sampler(0, 5);

    Vec3<L> worldPos(f.inputs[0][0], f.inputs[0][1], f.inputs[0][2]);
    Vec3<L> nGeom(f.inputs[1][0], f.inputs[1][1], f.inputs[1][2]);
    Vec2<L> uv(f.inputs[2][0], f.inputs[2][1]);
    Vec4<L> tangent(f.inputs[3][0], f.inputs[3][1], f.inputs[3][2], f.inputs[3][3]);
    if (!f.frontFacing) nGeom = -nGeom; // double-sided: the back face uses the flipped normal

    Vec4<L> albedo = textureSample(albedoTex, samp, uv);
    Vec4<L> nTexel = textureSample(normalTex, samp, uv);
    Vec4<L> mr = textureSample(mrTex, samp, uv);
    Vec3<L> baseColor(albedo.x * L(mat.baseColorFactor.x), albedo.y * L(mat.baseColorFactor.y),
                      albedo.z * L(mat.baseColorFactor.z));
    L alpha = albedo.w * L(mat.baseColorFactor.w);
    L roughness = clamp(mr.y * L(mat.roughness), L(0.0f), L(1.0f));
    L metallic = clamp(mr.z * L(mat.metallic), L(0.0f), L(1.0f));
    L occlusion = L(1.0f) + L(mat.occlusionStrength) * (mr.x - L(1.0f));

    Vec3<L> N = perturb_normal(nGeom, tangent, Vec3<L>(nTexel.x, nTexel.y, nTexel.z), mat.normalScale);
    Vec3<L> toCam = Vec3<L>(L(frame.cameraPos.x), L(frame.cameraPos.y), L(frame.cameraPos.z)) - worldPos;
    Vec3<L> V = toCam * inverseSqrt(max(dot(toCam, toCam), L(1e-20f)));
    L NdotV = dot(N, V);

    Vec3<L> color(L(0.0f));
    int count = int(frame.ambient.w);
    for (int i = 0; i < count && i < kMaxLights; ++i) {
      Vec3<L> Ld;
      Vec3<L> radiance = light_radiance(frame.lights[i], worldPos, Ld);
      Vec3<L> H = Ld + V;
      H = H * inverseSqrt(max(dot(H, H), L(1e-20f)));
      L NdotL = dot(N, Ld);
      L NdotLc = max(NdotL, L(0.0f)); // light from below the surface adds nothing
      Vec3<L> brdf = gltfBrdf(baseColor, metallic, roughness, NdotL, NdotV, dot(N, H), dot(H, Ld), dot(H, V));
      color = color + brdf * radiance * NdotLc;
    }
    // The guide's ambient term: ambient * albedo * occlusion.
    color = color + Vec3<L>(L(frame.ambient.x), L(frame.ambient.y), L(frame.ambient.z)) * baseColor * occlusion;
    color = color + Vec3<L>(L(mat.emissive.x), L(mat.emissive.y), L(mat.emissive.z));
    f.color[0][0] = color.x;
    f.color[0][1] = color.y;
    f.color[0][2] = color.z;
    f.color[0][3] = alpha;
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
  m.entryPoints = {vs, fs};
  return m;
}

} // namespace tessera::shaders
