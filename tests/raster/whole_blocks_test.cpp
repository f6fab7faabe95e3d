// The SIMD path shades an 8x8 block that lies wholly inside a triangle (with no early depth
// test) as four batches of four quads in a row, whose barycentrics come from quad 0's edge
// values plus precomputed per-lane steps; every other quad goes through the per-lane products.
// Entry points with a block form (EntryPoint::fragmentBlock) shade such a block as one
// invocation of 64 lanes where the merge allows it (4- and 8-byte targets, no depth test).
// Large perspective triangles, whose blocks are mostly whole but whose edges cut others, must
// give the scalar reference path's frame bit for bit (rgba32float: the interpolated values
// themselves, not their rounding to a narrower format; rgba16float and rgba8unorm: the block
// invocations).
#include "shading/mipmaps.hpp"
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

struct Frame {
  std::vector<uint8_t> bytes;
  FragmentWork work;
};
// blocks: RasterOptions::blockShading.
Frame renderFrame(const std::string& vs, const std::string& fs, bool simd, uint32_t threads,
                  TextureFormat format, bool blocks, const std::vector<ColorVertex>& vertices) {
  Harness h(threads, simd);
  rasterizerOf(*h.device)->options().blockShading = blocks;
  auto color = h.target(kW, kH, format);
  auto pd = h.colorPipeline(format, vs, fs);
  pd.primitive.cullMode = CullMode::None; // both windings of the random triangles
  h.draw(color, pd, h.vertices(vertices), uint32_t(vertices.size()), {0.1, 0.2, 0.3, 1.0});
  return {h.readBytes(color), rasterizerOf(*h.device)->stats().fragments};
}
std::vector<uint8_t> render(const std::string& vs, const std::string& fs, bool simd,
                            uint32_t threads) {
  return renderFrame(vs, fs, simd, threads, TextureFormat::RGBA32Float, true, largeTriangles())
      .bytes;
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

TEST_CASE("whole blocks shaded as one 64-lane invocation give the reference path's frame",
          "[raster][simd][batching]") {
  const std::pair<const char*, const char*> stages[] = {{"vs_color", "fs_color"},
                                                        {"vs_color_linear", "fs_color_linear"},
                                                        {"vs_color_flat", "fs_color_flat"}};
  const auto vertices = largeTriangles();
  for (TextureFormat format : {TextureFormat::RGBA16Float, TextureFormat::RGBA8Unorm})
    for (const auto& [vs, fs] : stages) {
      INFO(vs << " / " << fs << ", format " << int(format));
      const Frame reference = renderFrame(vs, fs, false, 1, format, true, vertices);
      CHECK(reference.work.blocks == 0u); // the scalar path has no block form
      for (uint32_t threads : {1u, 2u}) {
        const Frame blocks = renderFrame(vs, fs, true, threads, format, true, vertices);
        const Frame batches = renderFrame(vs, fs, true, threads, format, false, vertices);
        REQUIRE(blocks.bytes == reference.bytes);
        REQUIRE(batches.bytes == reference.bytes);
        CHECK(blocks.work.blocks > 0u);
        CHECK(batches.work.blocks == 0u);
        // A block counts as its four batches: the counts do not depend on the path.
        CHECK(blocks.work.batches == batches.work.batches);
        CHECK(blocks.work.quads == batches.work.quads);
        CHECK(blocks.work.samplesWritten == batches.work.samplesWritten);
      }
    }
}

TEST_CASE("a full-screen triangle runs one block invocation per 8x8 block inside the target",
          "[raster][simd][batching]") {
  // The oversized triangle covers every pixel: the 8-aligned blocks wholly inside the 203x141
  // target, 25 x 17 of them, are whole; the partial ones at the right and bottom edges are not.
  // A 16-byte target (rgba32float) has no block form (the merge stores rows of 4 or 8 bytes).
  const std::vector<ColorVertex> screen = {{-1, -1, 0.5f, 1, 0.25f, 0.5f, 0.75f, 1},
                                           {3, -1, 0.5f, 1, 1, 0, 0.5f, 1},
                                           {-1, 3, 0.5f, 1, 0, 1, 0.25f, 1}};
  const Frame f =
      renderFrame("vs_color", "fs_color", true, 2, TextureFormat::RGBA8Unorm, true, screen);
  CHECK(f.work.blocks == uint64_t((kW / 8) * (kH / 8)));
  CHECK(renderFrame("vs_color", "fs_color", false, 1, TextureFormat::RGBA8Unorm, true, screen)
            .bytes == f.bytes);
  CHECK(renderFrame("vs_color", "fs_color", true, 2, TextureFormat::RGBA32Float, true, screen)
            .work.blocks == 0u);
}

TEST_CASE("a block invocation samples each of its quads as a batch of 16 does",
          "[raster][simd][batching][sampling]") {
  // fs_sample_texture samples at its input (the vertices' colour as uv) with implicit
  // derivatives: the random perspective triangles stretch a mipmapped sRGB texture of odd size
  // (linear filters, repeat) over the target, each vertex with its own w and uv, so the quads'
  // footprints and weights differ. The block invocation samples its 64 lanes in runs of 16;
  // every texel must be the reference path's.
  const auto vertices = largeTriangles();
  const auto frame = [&](bool simd, bool blocks) {
    Harness h(2, simd);
    rasterizerOf(*h.device)->options().blockShading = blocks;
    constexpr uint32_t tw = 37, th = 29;
    std::vector<uint8_t> texels(size_t(tw) * th * 4);
    uint32_t state = 99;
    for (uint8_t& t : texels) t = uint8_t((state = state * 1664525u + 1013904223u) >> 24);
    auto tex = createTextureWithMips(*h.device, "noise", texels.data(), tw, th, true);
    SamplerDescriptor sd;
    sd.magFilter = sd.minFilter = FilterMode::Linear;
    sd.mipmapFilter = MipmapFilterMode::Linear;
    sd.addressModeU = sd.addressModeV = AddressMode::Repeat;
    auto color = h.target(kW, kH, TextureFormat::RGBA8Unorm);
    auto pd = h.colorPipeline(TextureFormat::RGBA8Unorm, "vs_color", "fs_sample_texture");
    pd.primitive.cullMode = CullMode::None;
    auto pipeline = h.device->createRenderPipeline(pd);
    BindGroupEntry te, se;
    te.binding = 0, te.textureView = tex->createView();
    se.binding = 1, se.sampler = h.device->createSampler(sd);
    auto group = h.device->createBindGroup({"noise", pipeline->getBindGroupLayout(0), {te, se}});
    auto enc = h.device->createCommandEncoder();
    auto pass = enc->beginRenderPass({"sampled", {clearStore(color)}, {}});
    pass->setPipeline(pipeline);
    pass->setBindGroup(0, group);
    pass->setVertexBuffer(0, h.vertices(vertices));
    pass->draw(uint32_t(vertices.size()));
    pass->end();
    h.device->queue().submit({enc->finish()});
    return Frame{h.readBytes(color), rasterizerOf(*h.device)->stats().fragments};
  };
  const Frame reference = frame(false, true), blocks = frame(true, true),
              batches = frame(true, false);
  CHECK(blocks.work.blocks > 0u);
  REQUIRE(blocks.bytes == reference.bytes);
  REQUIRE(batches.bytes == reference.bytes);
}
