// The PNG, JPEG and EXR codecs (core/image_codecs.hpp) against files from independent encoders
// (tests/core/image_fixtures.hpp, made by make_image_fixtures.py), OpenEXR's own reader and the
// IEEE 754 rounding rules, plus round trips.
#include "core/image.hpp"
#include "core/image_codecs.hpp"
#include "core/image_fixtures.hpp"

#include <OpenEXR/ImfChannelList.h>
#include <OpenEXR/ImfFrameBuffer.h>
#include <OpenEXR/ImfHeader.h>
#include <OpenEXR/ImfInputFile.h>
#include <catch2/catch.hpp>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <limits>
#include <random>
#include <unistd.h>

using namespace tessera;
namespace fs = std::filesystem;

namespace {

template <size_t N>
std::span<const std::byte> bytesOf(const uint8_t (&a)[N]) {
  return {reinterpret_cast<const std::byte*>(a), N};
}

std::vector<std::byte> readFile(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::vector<char> c((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  std::vector<std::byte> b(c.size());
  std::memcpy(b.data(), c.data(), c.size());
  return b;
}

struct TempDir {
  fs::path path = fs::temp_directory_path() / ("tessera-codec-" + std::to_string(::getpid()));
  TempDir() { fs::create_directories(path); }
  ~TempDir() { fs::remove_all(path); }
};

template <class T, size_t M>
void requirePixels(const RgbaPixels<T>& got, uint32_t w, uint32_t h, const uint16_t (&want)[M]) {
  REQUIRE(got.width == w);
  REQUIRE(got.height == h);
  REQUIRE(got.rgba.size() == M);
  for (size_t i = 0; i < M; ++i) {
    INFO("value " << i);
    REQUIRE(uint32_t(got.rgba[i]) == uint32_t(want[i]));
  }
}

// The sRGB transfer functions (IEC 61966-2-1), in double.
double srgbEncode(double v) {
  v = std::clamp(v, 0.0, 1.0);
  return v <= 0.0031308 ? 12.92 * v : 1.055 * std::pow(v, 1 / 2.4) - 0.055;
}
double srgbDecode(double c) {
  return c <= 0.04045 ? c / 12.92 : std::pow((c + 0.055) / 1.055, 2.4);
}

} // namespace

TEST_CASE("PNG decodes every colour type, bit depth and interlacing to the stored values",
          "[image]") {
  using namespace fixtures;
  const DecodeLimits lim;
  requirePixels(decodePng8(bytesOf(kPngRgba8File), lim), 3, 2, kPngRgba8Pixels);
  requirePixels(decodePng16(bytesOf(kPngRgb16File), lim), 2, 2, kPngRgb16Pixels);
  requirePixels(decodePng8(bytesOf(kPngRgb16As8File), lim), 2, 2, kPngRgb16As8Pixels);
  requirePixels(decodePng8(bytesOf(kPngPaletteFile), lim), 2, 2, kPngPalettePixels);
  requirePixels(decodePng8(bytesOf(kPngGrey2File), lim), 4, 1, kPngGrey2Pixels);
  requirePixels(decodePng8(bytesOf(kPngGreyAlphaFile), lim), 2, 1, kPngGreyAlphaPixels);
  requirePixels(decodePng8(bytesOf(kPngAdam7File), lim), 9, 9, kPngAdam7Pixels);
  // 8-bit values widen to 16 bits as v * 257 (v / 255 == v * 257 / 65535).
  const RgbaPixels<uint16_t> wide = decodePng16(bytesOf(kPngRgba8File), lim);
  for (size_t i = 0; i < wide.rgba.size(); ++i)
    REQUIRE(wide.rgba[i] == uint32_t(kPngRgba8Pixels[i]) * 257);
}

TEST_CASE("PNG refuses truncated, corrupt and oversized files before decoding them", "[image]") {
  using namespace fixtures;
  CHECK_THROWS_WITH(decodePng8(bytesOf(kPngTruncated), {}), Catch::Contains("truncated"));
  CHECK_THROWS_WITH(decodePng8(bytesOf(kPngBadCrc), {}), Catch::Contains("CRC"));
  CHECK_THROWS_WITH(decodePng8(bytesOf(kPngBadData), {}), Catch::Contains("data check"));
  CHECK_THROWS_WITH(decodePng8(bytesOf(kPngHuge), {}), Catch::Contains("over the limit"));
  CHECK_THROWS_WITH(decodePng8(bytesOf(kPngRgba8File), {2, 100}), Catch::Contains("3x2"));
  CHECK_THROWS_WITH(decodePng8(bytesOf(kPngRgba8File), {16, 5}), Catch::Contains("over the limit"));
  CHECK_THROWS_WITH(decodePng8(bytesOf(kJpegGrey), {}), Catch::Contains("not a PNG"));
}

TEST_CASE("PNG output round-trips 8-bit RGBA and is tagged sRGB", "[image]") {
  TempDir dir;
  std::mt19937 rng(7);
  const uint32_t w = 37, h = 19;
  std::vector<uint8_t> px(size_t(w) * h * 4);
  for (auto& b : px) b = uint8_t(rng());
  const fs::path p = dir.path / "r.png";
  writePng8(p.string(), w, h, px.data(), 6);
  const std::vector<std::byte> file = readFile(p);
  const RgbaPixels<uint8_t> back = decodePng8(file, {});
  REQUIRE(back.width == w);
  REQUIRE(back.height == h);
  REQUIRE(back.rgba == px);
  const std::string s(reinterpret_cast<const char*>(file.data()), file.size());
  CHECK(s.find("sRGB") != std::string::npos);
}

TEST_CASE("writeImage / readImage PNG: linear values through 8-bit sRGB codes", "[image]") {
  TempDir dir;
  Image img;
  img.width = 64, img.height = 1;
  for (uint32_t x = 0; x < 64; ++x)
    for (int c = 0; c < 4; ++c) img.rgba.push_back(float(x * 4 + c) / 255.0f);
  const std::string p = (dir.path / "l.png").string();
  writeImage(p, img);
  const Image back = readImage(p);
  REQUIRE(back.width == 64);
  for (size_t i = 0; i < back.rgba.size(); ++i) {
    const double v = img.rgba[i];
    // The code the spec's encode rounds to, decoded by the spec's formula. The 8-bit code is
    // exact; float decode tables agree with the double formula to within 1e-6 (format tests
    // check the tables bit for bit).
    const double code = std::round(255.0 * (i % 4 == 3 ? v : srgbEncode(v))) / 255.0;
    const double want = i % 4 == 3 ? code : srgbDecode(code);
    INFO("value " << i);
    REQUIRE(std::abs(back.rgba[i] - want) <= 1e-6);
  }
}

TEST_CASE("EXR float output round-trips every bit; half output rounds to nearest even", "[image]") {
  TempDir dir;
  const float inf = std::numeric_limits<float>::infinity();
  const float denorm = std::numeric_limits<float>::denorm_min();
  // Each value, and what IEEE 754 binary16 round-to-nearest-even makes of it.
  const std::vector<std::pair<float, float>> cases = {
      {1.0f + 0x1p-11f, 1.0f},           // a tie: to the even mantissa (1.0)
      {1.0f + 0x3p-11f, 1.0f + 0x1p-9f}, // a tie: to the even mantissa (2)
      {65519.0f, 65504.0f},              // below the midpoint to infinity
      {65520.0f, inf},                   // the midpoint: ties to even, which is infinity
      {0x1p-25f, 0.0f},                  // half the smallest subnormal: a tie, to zero
      {0x3p-26f, 0x1p-24f},              // 0.75 of it: up to the smallest subnormal
      {-0.0f, -0.0f},
      {-inf, -inf},
      {0.333333343f, 0.333251953f},
      {1e-30f, 0.0f}};
  Image img;
  img.width = uint32_t(cases.size()), img.height = 1;
  for (auto& [v, h] : cases)
    for (int c = 0; c < 4; ++c) img.rgba.push_back(c == 3 ? 1.0f : v);
  img.rgba[3] = denorm; // a float subnormal: float output keeps it
  const std::string pf = (dir.path / "f.exr").string(), ph = (dir.path / "h.exr").string();
  writeImage(pf, img, {}, ExrPixels::Float);
  writeImage(ph, img, {}, ExrPixels::Half);
  const Image f = readImage(pf), h = readImage(ph);
  REQUIRE(f.rgba.size() == img.rgba.size());
  REQUIRE(std::memcmp(f.rgba.data(), img.rgba.data(), img.rgba.size() * sizeof(float)) == 0);
  for (size_t i = 0; i < cases.size(); ++i) {
    INFO("case " << i << ": " << cases[i].first);
    const float got = h.rgba[i * 4];
    REQUIRE(std::memcmp(&got, &cases[i].second, sizeof got) == 0);
  }
}

TEST_CASE("EXR output carries named layers; OpenEXR reads them back", "[image]") {
  TempDir dir;
  Image img;
  img.width = 3, img.height = 2;
  img.rgba.assign(24, 0.5f);
  ImageLayer depth{{"Z"}, {1, 2, 3, 4, 5, 6}};
  ImageLayer normal{{"N.X", "N.Y", "N.Z"}, {}};
  for (int i = 0; i < 18; ++i) normal.values.push_back(float(i) * 0.25f);
  const std::string p = (dir.path / "l.exr").string();
  writeImage(p, img, {depth, normal}, ExrPixels::Float);
  Imf::InputFile file(p.c_str());
  std::vector<std::string> names;
  for (auto it = file.header().channels().begin(); it != file.header().channels().end(); ++it)
    names.push_back(it.name());
  CHECK(names == std::vector<std::string>{"A", "B", "G", "N.X", "N.Y", "N.Z", "R", "Z"});
  std::vector<float> z(6), ny(6);
  Imf::FrameBuffer fb;
  fb.insert("Z", Imf::Slice(Imf::FLOAT, reinterpret_cast<char*>(z.data()), 4, 12));
  fb.insert("N.Y", Imf::Slice(Imf::FLOAT, reinterpret_cast<char*>(ny.data()), 4, 12));
  file.setFrameBuffer(fb);
  file.readPixels(0, 1);
  CHECK(z == depth.values);
  for (int i = 0; i < 6; ++i) CHECK(ny[i] == normal.values[i * 3 + 1]);
}

TEST_CASE("EXR input: missing channels read as 0 (alpha 1), a Y-only file as grey", "[image]") {
  TempDir dir;
  const std::vector<float> y = {0.25f, 2.0f, -1.0f, 8.0f};
  const std::string p = (dir.path / "y.exr").string();
  writeExr(p, 2, 2, {{"Y", y.data(), 1}}, false);
  const Image g = readImage(p);
  REQUIRE(g.width == 2);
  for (size_t i = 0; i < 4; ++i)
    CHECK(std::vector<float>(g.rgba.begin() + i * 4, g.rgba.begin() + i * 4 + 4) ==
          std::vector<float>{y[i], y[i], y[i], 1.0f});
  const std::string q = (dir.path / "g.exr").string();
  writeExr(q, 2, 2, {{"G", y.data(), 1}}, false);
  const Image gOnly = readImage(q);
  CHECK(std::vector<float>(gOnly.rgba.begin() + 4, gOnly.rgba.begin() + 8) ==
        std::vector<float>{0.0f, 2.0f, 0.0f, 1.0f});
  const std::string t = (dir.path / "t.exr").string();
  std::ofstream(t) << "not an image";
  CHECK_THROWS_WITH(readImage(t), Catch::Contains("PNG or EXR"));
  CHECK_THROWS_WITH(readImage((dir.path / "missing.png").string()), Catch::Contains("cannot open"));
}

TEST_CASE("JPEG decodes baseline, progressive and greyscale files to their source colours",
          "[image]") {
  using namespace fixtures;
  const uint8_t colours[4][3] = {{200, 30, 40}, {20, 180, 60}, {40, 60, 220}, {250, 250, 10}};
  const uint8_t greys[4] = {16, 96, 160, 235};
  // JPEG is lossy. Each 8x8 block is one flat colour and one 4:4:4 MCU, so only the DC terms
  // carry it: the error is the YCbCr round trip's rounding (1) plus the DC quantisation's (none
  // at quality 100, whose steps are 1; up to 3 at 95, shared between Y and Cb/Cr).
  struct Case {
    std::span<const std::byte> file;
    bool grey;
    int tolerance;
  };
  for (const Case& k :
       {Case{bytesOf(kJpegBaseline), false, 1}, Case{bytesOf(kJpegProgressive), false, 4},
        Case{bytesOf(kJpegGrey), true, 1}}) {
    const RgbaPixels<uint8_t> px = decodeJpeg8(k.file, {});
    REQUIRE(px.width == 16);
    REQUIRE(px.height == 16);
    for (uint32_t y = 0; y < 16; ++y)
      for (uint32_t x = 0; x < 16; ++x) {
        const int block = int(y / 8) * 2 + int(x / 8);
        const uint8_t* p = &px.rgba[(size_t(y) * 16 + x) * 4];
        INFO("pixel " << x << "," << y);
        for (int c = 0; c < 3; ++c)
          REQUIRE(std::abs(int(p[c]) - int(k.grey ? greys[block] : colours[block][c])) <=
                  k.tolerance);
        REQUIRE(p[3] == 255);
      }
  }
  CHECK_THROWS_WITH(decodeJpeg8(bytesOf(kJpegBaseline), {8, 1000}), Catch::Contains("16x16"));
  CHECK_THROWS(decodeJpeg8(bytesOf(kJpegBaseline).first(100), {}));
  CHECK_THROWS(decodeJpeg8(bytesOf(kPngRgba8File), {}));
}
