// The glTF 2.0 metallic-roughness BRDF, exactly as the specification's Appendix B ("full code")
// writes it: GGX/Trowbridge-Reitz D, height-correlated Smith visibility V (with the Heaviside
// terms), Schlick's Fresnel weight, and the mix of dielectric and metal. Small free functions,
// generic over float and lanes, mirrored by shading/wgsl/pbr.wgsl.
#pragma once
#include "shading/wgsl_math.hpp"

#include <numbers>

namespace tessera::wgsl {

// alpha = roughness^2 is clamped below so D stays finite for perfectly smooth surfaces: at
// alpha = 1e-3 the peak of D is 1 / (pi alpha^2) ~ 3.2e5, well inside float range, and the
// highlight is still sub-pixel sharp. Documented in docs/accuracy.md.
constexpr float kMinAlpha = 1.0e-3f;
constexpr float kPi = std::numbers::pi_v<float>;

inline float heaviside(float x) { return x > 0.0f ? 1.0f : 0.0f; }
// One vector compare and select (0 for NaN, as above). As a lane loop (Lanes::map) GCC left it
// scalar, 16 compares and stores that the next vector load could not take forwarded: three such
// loops in fs_main were about 2.5% of the PBR frame.
template <class T, int N, class M>
Lanes<T, N, M> heaviside(const Lanes<T, N, M>& x) {
  using L = Lanes<T, N, M>;
  return select(L(T(0)), L(T(1)), greaterThan(x, L(T(0))));
}

// glTF Appendix B: D = alpha^2 * H(N.H) / (pi * ((N.H)^2 (alpha^2 - 1) + 1)^2)
// The denominator's (N.H)^2 (a2 - 1) + 1 is evaluated as (1 - N.H)(1 + N.H) + (N.H)^2 a2, the
// same value without the cancellation that costs float ~6% at the peak when alpha is 1e-3.
template <class T>
T distributionGGX(T NdotH, T alpha) {
  T a2 = alpha * alpha;
  T f = (T(1.0f) - NdotH) * (T(1.0f) + NdotH) + NdotH * NdotH * a2;
  return a2 * heaviside(NdotH) / (T(kPi) * f * f);
}

// glTF Appendix B: V = H(H.L) / (|N.L| + sqrt(a2 + (1 - a2)(N.L)^2)) * H(H.V) / (|N.V| + sqrt(...))
template <class T>
T visibilitySmithGGXCorrelated(T NdotL, T NdotV, T HdotL, T HdotV, T alpha) {
  T a2 = alpha * alpha;
  T vl = abs(NdotL) + sqrt(a2 + (T(1.0f) - a2) * NdotL * NdotL);
  T vv = abs(NdotV) + sqrt(a2 + (T(1.0f) - a2) * NdotV * NdotV);
  return heaviside(HdotL) / vl * heaviside(HdotV) / vv;
}

// (1 - |V.H|)^5, the Schlick weight both fresnel_mix and conductor_fresnel use.
template <class T>
T fresnelWeight(T VdotH) {
  T m = T(1.0f) - abs(VdotH);
  T m2 = m * m;
  return m2 * m2 * m;
}

// The full material BRDF value f(l, v) for one light direction; multiply by radiance and N.L.
template <class T>
Vec3<T> gltfBrdf(const Vec3<T>& baseColor, T metallic, T roughness, T NdotL, T NdotV, T NdotH,
                 T HdotL, T HdotV) {
  T alpha = max(roughness * roughness, T(kMinAlpha));
  T specular = distributionGGX(NdotH, alpha) *
               visibilitySmithGGXCorrelated(NdotL, NdotV, HdotL, HdotV, alpha);
  Vec3<T> diffuse = baseColor * T(1.0f / kPi);
  T fw = fresnelWeight(HdotV);
  // fresnel_mix(ior 1.5): mix(diffuse, specular, f0 + (1 - f0) fw) with f0 = 0.04
  T dielectricWeight = T(0.04f) + T(0.96f) * fw;
  Vec3<T> dielectric = mix(diffuse, Vec3<T>(specular), dielectricWeight);
  // conductor_fresnel(f0 = baseColor): specular * (baseColor + (1 - baseColor) fw)
  Vec3<T> metal = Vec3<T>(specular) * (baseColor + (Vec3<T>(T(1.0f)) - baseColor) * fw);
  return mix(dielectric, metal, metallic);
}

} // namespace tessera::wgsl
