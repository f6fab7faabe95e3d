// The SIMD path shades an 8x8 block that lies wholly inside a triangle (with no early depth
// test) as four batches of four quads in a row, whose barycentrics come from quad 0's edge
// values plus precomputed per-lane steps; every other quad goes through the per-lane products.
// Large perspective triangles, whose blocks are mostly whole but whose edges cut others, must
// give the scalar reference path's frame bit for bit (rgba32float: the interpolated values
// themselves, not their rounding to a narrower format).
#include "support/render_helpers.hpp"

#include <catch2/catch.hpp>

using namespace tessera;
using namespace tessera::test;

namespace {
// Odd sizes: whole blocks in the middle of tiles, partial blocks, quads and tiles at the edges.
constexpr uint32_t kW = 203, kH = 141;

// Large triangles over and beyond the viewport (clipped), each vertex with its own w (0.4 to
// 3: perspective weights that differ across the triangle) and its own colour.
std::vector<ColorVertex> largeTriangles() {
  uint32_t state = 1789;
  auto unit = [&] { return float((state = state * 1664525u + 1013904223u) >> 8) / 16777216.0f; };
  std::vector<ColorVertex> v;
  for (int i = 0; i < 12 * 3; ++i) {
    const float w = 0.4f + 2.6f * unit();
    const float x = -1.4f + 2.8f * unit(), y = -1.4f + 2.8f * unit();
    v.push_back({x * w, y * w, 0.5f * w, w, unit(), unit(), unit(), unit()});
  }
  return v;
}

std::vector<uint8_t> render(const std::string& vs, const std::string& fs, bool simd,
                            uint32_t threads) {
  Harness h(threads, simd);
  auto color = h.target(kW, kH, TextureFormat::RGBA32Float);
  auto pd = h.colorPipeline(TextureFormat::RGBA32Float, vs, fs);
  pd.primitive.cullMode = CullMode::None; // both windings of the random triangles
  const auto vertices = largeTriangles();
  h.draw(color, pd, h.vertices(vertices), uint32_t(vertices.size()), {0.1, 0.2, 0.3, 1.0});
  return h.readBytes(color);
}
} // namespace

TEST_CASE("whole blocks of large triangles give the reference path's frame bit for bit",
          "[raster][simd][batching]") {
  // Perspective-correct, linear and flat inputs (fs_color_flat: the provoking vertex's value).
  const std::pair<const char*, const char*> stages[] = {{"vs_color", "fs_color"},
                                                        {"vs_color_linear", "fs_color_linear"},
                                                        {"vs_color_flat", "fs_color_flat"}};
  for (const auto& [vs, fs] : stages) {
    INFO(vs << " / " << fs);
    const auto reference = render(vs, fs, false, 1);
    REQUIRE(render(vs, fs, true, 1) == reference);
    REQUIRE(render(vs, fs, true, 2) == reference);
  }
}
