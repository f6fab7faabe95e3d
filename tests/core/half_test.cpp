// binary16 conversions against an independent decode and exhaustive rounding checks.
#include "core/half.hpp"

#include <catch2/catch.hpp>
#include <cmath>

using namespace tessera;

namespace {
double refHalf(uint16_t h) {
  int s = h >> 15, e = (h >> 10) & 31, f = h & 1023;
  double v = e == 0 ? std::ldexp(double(f), -24)
                    : (e == 31 ? (f ? NAN : INFINITY) : std::ldexp(double(f + 1024), e - 25));
  return s ? -v : v;
}
} // namespace

TEST_CASE("every half bit pattern decodes exactly and re-encodes to itself", "[half]") {
  for (uint32_t h = 0; h < 65536; ++h) {
    double ref = refHalf(uint16_t(h));
    float got = halfToFloat(uint16_t(h));
    if (std::isnan(ref)) {
      REQUIRE(std::isnan(got));
      REQUIRE(std::isnan(halfToFloat(floatToHalf(got))));
      continue;
    }
    REQUIRE(double(got) == ref);
    REQUIRE(floatToHalf(got) == h);
  }
}

TEST_CASE("float to half rounds to nearest, ties to even", "[half]") {
  // Midpoints between consecutive finite halves must round to the even code.
  for (uint32_t h = 0; h < 0x7bff; ++h) {
    double a = refHalf(uint16_t(h)), b = refHalf(uint16_t(h + 1));
    float mid = float((a + b) / 2); // exact in float: halves have 11 significant bits
    uint16_t expected = uint16_t((h % 2 == 0) ? h : h + 1);
    REQUIRE(floatToHalf(mid) == expected);
    float justAbove = std::nextafter(mid, 1e9f);
    REQUIRE(floatToHalf(justAbove) == h + 1);
  }
  REQUIRE(floatToHalf(65520.0f) == 0x7c00); // rounds up past the largest half to Inf
  REQUIRE(floatToHalf(65519.0f) == 0x7bff);
  REQUIRE(floatToHalf(-INFINITY) == 0xfc00);
}
