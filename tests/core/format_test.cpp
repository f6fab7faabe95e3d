// Texel encode/decode against the WebGPU/Vulkan conversion rules, evaluated independently in
// double precision.
#include "core/format.hpp"

#include <bit>
#include <catch2/catch.hpp>
#include <cmath>
#include <cstring>

using namespace tessera;

namespace {
std::byte* B(void* p) { return static_cast<std::byte*>(p); }
double srgbDecodeSpec(double c) {
  return c <= 0.04045 ? c / 12.92 : std::pow((c + 0.055) / 1.055, 2.4);
}
} // namespace

TEST_CASE("8-bit unorm formats round-trip every value", "[format]") {
  for (TextureFormat f : {TextureFormat::R8Unorm, TextureFormat::RG8Unorm,
                          TextureFormat::RGBA8Unorm, TextureFormat::BGRA8Unorm}) {
    int n = formatInfo(f).components;
    for (int v = 0; v < 256; ++v) {
      uint8_t texel[4] = {uint8_t(v), uint8_t(255 - v), uint8_t(v / 2), uint8_t(v ^ 0x5a)};
      float rgba[4];
      decodeTexel(f, B(texel), rgba);
      uint8_t back[4] = {0, 0, 0, 0};
      encodeTexel(f, rgba, B(back));
      for (int c = 0; c < n; ++c) REQUIRE(back[c] == texel[c]);
    }
  }
}

TEST_CASE("unorm8ToFloat is the correctly rounded v / 255 for every byte", "[format]") {
  // f is the float nearest to v / 255 when neither neighbour is nearer; f * 255 and the
  // neighbours' products are exact in double (24-bit by 8-bit significands), so the distances
  // compare exactly. The decode table (textureLoad's scalar path) must hold the same values.
  const float* table = unorm8DecodeTable();
  for (uint32_t v = 0; v < 256; ++v) {
    const float f = unorm8ToFloat(v);
    INFO("v " << v);
    const double err = std::fabs(double(f) * 255.0 - double(v));
    REQUIRE(std::fabs(double(std::nextafter(f, 2.0f)) * 255.0 - double(v)) >= err);
    REQUIRE(std::fabs(double(std::nextafter(f, -1.0f)) * 255.0 - double(v)) >= err);
    REQUIRE(std::bit_cast<uint32_t>(f) == std::bit_cast<uint32_t>(table[v]));
  }
}

TEST_CASE("unorm encode rounds to nearest and clamps, and NaN encodes to 0", "[format]") {
  REQUIRE(floatToUnorm(0.5f / 255.0f + 1e-6f, 8) == 1);
  REQUIRE(floatToUnorm(0.5f / 255.0f - 1e-6f, 8) == 0);
  REQUIRE(floatToUnorm(-3.0f, 8) == 0);
  REQUIRE(floatToUnorm(7.0f, 8) == 255);
  REQUIRE(floatToUnorm(std::nanf(""), 8) == 0);
  REQUIRE(floatToUnorm(1.0f, 16) == 65535);
}

TEST_CASE("BGRA formats swap red and blue in memory", "[format]") {
  float rgba[4] = {1.0f, 0.5f, 0.0f, 1.0f};
  uint8_t t[4];
  encodeTexel(TextureFormat::BGRA8Unorm, rgba, B(t));
  REQUIRE(t[0] == 0);
  REQUIRE(t[1] == 128);
  REQUIRE(t[2] == 255);
  REQUIRE(t[3] == 255);
}

TEST_CASE("sRGB decode of all 256 values matches the spec formula", "[format][srgb]") {
  for (int v = 0; v < 256; ++v) {
    uint8_t t[4] = {uint8_t(v), uint8_t(v), uint8_t(v), 255};
    float rgba[4];
    decodeTexel(TextureFormat::RGBA8UnormSrgb, B(t), rgba);
    double expected = srgbDecodeSpec(v / 255.0);
    REQUIRE(std::fabs(rgba[0] - expected) <= 1e-6 * std::max(1.0, expected) + 1e-9);
    REQUIRE(rgba[3] == 1.0f); // alpha is linear
    uint8_t back[4];
    encodeTexel(TextureFormat::RGBA8UnormSrgb, rgba, B(back));
    REQUIRE(back[0] == v); // encode(decode(b)) == b for every byte
    decodeTexel(TextureFormat::BGRA8UnormSrgb, B(t), rgba);
    REQUIRE(std::fabs(rgba[2] - expected) <= 1e-6 * std::max(1.0, expected) + 1e-9);
  }
}

TEST_CASE("sRGB encode picks the nearest code in sRGB space", "[format][srgb]") {
  // Independent: for linear values, the encoded byte must be the one whose sRGB value (not
  // linear value) is nearest to the exact transfer function of the input.
  for (int i = 0; i <= 1000; ++i) {
    double l = i / 1000.0;
    double s = l <= 0.0031308 ? l * 12.92 : 1.055 * std::pow(l, 1 / 2.4) - 0.055;
    int expected = int(std::floor(s * 255 + 0.5));
    float rgba[4] = {float(l), 0, 0, 1};
    uint8_t t[4];
    encodeTexel(TextureFormat::RGBA8UnormSrgb, rgba, B(t));
    INFO("linear " << l);
    REQUIRE(std::abs(int(t[0]) - expected) <=
            (std::fabs(s * 255 - std::floor(s * 255) - 0.5) < 1e-4 ? 1 : 0));
  }
}

TEST_CASE("the table-driven sRGB encode equals the transfer function's rounding",
          "[format][srgb]") {
  // The definition: floatToUnorm(linearToSrgb(l), 8). Every 64th float in (0, 1) (about 16M),
  // plus each code's threshold and its neighbours, where a wrong table would first show.
  auto defined = [](float l) { return uint8_t(floatToUnorm(linearToSrgb(l), 8)); };
  for (uint32_t bits = 1; bits < 0x3f800000u; bits += 64) {
    float l = std::bit_cast<float>(bits);
    if (linearToSrgb8(l) != defined(l)) FAIL("linear " << l);
  }
  for (int k = 1; k < 256; ++k) {
    float t = srgb8EncodeThresholds()[k];
    for (float l : {std::nextafter(t, 0.0f), t, std::nextafter(t, 2.0f)})
      REQUIRE(linearToSrgb8(l) == defined(l));
  }
}

TEST_CASE("rgb10a2unorm packs 10-10-10-2 bits", "[format]") {
  float rgba[4] = {1.0f, 0.0f, 512.0f / 1023.0f, 2.0f / 3.0f};
  uint32_t v;
  encodeTexel(TextureFormat::RGB10A2Unorm, rgba, B(&v));
  REQUIRE((v & 1023u) == 1023u);
  REQUIRE(((v >> 10) & 1023u) == 0u);
  REQUIRE(((v >> 20) & 1023u) == 512u);
  REQUIRE((v >> 30) == 2u);
  float back[4];
  decodeTexel(TextureFormat::RGB10A2Unorm, B(&v), back);
  REQUIRE(back[2] == Approx(512.0 / 1023.0).epsilon(1e-7));
}

TEST_CASE("float formats store values exactly or as IEEE half", "[format]") {
  float rgba[4] = {0.1f, -2.5f, 1e-5f, 65504.0f};
  float out[4];
  std::byte t[16];
  encodeTexel(TextureFormat::RGBA32Float, rgba, t);
  decodeTexel(TextureFormat::RGBA32Float, t, out);
  for (int c = 0; c < 4; ++c) REQUIRE(out[c] == rgba[c]);
  encodeTexel(TextureFormat::RGBA16Float, rgba, t);
  decodeTexel(TextureFormat::RGBA16Float, t, out);
  REQUIRE(out[1] == -2.5f);
  REQUIRE(out[3] == 65504.0f);
  REQUIRE(out[0] == Approx(0.1).epsilon(1e-3));
  encodeTexel(TextureFormat::RG16Float, rgba, t);
  decodeTexel(TextureFormat::RG16Float, t, out);
  REQUIRE(out[2] == 0.0f); // missing channels read as 0, alpha as 1
  REQUIRE(out[3] == 1.0f);
  encodeTexel(TextureFormat::R32Float, rgba, t);
  decodeTexel(TextureFormat::R32Float, t, out);
  REQUIRE(out[0] == 0.1f);
  encodeTexel(TextureFormat::RG32Float, rgba, t);
  decodeTexel(TextureFormat::RG32Float, t, out);
  REQUIRE(out[1] == -2.5f);
  encodeTexel(TextureFormat::R16Float, rgba, t);
  decodeTexel(TextureFormat::R16Float, t, out);
  REQUIRE(out[0] == Approx(0.1).epsilon(1e-3));
}

TEST_CASE("rg11b10ufloat round-trips every finite code and clamps negatives to 0", "[format]") {
  // Independent decode: 5-bit exponent (bias 15), 6 or 5 mantissa bits.
  auto ref = [](uint32_t bits, int m) {
    uint32_t e = bits >> m, f = bits & ((1u << m) - 1);
    if (e == 0) return std::ldexp(double(f), -14 - m);
    return std::ldexp(double(f + (1u << m)), int(e) - 15 - m);
  };
  for (int m : {6, 5})
    for (uint32_t bits = 0; bits < (31u << m); ++bits) { // below exponent 31 (Inf/NaN)
      float v = float(ref(bits, m));
      float rgba[4] = {m == 6 ? v : 0, m == 6 ? v : 0, m == 5 ? v : 0, 1};
      uint32_t t;
      encodeTexel(TextureFormat::RG11B10Ufloat, rgba, B(&t));
      uint32_t got = m == 6 ? (t & 0x7ffu) : (t >> 22);
      REQUIRE(got == bits);
      float back[4];
      decodeTexel(TextureFormat::RG11B10Ufloat, B(&t), back);
      REQUIRE(back[m == 6 ? 0 : 2] == v);
    }
  float neg[4] = {-1.0f, -0.0f, -5.0f, 1.0f};
  uint32_t t;
  encodeTexel(TextureFormat::RG11B10Ufloat, neg, B(&t));
  REQUIRE(t == 0u);
}

TEST_CASE("depth formats quantise as unorm or store float", "[format][depth]") {
  for (int v : {0, 1, 32767, 65534, 65535}) {
    uint16_t t = uint16_t(v);
    float d[4];
    decodeTexel(TextureFormat::Depth16Unorm, B(&t), d);
    REQUIRE(d[0] == Approx(v / 65535.0).margin(1e-9));
    uint16_t back;
    encodeTexel(TextureFormat::Depth16Unorm, d, B(&back));
    REQUIRE(back == v);
  }
  for (uint32_t v : {0u, 1u, 8388608u, 16777215u}) {
    uint32_t t = v | 0xAB000000u; // stencil byte must survive a depth write
    float d[4];
    decodeTexel(TextureFormat::Depth24PlusStencil8, B(&t), d);
    REQUIRE(d[0] == Approx(v / 16777215.0).margin(1e-7));
    encodeTexel(TextureFormat::Depth24PlusStencil8, d, B(&t));
    REQUIRE((t & 0xFFFFFFu) == v);
    REQUIRE(decodeStencil(TextureFormat::Depth24PlusStencil8, B(&t)) == 0xAB);
    encodeStencil(TextureFormat::Depth24PlusStencil8, 0x12, B(&t));
    REQUIRE((t & 0xFFFFFFu) == v);
    REQUIRE((t >> 24) == 0x12u);
  }
  float z[4] = {0.123456789f, 0, 0, 0}, out[4];
  float t;
  encodeTexel(TextureFormat::Depth32Float, z, B(&t));
  decodeTexel(TextureFormat::Depth32Float, B(&t), out);
  REQUIRE(out[0] == z[0]);
}

TEST_CASE("format capability table follows the WebGPU core tables", "[format]") {
  REQUIRE(formatInfo(TextureFormat::RGBA8UnormSrgb).renderable);
  REQUIRE(formatInfo(TextureFormat::RGBA8UnormSrgb).isSrgb);
  REQUIRE_FALSE(formatInfo(TextureFormat::R32Float).blendable);
  REQUIRE(formatInfo(TextureFormat::R32Float).sampleType == TextureSampleType::UnfilterableFloat);
  REQUIRE_FALSE(formatInfo(TextureFormat::RG11B10Ufloat).renderable);
  REQUIRE(formatInfo(TextureFormat::Depth32Float).sampleType == TextureSampleType::Depth);
  REQUIRE(formatInfo(TextureFormat::Depth24PlusStencil8).hasStencil);
  REQUIRE_FALSE(formatInfo(TextureFormat::RGBA32Float).multisample);
  REQUIRE(formatInfo(TextureFormat::RGBA16Float).bytesPerTexel == 8);
}

TEST_CASE("the sRGB tables equal the transfer-function formulas bit for bit", "[format][srgb]") {
  for (int v = 0; v < 256; ++v) REQUIRE(srgb8ToLinear(uint8_t(v)) == srgbToLinear(v / 255.0f));
  // Encode: every float around each code boundary, and a dense sweep of [0, 1].
  auto ref = [](float l) { return uint8_t(floatToUnorm(linearToSrgb(l), 8)); };
  for (int k = 1; k < 256; ++k) {
    float lo = 0, hi = 1;
    for (int it = 0; it < 60; ++it) { // locate the boundary independently of the table
      float mid = (lo + hi) / 2;
      (ref(mid) >= k ? hi : lo) = mid;
    }
    float x = hi;
    for (int i = 0; i < 64; ++i) x = std::nextafter(x, 0.0f);
    for (int i = 0; i < 128; ++i, x = std::nextafter(x, 2.0f)) REQUIRE(linearToSrgb8(x) == ref(x));
  }
  for (int i = 0; i <= 2000000; ++i) {
    float l = i / 2000000.0f;
    REQUIRE(linearToSrgb8(l) == ref(l));
  }
  REQUIRE(linearToSrgb8(std::nanf("")) == 0);
  REQUIRE(linearToSrgb8(-1.0f) == 0);
  REQUIRE(linearToSrgb8(INFINITY) == 255);
}

#include "core/sha256.hpp"

TEST_CASE("SHA-256 matches the FIPS 180-4 test vectors", "[sha256]") {
  REQUIRE(sha256Hex("abc", 3) ==
          "ba7816bf8f01cfea414140de5dae2223b00361a396177a9cb410ff61f20015ad");
  REQUIRE(sha256Hex("", 0) == "e3b0c44298fc1c149afbf4c8996fb92427ae41e4649b934ca495991b7852b855");
  std::string m = "abcdbcdecdefdefgefghfghighijhijkijkljklmklmnlmnomnopnopq";
  REQUIRE(sha256Hex(m.data(), m.size()) ==
          "248d6a61d20638b8e5c026930c3e6039a33ce45964ff2167f6ecedd419db06c1");
}
