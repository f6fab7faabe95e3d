// The SIMD path shades quads of several consecutive triangles of a draw as one batch; the scalar
// reference path shades one quad at a time, triangle by triangle. Frames of many small and
// overlapping triangles must come out the same bit for bit: interpolation per quad from its own
// triangle, depth tests and blending in primitive order, one facing per batch.
#include "support/render_helpers.hpp"

#include <catch2/catch.hpp>
#include <cstring>
#include <set>

using namespace tessera;
using namespace tessera::test;

namespace {
constexpr uint32_t kW = 61, kH = 37; // odd sizes: partial quads, blocks and tiles at the edges

// Small triangles, 1-6 pixels across: a strip mesh (shared edges, so quads of neighbours cover
// the same 2x2 quad with disjoint pixels) and loose triangles on top of it in threes (overlaps,
// so a pixel can repeat within a batch), both windings, depths on a coarse grid (ties for Equal and NotEqual).
// twoDepths: every triangle flat at 0.25 or 0.5 instead, so that for NotEqual against a 0.5
// clear, a fragment's fate often depends on the fragment just before it at its pixel.
std::vector<ColorVertex> smallTriangles(bool twoDepths) {
  uint32_t state = 2024;
  auto next = [&] { return (state = state * 1664525u + 1013904223u) >> 8; };
  auto colour = [&](float x, float y, float z) {
    return ColorVertex{x,
                       y,
                       z,
                       1.0f,
                       float(next() % 256) / 255.0f,
                       float(next() % 256) / 255.0f,
                       float(next() % 256) / 255.0f,
                       float(next() % 5 + 4) / 8.0f};
  };
  std::vector<ColorVertex> v;
  const float cell = 6.0f / float(kW) * 2.0f; // 6 pixels in clip units (x)
  for (float y = -0.8f; y < 0.0f; y += cell)
    for (float x = -0.9f; x < 0.9f; x += cell) {
      const float z = twoDepths ? float(next() % 2 + 1) / 4.0f : float(next() % 5) / 8.0f;
      v.push_back(colour(x, y, z)), v.push_back(colour(x + cell, y, z)),
          v.push_back(colour(x, y + cell, z));
      v.push_back(colour(x + cell, y, z)), v.push_back(colour(x + cell, y + cell, z)),
          v.push_back(colour(x, y + cell, z));
    }
  float cx = 0, cy = 0;
  for (int i = 0; i < 900; ++i) {
    // Three consecutive triangles around one centre: they overlap while one batch is pending.
    if (i % 3 == 0)
      cx = float(next() % 2001) / 1000.0f - 1.0f, cy = float(next() % 2001) / 1000.0f - 1.0f;
    const float z = twoDepths ? float(next() % 2 + 1) / 4.0f : float(next() % 9) / 8.0f;
    for (int k = 0; k < 3; ++k) {
      // Up to 3 pixels from the centre: tiny triangles, several to a batch.
      const float dx = float(int(next() % 601) - 300) / 300.0f * 6.0f / float(kW),
                  dy = float(int(next() % 601) - 300) / 300.0f * 6.0f / float(kH);
      v.push_back(
          colour(cx + dx, cy + dy, i % 2 || twoDepths ? z : std::min(1.0f, z + 0.05f * float(k))));
    }
  }
  return v;
}

struct Variant {
  const char* name;
  bool depth = true;
  CompareFunction compare = CompareFunction::Less;
  float clearDepth = 1.0f;
  bool blend = false;
  bool bothFacings = false; // cull none, front_facing decides the colour
  bool flat = false;
  uint32_t samples = 1;
  bool twoDepths = false;
};

// Renders the triangles with the variant's state; returns the colour (resolved) and depth bytes.
std::pair<std::vector<uint8_t>, std::vector<uint8_t>> render(const Variant& v, bool simd) {
  Harness h(2, simd);
  const auto vertices = smallTriangles(v.twoDepths);
  auto color = h.target(kW, kH, TextureFormat::RGBA16Float, v.samples);
  auto resolved = v.samples > 1 ? h.target(kW, kH, TextureFormat::RGBA16Float) : nullptr;
  std::shared_ptr<Texture> depth;
  if (v.depth) {
    TextureDescriptor d;
    d.size = {kW, kH, 1};
    d.format = TextureFormat::Depth32Float;
    d.sampleCount = v.samples;
    d.usage = TextureUsage::RenderAttachment | (v.samples == 1 ? TextureUsage::CopySrc : 0u);
    depth = h.device->createTexture(d);
  }
  auto pd = v.bothFacings ? h.colorPipeline(TextureFormat::RGBA16Float, "vs_color", "fs_front")
            : v.flat ? h.colorPipeline(TextureFormat::RGBA16Float, "vs_color_flat", "fs_color_flat")
                     : h.colorPipeline(TextureFormat::RGBA16Float);
  pd.primitive.cullMode = v.bothFacings ? CullMode::None : CullMode::Back;
  pd.multisample.count = v.samples;
  if (v.depth) pd.depthStencil = DepthStencilState{TextureFormat::Depth32Float, true, v.compare};
  if (v.blend)
    pd.fragment->targets[0].blend =
        BlendState{{BlendOperation::Add, BlendFactor::SrcAlpha, BlendFactor::OneMinusSrcAlpha},
                   {BlendOperation::Add, BlendFactor::One, BlendFactor::OneMinusSrcAlpha}};
  auto pipeline = h.device->createRenderPipeline(pd);
  auto enc = h.device->createCommandEncoder();
  RenderPassColorAttachment ca = clearStore(color, {0.1, 0.2, 0.3, 1.0});
  if (resolved) ca.resolveTarget = resolved->createView();
  RenderPassDescriptor rp{"batching", {ca}, {}};
  if (depth) {
    RenderPassDepthStencilAttachment da;
    da.view = depth->createView();
    da.depthClearValue = v.clearDepth, da.depthLoadOp = LoadOp::Clear,
    da.depthStoreOp = StoreOp::Store;
    rp.depthStencilAttachment = da;
  }
  auto pass = enc->beginRenderPass(rp);
  pass->setPipeline(pipeline);
  pass->setVertexBuffer(0, h.vertices(vertices));
  pass->draw(uint32_t(vertices.size()));
  pass->end();
  h.device->queue().submit({enc->finish()});
  return {h.readBytes(resolved ? resolved : color),
          depth && v.samples == 1 ? h.readBytes(depth) : std::vector<uint8_t>{}};
}
} // namespace

TEST_CASE("quads of several triangles shaded as one batch give the triangle-by-triangle frame",
          "[raster][simd][batching]") {
  Variant variants[] = {
      {"less"},
      {"less-equal", true, CompareFunction::LessEqual},
      // Not monotone: a pending quad's depth write can turn a later fragment's
      // failure into a pass, so a batch must not hold a pixel twice.
      {"not-equal", true, CompareFunction::NotEqual, 0.5f},
      {"not-equal, two depths", true, CompareFunction::NotEqual, 0.5f, false, false, false, 1,
       true},
      {"equal", true, CompareFunction::Equal, 0.5f},
      {"alpha blending, no depth", false, CompareFunction::Always, 1.0f, true},
      {"both facings", true, CompareFunction::LessEqual, 1.0f, false, true},
      {"flat interpolation", true, CompareFunction::Less, 1.0f, false, false, true},
      {"4x MSAA", true, CompareFunction::Less, 1.0f, false, false, false, 4}};
  for (const Variant& v : variants) {
    INFO(v.name);
    const auto simd = render(v, true), scalar = render(v, false);
    REQUIRE(simd.first == scalar.first);
    REQUIRE(simd.second == scalar.second);
    // Not trivial: many distinct colours landed (one texel is 8 bytes).
    std::set<uint64_t> distinct;
    for (size_t i = 0; i + 8 <= simd.first.size(); i += 8) {
      uint64_t t;
      std::memcpy(&t, simd.first.data() + i, 8);
      distinct.insert(t);
    }
    REQUIRE(distinct.size() > (v.bothFacings ? 2u : 100u));
  }
}
