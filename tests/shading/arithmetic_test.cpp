// The shading-arithmetic knob: the fast approximations within their stated bounds (checked
// against double-precision libm), special values identical to the exact functions, and whole
// frames of the exact and fast arithmetic measured against the double-precision reference.
#include "core/image.hpp"
#include "core/image_compare.hpp"
#include "raster/rasterizer.hpp"
#include "scenes/demo_scenes.hpp"
#include "scenes/scene_renderer.hpp"
#include "shading/fast_math.hpp"

#include <catch2/catch.hpp>
#include <cmath>
#include <limits>

using namespace tessera;
using namespace tessera::wgsl;

namespace {
// Geometric sweep over [lo, hi] with `n` points (float-rounded).
template <class F>
void sweep(double lo, double hi, int n, F f) {
  for (int i = 0; i <= n; ++i) f(float(lo * std::pow(hi / lo, double(i) / n)));
}
} // namespace

TEST_CASE("fast log2 and exp2 stay within their stated bounds", "[shading][arithmetic]") {
  double worstLog = 0, worstExp = 0;
  // The final float addition of exponent and polynomial rounds like any float result: the bound
  // is 3e-6 plus half an ulp of the result.
  sweep(1.2e-38, 3.0e38, 200000, [&](float x) {
    double e = std::log2(double(x));
    float r = float(e);
    double halfUlp = 0.5 * (double(std::nextafter(std::fabs(r), INFINITY)) - std::fabs(r));
    worstLog = std::max(worstLog, std::fabs(double(fastLog2(x)) - e) - halfUlp);
  });
  for (int i = 0; i <= 200000; ++i) {
    float x = float(-126.0 + 253.99 * i / 200000);
    double e = std::exp2(double(x));
    worstExp = std::max(worstExp, std::fabs(double(fastExp2(x)) - e) / e);
  }
  INFO("log2 abs " << worstLog << ", exp2 rel " << worstExp);
  CHECK(worstLog <= 3e-6); // fast_math.hpp: 3e-6 absolute (beyond the result's own rounding)
  CHECK(worstExp <= 3e-7); // fast_math.hpp: 3e-7 relative
}

TEST_CASE("fast pow, inverseSqrt and sqrt stay within their stated bounds",
          "[shading][arithmetic]") {
  double worstPow = 0, worstRsq = 0, worstSqrt = 0;
  for (float y : {-8.0f, -2.4f, -0.5f, 0.4166667f, 1.0f, 2.2f, 5.0f, 8.0f})
    sweep(1e-6, 1e6, 20000, [&](float x) {
      double e = std::pow(double(x), double(y));
      if (e > 1e38 || e < 1e-37)
        return; // outside float's normal range the float result itself is inf or subnormal
      worstPow = std::max(worstPow, std::fabs(double(fastPow(x, y)) - e) / e);
    });
  sweep(1.2e-38, 3.0e38, 200000, [&](float x) {
    double r = 1.0 / std::sqrt(double(x)), q = std::sqrt(double(x));
    worstRsq = std::max(worstRsq, std::fabs(double(fastInverseSqrt(x)) - r) / r);
    worstSqrt = std::max(worstSqrt, std::fabs(double(fastSqrt(x)) - q) / q);
  });
  INFO("pow " << worstPow << ", inverseSqrt " << worstRsq << ", sqrt " << worstSqrt);
  // |y| ln2 (3e-6 + rounding of y log2 x) for |y| <= 8: fast_math.hpp states 3e-5.
  CHECK(worstPow <= 3e-5);
  CHECK(worstRsq <= 1.8e-3);
  CHECK(worstSqrt <= 1.8e-3);
}

TEST_CASE("fast math gives the exact functions' results for special values",
          "[shading][arithmetic][robust]") {
  const float inf = std::numeric_limits<float>::infinity(),
              nan = std::numeric_limits<float>::quiet_NaN();
  auto same = [](float a, float b) { return (std::isnan(a) && std::isnan(b)) || a == b; };
  for (float x : {0.0f, -0.0f, -1.0f, inf, -inf, nan, 1e-40f, 1e-45f}) {
    INFO(x);
    CHECK(same(fastLog2(x), std::log2(x)));
    CHECK(same(fastInverseSqrt(x), 1.0f / std::sqrt(x)));
    CHECK(same(fastSqrt(x), std::sqrt(x)));
  }
  for (float x : {-200.0f, 128.0f, 1000.0f, inf, -inf, nan}) {
    INFO(x);
    CHECK(same(fastExp2(x), std::exp2(x)));
  }
  CHECK(same(fastPow(0.0f, 2.0f), 0.0f));
  CHECK(same(fastPow(2.0f, 0.0f), 1.0f));
  CHECK(same(fastPow(-2.0f, 3.0f), -8.0f));
}

namespace {
Image renderWith(const std::string& scene, shaders::ShadingArithmetic a) {
  auto device = createDevice();
  SceneRenderer r(*device);
  Scene s = builtinScene(scene);
  FrameSettings fs = s.settings;
  fs.width = 160, fs.height = 90;
  fs.outputFormat = TextureFormat::RGBA32Float; // no output rounding between the arithmetics
  fs.arithmetic = a;
  return readTexture(*r.render(r.upload(s, fs), fs).color);
}
bool allFinite(const Image& img) {
  for (float v : img.rgba)
    if (!std::isfinite(v)) return false;
  return true;
}
} // namespace

TEST_CASE("exact float shading agrees with the double-precision reference to within one 8-bit step",
          "[shading][arithmetic]") {
  for (const char* scene : {"demo", "ssao"}) {
    INFO(scene);
    Image ref = renderWith(scene, shaders::ShadingArithmetic::Reference);
    Image exact = renderWith(scene, shaders::ShadingArithmetic::Exact);
    REQUIRE(allFinite(ref));
    REQUIRE(allFinite(exact));
    ImageDiff d = compareImages(exact, ref, false);
    INFO(d.summary());
    CHECK(d.maxAbs <=
          1.0 / 255.0);    // float arithmetic must not change an 8-bit output by more than one step
    CHECK(d.maxAbs > 0.0); // the reference really is a different computation
  }
}

TEST_CASE("fast shading stays finite and close to the reference on average",
          "[shading][arithmetic]") {
  for (const char* scene : {"demo", "ssao"}) {
    INFO(scene);
    Image ref = renderWith(scene, shaders::ShadingArithmetic::Reference);
    Image fast = renderWith(scene, shaders::ShadingArithmetic::Fast);
    REQUIRE(allFinite(fast));
    ImageDiff d = compareImages(fast, ref, false);
    INFO(d.summary());
    // Documented in docs/accuracy.md: inverseSqrt's 1.8e-3 relative error moves N.H by more than
    // the narrowest GGX lobes are wide, so single highlight pixels can be far off; the frame's
    // RMS error stays below 1e-2 (40 dB).
    CHECK(d.rms <= 1e-2);
  }
}
