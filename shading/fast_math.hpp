// The "fast" shading arithmetic: documented approximations of the transcendental functions, the
// kind GPU fast-math paths use, written to run across lanes without a libm call. Each states its
// error bound, which tests/shading/arithmetic_test.cpp checks against double precision.
//   fastLog2:        absolute error <= 3e-6 plus half an ulp of the result, for normal positive x
//                    (degree-6 polynomial on the mantissa; coefficients from
//                    tools/fit-fast-math.py, Chebyshev nodes)
//   fastExp2:        relative error <= 3e-7 for x in [-126, 128) (degree-5 polynomial on the
//                    fraction, exponent by bits)
//   fastPow:         exp2(y log2 x): relative error <= 3e-5 for x in [1e-6, 1e6], |y| <= 8 and
//                    results in float's normal range
//   fastInverseSqrt: relative error <= 1.8e-3 (bit-level initial guess 0x5f375a86, one Newton step)
//   fastSqrt:        x * fastInverseSqrt(x), the same relative bound
// Special values (zero, negatives, infinities, NaN, subnormals) go to the exact functions, so
// fast mode never makes a NaN the exact mode would not.
#pragma once
#include <bit>
#include <cmath>
#include <cstdint>

namespace tessera::wgsl {

inline float fastLog2(float x) {
  uint32_t bits = std::bit_cast<uint32_t>(x);
  if (!(x >= 1.17549435e-38f) || !(x < 3.4028235e38f))
    return std::log2(x); // 0, subnormal, negative, inf, NaN
  float e = float(int32_t(bits >> 23) - 127);
  float t =
      std::bit_cast<float>((bits & 0x007fffffu) | 0x3f800000u) - 1.0f; // mantissa - 1, in [0, 1)
  float p = -0.0245685354f;
  p = p * t + 0.117613085f;
  p = p * t + -0.272697568f;
  p = p * t + 0.454508483f;
  p = p * t + -0.717312753f;
  p = p * t + 1.4424535f;
  p = p * t + 2.44343869e-06f;
  return e + p;
}

inline float fastExp2(float x) {
  if (!(x >= -126.0f) || !(x < 128.0f)) return std::exp2(x); // subnormal results, overflow, NaN
  float i = std::floor(x);
  float t = x - i; // in [0, 1)
  float p = 0.001893754f;
  p = p * t + 0.00894959085f;
  p = p * t + 0.0558603369f;
  p = p * t + 0.240141824f;
  p = p * t + 0.693154514f;
  p = p * t + 0.999999881f;
  return p * std::bit_cast<float>(uint32_t(int32_t(i) + 127) << 23);
}

inline float fastPow(float x, float y) {
  if (!(x > 0.0f) || y == 0.0f) return std::pow(x, y);
  return fastExp2(y * fastLog2(x));
}

inline float fastInverseSqrt(float x) {
  if (!(x >= 1.17549435e-38f) || !(x < 3.4028235e38f)) return 1.0f / std::sqrt(x);
  float y = std::bit_cast<float>(0x5f375a86u - (std::bit_cast<uint32_t>(x) >> 1));
  return y * (1.5f - 0.5f * x * y * y);
}

inline float fastSqrt(float x) {
  if (!(x >= 1.17549435e-38f) || !(x < 3.4028235e38f)) return std::sqrt(x);
  return x * fastInverseSqrt(x);
}

inline float fastExp(float x) { return fastExp2(x * 1.44269504f); }

} // namespace tessera::wgsl
