// C++ ports of shading/wgsl/ssao.wgsl and ssr.wgsl (same function names).
#include "shading/shaders/screen_space.hpp"

#include "shading/shaders/fullscreen_vs.hpp"
#include "shading/texture_builtins.hpp"

#include <algorithm>
#include <cmath>
#include <cstring>

namespace tessera::shaders {

using namespace wgsl;

namespace {

// T is float (one pixel) or F32<N> (lanes).
template <class T>
Vec3<T> view_position(const mat4x4f& invProj, T u, T v, T depth) {
  Vec4<T> p = invProj * Vec4<T>(u * T(2.0f) - T(1.0f), T(1.0f) - v * T(2.0f), depth, T(1.0f));
  return Vec3<T>(p.x, p.y, p.z) / p.w;
}

// hash_rotation of each lane's pixel (its position's integer part): the hash in uint32 vectors,
// cos and sin by sinCos across the lanes.
template <int N>
Vec3<F32<N>> hash_rotation(const F32<N>& px, const F32<N>& py) {
  using VF = typename VectorOf<float, N>::type;
  using VU = typename VectorOf<uint32_t, N>::type;
  VF x, y;
  std::memcpy(&x, px.v, sizeof x), std::memcpy(&y, py.v, sizeof y);
  VU h = __builtin_convertvector(x, VU) * 1973u + __builtin_convertvector(y, VU) * 9277u + 89173u;
  h = (h ^ (h >> 13u)) * 1274126177u;
  h = h ^ (h >> 16u);
  const VF angle = __builtin_convertvector(h & 65535u, VF) / 65536.0f * 6.28318530718f;
  F32<N> a, s, c;
  std::memcpy(a.v, &angle, sizeof angle);
  sinCos(a, s, c);
  return {c, s, F32<N>(0.0f)};
}

template <int N>
void writeColor(FragmentInvocation<N>& f, const Vec4<F32<N>>& c) {
  f.color[0][0] = c.x, f.color[0][1] = c.y, f.color[0][2] = c.z, f.color[0][3] = c.w;
}

// clamp(i32(t) + offset, 0, size - 1) per lane, as a float (size a texture size, exact in
// float): the same int32 conversion and clamp as lane by lane, as vector operations.
template <int N>
F32<N> clampedTexel(const F32<N>& t, int offset, float size) {
  using VF = typename VectorOf<float, N>::type;
  using VI = typename VectorOf<int32_t, N>::type;
  VF v;
  std::memcpy(&v, t.v, sizeof v);
  VI i = __builtin_convertvector(v, VI) + offset; // truncation, as i32()
  const int32_t last = int32_t(size) - 1;
  i = i < 0 ? 0 : i;
  i = i > last ? last : i;
  F32<N> r;
  v = __builtin_convertvector(i, VF);
  std::memcpy(r.v, &v, sizeof v);
  return r;
}

} // namespace

template <int N>
LaneMask ssaoSampleTexels(const F32<N>& w, const F32<N>& su, const F32<N>& sv, float width,
                          float height, F32<N>& qx, F32<N>& qy) {
  using L = F32<N>;
  // Off screen: any(suv < 0) or any(suv >= 1) (so a NaN coordinate is on screen, as in the WGSL).
  const LaneMask off = lessThan(su, L(0.0f)) | lessThan(sv, L(0.0f)) | lessEqual(L(1.0f), su) |
                       lessEqual(L(1.0f), sv);
  const LaneMask in = lessThan(L(0.0f), w) & ~off;
  qx = select(L(0.0f), clampedTexel(su * L(width), 0, width), in);
  qy = select(L(0.0f), clampedTexel(sv * L(height), 0, height), in);
  return in;
}
template LaneMask ssaoSampleTexels<4>(const F32<4>&, const F32<4>&, const F32<4>&, float, float,
                                      F32<4>&, F32<4>&);
template LaneMask ssaoSampleTexels<16>(const F32<16>&, const F32<16>&, const F32<16>&, float, float,
                                       F32<16>&, F32<16>&);

namespace {

template <int N>
void writeAo(FragmentInvocation<N>& f, const F32<N>& ao) {
  f.color[0][0] = ao, f.color[0][1] = ao, f.color[0][2] = ao, f.color[0][3] = F32<N>(1.0f);
}

// The SSAO passes run across lanes: per-lane branches of the WGSL become masks, and a lane that
// would `continue` adds exactly 0 to its sums, so every lane computes what the WGSL computes.
struct FsSsao {
  template <int Lanes>
  static void run(FragmentInvocation<Lanes>& f) {
    using L = F32<Lanes>;
    const BindingTable& b = *f.bindings;
    const auto& p = b.uniform<SsaoUniforms>(0, 2);
    const TextureView& depthTex = b.texture(0, 0);
    const L u = f.inputs[0][0], v = f.inputs[0][1];
    const L depth = textureLoad(depthTex, f.position[0], f.position[1]).x;
    const LaneMask sky = ~lessThan(depth, L(1.0f));
    if ((f.activeMask & ~sky) == 0) return writeAo(f, L(1.0f)); // all sky: what every lane returns
    const Vec3<L> P = view_position(p.inverseProjection, u, v, depth);
    const Vec4<L> n4 = textureLoad(b.texture(0, 1), f.position[0], f.position[1]);
    const Vec3<L> N = normalize(Vec3<L>(n4.x, n4.y, n4.z));
    const Vec3<L> r = hash_rotation(f.position[0], f.position[1]);
    const Vec3<L> T = normalize(r - N * dot(r, N) + Vec3<L>(L(1e-6f), L(0.0f), L(0.0f)));
    const Vec3<L> B = cross(N, T);
    L occlusion(0.0f);
    const uint32_t count = std::min(p.sampleCount, kMaxSsaoSamples);
    // The WGSL's loop in two passes over the samples, each sample's arithmetic unchanged: first
    // every sample's position and texel, then the depth loads and the occlusion sum (in sample
    // order). The loads of all samples are then independent of each other's arithmetic, so they
    // overlap instead of each waiting behind its sample's divisions.
    constexpr uint32_t kChunk = 16; // samples per pass: bounds the per-sample state on the stack
    for (uint32_t k0 = 0; k0 < count; k0 += kChunk) {
      const uint32_t m = std::min(count - k0, kChunk);
      L sz[kChunk], su[kChunk], sv[kChunk], qx[kChunk], qy[kChunk];
      LaneMask in[kChunk];
      for (uint32_t j = 0; j < m; ++j) {
        const vec3f kk = p.kernel[k0 + j].xyz();
        const Vec3<L> s = P + (T * L(kk.x) + B * L(kk.y) + N * L(kk.z)) * L(p.radius);
        const Vec4<L> c = p.projection * Vec4<L>(s, L(1.0f));
        sz[j] = s.z;
        su[j] = c.x / c.w * L(0.5f) + L(0.5f), sv[j] = L(0.5f) - c.y / c.w * L(0.5f);
        // load_depth across lanes: the clamped texel of each on-screen lane, one textureLoad for
        // all of them (off-screen lanes load texel 0 and take depth 1, as if they had continued).
        in[j] = ssaoSampleTexels(c.w, su[j], sv[j], p.width, p.height, qx[j], qy[j]);
      }
      L loaded[kChunk];
      textureLoadTapsX(depthTex, qx, qy, loaded, int(m)); // every sample's load_depth in one call
      for (uint32_t j = 0; j < m; ++j) {
        const L sd = select(L(1.0f), loaded[j], in[j]);
        const LaneMask valid = in[j] & lessThan(sd, L(1.0f));
        const L sceneZ = view_position(p.inverseProjection, su[j], sv[j], sd).z;
        const L rangeCheck =
            smoothstep(L(0.0f), L(1.0f), L(p.radius) / max(abs(P.z - sceneZ), L(1e-6f)));
        const L hit = select(L(0.0f), L(1.0f), ~lessThan(sceneZ, sz[j] + L(p.bias)));
        occlusion += select(L(0.0f), hit * rangeCheck, valid);
      }
    }
    const L ao = select(L(1.0f) - occlusion / L(float(std::max(count, 1u))), L(1.0f), sky);
    writeAo(f, ao);
  }
};

struct FsSsaoBlur {
  template <int N>
  static void run(FragmentInvocation<N>& f) {
    using L = F32<N>;
    const BindingTable& b = *f.bindings;
    const auto& p = b.uniform<SsaoUniforms>(0, 2);
    const TextureView& depthTex = b.texture(0, 0);
    const TextureView& aoTex = b.texture(0, 3);
    const L depth = textureLoad(depthTex, f.position[0], f.position[1]).x;
    const LaneMask sky = ~lessThan(depth, L(1.0f));
    if ((f.activeMask & ~sky) == 0) return writeAo(f, L(1.0f));
    const L zc = view_position(p.inverseProjection, f.inputs[0][0], f.inputs[0][1], depth).z;
    const int r = int(p.blurRadius);
    L sum(0.0f), weight(0.0f);
    // The WGSL's taps in chunks: each chunk's texels first, then both textures' loads of the
    // whole chunk in one call each, then its sums, in the WGSL's order.
    constexpr int kChunk = 16; // taps per chunk (the default 4x4 blur is one): bounds the stack
    L qx[kChunk], qy[kChunk], dq[kChunk], aq[kChunk];
    int n = 0;
    const auto sumTaps = [&]() __attribute__((always_inline)) {
      textureLoadTapsX(depthTex, qx, qy, dq, n);
      textureLoadTapsX(aoTex, qx, qy, aq, n);
      for (int k = 0; k < n; ++k) {
        const L zq = view_position(p.inverseProjection, (qx[k] + L(0.5f)) / L(p.width),
                                   (qy[k] + L(0.5f)) / L(p.height), dq[k])
                         .z;
        const LaneMask near =
            lessThan(dq[k], L(1.0f)) & ~greaterThan(abs(zq - zc), L(0.1f) * abs(zc));
        const L w = select(L(0.0f), L(1.0f), near);
        sum += aq[k] * w;
        weight += w;
      }
      n = 0;
    };
    for (int y = -r; y < r; ++y)
      for (int x = -r; x < r; ++x) {
        // clamp(pix + vec2i(x, y), 0, size - 1), pix the pixel centre's integer part.
        qx[n] = clampedTexel(f.position[0], x, p.width),
        qy[n] = clampedTexel(f.position[1], y, p.height);
        if (++n == kChunk) sumTaps();
      }
    if (n) sumTaps();
    const L own = textureLoad(aoTex, f.position[0], f.position[1]).x;
    const L ao = select(select(own, sum / weight, greaterThan(weight, L(0.0f))), L(1.0f), sky);
    writeAo(f, ao);
  }
};

template <class T>
T edge_fade(const T& u, const T& v) {
  const T one(1.0f);
  const T d = minNum(minNum(u, one - u), minNum(v, one - v));
  return smoothstep(T(0.0f), T(0.1f), d);
}

// fs_ssr across lanes: every lane marches its own ray, the WGSL's per-lane exits become masks
// (live: still marching), and the batch stops stepping once no active lane is live. A lane's
// result depends only on its own steps, so each pixel gets what the WGSL computes for it; lane
// by lane (one scalar lookup per load) the pass measured 368 ms at 1080p.
struct FsSsr {
  template <int N>
  static void run(FragmentInvocation<N>& f) {
    using L = F32<N>;
    const BindingTable& b = *f.bindings;
    const auto& p = b.uniform<SsrUniforms>(0, 4);
    const TextureView& litTex = b.texture(0, 0);
    const TextureView& depthTex = b.texture(0, 1);
    const L &px = f.position[0], &py = f.position[1]; // pixel centres: textureLoad floors them
    const Vec4<L> lit = textureLoad(litTex, px, py);
    const L depth = textureLoad(depthTex, px, py).x;
    const LaneMask all = LaneMask((uint64_t(1) << N) - 1);
    LaneMask live = all & ~lessEqual(L(1.0f), depth); // depth >= 1 (sky) returns lit
    if (!(live & f.activeMask)) return writeColor(f, lit);
    const Vec4<L> m = textureLoad(b.texture(0, 3), px, py);
    const L roughness = m.y;
    const L reflectance = mix(L(0.04f), L(1.0f), m.z);
    const L gloss = L(1.0f) - roughness;
    live &= ~lessEqual(gloss, L(0.0f));
    const Vec3<L> P = view_position(p.inverseProjection, f.inputs[0][0], f.inputs[0][1], depth);
    const Vec4<L> n4 = textureLoad(b.texture(0, 2), px, py);
    const Vec3<L> Nrm = normalize(Vec3<L>(n4.x, n4.y, n4.z));
    const Vec3<L> V = normalize(P);
    const Vec3<L> R = reflect(V, Nrm);
    const float stepLen = p.maxDistance / float(std::max(p.steps, 1u));
    LaneMask hit = 0;
    L hitX(0.0f), hitY(0.0f), fade(0.0f);
    for (uint32_t i = 1; i <= p.steps && (live & f.activeMask); ++i) {
      const Vec3<L> s = P + R * L(stepLen * float(i));
      const Vec4<L> c = p.projection * Vec4<L>(s, L(1.0f));
      live &= ~lessEqual(c.w, L(0.0f)); // behind the camera: break
      const L su = c.x / c.w * L(0.5f) + L(0.5f), sv = L(0.5f) - c.y / c.w * L(0.5f);
      live &= ~(lessThan(su, L(0.0f)) | lessThan(sv, L(0.0f)) | lessEqual(L(1.0f), su) |
                lessEqual(L(1.0f), sv)); // left the screen: break
      if (!(live & f.activeMask)) break;
      // vec2i(suv * size): suv is in [0, 1) on live lanes, so truncation is the floor that
      // textureLoad takes of a float coordinate (a NaN reads 0 either way).
      const L qx = su * L(p.width), qy = sv * L(p.height);
      const L sd = textureLoad(depthTex, qx, qy).x;
      const LaneMask valid = live & ~lessEqual(L(1.0f), sd); // sd >= 1: continue
      const L sceneZ = view_position(p.inverseProjection, su, sv, sd).z;
      const L behind = sceneZ - s.z;
      const LaneMask now = valid & lessThan(L(0.0f), behind) & lessThan(behind, L(p.thickness));
      if (!now) continue;
      const float t = float(i) / float(p.steps);
      fade = select(fade, gloss * L(1.0f - t) * edge_fade(su, sv) * reflectance, now);
      hitX = select(hitX, qx, now), hitY = select(hitY, qy, now);
      hit |= now, live &= ~now;
    }
    if (!hit) return writeColor(f, lit);
    const Vec4<L> h = textureLoad(litTex, hitX, hitY);
    writeColor(f, Vec4<L>(select(lit.x, lit.x + h.x * fade, hit),
                          select(lit.y, lit.y + h.y * fade, hit),
                          select(lit.z, lit.z + h.z * fade, hit), lit.w));
  }
};

BindingReflection tex(uint32_t b, bool depth = false) {
  return {0,
          b,
          depth ? BindingReflection::Kind::DepthTexture : BindingReflection::Kind::Texture,
          TextureViewDimension::D2,
          TextureSampleType::Float,
          0};
}
BindingReflection ubo(uint32_t b, uint64_t size) {
  return {0,
          b,
          BindingReflection::Kind::UniformBuffer,
          TextureViewDimension::D2,
          TextureSampleType::Float,
          size};
}

EntryPoint screenEntry(EntryPoint e, std::vector<BindingReflection> bindings) {
  e.bindings = std::move(bindings);
  e.inputs = {{0, ShaderBaseType::F32, 2}};
  e.outputs = {{0, ShaderBaseType::F32, 4}};
  return e;
}

} // namespace

std::vector<vec4f> ssaoKernel(uint32_t count) {
  // Low-discrepancy (golden-angle spiral on the hemisphere, radical-inverse radii) instead of
  // rand(), so the kernel is the same on every platform and in the WGSL replay.
  std::vector<vec4f> k(kMaxSsaoSamples, vec4f(0.0f));
  count = std::min(count, kMaxSsaoSamples);
  for (uint32_t i = 0; i < count; ++i) {
    float t = (float(i) + 0.5f) / float(count);
    float z = 1.0f - t; // cos(theta), hemisphere z >= 0
    float rxy = std::sqrt(maxNum(0.0f, 1.0f - z * z));
    float phi = float(i) * 2.39996323f; // golden angle
    uint32_t bits = i;                  // base-2 radical inverse
    bits = (bits << 16u) | (bits >> 16u);
    bits = ((bits & 0x55555555u) << 1u) | ((bits & 0xAAAAAAAAu) >> 1u);
    bits = ((bits & 0x33333333u) << 2u) | ((bits & 0xCCCCCCCCu) >> 2u);
    bits = ((bits & 0x0F0F0F0Fu) << 4u) | ((bits & 0xF0F0F0F0u) >> 4u);
    bits = ((bits & 0x00FF00FFu) << 8u) | ((bits & 0xFF00FF00u) >> 8u);
    float radial = (float(bits) + 0.5f) * 2.3283064365386963e-10f;
    float scale = 0.1f + 0.9f * radial * radial; // more samples near the origin
    k[i] = {rxy * std::cos(phi) * scale, rxy * std::sin(phi) * scale, z * scale, 0.0f};
  }
  return k;
}

ShaderModuleDescriptor ssaoShaderModule() {
  uint64_t u = sizeof(SsaoUniforms);
  return {
      "ssao",
      "ssao.wgsl",
      {fullscreenVertexEntry(),
       screenEntry(fragmentEntry<FsSsao>("fs_ssao"), {tex(0, true), tex(1), ubo(2, u)}),
       screenEntry(fragmentEntry<FsSsaoBlur>("fs_ssao_blur"), {tex(0, true), ubo(2, u), tex(3)})}};
}

ShaderModuleDescriptor ssrShaderModule() {
  return {"ssr",
          "ssr.wgsl",
          {fullscreenVertexEntry(),
           screenEntry(fragmentEntry<FsSsr>("fs_ssr"),
                       {tex(0), tex(1, true), tex(2), tex(3), ubo(4, sizeof(SsrUniforms))})}};
}

} // namespace tessera::shaders
