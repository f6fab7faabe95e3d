// IEEE 754 binary16 and the small unsigned floats of rg11b10ufloat, with round-to-nearest-even
// on encode (what Vulkan and D3D require for float-to-half conversion of render target writes).
#pragma once
#include <cstdint>

namespace tessera {

uint16_t floatToHalf(float f);
float halfToFloat(uint16_t h);
// Unsigned floats with 5 exponent bits and `mantissaBits` (6 for R/G, 5 for B) of rg11b10ufloat.
// Negative values and -Inf encode as 0; NaN stays NaN; values above the maximum finite value
// round to +Inf per IEEE rounding.
uint32_t floatToUfloat(float f, int mantissaBits);
float ufloatToFloat(uint32_t bits, int mantissaBits);

} // namespace tessera
