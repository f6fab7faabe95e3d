// MSAA 4x: coverage at WebGPU's standard sample positions (0.375,0.125) (0.875,0.375)
// (0.125,0.625) (0.625,0.875), per-sample depth, and the resolve.
#include "support/render_helpers.hpp"

#include <catch2/catch.hpp>

using namespace tessera;
using namespace tessera::test;

namespace {
const double kPos[4][2] = {{0.375, 0.125}, {0.875, 0.375}, {0.125, 0.625}, {0.625, 0.875}};

// Renders white left of framebuffer x = edge (vertical edge) or above y = edge (horizontal) into a 4x-multisampled target and
// returns the resolved value of pixel 1 (which spans x in [1, 2)).
float resolvedLeftOf(double edge, bool horizontal) {
  Harness h;
  auto ms = h.target(4, 4, TextureFormat::RGBA8Unorm, 4);
  auto resolve = h.target(4, 4, TextureFormat::RGBA8Unorm);
  auto pd = h.colorPipeline(TextureFormat::RGBA8Unorm);
  pd.multisample.count = 4;
  float e = float(edge / 4.0 * 2.0 - 1.0);
  auto q = horizontal ? quad(-1, -e, 1, 1, 0.5f, 1, 1, 1, 1) : quad(-1, -1, e, 1, 0.5f, 1, 1, 1, 1);
  h.drawResolved(ms, resolve, pd, h.vertices(q), 6);
  return h.read(resolve).pixel(1, 1)[0];
}
} // namespace

TEST_CASE("4x MSAA covers exactly the standard sample positions", "[raster][msaa]") {
  for (double frac : {0.1, 0.2, 0.3, 0.5, 0.7, 0.8, 0.95}) {
    for (bool horizontal : {false, true}) {
      // Expected: samples of pixel (1,1) on the covered side of the edge at 1 + frac.
      int n = 0;
      for (auto& p : kPos)
        n += horizontal ? (p[1] < frac) : (p[0] < frac); // covered side: above / left
      INFO("edge at " << frac << (horizontal ? " (horizontal)" : " (vertical)"));
      float expected = std::floor(n / 4.0 * 255.0 + 0.5) / 255.0f;
      REQUIRE(resolvedLeftOf(1.0 + frac, horizontal) == Approx(expected).margin(1e-6));
    }
  }
}
