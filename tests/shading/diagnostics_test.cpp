// The guide's soft mistakes, which WebGPU allows, each warned once with the resource and the fix.
#include "support/render_helpers.hpp"

#include <catch2/catch.hpp>

using namespace tessera;
using namespace tessera::test;

TEST_CASE("geometry in -1 <= z/w < 0 (a WebGL projection) warns about [0,1] clip-space Z",
          "[shading][diagnostics]") {
  Harness h;
  std::vector<Warning> w;
  h.device->errors().setWarningCallback([&](const Warning& x) { w.push_back(x); });
  auto t = h.target(8, 8);
  auto pd = h.colorPipeline(TextureFormat::RGBA8Unorm);
  pd.label = "webgl camera";
  // A quad at z/w = -0.5: visible under WebGL's [-1, 1] depth, clipped by WebGPU.
  h.draw(t, pd, h.vertices(quad(-1, -1, 1, 1, -0.5f, 1, 1, 1, 1)), 6);
  h.draw(t, pd, h.vertices(quad(-1, -1, 1, 1, -0.5f, 1, 1, 1, 1)), 6);
  REQUIRE(w.size() == 1);
  REQUIRE(w[0].code == "near-plane-minus-one");
  REQUIRE_THAT(w[0].message, Catch::Matchers::Contains("'webgl camera'") &&
                                 Catch::Matchers::Contains("perspectiveZO"));
  // Geometry correctly in front of the near plane does not warn.
  Harness h2;
  std::vector<Warning> w2;
  h2.device->errors().setWarningCallback([&](const Warning& x) { w2.push_back(x); });
  h2.draw(h2.target(8, 8), h2.colorPipeline(TextureFormat::RGBA8Unorm),
          h2.vertices(quad(-1, -1, 1, 1, 0.5f, 1, 1, 1, 1)), 6);
  REQUIRE(w2.empty());
}
