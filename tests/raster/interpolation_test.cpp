// Inter-stage interpolation against the analytic values: perspective-correct (the default),
// linear (noperspective) and flat (the first vertex of the primitive).
#include "support/render_helpers.hpp"

#include <catch2/catch.hpp>
#include <cmath>

using namespace tessera;
using namespace tessera::test;

namespace {
struct Expected {
  double persp, linear;
  bool inside;
};
// Independent evaluation in double: screen-space barycentrics at the pixel centre, then the
// perspective-correct weights l_i / w_i normalised.
Expected analytic(const std::vector<ColorVertex>& v, uint32_t W, uint32_t H, double px, double py) {
  double sx[3], sy[3];
  for (int i = 0; i < 3; ++i) {
    // Vertices snap to the 8-bit subpixel grid before rasterization (RasterOptions), so the
    // reference uses snapped positions too; everything after that is exact double arithmetic.
    sx[i] = std::round((v[i].x / v[i].w + 1) * 0.5 * W * 256.0) / 256.0;
    sy[i] = std::round((1 - v[i].y / v[i].w) * 0.5 * H * 256.0) / 256.0;
  }
  auto edge = [&](int a, int b) {
    return (sx[b] - sx[a]) * (py - sy[a]) - (sy[b] - sy[a]) * (px - sx[a]);
  };
  double area = (sx[1] - sx[0]) * (sy[2] - sy[0]) - (sy[1] - sy[0]) * (sx[2] - sx[0]);
  double l0 = edge(1, 2) / area, l1 = edge(2, 0) / area, l2 = edge(0, 1) / area;
  double q0 = l0 / v[0].w, q1 = l1 / v[1].w, q2 = l2 / v[2].w;
  Expected e;
  e.persp = (q0 * v[0].r + q1 * v[1].r + q2 * v[2].r) / (q0 + q1 + q2);
  e.linear = l0 * v[0].r + l1 * v[1].r + l2 * v[2].r;
  double m = 1e-3; // stay away from edges, where coverage ties are the fill rule's business
  e.inside = l0 > m && l1 > m && l2 > m;
  return e;
}
} // namespace

TEST_CASE("interpolation is perspective-correct, linear or flat as declared",
          "[raster][interpolation]") {
  const uint32_t W = 48, H = 40;
  // Very different w per vertex so perspective correction matters.
  std::vector<ColorVertex> v = {{-0.9f, -0.8f, 0.1f, 1.0f, 0.0f, 0, 0, 1},
                                {3.6f, -2.4f, 1.0f, 4.0f, 1.0f, 0, 0, 1},
                                {-0.5f, 1.6f, 0.5f, 2.0f, 0.5f, 0, 0, 1}};
  Harness h;
  auto t = h.target(W, H, TextureFormat::RGBA32Float);
  auto run = [&](const char* vs, const char* fs) {
    h.draw(t, h.colorPipeline(TextureFormat::RGBA32Float, vs, fs), h.vertices(v), 3, {-1, 0, 0, 0});
    return h.read(t);
  };
  Image persp = run("vs_color", "fs_color");
  Image lin = run("vs_color_linear", "fs_color_linear");
  Image flat = run("vs_color_flat", "fs_color_flat");
  int checked = 0;
  for (uint32_t y = 0; y < H; ++y)
    for (uint32_t x = 0; x < W; ++x) {
      Expected e = analytic(v, W, H, x + 0.5, y + 0.5);
      if (!e.inside) continue;
      ++checked;
      INFO("pixel " << x << "," << y);
      // Float evaluation of the same formulas: a few ulps of the [0,1] range.
      REQUIRE(persp.pixel(x, y)[0] == Approx(e.persp).margin(2e-6));
      REQUIRE(lin.pixel(x, y)[0] == Approx(e.linear).margin(2e-6));
      REQUIRE(flat.pixel(x, y)[0] == v[0].r);
    }
  REQUIRE(checked > 300);
}
