// IEEE 754 binary16 and the small unsigned floats of rg11b10ufloat, with round-to-nearest-even
// on encode (what Vulkan and D3D require for float-to-half conversion of render target writes).
#pragma once
#include <bit>
#include <cstdint>

namespace tessera {

uint16_t floatToHalf(float f);
// Exact (every binary16 value is a float); inline because texture decode calls it per texel.
inline float halfToFloat(uint16_t h) {
  // Rebias the exponent; subnormals scale by 2^-24.
  uint32_t sign = uint32_t(h & 0x8000u) << 16;
  uint32_t exp = (h >> 10) & 31u, mant = h & 1023u;
  if (exp == 31) return std::bit_cast<float>(sign | 0x7f800000u | (mant << 13));
  if (exp == 0) {
    float v = float(mant) * (1.0f / 16777216.0f); // mant * 2^-24, exact
    return sign ? -v : v;
  }
  return std::bit_cast<float>(sign | ((exp + 112u) << 23) | (mant << 13));
}
// Unsigned floats with 5 exponent bits and `mantissaBits` (6 for R/G, 5 for B) of rg11b10ufloat.
// Negative values and -Inf encode as 0; NaN stays NaN; values above the maximum finite value
// round to +Inf per IEEE rounding.
uint32_t floatToUfloat(float f, int mantissaBits);
float ufloatToFloat(uint32_t bits, int mantissaBits);

} // namespace tessera
