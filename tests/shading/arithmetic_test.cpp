// The shading-arithmetic knob: the fast approximations within their stated bounds (checked
// against double-precision libm), special values identical to the exact functions, and whole
// frames of the exact and fast arithmetic measured against the double-precision reference.
#include "core/image.hpp"
#include "core/image_compare.hpp"
#include "raster/rasterizer.hpp"
#include "scenes/demo_scenes.hpp"
#include "scenes/scene_renderer.hpp"
#include "shading/fast_math.hpp"

#include <algorithm>
#include <catch2/catch.hpp>
#include <cmath>
#include <cstring>
#include <limits>
#include <vector>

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

// sinCos (the lane form fs_ssao's rotation uses) against double-precision libm rounded to float:
// within 1 ulp everywhere, and equal to the correctly rounded value but for the rare arguments
// whose sine or cosine lies within about 3e-16 of a float midpoint (stated: at most 1 in 10^5).
// Arguments: every angle fs_ssao's hash produces, an even sweep of [-1e5, 1e5], the floats next
// to multiples of pi/2 (where the reduction cancels), tiny values, and lanes past 1e5 and
// non-finite ones (libm's).
TEST_CASE("lane sinCos is within an ulp of double-precision sin and cos", "[shading][arithmetic]") {
  std::vector<float> xs;
  for (uint32_t k = 0; k < 65536; ++k) xs.push_back(float(k) / 65536.0f * 6.28318530718f);
  for (int i = 0; i <= 1000000; ++i) xs.push_back(float(-1e5 + 2e5 * double(i) / 1e6));
  for (int k = -2000; k <= 2000; ++k) {
    const float m = float(double(k) * 1.5707963267948966);
    xs.insert(xs.end(), {m, std::nextafter(m, 1e9f), std::nextafter(m, -1e9f)});
  }
  xs.insert(xs.end(), {0.0f, -0.0f, 1e-30f, -1e-30f, 1e-45f, 3e-8f, 1e5f, 1.5e5f, -3e7f, 1e30f,
                       INFINITY, -INFINITY, NAN});
  while (xs.size() % 16) xs.push_back(1.0f);
  const auto ulps = [](float got, double exact) {
    const float want = float(exact);
    if (std::isnan(want)) return std::isnan(got) ? 0.0 : 1e9;
    return std::fabs(double(got) - double(want)) /
           double(std::nextafter(std::fabs(want), INFINITY) - std::fabs(want));
  };
  double worst = 0;
  size_t inexact = 0, count = 0;
  for (size_t base = 0; base < xs.size(); base += 16) {
    F32<16> x, s, c;
    for (int l = 0; l < 16; ++l) x[l] = xs[base + size_t(l)];
    sinCos(x, s, c);
    for (int l = 0; l < 16; ++l) {
      if (!(std::fabs(x[l]) <= 1e5f)) { // libm's, as the lanes past the reduction's range
        const float ls = std::sin(x[l]), lc = std::cos(x[l]);
        REQUIRE(std::memcmp(&s[l], &ls, sizeof ls) == 0);
        REQUIRE(std::memcmp(&c[l], &lc, sizeof lc) == 0);
        continue;
      }
      const double es = std::sin(double(x[l])), ec = std::cos(double(x[l]));
      const double us = ulps(s[l], es), uc = ulps(c[l], ec);
      worst = std::max({worst, us, uc});
      inexact += (us != 0) + (uc != 0), count += 2;
    }
  }
  INFO("worst " << worst << " ulp, " << inexact << " of " << count
                << " not the correctly rounded value");
  REQUIRE(worst <= 1.0);
  REQUIRE(double(inexact) <= double(count) * 1e-5);
}
