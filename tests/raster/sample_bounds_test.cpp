// Setup's bounding box holds only pixels with a sample position inside the triangle's vertex
// extent: a triangle between sample positions is dropped before binning, and the pixels covered
// stay those an exact edge test finds (worked out here independently, with the top-left rule).
#include "support/render_helpers.hpp"

#include <catch2/catch.hpp>
#include <cstdint>
#include <random>

using namespace tessera;
using namespace tessera::test;

namespace {
constexpr int64_t kSub = 256; // 8 subpixel bits: vertices below lie on this grid exactly

// Clip coordinates of the framebuffer point (px, py) of a w x h target (Y-down to Y-up); exact
// for the power-of-two sizes and grid points used here.
ColorVertex at(double px, double py, uint32_t w, uint32_t h, float r = 1) {
  return {float(px / w * 2 - 1), float(1 - py / h * 2), 0.5f, 1, r, r, r, r};
}
RenderPipelineDescriptor counting(Harness& h, uint32_t samples = 1) {
  auto pd = h.colorPipeline(TextureFormat::RGBA16Float);
  pd.primitive.cullMode = CullMode::None;
  pd.multisample.count = samples;
  BlendState b;
  b.color = {BlendOperation::Add, BlendFactor::One, BlendFactor::One};
  b.alpha = b.color;
  pd.fragment->targets[0].blend = b;
  return pd;
}

// Whether the sample at fixed point (sx, sy) is inside the triangle (fixed-point vertices x, y):
// inside every edge, or on an edge whose interior side is to its right (a left edge) or, for a
// horizontal edge, below it (a top edge; the framebuffer is Y-down).
bool covers(const int64_t x[3], const int64_t y[3], int64_t sx, int64_t sy) {
  const int64_t area = (x[1] - x[0]) * (y[2] - y[0]) - (y[1] - y[0]) * (x[2] - x[0]);
  const int64_t s = area > 0 ? 1 : -1;
  for (int i = 0; i < 3; ++i) {
    const int a = i, b = (i + 1) % 3;
    const int64_t e = s * ((x[b] - x[a]) * (sy - y[a]) - (y[b] - y[a]) * (sx - x[a]));
    const int64_t gx = -s * (y[b] - y[a]), gy = s * (x[b] - x[a]); // towards the interior
    if (e < 0 || (e == 0 && !(gx > 0 || (gx == 0 && gy > 0)))) return false;
  }
  return true;
}
} // namespace

TEST_CASE("a triangle between pixel centres is dropped at setup; with 4x MSAA its sample is kept",
          "[raster][setup]") {
  constexpr uint32_t W = 16, H = 16;
  // Inside pixel (5, 6), around the third standard sample position (0.125, 0.625) and clear of
  // the centre (5.5, 6.5) and of the other three positions (x + y <= 11.8 inside).
  const std::vector<ColorVertex> tri = {at(5.05, 6.55, W, H), at(5.25, 6.55, W, H),
                                        at(5.05, 6.75, W, H)};
  for (bool simd : {true, false}) {
    INFO("simd " << simd);
    {
      Harness h(1, simd);
      auto color = h.target(W, H, TextureFormat::RGBA16Float);
      h.draw(color, counting(h), h.vertices(tri), 3);
      const RasterStats& st = rasterizerOf(*h.device)->stats();
      CHECK(st.trianglesCulled == 1u);
      CHECK(st.triangles == 0u);
      CHECK(st.fragments.quads == 0u);
      CHECK(h.read(color).pixel(5, 6)[0] == 0.0f);
    }
    {
      Harness h(1, simd);
      auto ms = h.target(W, H, TextureFormat::RGBA16Float, 4);
      auto resolve = h.target(W, H, TextureFormat::RGBA16Float);
      h.drawResolved(ms, resolve, counting(h, 4), h.vertices(tri), 3);
      const RasterStats& st = rasterizerOf(*h.device)->stats();
      CHECK(st.trianglesCulled == 0u);
      CHECK(st.triangles == 1u);
      // One sample of four covered: the resolve averages it to 1/4 (exact in half floats).
      const Image img = h.read(resolve);
      CHECK(img.pixel(5, 6)[0] == 0.25f);
      CHECK(img.pixel(4, 6)[0] == 0.0f);
      CHECK(img.pixel(6, 6)[0] == 0.0f);
    }
  }
}

TEST_CASE("small random triangles cover exactly the pixel centres an exact edge test finds",
          "[raster][setup]") {
  constexpr uint32_t W = 64, H = 64;
  constexpr int kTriangles = 1500;
  std::mt19937 rng(20261222);
  // Vertices on the 1/256 grid: a first one inside [2, 62), the others up to 2.5 pixels away.
  std::uniform_int_distribution<int64_t> first(2 * kSub, 62 * kSub), offset(-640, 640);
  std::vector<ColorVertex> v;
  std::vector<int> expected(W * H, 0);
  uint64_t emptyBoxes = 0, coverNothing = 0;
  while (v.size() < 3 * size_t(kTriangles)) {
    int64_t x[3], y[3];
    x[0] = first(rng), y[0] = first(rng);
    for (int k = 1; k < 3; ++k) x[k] = x[0] + offset(rng), y[k] = y[0] + offset(rng);
    if ((x[1] - x[0]) * (y[2] - y[0]) - (y[1] - y[0]) * (x[2] - x[0]) == 0) continue;
    int covered = 0;
    for (uint32_t py = 0; py < H; ++py)
      for (uint32_t px = 0; px < W; ++px)
        if (covers(x, y, int64_t(px) * kSub + kSub / 2, int64_t(py) * kSub + kSub / 2))
          ++expected[py * W + px], ++covered;
    // No pixel centre inside the vertices' extent on some axis: setup's box is empty.
    bool centreX = false, centreY = false;
    for (uint32_t p = 0; p < W; ++p) {
      const int64_t c = int64_t(p) * kSub + kSub / 2;
      centreX |= c >= std::min({x[0], x[1], x[2]}) && c <= std::max({x[0], x[1], x[2]});
      centreY |= c >= std::min({y[0], y[1], y[2]}) && c <= std::max({y[0], y[1], y[2]});
    }
    emptyBoxes += !(centreX && centreY);
    coverNothing += covered == 0;
    for (int k = 0; k < 3; ++k) v.push_back(at(double(x[k]) / kSub, double(y[k]) / kSub, W, H));
  }
  // Both kinds occur: triangles with an empty box, and others that cover nothing all the same.
  REQUIRE(emptyBoxes > 50u);
  REQUIRE(coverNothing > emptyBoxes);
  for (bool simd : {true, false})
    for (uint32_t threads : {1u, 2u}) {
      INFO("simd " << simd << ", threads " << threads);
      Harness h(threads, simd);
      auto color = h.target(W, H, TextureFormat::RGBA16Float);
      h.draw(color, counting(h), h.vertices(v), uint32_t(v.size()));
      CHECK(rasterizerOf(*h.device)->stats().trianglesCulled == emptyBoxes);
      const Image img = h.read(color);
      int mismatches = 0;
      for (uint32_t py = 0; py < H; ++py)
        for (uint32_t px = 0; px < W; ++px)
          mismatches += img.pixel(px, py)[0] != float(expected[py * W + px]);
      CHECK(mismatches == 0);
    }
}
