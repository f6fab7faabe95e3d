#include "core/half.hpp"

#include <bit>
#include <cmath>
#include <limits>

namespace tessera {

namespace {
// Encodes a non-negative float (or NaN) into an unsigned float with 5 exponent bits (bias 15) and
// `m` mantissa bits, rounding to nearest even; shared by binary16 (m = 10) and the ufloats.
uint32_t encodeSmallFloat(float f, int m) {
  uint32_t bits = std::bit_cast<uint32_t>(f) & 0x7fffffffu;
  const uint32_t expMax = 31u;
  if (bits > 0x7f800000u) return (expMax << m) | (1u << (m - 1)); // quiet NaN
  if (bits == 0x7f800000u) return expMax << m;                    // Inf
  int exp = int(bits >> 23) - 127 + 15;
  uint32_t mant = bits & 0x7fffffu;
  if (exp >= 31) return expMax << m; // overflow rounds to Inf
  if (exp <= 0) {
    // Subnormal in the target: shift the implicit-one mantissa right, round to nearest even.
    if (exp < -m) return 0;
    mant |= 0x800000u;
    int shift = 23 - m + 1 - exp;
    uint32_t result = mant >> shift;
    uint32_t rem = mant & ((1u << shift) - 1u);
    uint32_t half = 1u << (shift - 1);
    if (rem > half || (rem == half && (result & 1u))) ++result;
    return result; // a carry into the exponent field is the correct smallest normal
  }
  int shift = 23 - m;
  uint32_t result = (uint32_t(exp) << m) | (mant >> shift);
  uint32_t rem = mant & ((1u << shift) - 1u);
  uint32_t half = 1u << (shift - 1);
  if (rem > half || (rem == half && (result & 1u))) ++result; // may carry into Inf: correct
  return result;
}

float decodeSmallFloat(uint32_t v, int m) {
  uint32_t exp = (v >> m) & 31u;
  uint32_t mant = v & ((1u << m) - 1u);
  if (exp == 0) return std::ldexp(float(mant), -14 - m);
  if (exp == 31)
    return mant ? std::numeric_limits<float>::quiet_NaN() : std::numeric_limits<float>::infinity();
  return std::ldexp(float(mant | (1u << m)), int(exp) - 15 - m);
}
} // namespace

uint32_t floatToUfloat(float f, int mantissaBits) {
  if (std::isnan(f)) return encodeSmallFloat(f, mantissaBits);
  if (!(f > 0.0f)) return 0;
  return encodeSmallFloat(f, mantissaBits);
}

float ufloatToFloat(uint32_t bits, int mantissaBits) {
  return decodeSmallFloat(bits, mantissaBits);
}

} // namespace tessera
