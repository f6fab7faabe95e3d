// Tone map and grade read their same-size input with textureLoad at each fragment's pixel: every
// output pixel is the curve of its own input texel. Odd sizes put quads across the right and
// bottom edges; every texel differs, so reading a neighbour or a flipped row shows. The expected
// values come from the scalar curves (acesFit, gradeColor) on the input values, not from a pass.
#include "core/half.hpp"
#include "passes/post_passes.hpp"
#include "raster/rasterizer.hpp"
#include "shading/shaders/effects.hpp"

#include <catch2/catch.hpp>
#include <vector>

using namespace tessera;

namespace {
constexpr uint32_t kW = 7, kH = 5;

// Texel (x, y) channel c of a kW-wide input: distinct multiples of 1/32 in [0, 4.5), exact in
// half precision (wider inputs repeat them every 144 texels).
float inputValue(uint32_t x, uint32_t y, int c, uint32_t w = kW) {
  return float((x + w * y) % 144) / 32.0f + float(c) * 0.375f + (c == 3 ? 0.0f : 0.0625f);
}

// Runs the post chain `s` asks for on the input above, of size kW x kH, and returns the
// output, in `format`, decoded to floats; work: the passes' fragment work; blocks:
// RasterOptions::blockShading.
std::vector<float> runChain(FrameSettings s, uint32_t kW = ::kW, uint32_t kH = ::kH,
                            TextureFormat format = TextureFormat::RGBA32Float,
                            FragmentWork* work = nullptr, bool blocks = true) {
  auto device = createDevice();
  rasterizerOf(*device)->options().blockShading = blocks;
  std::vector<uint16_t> halves;
  for (uint32_t y = 0; y < kH; ++y)
    for (uint32_t x = 0; x < kW; ++x)
      for (int c = 0; c < 4; ++c) halves.push_back(floatToHalf(inputValue(x, y, c, kW)));
  TextureDescriptor td;
  td.label = "hdr input";
  td.size = {kW, kH, 1};
  td.format = TextureFormat::RGBA16Float;
  td.usage = TextureUsage::TextureBinding | TextureUsage::CopyDst;
  auto input = device->createTexture(td);
  device->queue().writeTexture({input, 0}, halves.data(), halves.size() * 2, {0, kW * 8, kH},
                               {kW, kH, 1});
  s.width = kW, s.height = kH, s.outputFormat = format;
  FrameGraph g;
  const ResourceId hdr = g.importTexture("hdr", input);
  const ResourceId out = g.createTexture("out", {kW, kH, format});
  g.markOutput(out);
  PostPasses post(*device);
  post.addChain(g, s, hdr, out);
  g.compile();
  g.execute(*device);
  std::vector<float> result(kW * kH * 4);
  for (uint32_t y = 0; y < kH; ++y)
    for (uint32_t x = 0; x < kW; ++x)
      decodeTexel(format, g.texture(out)->texel(0, 0, x, y), &result[(y * kW + x) * 4]);
  if (work) *work = rasterizerOf(*device)->stats().fragments;
  return result;
}
} // namespace

TEST_CASE("tone map reads each pixel's own input texel", "[passes][post]") {
  FrameSettings s;
  s.effects.tonemap = true;
  s.exposure = 1.5f;
  s.toneMap = shaders::ToneMapOperator::AcesFit;
  const std::vector<float> got = runChain(s);
  for (uint32_t y = 0; y < kH; ++y)
    for (uint32_t x = 0; x < kW; ++x) {
      INFO("pixel " << x << "," << y);
      const float* p = &got[(y * kW + x) * 4];
      // The lane shader runs acesFit's operations in the same order (no contraction): equal bits.
      for (int c = 0; c < 3; ++c) REQUIRE(p[c] == shaders::acesFit(inputValue(x, y, c) * 1.5f));
      REQUIRE(p[3] == 1.0f);
    }
}

TEST_CASE("tone map's block invocations give each pixel the curve of its own texel",
          "[passes][post]") {
  // 37x21 into rgba16float: 4x2 whole 8x8 blocks, shaded as 64-lane invocations
  // (EntryPoint::fragmentBlock), and partial ones at the edges, shaded as batches of 16.
  FrameSettings s;
  s.effects.tonemap = true;
  s.exposure = 1.5f;
  s.toneMap = shaders::ToneMapOperator::AcesFit;
  constexpr uint32_t w = 37, h = 21;
  FragmentWork work;
  const std::vector<float> got = runChain(s, w, h, TextureFormat::RGBA16Float, &work);
  CHECK(work.blocks == 8u);
  for (uint32_t y = 0; y < h; ++y)
    for (uint32_t x = 0; x < w; ++x) {
      INFO("pixel " << x << "," << y);
      const float* p = &got[(y * w + x) * 4];
      for (int c = 0; c < 3; ++c)
        REQUIRE(p[c] == halfToFloat(floatToHalf(shaders::acesFit(inputValue(x, y, c, w) * 1.5f))));
      REQUIRE(p[3] == 1.0f);
    }
}

TEST_CASE("the post chain's block invocations give the frame its batches give", "[passes][post]") {
  // Bloom (its levels down and up, and the composite), tone map and grade have block forms
  // (EntryPoint::fragmentBlock); 70x45 has whole 8x8 blocks at the top levels and none below.
  FrameSettings s;
  s.effects.bloom = s.effects.tonemap = s.effects.grade = true;
  s.bloom.threshold = 0.5f;
  s.grade.contrast = 1.2f, s.grade.saturation = 0.7f;
  FragmentWork blockWork, batchWork;
  const auto blocks = runChain(s, 70, 45, TextureFormat::RGBA16Float, &blockWork, true);
  const auto batches = runChain(s, 70, 45, TextureFormat::RGBA16Float, &batchWork, false);
  CHECK(blockWork.blocks > 0u);
  CHECK(batchWork.blocks == 0u);
  CHECK(blockWork.batches == batchWork.batches);
  REQUIRE(blocks == batches);
}

TEST_CASE("grade reads each pixel's own input texel", "[passes][post]") {
  FrameSettings s;
  s.effects.grade = true;
  s.grade.contrast = 1.1f, s.grade.saturation = 0.8f;
  for (int c = 0; c < 3; ++c)
    s.grade.lift[c] = 0.02f, s.grade.gamma[c] = 1.2f + 0.1f * float(c), s.grade.gain[c] = 0.9f;
  shaders::GradeUniforms u{};
  for (int c = 0; c < 3; ++c)
    u.lift[c] = s.grade.lift[c], u.gamma[c] = s.grade.gamma[c], u.gain[c] = s.grade.gain[c];
  u.contrast = s.grade.contrast, u.saturation = s.grade.saturation;
  const std::vector<float> got = runChain(s);
  for (uint32_t y = 0; y < kH; ++y)
    for (uint32_t x = 0; x < kW; ++x) {
      INFO("pixel " << x << "," << y);
      const float* p = &got[(y * kW + x) * 4];
      float want[3] = {inputValue(x, y, 0), inputValue(x, y, 1), inputValue(x, y, 2)};
      shaders::gradeColor(u, want); // one template with the lane shader: equal bits
      for (int c = 0; c < 3; ++c) REQUIRE(p[c] == want[c]);
      REQUIRE(p[3] == inputValue(x, y, 3)); // alpha passes through
    }
}
