// Punctual lights and the light loop, shared by the forward (fs_main) and deferred
// (fs_deferred) PBR entry points; mirrors light_radiance and shade_lights in pbr.wgsl.
#pragma once
#include "shading/brdf.hpp"
#include "shading/shaders/pbr.hpp"

namespace tessera::shaders {

using namespace wgsl;

// normalize(vec3f(x, y, z)) of a uniform vector, computed once and broadcast: every lane would
// run the same operations on the same values (FP contraction is off), so each lane gets the same
// bits, without its square root and division (the sun of the PBR spheres' frame).
template <class T>
Vec3<T> normalizeUniform(float x, float y, float z) {
  if constexpr (laneCount<T>() == 1) {
    return normalize(Vec3<T>(T(x), T(y), T(z)));
  } else {
    using One = Lanes<typename T::Scalar, 1, typename T::MathPolicy>;
    const Vec3<One> n = normalize(Vec3<One>(One(x), One(y), One(z)));
    return Vec3<T>(T(n.x[0]), T(n.y[0]), T(n.z[0]));
  }
}

// fn light_radiance: radiance arriving from light i and the direction towards it.
template <class T>
Vec3<T> light_radiance(const GpuLight& light, const Vec3<T>& worldPos, Vec3<T>& L) {
  Vec3<T> color(T(light.colorIntensity.x * light.colorIntensity.w),
                T(light.colorIntensity.y * light.colorIntensity.w),
                T(light.colorIntensity.z * light.colorIntensity.w));
  if (light.positionType.w == 0.0f) {
    L = normalizeUniform<T>(-light.directionRange.x, -light.directionRange.y,
                            -light.directionRange.z);
    return color;
  }
  Vec3<T> toLight =
      Vec3<T>(T(light.positionType.x), T(light.positionType.y), T(light.positionType.z)) - worldPos;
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
    Vec3<T> dir =
        normalizeUniform<T>(light.directionRange.x, light.directionRange.y, light.directionRange.z);
    T cd = dot(dir, -L);
    T spot = smoothstep(T(light.cone.y), T(light.cone.x), cd);
    attenuation = attenuation * spot;
  }
  return color * attenuation;
}

// fn shade_lights: sum over the frame's lights of BRDF * radiance * max(N.L, 0).
template <class T>
Vec3<T> shade_lights(const FrameUniforms& frame, const Vec3<T>& baseColor, T metallic, T roughness,
                     const Vec3<T>& N, const Vec3<T>& V, const Vec3<T>& worldPos) {
  Vec3<T> color(T(0.0f));
  T NdotV = dot(N, V);
  int count = int(frame.ambient.w);
  for (int i = 0; i < count && i < kMaxLights; ++i) {
    Vec3<T> Ld;
    Vec3<T> radiance = light_radiance(frame.lights[i], worldPos, Ld);
    Vec3<T> H = Ld + V;
    H = H * inverseSqrt(max(dot(H, H), T(1e-20f)));
    T NdotL = dot(N, Ld);
    Vec3<T> brdf =
        gltfBrdf(baseColor, metallic, roughness, NdotL, NdotV, dot(N, H), dot(H, Ld), dot(H, V));
    color = color + brdf * radiance * max(NdotL, T(0.0f)); // light from below adds nothing
  }
  return color;
}

} // namespace tessera::shaders
