// Vertex fetch: format conversions per the spec, step modes, instancing and firstInstance.
#include "core/vertex_format.hpp"
#include "support/render_helpers.hpp"

#include <bit>
#include <catch2/catch.hpp>

using namespace tessera;
using namespace tessera::test;

TEST_CASE("vertex formats convert per the spec's rules", "[raster][vertex]") {
  float out[4];
  uint8_t u8[4] = {0, 128, 255, 1};
  fetchVertexAttribute(VertexFormat::Unorm8x4, reinterpret_cast<std::byte*>(u8), out);
  REQUIRE(out[1] == 128 / 255.0f);
  REQUIRE(out[2] == 1.0f);
  int8_t s8[2] = {-128, 127};
  fetchVertexAttribute(VertexFormat::Snorm8x2, reinterpret_cast<std::byte*>(s8), out);
  REQUIRE(out[0] == -1.0f); // -128 clamps to -1
  REQUIRE(out[1] == 1.0f);
  REQUIRE(out[2] == 0.0f);
  REQUIRE(out[3] == 1.0f); // missing components (0, 0, 0, 1)
  uint16_t u16[2] = {7, 65535};
  fetchVertexAttribute(VertexFormat::Uint16x2, reinterpret_cast<std::byte*>(u16), out);
  REQUIRE(std::bit_cast<uint32_t>(out[1]) == 65535u);
  REQUIRE(std::bit_cast<uint32_t>(out[3]) == 1u); // integer default 1
  int32_t s32[1] = {-5};
  fetchVertexAttribute(VertexFormat::Sint32, reinterpret_cast<std::byte*>(s32), out);
  REQUIRE(std::bit_cast<int32_t>(out[0]) == -5);
  uint16_t h[2] = {0x3c00, 0xc000}; // 1.0, -2.0
  fetchVertexAttribute(VertexFormat::Float16x2, reinterpret_cast<std::byte*>(h), out);
  REQUIRE(out[0] == 1.0f);
  REQUIRE(out[1] == -2.0f);
}

TEST_CASE("instance-step attributes advance per instance from firstInstance",
          "[raster][vertex][instancing]") {
  Harness h;
  auto t = h.target(8, 2);
  auto pd = h.colorPipeline(TextureFormat::RGBA8Unorm, "vs_color_instanced", "fs_color");
  VertexBufferLayout inst;
  inst.arrayStride = 16;
  inst.stepMode = VertexStepMode::Instance;
  inst.attributes = {{VertexFormat::Float32x4, 0, 2}};
  pd.vertex.buffers.push_back(inst);
  auto pipeline = h.device->createRenderPipeline(pd);
  // One quad covering clip x in [-1, -0.5] (pixels 0..1); offsets move it by 0.5 clip units
  // = 2 pixels per instance step.
  float offsets[] = {9, 9, 9, 0, 0.5f, 0, 0, 0, 1.0f, 0, 0, 0, 1.5f, 0, 0, 0};
  auto enc = h.device->createCommandEncoder();
  RenderPassColorAttachment ca;
  ca.view = t->createView();
  ca.loadOp = LoadOp::Clear, ca.storeOp = StoreOp::Store;
  auto pass = enc->beginRenderPass({"instanced", {ca}, {}});
  pass->setPipeline(pipeline);
  pass->setVertexBuffer(0, h.vertices(quad(-1, -1, -0.5f, 1, 0.5f, 1, 1, 1, 1)));
  pass->setVertexBuffer(1, h.buffer(offsets, sizeof offsets, BufferUsage::Vertex));
  pass->draw(6, 2, 0, 1); // instances 1 and 2: offsets 0.5 and 1.0
  pass->end();
  h.device->queue().submit({enc->finish()});
  Image img = h.read(t);
  for (uint32_t x = 0; x < 8; ++x) REQUIRE((img.pixel(x, 0)[0] == 1.0f) == (x >= 2 && x < 6));
}
