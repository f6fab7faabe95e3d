// IEEE 754 binary16 and the small unsigned floats of rg11b10ufloat, with round-to-nearest-even
// on encode (what Vulkan and D3D require for float-to-half conversion of render target writes).
#pragma once
#include <bit>
#include <cstdint>

namespace tessera {

// Round to nearest even, inline (render-target writes call it per channel): normal results by
// integer arithmetic on the bits, subnormal results by letting the FPU round the value scaled
// into the float mantissa's low bits. Every case is computed and one selected, so loops of it
// across lanes vectorize.
inline uint16_t floatToHalf(float f) {
  const uint32_t bits = std::bit_cast<uint32_t>(f);
  const uint32_t sign = (bits >> 16) & 0x8000u;
  const uint32_t x = bits & 0x7fffffffu;
  // |f| >= 65536 (always Inf), Inf, NaN (quiet, as the spec's encode).
  const uint32_t special = x > 0x7f800000u ? 0x7e00u : 0x7c00u;
  // |f| < 2^-14, a subnormal half or zero: adding 0.5 (2^-1) puts |f| / 2^-24 into the low
  // mantissa bits, rounded to nearest even.
  const uint32_t subnormal = std::bit_cast<uint32_t>(std::bit_cast<float>(x) + 0.5f) - 0x3f000000u;
  // Otherwise rebias the exponent (127 -> 15) and round the 13 dropped mantissa bits to nearest
  // even; a carry out of the mantissa correctly bumps the exponent, up to Inf for [65520, 65536).
  const uint32_t normal = (x - ((127u - 15u) << 23) + 0x0fffu + ((x >> 13) & 1u)) >> 13;
  return uint16_t(sign | (x >= 0x47800000u ? special : x < 0x38800000u ? subnormal : normal));
}
// Exact (every binary16 value is a float); inline because texture decode calls it per texel.
// Every case is computed and one selected, so loops of it across lanes vectorize.
inline float halfToFloat(uint16_t h) {
  const uint32_t sign = uint32_t(h & 0x8000u) << 16;
  const uint32_t exp = (h >> 10) & 31u, mant = h & 1023u;
  // Rebias the exponent (15 -> 127); Inf and NaN keep their mantissa, NaNs made quiet (as the
  // hardware conversion, vcvtph2ps, makes them); subnormals are mant * 2^-24.
  const uint32_t normal = sign | ((exp + 112u) << 23) | (mant << 13);
  const uint32_t special = sign | 0x7f800000u | (mant << 13) | (mant ? 0x00400000u : 0u);
  const float sub = float(mant) * (1.0f / 16777216.0f); // exact
  const float subnormal = sign ? -sub : sub;
  return exp == 31u  ? std::bit_cast<float>(special)
         : exp == 0u ? subnormal
                     : std::bit_cast<float>(normal);
}
// Unsigned floats with 5 exponent bits and `mantissaBits` (6 for R/G, 5 for B) of rg11b10ufloat.
// Negative values and -Inf encode as 0; NaN stays NaN; values above the maximum finite value
// round to +Inf per IEEE rounding.
uint32_t floatToUfloat(float f, int mantissaBits);
float ufloatToFloat(uint32_t bits, int mantissaBits);

} // namespace tessera
