// Topologies: point-list, line-list, line-strip, triangle-strip with primitive restart, and
// indexed draws with baseVertex.
#include "support/render_helpers.hpp"

#include <catch2/catch.hpp>

using namespace tessera;
using namespace tessera::test;

namespace {
ColorVertex px(float fx, float fy, uint32_t W, uint32_t H) {
  return {fx / W * 2 - 1, 1 - fy / H * 2, 0.5f, 1, 1, 1, 1, 1};
}
int count(const Image& img) {
  int n = 0;
  for (uint32_t y = 0; y < img.height; ++y)
    for (uint32_t x = 0; x < img.width; ++x) n += img.pixel(x, y)[0] > 0.5f;
  return n;
}
} // namespace

TEST_CASE("points cover the one pixel they fall in", "[raster][topology]") {
  Harness h;
  auto t = h.target(8, 8);
  auto pd = h.colorPipeline(TextureFormat::RGBA8Unorm);
  pd.primitive.topology = PrimitiveTopology::PointList;
  h.draw(t, pd, h.vertices({px(1.5f, 1.5f, 8, 8), px(6.3f, 2.7f, 8, 8), px(4.5f, 7.5f, 8, 8)}), 3);
  Image img = h.read(t);
  REQUIRE(count(img) == 3);
  REQUIRE(img.pixel(1, 1)[0] == 1.0f);
  REQUIRE(img.pixel(6, 2)[0] == 1.0f);
  REQUIRE(img.pixel(4, 7)[0] == 1.0f);
}

TEST_CASE("lines are one pixel wide along their minor axis", "[raster][topology]") {
  Harness h;
  auto t = h.target(16, 8);
  auto pd = h.colorPipeline(TextureFormat::RGBA8Unorm);
  pd.primitive.topology = PrimitiveTopology::LineList;
  h.draw(t, pd, h.vertices({px(2.0f, 3.5f, 16, 8), px(12.0f, 3.5f, 16, 8)}), 2);
  Image img = h.read(t);
  REQUIRE(count(img) == 10); // pixels 2..11 of row 3
  for (uint32_t x = 2; x < 12; ++x) REQUIRE(img.pixel(x, 3)[0] == 1.0f);
  pd.primitive.topology = PrimitiveTopology::LineStrip;
  h.draw(t, pd, h.vertices({px(1.5f, 1.0f, 16, 8), px(1.5f, 7.0f, 16, 8), px(9.0f, 6.5f, 16, 8)}),
         3);
  img = h.read(t);
  for (uint32_t y = 1; y < 7; ++y) REQUIRE(img.pixel(1, y)[0] == 1.0f);
  REQUIRE(img.pixel(5, 6)[0] == 1.0f);
}

TEST_CASE("triangle strips restart at 0xFFFF with stripIndexFormat uint16", "[raster][topology]") {
  Harness h;
  const uint32_t W = 16, H = 8;
  auto t = h.target(W, H);
  std::vector<ColorVertex> v = {px(0, 0, W, H), px(0, 8, W, H), px(4, 0, W, H),  px(4, 8, W, H),
                                px(8, 0, W, H), px(8, 8, W, H), px(12, 0, W, H), px(12, 8, W, H)};
  uint16_t idx[] = {0, 1, 2, 3, 0xFFFF, 4, 5, 6, 7, 0};
  auto pd = h.colorPipeline(TextureFormat::RGBA8Unorm);
  pd.primitive.topology = PrimitiveTopology::TriangleStrip;
  pd.primitive.stripIndexFormat = IndexFormat::Uint16;
  pd.primitive.cullMode = CullMode::Back; // strips keep a consistent winding
  auto pipeline = h.device->createRenderPipeline(pd);
  auto vb = h.vertices(v);
  auto ib = h.buffer(idx, sizeof idx, BufferUsage::Index);
  auto enc = h.device->createCommandEncoder();
  RenderPassColorAttachment ca;
  ca.view = t->createView();
  ca.loadOp = LoadOp::Clear, ca.storeOp = StoreOp::Store;
  auto pass = enc->beginRenderPass({"strip", {ca}, {}});
  pass->setPipeline(pipeline);
  pass->setVertexBuffer(0, vb);
  pass->setIndexBuffer(ib, IndexFormat::Uint16);
  pass->drawIndexed(9);
  pass->end();
  h.device->queue().submit({enc->finish()});
  Image img = h.read(t);
  // Quads [0,4) and [8,12) are filled; the gap [4,8) is not (the restart broke the strip).
  for (uint32_t y = 0; y < H; ++y)
    for (uint32_t x = 0; x < W; ++x)
      REQUIRE((img.pixel(x, y)[0] == 1.0f) == (x < 4 || (x >= 8 && x < 12)));
}

TEST_CASE("drawIndexed applies baseVertex and firstIndex", "[raster][topology]") {
  Harness h;
  auto t = h.target(4, 4);
  std::vector<ColorVertex> v(3, ColorVertex{0, 0, 0, 1, 0, 0, 0, 0});
  auto q = quad(-1, -1, 1, 1, 0.5f, 0, 1, 0, 1);
  v.insert(v.end(), q.begin(), q.end());
  uint32_t idx[] = {99, 99, 0, 1, 2, 3, 4, 5};
  auto pipeline = h.device->createRenderPipeline(h.colorPipeline(TextureFormat::RGBA8Unorm));
  auto enc = h.device->createCommandEncoder();
  RenderPassColorAttachment ca;
  ca.view = t->createView();
  ca.loadOp = LoadOp::Clear, ca.storeOp = StoreOp::Store;
  auto pass = enc->beginRenderPass({"indexed", {ca}, {}});
  pass->setPipeline(pipeline);
  pass->setVertexBuffer(0, h.vertices(v));
  pass->setIndexBuffer(h.buffer(idx, sizeof idx, BufferUsage::Index), IndexFormat::Uint32);
  pass->drawIndexed(6, 1, 2, 3);
  pass->end();
  h.device->queue().submit({enc->finish()});
  REQUIRE(h.read(t).pixel(2, 2)[1] == 1.0f);
}
