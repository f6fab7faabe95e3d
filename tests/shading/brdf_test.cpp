// The BRDF against an independent double-precision transcription of glTF 2.0 Appendix B, and a
// white-furnace test of directional albedo.
#include "shading/brdf.hpp"

#include <catch2/catch.hpp>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <limits>
#include <type_traits>

using namespace tessera;

namespace {
// glTF 2.0 spec, Appendix B "full code", in double precision, written from the spec text.
struct Ref {
  static double H(double x) { return x > 0 ? 1.0 : 0.0; }
  static double D(double NdotH, double a) {
    double a2 = a * a, d = NdotH * NdotH * (a2 - 1) + 1;
    return a2 * H(NdotH) / (M_PI * d * d);
  }
  static double V(double NdotL, double NdotV, double HdotL, double HdotV, double a) {
    double a2 = a * a;
    return H(HdotL) / (std::fabs(NdotL) + std::sqrt(a2 + (1 - a2) * NdotL * NdotL)) * H(HdotV) /
           (std::fabs(NdotV) + std::sqrt(a2 + (1 - a2) * NdotV * NdotV));
  }
  // Returns one channel of the material BRDF for base colour c.
  static double f(double c, double metallic, double roughness, double NdotL, double NdotV,
                  double NdotH, double HdotL, double HdotV) {
    double a = std::max(roughness * roughness, double(wgsl::kMinAlpha));
    double spec = V(NdotL, NdotV, HdotL, HdotV, a) * D(NdotH, a);
    double fw = std::pow(1 - std::fabs(HdotV), 5);
    double dielectric = (c / M_PI) * (1 - (0.04 + 0.96 * fw)) + spec * (0.04 + 0.96 * fw);
    double metal = spec * (c + (1 - c) * fw);
    return dielectric * (1 - metallic) + metal * metallic;
  }
};

// Geometry in the tangent frame: N = +Z, V in the XZ plane, L at azimuth phi.
struct Dirs {
  double NdotL, NdotV, NdotH, HdotL, HdotV;
};
Dirs dirs(double thetaV, double thetaL, double phi) {
  double v[3] = {std::sin(thetaV), 0, std::cos(thetaV)};
  double l[3] = {std::sin(thetaL) * std::cos(phi), std::sin(thetaL) * std::sin(phi),
                 std::cos(thetaL)};
  double h[3] = {v[0] + l[0], v[1] + l[1], v[2] + l[2]};
  double hl = std::sqrt(h[0] * h[0] + h[1] * h[1] + h[2] * h[2]);
  for (double& x : h) x /= hl;
  return {l[2], v[2], h[2], h[0] * l[0] + h[1] * l[1] + h[2] * l[2],
          h[0] * v[0] + h[1] * v[1] + h[2] * v[2]};
}
} // namespace

TEST_CASE("the float BRDF matches the double-precision glTF reference on a grid",
          "[shading][brdf]") {
  double worst = 0;
  for (double rough : {0.0, 0.05, 0.2, 0.5, 0.8, 1.0})
    for (double metal : {0.0, 0.3, 0.7, 1.0})
      for (double tv : {0.0, 0.4, 0.9, 1.3, 1.55})
        for (double tl : {0.0, 0.3, 0.8, 1.2, 1.5})
          for (double phi : {0.0, 1.0, 2.5}) {
            Dirs d = dirs(tv, tl, phi);
            wgsl::Vec3<float> base(0.9f, 0.5f, 0.1f);
            auto got =
                wgsl::gltfBrdf(base, float(metal), float(rough), float(d.NdotL), float(d.NdotV),
                               float(d.NdotH), float(d.HdotL), float(d.HdotV));
            double c[3] = {0.9, 0.5, 0.1};
            float g[3] = {got.x, got.y, got.z};
            for (int k = 0; k < 3; ++k) {
              double e = Ref::f(c[k], metal, rough, d.NdotL, d.NdotV, d.NdotH, d.HdotL, d.HdotV);
              double rel = std::fabs(g[k] - e) / std::max(1e-3, std::fabs(e));
              worst = std::max(worst, rel);
              INFO("rough " << rough << " metal " << metal << " thetaV " << tv << " thetaL " << tl
                            << " phi " << phi);
              // Float evaluation of the same expression: relative error well under 1e-4, except
              // the sharpest peaks (alpha at its 1e-3 floor) where D spans 5 decades.
              REQUIRE(rel < (rough < 0.04 ? 2e-3 : 1e-4));
            }
          }
  std::printf("BRDF float vs double: worst relative error %.3g\n", worst);
}

TEST_CASE("white furnace: directional albedo is at most 1 for every roughness",
          "[shading][brdf][furnace]") {
  // Albedo(v) = integral over the hemisphere of f(l, v) cos(theta_l) dl, estimated on a stratified
  // 384x384 grid with a 50/50 mixture of cosine and GGX half-vector sampling (balance heuristic),
  // so sharp lobes are resolved. White base colour: the metal's Fresnel is 1 everywhere, the
  // worst case for energy gain. Estimator noise on this grid is below 0.3%.
  const int n = 384;
  for (double rough : {0.05, 0.1, 0.25, 0.5, 0.75, 1.0})
    for (double tv : {0.0, 0.7, 1.3}) {
      double a = std::max(rough * rough, double(wgsl::kMinAlpha));
      double v[3] = {std::sin(tv), 0, std::cos(tv)};
      double sum[2] = {0, 0};
      for (int i = 0; i < n; ++i)
        for (int j = 0; j < n; ++j)
          for (int strategy = 0; strategy < 2; ++strategy) {
            double u1 = (i + 0.5) / n, u2 = (j + 0.5) / n;
            double l[3];
            if (strategy == 0) { // cosine-weighted hemisphere
              double r = std::sqrt(u1), phi = 2 * M_PI * u2;
              l[0] = r * std::cos(phi), l[1] = r * std::sin(phi), l[2] = std::sqrt(1 - u1);
            } else { // GGX half vector, reflected about it
              double th = std::atan(a * std::sqrt(u1 / (1 - u1))), phi = 2 * M_PI * u2;
              double h[3] = {std::sin(th) * std::cos(phi), std::sin(th) * std::sin(phi),
                             std::cos(th)};
              double vh = v[0] * h[0] + v[1] * h[1] + v[2] * h[2];
              for (int k = 0; k < 3; ++k) l[k] = 2 * vh * h[k] - v[k];
            }
            if (l[2] <= 0) continue;
            double h[3] = {v[0] + l[0], v[1] + l[1], v[2] + l[2]};
            double hl = std::sqrt(h[0] * h[0] + h[1] * h[1] + h[2] * h[2]);
            for (double& x : h) x /= hl;
            double NdotH = h[2], VdotH = v[0] * h[0] + v[1] * h[1] + v[2] * h[2];
            double HdotL = h[0] * l[0] + h[1] * l[1] + h[2] * l[2];
            double pdfCos = l[2] / M_PI, pdfGgx = Ref::D(NdotH, a) * NdotH / (4 * std::fabs(VdotH));
            double pdf = 0.5 * pdfCos + 0.5 * pdfGgx;
            for (int m = 0; m < 2; ++m) {
              auto f = wgsl::gltfBrdf(wgsl::Vec3<float>(1.0f), float(m), float(rough), float(l[2]),
                                      float(v[2]), float(NdotH), float(HdotL), float(VdotH));
              sum[m] += 0.5 * f.x * l[2] / pdf; // 0.5: each strategy draws half the samples
            }
          }
      double albedoDielectric = sum[0] / (double(n) * n), albedoMetal = sum[1] / (double(n) * n);
      std::printf("furnace roughness %.2f theta_v %.1f: metal albedo %.4f (energy loss %.1f%%), "
                  "dielectric %.4f\n",
                  rough, tv, albedoMetal, 100 * (1 - albedoMetal), albedoDielectric);
      INFO("roughness " << rough << " theta_v " << tv);
      REQUIRE(albedoMetal <= 1.003);
      // The spec's dielectric, mix(diffuse, specular, F(V.H)), weights diffuse by 1 - F per half
      // vector, not by the directional albedo of the specular lobe, so it is not energy
      // conserving at grazing view: a smooth white dielectric reflects up to ~1.19 at 75 degrees
      // (measured here, as the spec writes it). The bound below is that measured gain plus the
      // estimator's noise; docs/accuracy.md reports the table.
      REQUIRE(albedoDielectric <= (tv > 1.0 ? 1.20 : 1.003));
      // Single-scattering GGX loses energy, most at high roughness: at roughness 1 (alpha 1) and
      // normal incidence the albedo is 0.3069 (a separate 2000x64 midpoint quadrature of the same
      // formulas in double gives 0.30685); a smooth white metal keeps nearly all of it.
      REQUIRE(albedoMetal > 0.30);
      if (rough <= 0.1) REQUIRE(albedoMetal > 0.97);
    }
}

TEST_CASE("the BRDF stays finite at its singular corners", "[shading][brdf][robust]") {
  for (float rough : {0.0f, 1.0f})
    for (float metal : {0.0f, 1.0f})
      for (float ndl : {-1.0f, -0.0f, 0.0f, 1e-7f, 1.0f})
        for (float ndv : {0.0f, 1e-7f, 1.0f})
          for (float ndh : {0.0f, 1.0f}) {
            auto r = wgsl::gltfBrdf(wgsl::Vec3<float>(1.0f), metal, rough, ndl, ndv, ndh, ndh, ndh);
            REQUIRE(std::isfinite(r.x));
            REQUIRE(r.x >= 0.0f);
          }
}

// heaviside and step across lanes (vector compares and selects) against their definitions lane
// by lane: glTF's H(x) = 1 for x > 0, else 0, and WGSL's step(edge, x) = 1 for edge <= x, else 0.
// NaN is outside both definitions (WGSL may assume none at run time); the lanes keep the scalar
// forms' choice there (H(NaN) = 0, step(edge, NaN) = step(NaN, x) = 1), so the SIMD and scalar
// paths agree on every input.
template <class T, int N>
void checkHeavisideAndStep() {
  const T inf = std::numeric_limits<T>::infinity(), nan = std::numeric_limits<T>::quiet_NaN(),
          tiny = std::numeric_limits<T>::denorm_min();
  const T values[] = {T(0), -T(0), tiny, -tiny, T(1), T(-1), T(0.5), inf, -inf, nan};
  constexpr int kCount = int(sizeof values / sizeof values[0]);
  for (int start = 0; start < kCount; ++start) {
    Lanes<T, N> x, e;
    for (int l = 0; l < N; ++l) x[l] = values[(start + l) % kCount], e[l] = values[l % kCount];
    const Lanes<T, N> h = wgsl::heaviside(x), s = wgsl::step(e, x);
    for (int l = 0; l < N; ++l) {
      const T xv = x[l], ev = e[l];
      const T expectH = xv > T(0) ? T(1) : T(0);
      const T expectS = std::isnan(xv) || std::isnan(ev) ? T(1) : (ev <= xv ? T(1) : T(0));
      INFO("lane " << l << ": x " << xv << ", edge " << ev);
      CHECK(std::memcmp(&h.v[l], &expectH, sizeof(T)) == 0); // +0 and 1 exactly, never -0
      CHECK(std::memcmp(&s.v[l], &expectS, sizeof(T)) == 0);
      if constexpr (std::is_same_v<T, float>) CHECK(h.v[l] == wgsl::heaviside(xv));
    }
  }
}

TEST_CASE("heaviside and step across lanes follow their definitions on edge values",
          "[shading][brdf]") {
  checkHeavisideAndStep<float, 4>();
  checkHeavisideAndStep<float, 16>();
  checkHeavisideAndStep<double, 16>();
}
