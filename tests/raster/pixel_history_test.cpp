// Pixel history on constructed frames whose history is known by construction.
#include "raster/pixel_history.hpp"
#include "support/render_helpers.hpp"

#include <catch2/catch.hpp>

using namespace tessera;
using namespace tessera::test;

namespace {
std::vector<FragmentFate> fates(const PixelHistoryRecorder& h) {
  std::vector<FragmentFate> f;
  for (auto& e : h.events()) f.push_back(e.fate);
  return f;
}
} // namespace

TEST_CASE("overlapping triangles with a depth test: one lands, one fails depth",
          "[raster][history]") {
  Harness h;
  PixelHistoryRecorder hist(4, 4);
  rasterizerOf(*h.device)->setPixelHistory(&hist);
  auto color = h.target(8, 8);
  TextureDescriptor d;
  d.size = {8, 8, 1};
  d.format = TextureFormat::Depth32Float;
  d.usage = TextureUsage::RenderAttachment;
  auto depth = h.device->createTexture(d);
  auto pd = h.colorPipeline(TextureFormat::RGBA8Unorm);
  pd.depthStencil = DepthStencilState{TextureFormat::Depth32Float, true, CompareFunction::Less};
  auto near = quad(-1, -1, 1, 1, 0.25f, 1, 0, 0, 1), far = quad(-1, -1, 1, 1, 0.75f, 0, 1, 0, 1);
  near.insert(near.end(), far.begin(), far.end());
  h.draw(color, pd, h.vertices(near), 12, {}, depth, 1.0f);
  REQUIRE(fates(hist) ==
          std::vector<FragmentFate>{FragmentFate::Written, FragmentFate::DepthFailed});
  REQUIRE(hist.events()[0].depth == 0.25f);
  REQUIRE(hist.events()[0].storedDepth == 1.0f);
  REQUIRE(hist.events()[1].depth == 0.75f);
  REQUIRE(hist.events()[1].storedDepth == 0.25f); // compared against the first triangle's depth
  REQUIRE(hist.events()[0].shaderOutput[0] == 1.0f);
  REQUIRE(hist.events()[0].position[0] == 4.5f); // pixel centre
  REQUIRE(hist.passes().size() == 1);
  REQUIRE(hist.passes()[0].color[0] == 1.0f); // red stays
  REQUIRE(hist.passes()[0].depth == 0.25f);
  REQUIRE(hist.table().find("depth test failed") != std::string::npos);
  REQUIRE(hist.json().find("\"fate\": \"written\"") != std::string::npos);
}

TEST_CASE("discarded, scissored and culled fragments say why", "[raster][history]") {
  Harness h;
  PixelHistoryRecorder hist(2, 2);
  rasterizerOf(*h.device)->setPixelHistory(&hist);
  auto color = h.target(8, 8);
  // Discard: alpha 0.25 < 0.5.
  h.draw(color, h.colorPipeline(TextureFormat::RGBA8Unorm, "vs_color", "fs_discard"),
         h.vertices(quad(-1, -1, 1, 1, 0.5f, 1, 1, 1, 0.25f)), 6);
  // Scissored: the scissor excludes pixel (2, 2).
  h.draw(color, h.colorPipeline(TextureFormat::RGBA8Unorm),
         h.vertices(quad(-1, -1, 1, 1, 0.5f, 1, 1, 1, 1)), 6, {}, nullptr, 1,
         [](RenderPassEncoder& p) { p.setScissorRect(4, 4, 4, 4); });
  // Culled: a clockwise (back-facing) triangle with cullMode back.
  auto pd = h.colorPipeline(TextureFormat::RGBA8Unorm);
  pd.primitive.cullMode = CullMode::Back;
  std::vector<ColorVertex> cw = {
      {-1, -1, 0.5f, 1, 1, 1, 1, 1}, {-1, 3, 0.5f, 1, 1, 1, 1, 1}, {3, -1, 0.5f, 1, 1, 1, 1, 1}};
  h.draw(color, pd, h.vertices(cw), 3);
  auto f = fates(hist);
  // The pixel lies in one of each quad's two triangles.
  REQUIRE(f == std::vector<FragmentFate>{FragmentFate::Discarded, FragmentFate::Scissored,
                                         FragmentFate::Culled});
  REQUIRE(hist.events()[0].shaded);
  REQUIRE_FALSE(hist.events()[1].shaded);
  REQUIRE(hist.passes().size() == 3);
}

TEST_CASE("a blended stack of three draws records each intermediate value", "[raster][history]") {
  Harness h;
  PixelHistoryRecorder hist(1, 1);
  rasterizerOf(*h.device)->setPixelHistory(&hist);
  auto color = h.target(4, 4, TextureFormat::RGBA16Float);
  auto pd = h.colorPipeline(TextureFormat::RGBA16Float);
  BlendState b;
  b.color = b.alpha = {BlendOperation::Add, BlendFactor::One, BlendFactor::One};
  pd.fragment->targets[0].blend = b;
  auto v = quad(-1, -1, 1, 1, 0.5f, 0.25f, 0.5f, 0.125f, 0.25f);
  auto three = v;
  three.insert(three.end(), v.begin(), v.end());
  three.insert(three.end(), v.begin(), v.end());
  h.draw(color, pd, h.vertices(three), 18, {0.5, 0, 0, 0});
  REQUIRE(hist.events().size() == 3);
  for (int i = 0; i < 3; ++i) {
    const auto& e = hist.events()[i];
    REQUIRE(e.blended);
    REQUIRE(e.blendDst[0] == 0.5f + 0.25f * i); // the value before this draw
    REQUIRE(e.result[0] == 0.5f + 0.25f * (i + 1));
    REQUIRE(e.result[2] == 0.125f * (i + 1));
  }
  REQUIRE(hist.passes()[0].color[0] == 1.25f);
}

TEST_CASE("an MSAA edge: the history lists only the covered samples", "[raster][history][msaa]") {
  Harness h;
  PixelHistoryRecorder hist(1, 1);
  rasterizerOf(*h.device)->setPixelHistory(&hist);
  auto ms = h.target(4, 4, TextureFormat::RGBA8Unorm, 4);
  auto pd = h.colorPipeline(TextureFormat::RGBA8Unorm);
  pd.multisample.count = 4;
  // Vertical edge at x = 1.5: samples with x offset < 0.5 (0.375 and 0.125: samples 0 and 2).
  auto pipeline = h.device->createRenderPipeline(pd);
  auto enc = h.device->createCommandEncoder();
  RenderPassColorAttachment ca;
  ca.view = ms->createView();
  ca.loadOp = LoadOp::Clear, ca.storeOp = StoreOp::Store;
  auto pass = enc->beginRenderPass({"msaa", {ca}, {}});
  pass->setPipeline(pipeline);
  pass->setVertexBuffer(0, h.vertices(quad(-1, -1, 1.5f / 4 * 2 - 1, 1, 0.5f, 1, 1, 1, 1)));
  pass->draw(6);
  pass->end();
  h.device->queue().submit({enc->finish()});
  REQUIRE(hist.events().size() == 2);
  REQUIRE(hist.events()[0].sample == 0);
  REQUIRE(hist.events()[1].sample == 2);
  PixelHistoryRecorder one(1, 1, 2);
  REQUIRE(one.watchesSample(2));
  REQUIRE_FALSE(one.watchesSample(0));
}
