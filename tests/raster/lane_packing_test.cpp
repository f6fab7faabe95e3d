// Packed lanes (raster/lane_pool.hpp, EntryPoint::packsLanes): covered fragments shaded 16 to a
// batch without their quads' helper lanes. Counts worked out from the geometry, triangle order
// where one draw covers a pixel twice, and the same bytes as quad batches.
#include "support/render_helpers.hpp"

#include <catch2/catch.hpp>

using namespace tessera;
using namespace tessera::test;

namespace {
constexpr uint32_t W = 64, H = 64; // one tile

// A triangle around the centre of pixel (px, py) that covers no other centre, at depth z, in
// colour (r, g, b).
void pixelTriangle(std::vector<ColorVertex>& v, int px, int py, float z, float r, float g,
                   float b) {
  const auto clip = [&](float x, float y) {
    return ColorVertex{x / float(W) * 2 - 1, 1 - y / float(H) * 2, z, 1, r, g, b, 1};
  };
  v.push_back(clip(px + 0.2f, py + 0.2f));
  v.push_back(clip(px + 0.8f, py + 0.2f));
  v.push_back(clip(px + 0.5f, py + 0.8f));
}

struct Frame {
  std::vector<uint8_t> bytes;
  Image image;
  FragmentWork work;
};
Frame render(bool pack, const std::vector<ColorVertex>& v, CompareFunction depthCompare,
             bool withDepth) {
  Harness h(1, true);
  rasterizerOf(*h.device)->options().packLanes = pack;
  auto color = h.target(W, H);
  auto pd = h.colorPipeline(TextureFormat::RGBA8Unorm);
  pd.primitive.cullMode = CullMode::None;
  std::shared_ptr<Texture> depth;
  if (withDepth) {
    TextureDescriptor dd;
    dd.size = {W, H, 1};
    dd.format = TextureFormat::Depth32Float;
    dd.usage = TextureUsage::RenderAttachment;
    depth = h.device->createTexture(dd);
    pd.depthStencil = DepthStencilState{TextureFormat::Depth32Float, true, depthCompare};
  }
  h.draw(color, pd, h.vertices(v), uint32_t(v.size()), {0, 0, 0, 0}, depth, 1.0f);
  return {h.readBytes(color), h.read(color), rasterizerOf(*h.device)->stats().fragments};
}
} // namespace

TEST_CASE("packed lanes: one-pixel triangles of one draw are shaded 16 to a batch",
          "[raster][packing]") {
  // 33 triangles, each covering one pixel of its own quad: quad batches of four quads (9), each
  // quad one covered lane and three helpers; packed, 16 + 16 + 1 lanes (3 batches).
  constexpr int kTris = 33;
  std::vector<ColorVertex> v;
  for (int i = 0; i < kTris; ++i)
    pixelTriangle(v, 4 * (i % 8) + 1, 4 * (i / 8) + 1, 0.5f, float(i + 1) / 64.0f, 1, 0);
  const Frame packed = render(true, v, CompareFunction::Less, false);
  const Frame quads = render(false, v, CompareFunction::Less, false);
  for (const Frame* f : {&packed, &quads}) {
    CHECK(f->work.quads == uint64_t(kTris));
    CHECK(f->work.coveredLanes == uint64_t(kTris));
    CHECK(f->work.batches == uint64_t((kTris + 3) / 4));
    CHECK(f->work.samplesWritten == uint64_t(kTris));
  }
  CHECK(packed.work.packedBatches == 3u);
  CHECK(quads.work.packedBatches == 0u);
  // Each triangle's pixel has its colour (red i + 1 of 64, within one step of the 8-bit target:
  // 32 of 64 is 127.5 steps), its quad's other pixels stay cleared.
  for (int i = 0; i < kTris; ++i) {
    const int px = 4 * (i % 8) + 1, py = 4 * (i / 8) + 1;
    INFO("triangle " << i);
    CHECK(packed.image.pixel(px, py)[0] == Approx(float(i + 1) / 64.0f).margin(1.0 / 255.0));
    CHECK(packed.image.pixel(px, py)[1] == 1.0f);
    CHECK(packed.image.pixel(px - 1, py)[3] == 0.0f);
    CHECK(packed.image.pixel(px, py - 1)[3] == 0.0f);
  }
  CHECK(packed.bytes == quads.bytes);
}

TEST_CASE("packed lanes: a pixel covered twice in one draw keeps the triangles' order",
          "[raster][packing]") {
  // A red triangle on pixel P, then `fillers` one-pixel triangles elsewhere (with 5, the red
  // fragment is waiting in the pool, not in the quad batch, when the green one comes), then a
  // green triangle on P at depth zGreen.
  constexpr int P[2] = {9, 9};
  struct Case {
    bool depth;
    CompareFunction cmp;
    float zGreen;
    bool greenWins;
  };
  const Case cases[] = {{false, CompareFunction::Less, 0.5f, true}, // no depth: the last wins
                        {true, CompareFunction::Less, 0.7f, false}, // farther: fails
                        {true, CompareFunction::Less, 0.3f, true},  // nearer: passes
                        {true, CompareFunction::LessEqual, 0.5f, true},
                        {true, CompareFunction::Less, 0.5f, false}};
  for (int fillers : {0, 5})
    for (const Case& c : cases) {
      INFO("fillers " << fillers << ", depth " << c.depth << ", green z " << c.zGreen);
      std::vector<ColorVertex> v;
      pixelTriangle(v, P[0], P[1], 0.5f, 1, 0, 0);
      for (int i = 0; i < fillers; ++i) pixelTriangle(v, 4 * i + 21, 1, 0.5f, 0, 0, 1);
      pixelTriangle(v, P[0], P[1], c.zGreen, 0, 1, 0);
      const Frame packed = render(true, v, c.cmp, c.depth);
      CHECK(packed.work.packedBatches > 0u);
      const float* p = packed.image.pixel(P[0], P[1]);
      CHECK(p[0] == (c.greenWins ? 0.0f : 1.0f));
      CHECK(p[1] == (c.greenWins ? 1.0f : 0.0f));
      CHECK(packed.bytes == render(false, v, c.cmp, c.depth).bytes);
    }
}

TEST_CASE("packed lanes: a waiting fragment is merged before a whole block over its pixel",
          "[raster][packing]") {
  // A red one-pixel triangle and three blue ones fill a quad batch, whose four covered lanes
  // then wait in the pool; the next triangle of the draw covers the target in green, in whole
  // 8x8 blocks built without the per-quad checks. No depth: green everywhere.
  std::vector<ColorVertex> v;
  pixelTriangle(v, 9, 9, 0.5f, 1, 0, 0);
  for (int i = 0; i < 3; ++i) pixelTriangle(v, 4 * i + 21, 1, 0.5f, 0, 0, 1);
  for (const ColorVertex& c : std::vector<ColorVertex>{{-1, -1, 0.5f, 1, 0, 1, 0, 1},
                                                       {3, -1, 0.5f, 1, 0, 1, 0, 1},
                                                       {-1, 3, 0.5f, 1, 0, 1, 0, 1}})
    v.push_back(c);
  const Frame packed = render(true, v, CompareFunction::Less, false);
  CHECK(packed.work.packedBatches == 1u);
  for (uint32_t y = 0; y < H; ++y)
    for (uint32_t x = 0; x < W; ++x) {
      const float* p = packed.image.pixel(x, y);
      if (p[0] != 0.0f || p[1] != 1.0f) FAIL_CHECK("pixel " << x << "," << y << " is not green");
    }
  CHECK(packed.bytes == render(false, v, CompareFunction::Less, false).bytes);
}

TEST_CASE("packed lanes: a later draw that blends over a waiting fragment sees it",
          "[raster][packing]") {
  // Draw 1 (packs): a red one-pixel triangle on P and three blue ones elsewhere, whose four lanes
  // then wait in the pool. Draw 2 (additive blending, so shaded as quads): a green one-pixel
  // triangle on P. P must read red + green; merged after draw 2, the red would overwrite it.
  constexpr int P[2] = {9, 9};
  for (bool pack : {true, false}) {
    INFO("packLanes " << pack);
    Harness h(1, true);
    rasterizerOf(*h.device)->options().packLanes = pack;
    auto color = h.target(W, H);
    auto first = h.colorPipeline(TextureFormat::RGBA8Unorm);
    first.primitive.cullMode = CullMode::None;
    auto second = first;
    second.fragment->targets[0].blend =
        BlendState{{BlendOperation::Add, BlendFactor::One, BlendFactor::One},
                   {BlendOperation::Add, BlendFactor::One, BlendFactor::One}};
    std::vector<ColorVertex> v1, v2;
    pixelTriangle(v1, P[0], P[1], 0.5f, 1, 0, 0);
    for (int i = 0; i < 3; ++i) pixelTriangle(v1, 4 * i + 21, 1, 0.5f, 0, 0, 1);
    pixelTriangle(v2, P[0], P[1], 0.5f, 0, 1, 0);
    auto firstPipeline = h.device->createRenderPipeline(first);
    auto secondPipeline = h.device->createRenderPipeline(second);
    auto vb1 = h.vertices(v1), vb2 = h.vertices(v2);
    // The harness draws last with the pipeline and buffer set here.
    h.draw(color, second, vb2, uint32_t(v2.size()), {0, 0, 0, 0}, nullptr, 1.0f,
           [&](RenderPassEncoder& pass) {
             pass.setPipeline(firstPipeline);
             pass.setVertexBuffer(0, vb1);
             pass.draw(uint32_t(v1.size()));
             pass.setPipeline(secondPipeline);
             pass.setVertexBuffer(0, vb2);
           });
    const Image img = h.read(color);
    const float* p = img.pixel(P[0], P[1]);
    CHECK(p[0] == 1.0f);
    CHECK(p[1] == 1.0f);
    CHECK(p[2] == 0.0f);
    CHECK(p[3] == 1.0f);
    if (pack) CHECK(rasterizerOf(*h.device)->stats().fragments.packedBatches == 1u);
  }
}
