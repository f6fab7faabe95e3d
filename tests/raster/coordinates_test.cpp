// Coordinate conventions: Y-down framebuffer, [0,1] clip Z (and unclippedDepth), the viewport
// transform, scissor, and front-face determination through the Y flip.
#include "support/render_helpers.hpp"

#include <catch2/catch.hpp>

using namespace tessera;
using namespace tessera::test;

namespace {
int covered(const Image& img, uint32_t x0, uint32_t y0, uint32_t x1, uint32_t y1) {
  int n = 0;
  for (uint32_t y = y0; y < y1; ++y)
    for (uint32_t x = x0; x < x1; ++x) n += img.pixel(x, y)[3] > 0.5f;
  return n;
}
std::shared_ptr<Texture> depthTarget(Harness& h, uint32_t w, uint32_t hgt,
                                     TextureFormat f = TextureFormat::Depth32Float) {
  TextureDescriptor d;
  d.size = {w, hgt, 1};
  d.format = f;
  d.usage = TextureUsage::RenderAttachment | TextureUsage::CopySrc;
  return h.device->createTexture(d);
}
} // namespace

TEST_CASE("clip space is Y-up and the framebuffer Y-down", "[raster][coordinates]") {
  Harness h;
  auto t = h.target(16, 16);
  // A quad in the upper half of clip space (y in [0, 1]) must land in rows 0..7.
  h.draw(t, h.colorPipeline(TextureFormat::RGBA8Unorm),
         h.vertices(quad(-1, 0, 1, 1, 0.5f, 1, 1, 1, 1)), 6);
  Image img = h.read(t);
  REQUIRE(covered(img, 0, 0, 16, 8) == 16 * 8);
  REQUIRE(covered(img, 0, 8, 16, 16) == 0);
}

TEST_CASE("the viewport maps NDC per the spec's formula and the scissor clips",
          "[raster][coordinates]") {
  Harness h;
  auto t = h.target(32, 32);
  auto pd = h.colorPipeline(TextureFormat::RGBA8Unorm);
  // fb.x = vp.x + 0.5 (n.x + 1) vp.w: NDC [-1, 0] with viewport (8, 4, 16, 8) covers x 8..15.
  h.draw(t, pd, h.vertices(quad(-1, -1, 0, 1, 0.5f, 1, 1, 1, 1)), 6, {}, nullptr, 1,
         [](RenderPassEncoder& p) { p.setViewport(8, 4, 16, 8, 0, 1); });
  Image img = h.read(t);
  REQUIRE(covered(img, 8, 4, 16, 12) == 8 * 8);
  REQUIRE(covered(img, 0, 0, 32, 32) == 8 * 8);
  // Scissor: full-viewport quad, scissor (3, 5, 4, 2).
  h.draw(t, pd, h.vertices(quad(-1, -1, 1, 1, 0.5f, 1, 1, 1, 1)), 6, {}, nullptr, 1,
         [](RenderPassEncoder& p) { p.setScissorRect(3, 5, 4, 2); });
  img = h.read(t);
  REQUIRE(covered(img, 3, 5, 7, 7) == 8);
  REQUIRE(covered(img, 0, 0, 32, 32) == 8);
}

TEST_CASE("primitives are clipped to 0 <= z <= w unless unclippedDepth, which clamps depth",
          "[raster][clip]") {
  Harness h;
  auto color = h.target(8, 8);
  auto depth = depthTarget(h, 8, 8);
  auto run = [&](float zOverW, bool unclipped) {
    auto pd = h.colorPipeline(TextureFormat::RGBA8Unorm);
    pd.primitive.unclippedDepth = unclipped;
    pd.depthStencil = DepthStencilState{TextureFormat::Depth32Float, true, CompareFunction::Always};
    // w = 2 everywhere, z = zOverW * w.
    std::vector<ColorVertex> v = quad(-2, -2, 2, 2, zOverW * 2, 1, 1, 1, 1);
    for (auto& x : v) x.w = 2;
    h.draw(color, pd, h.vertices(v), 6, {}, depth, 0.5f);
    return std::make_pair(h.read(color), h.read(depth));
  };
  for (float z : {-0.1f, 1.1f}) {
    auto [c, d] = run(z, false);
    INFO("z = " << z << " w");
    REQUIRE(covered(c, 0, 0, 8, 8) == 0);
    REQUIRE(d.pixel(4, 4)[0] == 0.5f);
    auto [c2, d2] = run(z, true);
    REQUIRE(covered(c2, 0, 0, 8, 8) == 64);
    REQUIRE(d2.pixel(4, 4)[0] == (z < 0 ? 0.0f : 1.0f)); // clamped to the viewport depth range
  }
  auto [c, d] = run(0.25f, false);
  REQUIRE(covered(c, 0, 0, 8, 8) == 64);
  REQUIRE(d.pixel(3, 3)[0] == 0.25f);
}

TEST_CASE("a triangle crossing the near plane keeps exactly its z >= 0 part", "[raster][clip]") {
  Harness h;
  auto color = h.target(16, 4);
  // z runs from -0.5 at x = -1 to +0.5 at x = +1 (w = 1): only the right half survives.
  std::vector<ColorVertex> v = {{-1, -1, -0.5f, 1, 1, 1, 1, 1}, {1, -1, 0.5f, 1, 1, 1, 1, 1},
                                {1, 1, 0.5f, 1, 1, 1, 1, 1},    {-1, -1, -0.5f, 1, 1, 1, 1, 1},
                                {1, 1, 0.5f, 1, 1, 1, 1, 1},    {-1, 1, -0.5f, 1, 1, 1, 1, 1}};
  h.draw(color, h.colorPipeline(TextureFormat::RGBA8Unorm), h.vertices(v), 6);
  Image img = h.read(color);
  REQUIRE(covered(img, 0, 0, 8, 4) == 0);
  REQUIRE(covered(img, 8, 0, 16, 4) == 32);
}

TEST_CASE("viewport depth range maps z to minDepth + z (maxDepth - minDepth)",
          "[raster][coordinates]") {
  Harness h;
  auto color = h.target(4, 4);
  auto depth = depthTarget(h, 4, 4);
  auto pd = h.colorPipeline(TextureFormat::RGBA8Unorm);
  pd.depthStencil = DepthStencilState{TextureFormat::Depth32Float, true, CompareFunction::Always};
  h.draw(color, pd, h.vertices(quad(-1, -1, 1, 1, 0.5f, 1, 1, 1, 1)), 6, {}, depth, 1.0f,
         [](RenderPassEncoder& p) { p.setViewport(0, 0, 4, 4, 0.2f, 0.6f); });
  REQUIRE(h.read(depth).pixel(1, 1)[0] == Approx(0.4f).epsilon(1e-6));
}

TEST_CASE("front faces are counter-clockwise in clip space, through the Y flip",
          "[raster][facing]") {
  Harness h;
  auto t = h.target(8, 8);
  auto pd = h.colorPipeline(TextureFormat::RGBA8Unorm, "vs_color", "fs_front");
  // Counter-clockwise in clip space (Y up): bottom-left, bottom-right, top.
  std::vector<ColorVertex> ccw = {
      {-1, -1, 0.5f, 1, 0, 0, 0, 1}, {3, -1, 0.5f, 1, 0, 0, 0, 1}, {-1, 3, 0.5f, 1, 0, 0, 0, 1}};
  std::vector<ColorVertex> cw = {ccw[0], ccw[2], ccw[1]};
  h.draw(t, pd, h.vertices(ccw), 3);
  REQUIRE(h.read(t).pixel(4, 4)[0] == 1.0f); // front: red
  h.draw(t, pd, h.vertices(cw), 3);
  REQUIRE(h.read(t).pixel(4, 4)[2] == 1.0f); // back: blue
  pd.primitive.frontFace = FrontFace::CW;
  h.draw(t, pd, h.vertices(cw), 3);
  REQUIRE(h.read(t).pixel(4, 4)[0] == 1.0f);
  pd.primitive.frontFace = FrontFace::CCW;
  pd.primitive.cullMode = CullMode::Back;
  h.draw(t, pd, h.vertices(cw), 3, {0, 1, 0, 1});
  REQUIRE(h.read(t).pixel(4, 4)[1] == 1.0f); // culled: the clear colour stays
  pd.primitive.cullMode = CullMode::Front;
  h.draw(t, pd, h.vertices(ccw), 3, {0, 1, 0, 1});
  REQUIRE(h.read(t).pixel(4, 4)[1] == 1.0f);
}
