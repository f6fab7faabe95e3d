// The colour-grade curve of shading/wgsl/grade.wgsl (gradeColor, which fs_grade runs per pixel)
// against an independent double-precision evaluation of the WGSL's formula, and the identity its
// gamma-1 shortcut relies on.
#include "shading/shaders/effects.hpp"

#include <algorithm>
#include <catch2/catch.hpp>
#include <cmath>
#include <cstdint>
#include <cstring>

using namespace tessera::shaders;

namespace {
// grade() of grade.wgsl in double: max, lift/gain, pow by 1/gamma, saturation about the
// Rec. 709 luma, contrast about 0.5, max. max as IEEE maxNum (fmax: a NaN operand yields the
// other), Tessera's reading of WGSL's max.
void gradeDouble(const GradeUniforms& p, const double in[3], double out[3]) {
  double c[3];
  for (int i = 0; i < 3; ++i) {
    double x = std::fmax(in[i], 0.0);
    x = double(p.gain[i]) * (x + double(p.lift[i]) * (1.0 - x));
    c[i] = std::pow(std::fmax(x, 0.0), 1.0 / std::fmax(double(p.gamma[i]), 1e-4));
  }
  const double luma = c[0] * 0.2126 + c[1] * 0.7152 + c[2] * 0.0722;
  for (int i = 0; i < 3; ++i) {
    const double s = luma * (1.0 - p.saturation) + c[i] * p.saturation;
    out[i] = std::fmax((s - 0.5) * p.contrast + 0.5, 0.0);
  }
}
GradeUniforms params(float gamma, float lift, float gain, float contrast, float saturation) {
  GradeUniforms p{};
  for (int i = 0; i < 3; ++i) p.lift[i] = lift, p.gamma[i] = gamma, p.gain[i] = gain;
  p.gamma[1] = gamma == 1.0f ? 1.0f : gamma * 1.1f; // channels may differ
  p.contrast = contrast, p.saturation = saturation;
  return p;
}
} // namespace

TEST_CASE("the grade curve matches a double-precision evaluation of grade.wgsl",
          "[shading][post]") {
  // About a dozen float operations and one pow (within an ulp) per channel: 1e-5 relative to the
  // result (or absolute below 1) bounds their rounding with a wide margin.
  for (const GradeUniforms& p :
       {params(1.0f, 0.0f, 1.0f, 1.05f, 1.15f), params(1.0f, 0.02f, 1.1f, 1.0f, 1.0f),
        params(2.2f, 0.0f, 1.0f, 1.0f, 1.0f), params(0.8f, 0.05f, 0.9f, 1.2f, 0.7f),
        params(0.0f, 0.0f, 1.0f, 1.0f, 1.0f)}) // gamma 0: clamped to 1e-4
    for (float r : {0.0f, 0.01f, 0.18f, 0.5f, 1.0f, 4.0f, -0.5f})
      for (float g : {0.0f, 0.3f, 0.9f})
        for (float b : {0.0f, 0.7f, 2.0f}) {
          float got[3] = {r, g, b};
          gradeColor(p, got);
          const double in[3] = {r, g, b};
          double want[3];
          gradeDouble(p, in, want);
          for (int i = 0; i < 3; ++i) {
            INFO("gamma " << p.gamma[i] << " in " << r << "," << g << "," << b << " channel " << i);
            REQUIRE(std::isfinite(got[i]));
            REQUIRE(std::abs(got[i] - want[i]) <= 1e-5 * std::max(1.0, std::abs(want[i])));
          }
        }
}

TEST_CASE("pow(x, 1) is x for non-negative floats, as the grade's gamma-1 shortcut assumes",
          "[shading][post]") {
  // Every 65521st bit pattern from +0 to +Inf (about 33,000 values, subnormals included) and
  // the ends; run over all 2^31 patterns once, this held for every one.
  volatile float one = 1.0f; // a run-time exponent, as the uniform's
  uint32_t checked = 0;
  for (uint64_t bits = 0; bits <= 0x7f800000u; bits += bits < 0x7f800000u - 65521u ? 65521u : 1u) {
    float x;
    const uint32_t u = uint32_t(bits);
    std::memcpy(&x, &u, sizeof x);
    const float r = std::pow(x, one);
    uint32_t ru;
    std::memcpy(&ru, &r, sizeof ru);
    INFO("x = " << x);
    REQUIRE(ru == u);
    ++checked;
  }
  REQUIRE(checked > 30000);
}
