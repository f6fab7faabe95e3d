// The fragment work counts behind `tessera render --stats` (RasterStats::fragments): batches,
// quads, covered lanes and written samples, against counts worked out from the geometry.
#include "support/render_helpers.hpp"

#include <catch2/catch.hpp>

using namespace tessera;
using namespace tessera::test;

namespace {
// One triangle over the whole target (clip (-1,-1), (3,-1), (-1,3)), flat colour, at depth z.
std::vector<ColorVertex> coveringTriangle(float z) {
  return {{-1, -1, z, 1, 1, 0, 0, 1}, {3, -1, z, 1, 1, 0, 0, 1}, {-1, 3, z, 1, 1, 0, 0, 1}};
}
// Clip coordinates of the framebuffer point (px, py) of a w x h target (Y-down to Y-up).
ColorVertex at(float px, float py, uint32_t w, uint32_t h) {
  return {px / float(w) * 2 - 1, 1 - py / float(h) * 2, 0.5f, 1, 0, 1, 0, 1};
}
FragmentWork workOf(Harness& h) { return rasterizerOf(*h.device)->stats().fragments; }
} // namespace

TEST_CASE("fragment work counts: a covering triangle shades every quad of the target once",
          "[raster][stats]") {
  for (bool simd : {true, false}) {
    INFO("simd " << simd);
    // 61 x 37: the last quad column and row hang past the target, so their outer lanes are
    // helpers. 31 x 19 quads; 61 * 37 covered pixels.
    constexpr uint32_t W = 61, H = 37;
    Harness h(2, simd);
    auto color = h.target(W, H);
    h.draw(color, h.colorPipeline(TextureFormat::RGBA8Unorm), h.vertices(coveringTriangle(0.5f)),
           3);
    const FragmentWork w = workOf(h);
    CHECK(w.quads == 31u * 19u);
    CHECK(w.coveredLanes == W * H);
    CHECK(w.samplesWritten == W * H);
    CHECK(w.helperShare() == Approx(double(4 * 31 * 19 - W * H) / double(4 * 31 * 19)));
    // The reference path shades one quad per batch; the SIMD path up to four.
    if (simd)
      CHECK(w.batches >= (w.quads + 3) / 4);
    else
      CHECK(w.batches == w.quads);
  }
}

TEST_CASE("fragment work counts: a one-pixel triangle is one quad with three helper lanes",
          "[raster][stats]") {
  constexpr uint32_t W = 16, H = 16;
  Harness h(1, true);
  auto color = h.target(W, H);
  // Around pixel (5, 6)'s centre (5.5, 6.5), inside the pixel: no other centre is covered.
  const std::vector<ColorVertex> tri = {at(5.2f, 6.2f, W, H), at(5.8f, 6.2f, W, H),
                                        at(5.5f, 6.8f, W, H)};
  auto pd = h.colorPipeline(TextureFormat::RGBA8Unorm);
  pd.primitive.cullMode = CullMode::None;
  h.draw(color, pd, h.vertices(tri), 3);
  const FragmentWork w = workOf(h);
  CHECK(w.batches == 1u);
  CHECK(w.quads == 1u);
  CHECK(w.coveredLanes == 1u);
  CHECK(w.samplesWritten == 1u);
  CHECK(w.helperShare() == 0.75);
  // And the pixel is the one written.
  const Image img = h.read(color);
  CHECK(img.pixel(5, 6)[1] == 1.0f);
  CHECK(img.pixel(4, 6)[1] == 0.0f);
}

TEST_CASE("fragment work counts: fragments that fail the depth test are not written",
          "[raster][stats]") {
  constexpr uint32_t W = 32, H = 32;
  for (CompareFunction cmp : {CompareFunction::Less, CompareFunction::LessEqual}) {
    Harness h(2, true);
    auto color = h.target(W, H);
    TextureDescriptor dd;
    dd.size = {W, H, 1};
    dd.format = TextureFormat::Depth32Float;
    dd.usage = TextureUsage::RenderAttachment;
    auto depth = h.device->createTexture(dd);
    auto pd = h.colorPipeline(TextureFormat::RGBA8Unorm);
    pd.depthStencil = DepthStencilState{TextureFormat::Depth32Float, true, cmp};
    // Two covering triangles at one depth in one pass: the second passes only LessEqual.
    std::vector<ColorVertex> two = coveringTriangle(0.5f);
    for (const ColorVertex& v : coveringTriangle(0.5f)) two.push_back(v);
    h.draw(color, pd, h.vertices(two), 6, {0, 0, 0, 0}, depth, 1.0f);
    const FragmentWork w = workOf(h);
    const uint64_t draws = cmp == CompareFunction::Less ? 1 : 2;
    CHECK(w.samplesWritten == draws * W * H);
    CHECK(w.coveredLanes == draws * W * H);
  }
}

TEST_CASE("stage timing splits the tiles' time and changes no pixel", "[raster][stats]") {
  constexpr uint32_t W = 64, H = 64;
  std::vector<uint8_t> images[2];
  for (bool timing : {false, true}) {
    Harness h(2, true);
    rasterizerOf(*h.device)->setStageTiming(timing);
    auto color = h.target(W, H);
    h.draw(color, h.colorPipeline(TextureFormat::RGBA8Unorm), h.vertices(coveringTriangle(0.5f)),
           3);
    images[timing] = h.readBytes(color);
    const RasterStats& st = rasterizerOf(*h.device)->stats();
    if (!timing) {
      CHECK(st.coverageMs == 0.0);
      CHECK(st.shadeMs == 0.0);
      CHECK(st.mergeMs == 0.0);
      continue;
    }
    // The three shares add up to the tiles' wall time (up to rounding) and none is negative
    // (the timestamp reads taken out of the timed intervals can leave a cheap shader at 0); the
    // merge holds the tiles' clear load op, so it is never 0.
    CHECK(st.coverageMs >= 0.0);
    CHECK(st.shadeMs >= 0.0);
    CHECK(st.mergeMs > 0.0);
    CHECK(st.coverageMs + st.shadeMs + st.mergeMs == Approx(st.rasterMs).epsilon(1e-9));
  }
  CHECK(images[0] == images[1]);
}
