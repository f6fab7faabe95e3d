// Texture sampling rules: address modes, bilinear weights, implicit LOD and mip selection,
// comparison sampling, cube faces, 1x1 and non-power-of-two textures, sRGB decode on sample.
#include "core/device.hpp"
#include "raster/rasterizer.hpp"
#include "shading/mipmaps.hpp"
#include "shading/texture_builtins.hpp"

#include <bit>
#include <catch2/catch.hpp>
#include <cmath>
#include <cstring>

using namespace tessera;
using namespace tessera::wgsl;

namespace {
struct Fixture {
  explicit Fixture(const RasterOptions& options = {}) : device(createDevice(options)) {}
  std::unique_ptr<Device> device;
  // An r32float ramp: texel (x, y) of level l holds x + 1000 l (exact in float).
  std::shared_ptr<TextureView> ramp(uint32_t width, uint32_t height = 1,
                                    TextureFormat f = TextureFormat::R32Float, uint32_t mips = 1) {
    TextureDescriptor d;
    d.size = {width, height, 1};
    d.format = f;
    d.mipLevelCount = mips;
    d.usage = TextureUsage::TextureBinding | TextureUsage::CopyDst;
    auto t = device->createTexture(d);
    for (uint32_t l = 0; l < mips; ++l) {
      uint32_t w = std::max(1u, width >> l), h = std::max(1u, height >> l);
      std::vector<float> v(size_t(w) * h);
      for (uint32_t y = 0; y < h; ++y)
        for (uint32_t x = 0; x < w; ++x) v[size_t(y) * w + x] = float(x + 1000 * l);
      device->queue().writeTexture({t, l}, v.data(), v.size() * 4, {0, w * 4, h}, {w, h, 1});
    }
    return t->createView();
  }
  std::shared_ptr<Sampler> sampler(AddressMode mode, FilterMode filter,
                                   MipmapFilterMode mip = MipmapFilterMode::Nearest) {
    SamplerDescriptor d;
    d.addressModeU = d.addressModeV = mode;
    d.magFilter = d.minFilter = filter;
    d.mipmapFilter = mip;
    return device->createSampler(d);
  }
};
} // namespace

TEST_CASE("address modes at u = -0.25, 0.5 and 1.25", "[shading][sampling]") {
  Fixture fx;
  auto tex = fx.ramp(4); // texels 0 1 2 3
  // Nearest: texel = floor(u * 4) then wrapped. u = -0.25 -> -1; u = 1.25 -> 5.
  struct Case {
    AddressMode mode;
    float expected[3];
  } cases[] = {{AddressMode::ClampToEdge, {0, 2, 3}},
               {AddressMode::Repeat, {3, 2, 1}},
               {AddressMode::MirrorRepeat, {0, 2, 2}}};
  for (auto& c : cases) {
    auto s = fx.sampler(c.mode, FilterMode::Nearest);
    float us[3] = {-0.25f, 0.5f, 1.25f};
    for (int i = 0; i < 3; ++i) {
      INFO("mode " << int(c.mode) << " u " << us[i]);
      REQUIRE(sampleLevel(*tex, *s, {us[i], 0.5f, 0}, 0).x == c.expected[i]);
    }
  }
}

TEST_CASE("bilinear weights have 8 sub-texel bits, or are exact where the device asks",
          "[shading][sampling]") {
  // Texel i's centre is at u = (i + 0.5) / 8 and the ramp is linear, so a sample t of the way
  // from centre i to centre i + 1 reads i plus its weight of texel i + 1.
  struct Case {
    float t;
    float quantized; // t rounded to the nearest multiple of 1/256 (by hand)
  } cases[] = {{0.0f, 0.0f},   {0.25f, 0.25f}, {0.5f, 0.5f},          {0.3f, 77.0f / 256.0f},
               {0.001f, 0.0f}, {0.999f, 1.0f}, {0.0025f, 1.0f / 256}, {0.998f, 255.0f / 256.0f}};
  for (bool exact : {false, true}) {
    RasterOptions ro;
    ro.exactTexelWeights = exact;
    Fixture fx(ro);
    auto tex = fx.ramp(8);
    auto s = fx.sampler(AddressMode::ClampToEdge, FilterMode::Linear);
    for (int i = 0; i < 7; ++i)
      for (const Case& c : cases) {
        INFO("exact " << exact << " texel " << i << " t " << c.t);
        const float u = (float(i) + 0.5f + c.t) / 8.0f;
        const float got = sampleLevel(*tex, *s, {u, 0.5f, 0}, 0).x;
        if (exact)
          REQUIRE(got == Approx(float(i) + c.t).margin(1e-5));
        else
          REQUIRE(got == float(i) + c.quantized); // multiples of 1/256: exact in float
      }
    // At the texture boundary clamp-to-edge holds the edge texel.
    REQUIRE(sampleLevel(*tex, *s, {0.0f, 0.5f, 0}, 0).x == 0.0f);
    REQUIRE(sampleLevel(*tex, *s, {1.0f, 0.5f, 0}, 0).x == 7.0f);
  }
}

TEST_CASE("implicit LOD is log2 of the larger scaled derivative; mip filters select and blend",
          "[shading][sampling][lod]") {
  Fixture fx;
  auto tex = fx.ramp(64, 64, TextureFormat::R32Float, 7); // level l adds 1000 * l
  // A derivative of k texels per pixel (du = k / 64) gives LOD log2(k).
  for (float k : {1.0f, 2.0f, 4.0f, 8.0f, 3.0f})
    REQUIRE(computeLod(*tex, {k / 64.0f, 0, 0, k / 128.0f}) == Approx(std::log2(k)).margin(1e-6));
  SamplerDescriptor d;
  d.magFilter = d.minFilter = FilterMode::Nearest;
  d.mipmapFilter = MipmapFilterMode::Nearest;
  auto nearest = fx.device->createSampler(d);
  // Nearest mip: level = ceil(lod + 0.5) - 1 -> lod 1.4 picks 1, lod 1.6 picks 2.
  auto levelOf = [&](float v) { return int(v / 1000.0f); };
  REQUIRE(
      levelOf(sampleGradScalar(*tex, *nearest, {0.5f, 0.5f, 0}, {std::exp2(1.4f) / 64, 0, 0, 0}, 0)
                  .x) == 1);
  REQUIRE(
      levelOf(sampleGradScalar(*tex, *nearest, {0.5f, 0.5f, 0}, {std::exp2(1.6f) / 64, 0, 0, 0}, 0)
                  .x) == 2);
  // Bias and lodMaxClamp.
  REQUIRE(levelOf(sampleGradScalar(*tex, *nearest, {0.5f, 0.5f, 0}, {std::exp2(1.0f) / 64, 0, 0, 0},
                                   2.0f)
                      .x) == 3);
  d.lodMaxClamp = 1.0f;
  auto clamped = fx.device->createSampler(d);
  REQUIRE(levelOf(sampleGradScalar(*tex, *clamped, {0.5f, 0.5f, 0}, {16.0f / 64, 0, 0, 0}, 0).x) ==
          1);
  // Linear mip filter blends the two levels by the LOD's fraction.
  d.lodMaxClamp = 32.0f;
  d.mipmapFilter = MipmapFilterMode::Linear;
  auto trilinear = fx.device->createSampler(d);
  float u = 0.5f; // texel 32 on level 0 -> 32 + 0; level 1: texel 16 -> 16 + 1000
  float v0 = sampleLevel(*tex, *nearest, {u, 0.5f, 0}, 0.0f).x,
        v1 = sampleLevel(*tex, *nearest, {u, 0.5f, 0}, 1.0f).x;
  REQUIRE(sampleLevel(*tex, *trilinear, {u, 0.5f, 0}, 0.25f).x ==
          Approx(v0 * 0.75 + v1 * 0.25).margin(1e-3));
}

TEST_CASE("zero and infinite derivatives give finite, clamped LODs",
          "[shading][sampling][robust]") {
  Fixture fx;
  auto tex = fx.ramp(16, 16, TextureFormat::R32Float, 5);
  auto s = fx.sampler(AddressMode::Repeat, FilterMode::Linear, MipmapFilterMode::Linear);
  float inf = INFINITY, nan = NAN;
  for (Footprint fp :
       {Footprint{0, 0, 0, 0}, Footprint{inf, 0, 0, inf}, Footprint{nan, nan, nan, nan}}) {
    float v = sampleGradScalar(*tex, *s, {0.3f, 0.3f, 0}, fp, 0).x;
    REQUIRE(std::isfinite(v));
  }
  // NaN / Inf / huge coordinates stay finite too.
  for (float u : {nan, inf, -inf, 1e6f, -1e6f, 3.4e38f})
    REQUIRE(std::isfinite(sampleLevel(*tex, *s, {u, u, 0}, 0).x));
}

TEST_CASE("u = 1e6 with repeat wraps to the exact texel", "[shading][sampling][robust]") {
  Fixture fx;
  auto tex = fx.ramp(16); // texel i holds i
  auto s = fx.sampler(AddressMode::Repeat, FilterMode::Nearest);
  // Float spacing at 1e6 is 1/16, one texel: u = 1e6 + k/16 is exact and lands on texel
  // (16e6 + k) mod 16 = k; 32-bit texel indices would overflow long before the spacing matters.
  for (int k = 0; k < 16; ++k) {
    float u = 1.0e6f + float(k) / 16.0f;
    INFO(k);
    REQUIRE(double(u) == 1.0e6 + k / 16.0);
    REQUIRE(sampleLevel(*tex, *s, {u, 0.5f, 0}, 0).x == float(k));
    REQUIRE(sampleLevel(*tex, *s, {-u, 0.5f, 0}, 0).x == float((16 - k) % 16)); // -16e6 - k mod 16
  }
}

TEST_CASE("anisotropic footprints take up to maxAnisotropy probes along the major axis",
          "[shading][sampling][aniso]") {
  Fixture fx;
  auto tex = fx.ramp(64, 64, TextureFormat::R32Float, 7);
  SamplerDescriptor d;
  d.magFilter = d.minFilter = FilterMode::Linear;
  d.mipmapFilter = MipmapFilterMode::Linear;
  d.maxAnisotropy = 8;
  auto aniso = fx.device->createSampler(d);
  d.maxAnisotropy = 1;
  auto iso = fx.device->createSampler(d);
  // Footprint 8 texels wide, 1 tall: isotropic LOD 3 (blurs to level 3); 8x anisotropic LOD 0.
  Footprint fp{8.0f / 64, 0, 0, 1.0f / 64};
  float a = sampleGradScalar(*tex, *aniso, {0.5f, 0.5f, 0}, fp, 0).x;
  float i = sampleGradScalar(*tex, *iso, {0.5f, 0.5f, 0}, fp, 0).x;
  REQUIRE(int(a / 1000) == 0);
  REQUIRE(int(i / 1000) == 3);
  // The probes average the ramp symmetrically around u: the mean equals the centre value.
  REQUIRE(a == Approx(sampleLevel(*tex, *iso, {0.5f, 0.5f, 0}, 0).x).margin(1e-3));
}

TEST_CASE("comparison sampling compares the reference against each texel, then filters",
          "[shading][sampling][compare]") {
  auto device = createDevice();
  TextureDescriptor td;
  td.size = {2, 1, 1};
  td.format = TextureFormat::Depth32Float;
  td.usage = TextureUsage::TextureBinding | TextureUsage::RenderAttachment;
  auto t = device->createTexture(td);
  float depths[2] = {0.25f, 0.75f};
  std::memcpy(t->texel(0, 0, 0, 0), &depths[0], 4);
  std::memcpy(t->texel(0, 0, 1, 0), &depths[1], 4);
  auto view = t->createView();
  SamplerDescriptor sd;
  sd.compare = CompareFunction::Less;
  auto nearest = device->createSampler(sd);
  REQUIRE(sampleCompareLevel(*view, *nearest, {0.25f, 0.5f, 0}, 0.5f, 0) ==
          0.0f); // 0.5 < 0.25 false
  REQUIRE(sampleCompareLevel(*view, *nearest, {0.75f, 0.5f, 0}, 0.5f, 0) ==
          1.0f); // 0.5 < 0.75 true
  sd.magFilter = sd.minFilter = FilterMode::Linear;
  auto linear = device->createSampler(sd);
  REQUIRE(sampleCompareLevel(*view, *linear, {0.5f, 0.5f, 0}, 0.5f, 0) ==
          Approx(0.5f)); // half the taps pass
}

TEST_CASE("cube face selection follows the major axis", "[shading][sampling][cube]") {
  REQUIRE(cubeCoord(1, 0.2f, -0.1f).layer == 0);
  REQUIRE(cubeCoord(-1, 0.2f, -0.1f).layer == 1);
  REQUIRE(cubeCoord(0.1f, 1, 0.3f).layer == 2);
  REQUIRE(cubeCoord(0.1f, -1, 0.3f).layer == 3);
  REQUIRE(cubeCoord(0.1f, 0.2f, 1).layer == 4);
  REQUIRE(cubeCoord(0.1f, 0.2f, -1).layer == 5);
  // +X face: sc = -z, tc = -y -> direction (1, 0.5, 0.5) maps to u = 0.25, v = 0.25.
  SampleCoord c = cubeCoord(1, 0.5f, 0.5f);
  REQUIRE(c.u == Approx(0.25f));
  REQUIRE(c.v == Approx(0.25f));
  // +Z face: sc = x, tc = -y.
  c = cubeCoord(0.5f, -0.5f, 1);
  REQUIRE(c.u == Approx(0.75f));
  REQUIRE(c.v == Approx(0.75f));
}

TEST_CASE("1x1 and non-power-of-two textures sample and mip correctly", "[shading][sampling]") {
  Fixture fx;
  auto one = fx.ramp(1);
  auto s = fx.sampler(AddressMode::Repeat, FilterMode::Linear, MipmapFilterMode::Linear);
  for (float u : {-3.7f, 0.0f, 0.5f, 12.25f})
    REQUIRE(sampleLevel(*one, *s, {u, u, 0}, 0).x == 0.0f);
  REQUIRE(mipLevelCountFor(5, 3) == 3); // 5x3 -> 2x1 -> 1x1
  REQUIRE(mipLevelCountFor(1, 1) == 1);
  REQUIRE(mipLevelCountFor(640, 360) == 10);
  // Mip chain of a 3x1 texture: level 1 texel averages columns 0 and 1 (the box clamps at the edge).
  uint8_t px[12] = {0, 0, 0, 255, 100, 100, 100, 255, 200, 200, 200, 255};
  auto chain = generateMipChain(px, 3, 1, false);
  REQUIRE(chain.size() == 1);
  REQUIRE(int(chain[0][0]) == 50);
  auto npot = fx.ramp(5);
  auto n = fx.sampler(AddressMode::Repeat, FilterMode::Nearest);
  REQUIRE(sampleLevel(*npot, *n, {0.99f, 0.5f, 0}, 0).x == 4.0f);
  REQUIRE(sampleLevel(*npot, *n, {1.01f, 0.5f, 0}, 0).x == 0.0f);
}

TEST_CASE("sRGB textures decode on sample and the mip chain averages in linear space",
          "[shading][sampling][srgb]") {
  auto device = createDevice();
  // A 2x1 sRGB texture of black and white: its 1x1 mip is linear 0.5, i.e. sRGB byte 188.
  uint8_t px[8] = {0, 0, 0, 255, 255, 255, 255, 255};
  auto chain = generateMipChain(px, 2, 1, true);
  REQUIRE(int(chain[0][0]) == 188);
  auto tex = createTextureWithMips(*device, "bw", px, 2, 1, true);
  auto view = tex->createView();
  SamplerDescriptor sd;
  auto s = device->createSampler(sd);
  // Byte 188 decodes to 0.50289 (the spec formula), not 188/255.
  REQUIRE(sampleLevel(*view, *s, {0.5f, 0.5f, 0}, 1.0f).x ==
          Approx(std::pow((188 / 255.0 + 0.055) / 1.055, 2.4)).margin(1e-6));
  REQUIRE(sampleLevel(*view, *s, {0.75f, 0.5f, 0}, 0.0f).x == 1.0f);
}

namespace {
// A texture with `layers` layers of 2x2 texels, layer l filled with value l + 1 (R channel).
std::shared_ptr<Texture> layered(Device& d, uint32_t layers, uint32_t size = 2) {
  TextureDescriptor td;
  td.size = {size, size, layers};
  td.format = TextureFormat::R32Float;
  td.usage = TextureUsage::TextureBinding | TextureUsage::CopyDst;
  auto t = d.createTexture(td);
  for (uint32_t l = 0; l < layers; ++l) {
    std::vector<float> v(size * size, float(l + 1));
    d.queue().writeTexture({t, 0, {0, 0, l}}, v.data(), v.size() * 4, {0, size * 4, size},
                           {size, size, 1});
  }
  return t;
}
} // namespace

TEST_CASE("texture_2d_array samples the requested layer; cube views pick the face",
          "[shading][sampling][array][cube]") {
  auto device = createDevice();
  auto s = device->createSampler();
  auto arr = layered(*device, 3);
  TextureViewDescriptor vd;
  vd.dimension = TextureViewDimension::D2Array;
  auto view = arr->createView(vd);
  Vec2<F32<4>> uv(F32<4>(0.5f), F32<4>(0.5f));
  REQUIRE(textureSample(*view, *s, uv, 2u).x[0] == 3.0f);
  REQUIRE(textureSample(*view, *s, uv, 0u).x[3] == 1.0f);
  auto cube = layered(*device, 6);
  vd.dimension = TextureViewDimension::Cube;
  auto cv = cube->createView(vd);
  // +X, -X, +Y, -Y, +Z, -Z hold 1..6.
  float dirs[6][3] = {{1, 0.1f, 0.2f},  {-1, 0.1f, 0.2f}, {0.1f, 1, 0.2f},
                      {0.1f, -1, 0.2f}, {0.1f, 0.2f, 1},  {0.1f, 0.2f, -1}};
  for (int f = 0; f < 6; ++f) {
    Vec3<F32<4>> d(F32<4>(dirs[f][0]), F32<4>(dirs[f][1]), F32<4>(dirs[f][2]));
    REQUIRE(textureSample(*cv, *s, d).x[0] == float(f + 1));
  }
  vd.arrayLayerCount = 5;
  device->pushErrorScope(ErrorFilter::Validation);
  cube->createView(vd);
  REQUIRE(device->popErrorScope()); // a cube view needs exactly 6 layers
}

TEST_CASE("textureSampleCompare uses the implicit LOD's level", "[shading][sampling][compare]") {
  auto device = createDevice();
  TextureDescriptor td;
  td.size = {4, 4, 1};
  td.mipLevelCount = 3;
  td.format = TextureFormat::Depth32Float;
  td.usage = TextureUsage::TextureBinding | TextureUsage::RenderAttachment;
  auto t = device->createTexture(td);
  // Level 0 holds 0.25, level 1 holds 0.75.
  for (uint32_t l = 0; l < 2; ++l)
    for (uint32_t y = 0; y < t->mipHeight(l); ++y)
      for (uint32_t x = 0; x < t->mipWidth(l); ++x) {
        float v = l == 0 ? 0.25f : 0.75f;
        std::memcpy(t->texel(l, 0, x, y), &v, 4);
      }
  SamplerDescriptor sd;
  sd.compare = CompareFunction::Less;
  auto s = device->createSampler(sd);
  auto view = t->createView();
  // Quad UVs one texel of level 0 apart per pixel: LOD 0 -> 0.5 < 0.25 fails.
  F32<4> u, v;
  for (int i = 0; i < 4; ++i) u[i] = 0.5f + (i & 1) * 0.25f, v[i] = 0.5f + (i >> 1) * 0.25f;
  REQUIRE(textureSampleCompare(*view, *s, Vec2<F32<4>>(u, v), F32<4>(0.5f))[0] == 0.0f);
  // Two texels per pixel: LOD 1 -> 0.5 < 0.75 passes.
  for (int i = 0; i < 4; ++i) u[i] = 0.25f + (i & 1) * 0.5f, v[i] = 0.25f + (i >> 1) * 0.5f;
  REQUIRE(textureSampleCompare(*view, *s, Vec2<F32<4>>(u, v), F32<4>(0.5f))[0] == 1.0f);
}

TEST_CASE("depth array and cube forms: load and compare pick the layer or face",
          "[shading][sampling][depth]") {
  auto device = createDevice();
  TextureDescriptor td;
  td.size = {2, 2, 6};
  td.format = TextureFormat::Depth32Float;
  td.usage = TextureUsage::TextureBinding | TextureUsage::RenderAttachment;
  auto t = device->createTexture(td);
  for (uint32_t l = 0; l < 6; ++l)
    for (uint32_t y = 0; y < 2; ++y)
      for (uint32_t x = 0; x < 2; ++x) {
        float v = 0.1f * float(l + 1);
        std::memcpy(t->texel(0, l, x, y), &v, 4);
      }
  TextureViewDescriptor vd;
  vd.dimension = TextureViewDimension::D2Array;
  auto arr = t->createView(vd);
  REQUIRE(textureLoad(*arr, F32<4>(1.0f), F32<4>(1.0f), 4u, 0u).x[0] == 0.5f);
  SamplerDescriptor sd;
  sd.compare = CompareFunction::Greater;
  auto s = device->createSampler(sd);
  Vec2<F32<4>> uv(F32<4>(0.5f), F32<4>(0.5f));
  REQUIRE(textureSampleCompareLevel(*arr, *s, uv, 2u, F32<4>(0.35f))[0] == 1.0f); // 0.35 > 0.3
  REQUIRE(textureSampleCompareLevel(*arr, *s, uv, 3u, F32<4>(0.35f))[0] ==
          0.0f); // 0.35 > 0.4 fails
  vd.dimension = TextureViewDimension::Cube;
  auto cube = t->createView(vd);
  Vec3<F32<4>> minusY(F32<4>(0.1f), F32<4>(-1.0f), F32<4>(0.2f)); // face 3 holds 0.4
  REQUIRE(textureSampleCompareLevel(*cube, *s, minusY, F32<4>(0.45f))[0] == 1.0f);
  REQUIRE(textureSampleCompareLevel(*cube, *s, minusY, F32<4>(0.35f))[0] == 0.0f);
}

TEST_CASE("the LOD's log2 is within one ulp of log2 in double and exact at powers of two",
          "[shading][sampling][lod]") {
  // One ulp of the float nearest to the exact value (for |log2 x| < 2^-126 it is the smallest
  // subnormal step; no float other than 1 has a log2 that small).
  auto ulpAt = [](double exact) {
    const float f = float(exact);
    return double(std::nextafter(std::fabs(f), INFINITY)) - double(std::fabs(f));
  };
  double worst = 0; // in ulps
  auto check = [&](float x) {
    const double exact = std::log2(double(x));
    const double err = std::fabs(double(lodLog2(x)) - exact) / ulpAt(exact);
    worst = std::max(worst, err);
  };
  // Every 61st mantissa of the binades around 1 (where the result is smallest and its ulp
  // finest), of a large and a small binade, and of the subnormals.
  for (float base : {0.5f, 1.0f, 2.0f, 0x1p40f, 0x1p-100f, 0x1p-140f})
    for (uint32_t m = 0; m < (1u << 23); m += 61)
      check(std::bit_cast<float>(std::bit_cast<uint32_t>(base) + m));
  // Bit patterns spread over every positive finite float.
  for (uint32_t b = 1; b < 0x7f800000u; b += 9973) check(std::bit_cast<float>(b));
  INFO("worst error " << worst << " ulp");
  REQUIRE(worst <= 1.0);
  for (int e = -149; e <= 127; ++e) REQUIRE(lodLog2(std::ldexp(1.0f, e)) == float(e));
  REQUIRE(lodLog2(INFINITY) == INFINITY);
}

namespace {
// A 2D texture to fill texel by texel (Texture::texel) and sample.
std::shared_ptr<Texture> texture2d(Device& device, uint32_t w, uint32_t h, TextureFormat f) {
  TextureDescriptor td;
  td.size = {w, h, 1};
  td.format = f;
  td.usage = TextureUsage::TextureBinding | TextureUsage::CopyDst;
  return device.createTexture(td);
}
// Whether lane l of a lane batch holds e's four components bit for bit (NaNs included).
bool sameBits(const vec4f& e, const float (&out)[4][16], int l) {
  const float ev[4] = {e.x, e.y, e.z, e.w};
  for (int c = 0; c < 4; ++c)
    if (std::memcmp(&ev[c], &out[c][l], 4) != 0) return false;
  return true;
}
} // namespace

TEST_CASE("a view's baseMipLevel makes the texture's level base + l the view's level l",
          "[shading][sampling][lod]") {
  // Expected values from the ramp's contents (texel x of texture level l holds x + 1000 l) and
  // the spec's view rule, not from the sampler: the view's level 0 is texture level 2 (16 texels
  // wide), its level 1 is texture level 3 (8 wide).
  Fixture fx;
  auto full = fx.ramp(64, 64, TextureFormat::R32Float, 7);
  TextureViewDescriptor vd;
  vd.baseMipLevel = 2;
  auto view = full->texture().createView(vd);
  REQUIRE(view->width(0) == 16);
  auto nearest = fx.sampler(AddressMode::ClampToEdge, FilterMode::Nearest);
  CHECK(sampleLevel(*view, *nearest, {5.5f / 16, 0.5f, 0}, 0.0f).x == 2005.0f);
  CHECK(sampleLevel(*view, *nearest, {3.5f / 8, 0.5f, 0}, 1.0f).x == 3003.0f);
  // The lane paths: implicit LOD 1 from derivatives of 2 texels per pixel of the view's level 0
  // (nearest mip: lod 1 picks level 1), and textureLoad of the view's level 1.
  float u[16], v[16], du[16], zero[16] = {}, out[4][16], xs[16], ys[16];
  for (int l = 0; l < 16; ++l)
    u[l] = (float(l % 8) + 0.5f) / 8, v[l] = 0.5f, du[l] = 2.0f / 16, xs[l] = float(l % 8),
    ys[l] = 1.0f;
  sampleGradLanes(*view, *nearest, 0, 16, u, v, du, zero, zero, du, 0.0f,
                  {out[0], out[1], out[2], out[3]});
  for (int l = 0; l < 16; ++l) CHECK(out[0][l] == float(3000 + l % 8));
  loadLanes(*view, 0, 1, 16, xs, ys, {out[0], out[1], out[2], out[3]});
  for (int l = 0; l < 16; ++l) CHECK(out[0][l] == float(3000 + l % 8));
}

TEST_CASE("textureLoad across lanes equals the scalar load in every lane, 0 out of bounds",
          "[shading][sampling]") {
  auto device = createDevice();
  const float coords[] = {-1.5f, -0.0f, 0.0f,   0.5f, 2.99f,    3.0f,     4.999f,
                          5.0f,  1e10f, -1e10f, NAN,  INFINITY, -INFINITY};
  constexpr int kCoords = int(sizeof coords / sizeof coords[0]);
  for (TextureFormat f :
       {TextureFormat::RGBA8Unorm, TextureFormat::RGBA8UnormSrgb, TextureFormat::R8Unorm,
        TextureFormat::RGBA16Float, TextureFormat::R32Float, TextureFormat::Depth32Float,
        TextureFormat::RGBA32Float}) {
    auto t = texture2d(*device, 5, 3, f);
    // Distinct, finite bytes in every texel (for half, the exponent bits are kept below 0x7c00).
    for (uint32_t y = 0; y < 3; ++y)
      for (uint32_t x = 0; x < 5; ++x) {
        std::byte* p = t->texel(0, 0, x, y);
        for (uint32_t b = 0; b < t->texelBytes(); ++b)
          p[b] = std::byte((x * 37 + y * 11 + b * 5 + 1) & 0x3f);
      }
    auto view = t->createView();
    for (int n : {16, 5, 1})
      for (int shift = 0; shift < kCoords; ++shift) {
        float xs[16], ys[16], out[4][16];
        for (int l = 0; l < 16; ++l)
          xs[l] = coords[(l + shift) % kCoords], ys[l] = coords[(l * 7 + shift) % kCoords];
        // Lane pairs inside the texture, so every batch also loads real texels.
        xs[0] = 4.5f, ys[0] = 2.25f, xs[3] = 1.0f, ys[3] = 0.0f;
        loadLanes(*view, 0, 0, n, xs, ys, {out[0], out[1], out[2], out[3]});
        for (int l = 0; l < n; ++l) {
          const bool in = xs[l] >= 0 && xs[l] < 5 && ys[l] >= 0 && ys[l] < 3;
          const vec4f e = in ? loadTexel(*view, int(xs[l]), int(ys[l]), 0, 0) : vec4f{0, 0, 0, 0};
          INFO("format " << int(f) << " n " << n << " lane " << l << " at " << xs[l] << ", "
                         << ys[l]);
          REQUIRE(sameBits(e, out, l));
        }
      }
  }
}

TEST_CASE(
    "sRGB and unorm8 texels of every byte value decode the same across 16 lanes as one at a time",
    "[shading][sampling]") {
  auto device = createDevice();
  for (TextureFormat f :
       {TextureFormat::RGBA8UnormSrgb, TextureFormat::RGBA8Unorm, TextureFormat::R8Unorm}) {
    auto t = texture2d(*device, 16, 16, f);
    // Texel k = x + 16 y holds bytes k, 255 - k, 7k mod 256 and 3k + 1 mod 256 (r8unorm: k):
    // every byte value appears in every channel.
    for (uint32_t k = 0; k < 256; ++k) {
      std::byte* p = t->texel(0, 0, k % 16, k / 16);
      p[0] = std::byte(k);
      if (f != TextureFormat::R8Unorm)
        p[1] = std::byte(255 - k), p[2] = std::byte((7 * k) & 255),
        p[3] = std::byte((3 * k + 1) & 255);
    }
    auto view = t->createView();
    SamplerDescriptor sd; // nearest
    auto s = device->createSampler(sd);
    for (uint32_t row = 0; row < 16; ++row) {
      float u[16], v[16], zero[16] = {}, out[4][16];
      for (int l = 0; l < 16; ++l)
        u[l] = (float(l) + 0.5f) / 16.0f, v[l] = (float(row) + 0.5f) / 16.0f;
      sampleGradLanes(*view, *s, 0, 16, u, v, zero, zero, zero, zero, 0.0f,
                      {out[0], out[1], out[2], out[3]});
      for (int l = 0; l < 16; ++l) {
        const vec4f e = decodeTexelInline(f, t->texel(0, 0, uint32_t(l), row));
        INFO("format " << int(f) << " texel " << l << ", " << row);
        REQUIRE(sameBits(e, out, l));
      }
    }
  }
}

TEST_CASE("every rgba16float bit pattern decodes the same across 16 lanes as one at a time",
          "[shading][sampling]") {
  // 128 x 128 texels of 4 halves hold all 65536 patterns (NaNs, infinities, subnormals included).
  auto device = createDevice();
  auto t = texture2d(*device, 128, 128, TextureFormat::RGBA16Float);
  for (uint32_t k = 0; k < 128 * 128; ++k)
    for (uint32_t c = 0; c < 4; ++c) {
      const uint16_t h = uint16_t(4 * k + c);
      std::memcpy(t->texel(0, 0, k % 128, k / 128) + 2 * c, &h, 2);
    }
  auto view = t->createView();
  SamplerDescriptor sd; // nearest
  auto s = device->createSampler(sd);
  uint32_t mismatches = 0;
  for (uint32_t row = 0; row < 128; ++row)
    for (uint32_t col = 0; col < 128; col += 16) {
      float u[16], v[16], zero[16] = {}, out[4][16];
      for (int l = 0; l < 16; ++l)
        u[l] = (float(col + l) + 0.5f) / 128.0f, v[l] = (float(row) + 0.5f) / 128.0f;
      sampleGradLanes(*view, *s, 0, 16, u, v, zero, zero, zero, zero, 0.0f,
                      {out[0], out[1], out[2], out[3]});
      for (int l = 0; l < 16; ++l) {
        mismatches += !sameBits(
            decodeTexelInline(TextureFormat::RGBA16Float, t->texel(0, 0, col + uint32_t(l), row)),
            out, l);
      }
    }
  REQUIRE(mismatches == 0);
}

TEST_CASE(
    "a 1x1 texture samples as its texel in every lane, and as the full filter where that differs",
    "[shading][sampling]") {
  auto device = createDevice();
  auto t = texture2d(*device, 1, 1, TextureFormat::RGBA32Float);
  auto view = t->createView();
  const float coords[] = {0.5f, -3.7f, 12.25f, 1e30f, -0.0f, NAN, INFINITY};
  constexpr int kCoords = int(sizeof coords / sizeof coords[0]);
  // Texels where t + (t - t) w = t holds, then ones where it does not (-0, Inf, NaN).
  const vec4f texels[] = {{0.25f, 1.0f, 0.0f, 0.5f},
                          {3.0e38f, 1e-40f, 7.0f, 1.0f},
                          {-0.0f, 1.0f, 1.0f, 1.0f},
                          {INFINITY, 0.0f, 0.0f, 1.0f},
                          {NAN, 0.0f, 0.0f, 1.0f}};
  for (const vec4f& texel : texels) {
    std::memcpy(t->texel(0, 0, 0, 0), &texel, sizeof texel);
    const bool identity = std::isfinite(texel.x) && !std::signbit(texel.x);
    for (FilterMode filter : {FilterMode::Nearest, FilterMode::Linear})
      for (uint16_t aniso : {uint16_t(1), uint16_t(4)}) {
        SamplerDescriptor sd;
        sd.addressModeU = AddressMode::Repeat, sd.addressModeV = AddressMode::ClampToEdge;
        sd.magFilter = sd.minFilter = filter;
        sd.mipmapFilter = MipmapFilterMode::Linear;
        sd.maxAnisotropy = aniso;
        if (aniso > 1)
          sd.magFilter = sd.minFilter =
              FilterMode::Linear; // the spec requires linear filters with anisotropy
        auto s = device->createSampler(sd);
        for (int shift = 0; shift < kCoords; ++shift) {
          // Footprints 20 times longer along x than along y: anisotropic samplers take 4 probes.
          float u[16], v[16], du[16], dv[16], du2[16], dv2[16], lod[16], grad[4][16], level[4][16];
          for (int l = 0; l < 16; ++l) {
            u[l] = coords[(l + shift) % kCoords], v[l] = coords[(l * 3 + shift) % kCoords];
            du[l] = float(l) * 0.3f, dv[l] = float(l % 5) * 0.1f, lod[l] = float(l) - 4.0f;
            du2[l] = -dv[l] * 0.05f, dv2[l] = du[l] * 0.05f;
          }
          u[0] = v[0] = 0.5f; // one lane always in the identity's range
          sampleGradLanes(*view, *s, 0, 16, u, v, du, dv, du2, dv2, 0.0f,
                          {grad[0], grad[1], grad[2], grad[3]});
          sampleLevelLanes(*view, *s, 0, 16, u, v, lod, {level[0], level[1], level[2], level[3]});
          for (int l = 0; l < 16; ++l) {
            INFO("texel " << texel.x << " filter " << int(filter) << " aniso " << aniso << " lane "
                          << l << " at " << u[l] << ", " << v[l]);
            REQUIRE(sameBits(
                sampleGradScalar(*view, *s, {u[l], v[l], 0}, {du[l], dv[l], du2[l], dv2[l]}, 0.0f),
                grad, l));
            REQUIRE(sameBits(sampleLevel(*view, *s, {u[l], v[l], 0}, lod[l]), level, l));
            if (identity &&
                aniso == 1) { // non-finite coordinates included: texel space maps them to 0
              REQUIRE(sameBits(texel, grad, l));
              REQUIRE(sameBits(texel, level, l));
            }
          }
        }
      }
  }
}

TEST_CASE("consecutive lane samples with equal derivatives still choose levels by their own "
          "sampler, size and bias",
          "[shading][sampling][lod]") {
  Fixture fx;
  // Level l of a ramp holds x + 1000 l, so a result shows the level it came from. The others
  // differ from a in one thing: level count, width, height (the larger side sets the LOD here).
  auto a = fx.ramp(64, 64, TextureFormat::R32Float, 7),
       fewer = fx.ramp(64, 64, TextureFormat::R32Float, 4);
  auto wide = fx.ramp(128, 64, TextureFormat::R32Float, 7),
       tall = fx.ramp(64, 128, TextureFormat::R32Float, 7);
  // Samplers that differ from trilinear in one thing each.
  SamplerDescriptor sd;
  sd.magFilter = sd.minFilter = FilterMode::Nearest, sd.mipmapFilter = MipmapFilterMode::Linear;
  auto trilinear = fx.device->createSampler(sd);
  SamplerDescriptor x = sd;
  x.lodMaxClamp = 1.0f;
  auto lodMax = fx.device->createSampler(x);
  x = sd, x.lodMinClamp = 2.5f;
  auto lodMin = fx.device->createSampler(x);
  x = sd, x.mipmapFilter = MipmapFilterMode::Nearest;
  auto mipNearest = fx.device->createSampler(x);
  x = sd, x.minFilter = FilterMode::Linear;
  auto minLinear = fx.device->createSampler(x);
  x = sd, x.magFilter = FilterMode::Linear;
  auto magLinear = fx.device->createSampler(x);
  float u[16], v[16], du[16], zero[16] = {};
  for (int l = 0; l < 16; ++l) {
    u[l] = v[l] = (float(l) + 0.3f) / 16.0f;
    du[l] = std::exp2(float(l % 8) - 2.7f) /
            64.0f; // LODs from -2.7 to 4.3: magnified and minified lanes
  }
  struct Call {
    const TextureView* view;
    const Sampler* sampler;
    float bias;
  };
  // Every call but the first repeats the previous one's derivatives and changes one input.
  std::vector<Call> calls = {{a.get(), trilinear.get(), 0.0f}};
  for (const Call& c : std::vector<Call>{{wide.get(), trilinear.get(), 0.0f},
                                         {tall.get(), trilinear.get(), 0.0f},
                                         {fewer.get(), trilinear.get(), 0.0f},
                                         {a.get(), lodMax.get(), 0.0f},
                                         {a.get(), lodMin.get(), 0.0f},
                                         {a.get(), mipNearest.get(), 0.0f},
                                         {a.get(), minLinear.get(), 0.0f},
                                         {a.get(), magLinear.get(), 0.0f},
                                         {a.get(), trilinear.get(), 1.5f}})
    calls.push_back(c), calls.push_back(calls.front());
  for (size_t i = 0; i < calls.size(); ++i) {
    const Call& c = calls[i];
    float out[4][16];
    sampleGradLanes(*c.view, *c.sampler, 0, 16, u, v, du, zero, zero, du, c.bias,
                    {out[0], out[1], out[2], out[3]});
    for (int l = 0; l < 16; ++l) {
      INFO("call " << i << " lane " << l);
      REQUIRE(sameBits(
          sampleGradScalar(*c.view, *c.sampler, {u[l], v[l], 0}, {du[l], 0, 0, du[l]}, c.bias), out,
          l));
    }
  }
}

TEST_CASE("bilinear rgba8 and rgba16float lanes equal the scalar filter at texel centres, one ulp "
          "off them, at edges and across address modes",
          "[shading][sampling]") {
  // The 16-lane bilinear filter of rgba8 and rgba16float texels splits each coordinate in float
  // arithmetic on x86-64-v4 CPUs (tapAxis16); the scalar filter (sampleGradScalar) works in
  // double, where u * size is exact. Texel centres one rounding off (as a full-screen pass's uvs
  // are) are the split's hard case: there floor(u size - 0.5) is the centre's index or one less.
  // The rgba16float texels are random finite halves (a NaN's payload through the lerps is not
  // what this compares). Both weight modes: 8 sub-texel bits (tapAxisQuantized16, in double)
  // and exact weights (tapAxis16, in float).
  uint32_t checked = 0, mismatches = 0;
  for (bool exact : {false, true}) {
    RasterOptions ro;
    ro.exactTexelWeights = exact;
    auto device = createDevice(ro);
    struct Size {
      uint32_t w, h;
    };
    const Size sizes[] = {{1920, 1080}, {64, 32}, {48, 20}};
    const AddressMode modes[][2] = {{AddressMode::ClampToEdge, AddressMode::ClampToEdge},
                                    {AddressMode::Repeat, AddressMode::Repeat},
                                    {AddressMode::MirrorRepeat, AddressMode::MirrorRepeat},
                                    {AddressMode::Repeat, AddressMode::MirrorRepeat},
                                    {AddressMode::ClampToEdge, AddressMode::Repeat}};
    uint32_t seed = 12345;
    const auto next = [&seed] { return seed = seed * 1664525u + 1013904223u; };
    for (TextureFormat f :
         {TextureFormat::RGBA8UnormSrgb, TextureFormat::RGBA8Unorm, TextureFormat::RGBA16Float})
      for (const Size& sz : sizes) {
        auto t = texture2d(*device, sz.w, sz.h, f);
        for (uint32_t y = 0; y < sz.h; ++y)
          for (uint32_t x = 0; x < sz.w; ++x)
            for (int c = 0; c < 4; ++c) {
              if (f != TextureFormat::RGBA16Float) {
                t->texel(0, 0, x, y)[c] = std::byte(next() >> 24);
                continue;
              }
              uint16_t h = uint16_t(next() >> 16);
              if ((h & 0x7c00u) == 0x7c00u) h = uint16_t(h & ~0x4000u); // exponent 31: make finite
              std::memcpy(t->texel(0, 0, x, y) + 2 * c, &h, 2);
            }
        auto view = t->createView();
        for (const auto& mode : modes) {
          SamplerDescriptor sd;
          sd.addressModeU = mode[0], sd.addressModeV = mode[1];
          sd.magFilter = sd.minFilter = FilterMode::Linear;
          auto s = device->createSampler(sd);
          // textureSampleLevel too, at LODs of either sign, huge and NaN (one level and one
          // filter: the choice is the same for all of them).
          const float lods[16] = {0.0f,  -1.0f,    2.5f, 1e9f,  -1e9f, NAN,   0.25f, 7.0f,
                                  -0.0f, INFINITY, 1.0f, -3.5f, 0.5f,  0.75f, 3.0f,  -INFINITY};
          const auto check = [&](const float* u, const float* v) {
            float zero[16] = {}, out[4][16], level[4][16];
            sampleGradLanes(*view, *s, 0, 16, u, v, zero, zero, zero, zero, 0.0f,
                            {out[0], out[1], out[2], out[3]});
            sampleLevelLanes(*view, *s, 0, 16, u, v, lods,
                             {level[0], level[1], level[2], level[3]});
            for (int l = 0; l < 16; ++l) {
              ++checked;
              const vec4f e = sampleGradScalar(*view, *s, {u[l], v[l], 0}, {0, 0, 0, 0}, 0.0f);
              if (!sameBits(e, out, l) ||
                  !sameBits(sampleLevel(*view, *s, {u[l], v[l], 0}, lods[l]), level, l)) {
                ++mismatches;
                UNSCOPED_INFO("format " << int(f) << " " << sz.w << "x" << sz.h << " lane " << l
                                        << " modes " << int(mode[0]) << int(mode[1]) << " exact "
                                        << exact << " at " << u[l] << ", " << v[l]);
              }
            }
          };
          // Rows of 16 texel centres (x + 0.5) / w: at the left and right edges, inside, and at the
          // top and bottom rows; then the same one ulp below and above, lane by lane. Also in the
          // lane order of four quads side by side (lane 4 q + 2 r + c at texel (2 q + c, r) from
          // the first), as a full-screen pass reads them, two rows of 8 (read as two runs on
          // x86-64-v4 where every weight is 0).
          const uint32_t xs[] = {0, 7, sz.w / 2 - 3, sz.w - 16}, ys[] = {0, 1, sz.h / 2, sz.h - 1};
          for (bool quads : {false, true})
            for (uint32_t x0 : xs)
              for (uint32_t y0 : ys)
                for (int offset : {0, 1, 2}) {
                  float u[16], v[16];
                  for (int l = 0; l < 16; ++l) {
                    const uint32_t dx = quads ? uint32_t(2 * (l / 4) + (l & 1)) : uint32_t(l);
                    const uint32_t dy = quads ? uint32_t((l >> 1) & 1) : 0u;
                    u[l] = (float(x0 + dx) + 0.5f) / float(sz.w);
                    v[l] = (float(y0 + dy) + 0.5f) / float(sz.h);
                    if (offset == 1) u[l] = std::nextafter(u[l], l % 2 ? 2.0f : -2.0f);
                    if (offset == 2) v[l] = std::nextafter(v[l], l % 3 ? -2.0f : 2.0f);
                  }
                  check(u, v);
                }
          // Arbitrary footprints in the texture ([0, 1): the register form on every mode) and past
          // it ([0, 3): wrapped by repeat and mirror, clamped lanes back to the lane loops),
          // quarter-texel offsets (magnification), and footprints over [-2, 3) with lanes the split
          // hands back to the double form: huge, non-finite, below the first centre (u size < 0.5,
          // negative u included).
          for (int batch = 0; batch < 32; ++batch) {
            const float span[] = {1.0f, 3.0f, 0.0f, 5.0f}, from[] = {0.0f, 0.0f, 0.0f, -2.0f};
            float u[16], v[16];
            for (int l = 0; l < 16; ++l) {
              u[l] = float(next() >> 8) / 16777216.0f * span[batch % 4] + from[batch % 4];
              v[l] = float(next() >> 8) / 16777216.0f * span[batch % 4] + from[batch % 4];
              if (batch % 4 == 2)
                u[l] = (float(l) + 3.25f) / float(sz.w),
                v[l] = (float(batch) + 0.75f) / float(sz.h);
            }
            if (batch % 4 == 3) {
              const float odd[] = {1e7f, -3e4f, NAN, INFINITY, -INFINITY, 0.1f / float(sz.w), 0.0f};
              u[batch % 16] = odd[batch % 7], v[(batch * 5) % 16] = odd[(batch + 3) % 7];
            }
            check(u, v);
          }
        }
      }
  }
  REQUIRE(mismatches == 0); // first: the lanes' UNSCOPED_INFO go with the next assertion
  REQUIRE(checked > 0);
}

TEST_CASE("a batch whose quads choose different mip levels samples each lane as the scalar filter "
          "does",
          "[shading][sampling][lod]") {
  // Trilinear rgba8 textures with random texels on every level. Each quad of a 16-lane batch gets
  // its own footprint, so the lanes' level pairs differ across the batch: two to seven levels in
  // all, where the SIMD path filters each level over the whole batch (at most six levels) or
  // runs of equal levels (more). Every lane must equal the scalar filter (sampleGradScalar),
  // which samples one lane at a time in double.
  auto device = createDevice();
  uint32_t seed = 777;
  const auto next = [&seed] { return seed = seed * 1664525u + 1013904223u; };
  uint32_t checked = 0, mismatches = 0;
  for (TextureFormat f : {TextureFormat::RGBA8UnormSrgb, TextureFormat::RGBA8Unorm}) {
    TextureDescriptor td;
    td.size = {64, 64, 1};
    td.format = f;
    td.mipLevelCount = 7;
    td.usage = TextureUsage::TextureBinding | TextureUsage::CopyDst;
    auto t = device->createTexture(td);
    for (uint32_t level = 0; level < td.mipLevelCount; ++level) {
      const uint32_t w = 64u >> level, h = 64u >> level;
      for (uint32_t y = 0; y < h; ++y)
        for (uint32_t x = 0; x < w; ++x)
          for (int c = 0; c < 4; ++c) t->texel(level, 0, x, y)[c] = std::byte(next() >> 24);
    }
    auto view = t->createView();
    for (AddressMode mode : {AddressMode::Repeat, AddressMode::ClampToEdge}) {
      SamplerDescriptor sd;
      sd.addressModeU = sd.addressModeV = mode;
      sd.magFilter = sd.minFilter = FilterMode::Linear;
      sd.mipmapFilter = MipmapFilterMode::Linear;
      auto s = device->createSampler(sd);
      // Each quad's LOD: a base LOD plus a per-quad step of `spread` levels (0.6 to 2.2 levels
      // between quads: two to seven levels per batch), from magnified (below 0) to the last level.
      // Then steps of 0.45 levels from lane to lane, every level of the chain in one batch (more
      // than six: the runs).
      for (float spread : {0.6f, 1.0f, 1.4f, 2.2f, 0.45f})
        for (int batch = 0; batch < 24; ++batch) {
          float u[16], v[16], du[16], zero[16] = {};
          const float base = float(batch % 6) - 1.5f;
          const bool perLane = spread < 0.5f;
          for (int l = 0; l < 16; ++l) {
            u[l] = float(next() >> 8) / 16777216.0f * 2.0f - 0.5f;
            v[l] = float(next() >> 8) / 16777216.0f * 2.0f - 0.5f;
            const float lod =
                perLane ? float(l) * spread - 0.5f : base + spread * float((l / 4 + batch) % 4);
            du[l] = std::exp2(lod) / 64.0f; // the x footprint, in texels of level 0
          }
          float out[4][16];
          sampleGradLanes(*view, *s, 0, 16, u, v, du, zero, zero, du, 0.0f,
                          {out[0], out[1], out[2], out[3]});
          for (int l = 0; l < 16; ++l) {
            ++checked;
            if (!sameBits(sampleGradScalar(*view, *s, {u[l], v[l], 0}, {du[l], 0, 0, du[l]}, 0.0f),
                          out, l)) {
              ++mismatches;
              UNSCOPED_INFO("format " << int(f) << " mode " << int(mode) << " spread " << spread
                                      << " batch " << batch << " lane " << l);
            }
          }
        }
    }
  }
  REQUIRE(mismatches == 0);
  REQUIRE(checked == 2 * 2 * 5 * 24 * 16);
}

TEST_CASE("calls of 1 to 64 lanes on a one-level view sample as one lane at a time",
          "[shading][sampling]") {
  // A one-level view's level choice ignores the LOD, so its lanes are filtered in whole runs of
  // 16 by one call, and the lanes past the last whole run one run at a time. Each lane must get
  // the scalar path's result bit for bit, at every call size, in each format the fast filters
  // take (rgba8 sRGB and unorm, rgba16float) and one they do not, with the samplers' rounded and
  // exact texel weights.
  for (bool exact : {false, true}) {
    RasterOptions options;
    options.exactTexelWeights = exact;
    Fixture fx(options);
    for (TextureFormat f : {TextureFormat::RGBA8UnormSrgb, TextureFormat::RGBA8Unorm,
                            TextureFormat::RGBA16Float, TextureFormat::RGBA32Float}) {
      // 40 x 24 (not powers of two: repeat wraps by the modulo there) and 32 x 16.
      for (uint32_t size : {0u, 1u}) {
        const uint32_t w = size ? 32 : 40, h = size ? 16 : 24;
        auto t = texture2d(*fx.device, w, h, f);
        uint32_t state = 12345u + w;
        const auto next = [&] { return state = state * 1664525u + 1013904223u; };
        const size_t bytes = t->texelBytes();
        for (uint32_t y = 0; y < h; ++y)
          for (uint32_t x = 0; x < w; ++x) {
            std::byte* p = t->texel(0, 0, x, y);
            for (size_t b = 0; b < bytes; ++b) p[b] = std::byte(next() >> 24);
            if (f == TextureFormat::RGBA16Float) // finite halves: no NaN or infinity
              for (int c = 0; c < 4; ++c) p[2 * c + 1] &= std::byte(0x7b);
            if (f == TextureFormat::RGBA32Float)
              for (int c = 0; c < 4; ++c) {
                const float value = float(next() >> 8) / 65536.0f - 128.0f;
                std::memcpy(p + 4 * c, &value, 4);
              }
          }
        auto view = t->createView();
        for (AddressMode mode :
             {AddressMode::ClampToEdge, AddressMode::Repeat, AddressMode::MirrorRepeat})
          for (FilterMode filter : {FilterMode::Nearest, FilterMode::Linear}) {
            auto s = fx.sampler(mode, filter);
            for (int pattern = 0; pattern < 3; ++pattern)
              for (int n : {64, 53, 32, 16, 7, 1}) {
                // Pattern 0: an 8x8 block at one texel per pixel, in the block invocation's lane
                // order (lane 16 r + 4 q + 2 y + x is pixel (2 q + x, 2 r + y)) at texel centres
                // as a full-screen pass computes them; 1: random coordinates in [-0.5, 1.5);
                // 2: pattern 0 with a lane in each run off by a quarter texel.
                float u[64], v[64], zero[64] = {}, out[4][64], lod[64], level[4][64];
                for (int l = 0; l < 64; ++l) {
                  const int px = 2 * ((l >> 2) & 3) + (l & 1) + 8,
                            py = 2 * (l >> 4) + ((l >> 1) & 1) + 4;
                  u[l] = (float(px) + 0.5f) / float(w), v[l] = (float(py) + 0.5f) / float(h);
                  if (pattern == 1)
                    u[l] = float(next() >> 8) / 16777216.0f * 2.0f - 0.5f,
                    v[l] = float(next() >> 8) / 16777216.0f * 2.0f - 0.5f;
                  if (pattern == 2 && l % 16 == 5) u[l] += 0.25f / float(w);
                  lod[l] = float(l % 5) - 1.0f; // ignored by a one-level view
                }
                sampleGradLanes(*view, *s, 0, n, u, v, zero, zero, zero, zero, 0.0f,
                                {out[0], out[1], out[2], out[3]});
                sampleLevelLanes(*view, *s, 0, n, u, v, lod,
                                 {level[0], level[1], level[2], level[3]});
                for (int l = 0; l < n; ++l) {
                  INFO("exact " << exact << " format " << int(f) << " " << w << "x" << h << " mode "
                                << int(mode) << " filter " << int(filter) << " pattern " << pattern
                                << " lanes " << n << " lane " << l);
                  const vec4f e = sampleGradScalar(*view, *s, {u[l], v[l], 0}, {}, 0.0f);
                  const float got[4] = {out[0][l], out[1][l], out[2][l], out[3][l]},
                              gotLevel[4] = {level[0][l], level[1][l], level[2][l], level[3][l]};
                  REQUIRE(std::memcmp(&e, got, sizeof got) == 0);
                  REQUIRE(std::memcmp(&e, gotLevel, sizeof gotLevel) == 0);
                }
              }
          }
      }
    }
  }
}
