// Each validation rule raises its error at the call where WebGPU raises it, naming the object's
// label and the rule broken.
#include "support/render_helpers.hpp"

#include <catch2/catch.hpp>

using namespace tessera;
using namespace tessera::test;
using Catch::Matchers::Contains;

TEST_CASE("a texture with RENDER_ATTACHMENT needs a renderable format", "[validation]") {
  Harness h;
  TextureDescriptor d;
  d.label = "hdr target";
  d.size = {4, 4, 1};
  d.format = TextureFormat::RG11B10Ufloat;
  d.usage = TextureUsage::RenderAttachment;
  REQUIRE_THROWS_WITH(h.device->createTexture(d),
                      Contains("'hdr target'") && Contains("not renderable"));
}

TEST_CASE("buffers and textures need usage flags", "[validation]") {
  Harness h;
  REQUIRE_THROWS_AS(h.device->createBuffer({"b", 16, 0}), ValidationError);
  TextureDescriptor d;
  d.size = {4, 4, 1};
  d.format = TextureFormat::RGBA8Unorm;
  REQUIRE_THROWS_WITH(h.device->createTexture(d), Contains("no usage"));
  // MAP_READ combines only with COPY_DST.
  REQUIRE_THROWS_AS(h.device->createBuffer({"m", 16, BufferUsage::MapRead | BufferUsage::Vertex}),
                    ValidationError);
}

TEST_CASE("a render attachment without RENDER_ATTACHMENT usage fails at finish()", "[validation]") {
  Harness h;
  TextureDescriptor d;
  d.label = "sampled only";
  d.size = {4, 4, 1};
  d.format = TextureFormat::RGBA8Unorm;
  d.usage = TextureUsage::TextureBinding;
  auto t = h.device->createTexture(d);
  auto enc = h.device->createCommandEncoder({"frame"});
  RenderPassColorAttachment ca = clearStore(t);
  auto pass = enc->beginRenderPass({"p", {ca}, {}}); // no error yet: the encoder is invalidated
  pass->end();
  REQUIRE_THROWS_WITH(enc->finish(), Contains("'sampled only'") && Contains("RENDER_ATTACHMENT"));
}

TEST_CASE("attachments must agree in size and sample count", "[validation]") {
  Harness h;
  auto a = h.target(8, 8), b = h.target(8, 4);
  auto enc = h.device->createCommandEncoder();
  RenderPassColorAttachment ca, cb;
  ca.view = a->createView(), cb.view = b->createView();
  ca.loadOp = cb.loadOp = LoadOp::Clear, ca.storeOp = cb.storeOp = StoreOp::Store;
  enc->beginRenderPass({"p", {ca, cb}, {}})->end();
  REQUIRE_THROWS_WITH(enc->finish(), Contains("8x4") && Contains("8x8"));

  auto ms = h.target(8, 8, TextureFormat::RGBA8Unorm, 4);
  auto enc2 = h.device->createCommandEncoder();
  RenderPassColorAttachment cm;
  cm.view = ms->createView();
  cm.loadOp = LoadOp::Clear, cm.storeOp = StoreOp::Store;
  enc2->beginRenderPass({"p", {ca, cm}, {}})->end();
  REQUIRE_THROWS_WITH(enc2->finish(), Contains("sampleCount"));
}

TEST_CASE("a bind group must match the pipeline's layout", "[validation]") {
  Harness h;
  auto target = h.target(4, 4);
  // Pipeline samples a texture with a sampler (auto layout); the bind group uses another layout.
  auto pd = h.colorPipeline(TextureFormat::RGBA8Unorm, "vs_color", "fs_sample_texture");
  auto pipeline = h.device->createRenderPipeline(pd);
  BindGroupLayoutEntry e;
  e.binding = 0, e.visibility = ShaderStage::Fragment, e.kind = BindGroupLayoutEntry::Kind::Sampler;
  auto otherLayout = h.device->createBindGroupLayout({"other layout", {e}});
  auto group = h.device->createBindGroup(
      {"mismatched group", otherLayout, {{0, nullptr, 0, {}, h.device->createSampler()}}});
  auto vb = h.vertices(quad(-1, -1, 1, 1, 0, 0, 0, 0, 1));
  auto enc = h.device->createCommandEncoder();
  RenderPassColorAttachment ca = clearStore(target);
  auto pass = enc->beginRenderPass({"p", {ca}, {}});
  pass->setPipeline(pipeline);
  pass->setBindGroup(0, group);
  pass->setVertexBuffer(0, vb);
  pass->draw(6);
  pass->end();
  REQUIRE_THROWS_WITH(enc->finish(),
                      Contains("'mismatched group'") && Contains("does not match layout"));
}

TEST_CASE("createBindGroup checks entries against the layout", "[validation]") {
  Harness h;
  BindGroupLayoutEntry e;
  e.binding = 0, e.visibility = ShaderStage::Fragment, e.kind = BindGroupLayoutEntry::Kind::Buffer;
  auto layout = h.device->createBindGroupLayout({"ubo layout", {e}});
  auto vertexOnly = h.device->createBuffer({"vertex data", 256, BufferUsage::Vertex});
  REQUIRE_THROWS_WITH(h.device->createBindGroup({"g", layout, {{0, vertexOnly}}}),
                      Contains("UNIFORM"));
  REQUIRE_THROWS_WITH(h.device->createBindGroup({"g", layout, {}}), Contains("entries"));
  // A depth texture cannot fill a 'float' texture slot.
  BindGroupLayoutEntry t;
  t.binding = 0, t.visibility = ShaderStage::Fragment, t.kind = BindGroupLayoutEntry::Kind::Texture;
  auto texLayout = h.device->createBindGroupLayout({"float tex", {t}});
  TextureDescriptor d;
  d.label = "shadow map";
  d.size = {4, 4, 1};
  d.format = TextureFormat::Depth32Float;
  d.usage = TextureUsage::TextureBinding | TextureUsage::RenderAttachment;
  auto depth = h.device->createTexture(d);
  BindGroupEntry be;
  be.binding = 0, be.textureView = depth->createView();
  REQUIRE_THROWS_WITH(h.device->createBindGroup({"g", texLayout, {be}}),
                      Contains("depth32float") && Contains("'shadow map'"));
}

TEST_CASE("a depth texture sampled with a filtering sampler is rejected at pipeline creation",
          "[validation]") {
  Harness h;
  auto pd = h.colorPipeline(TextureFormat::RGBA8Unorm, "vs_color", "fs_sample_depth");
  pd.label = "ssao";
  REQUIRE_THROWS_WITH(h.device->createRenderPipeline(pd),
                      Contains("'ssao'") && Contains("filtering sampler"));
}

TEST_CASE("a texture is never sampled in the pass that has it as an attachment", "[validation]") {
  Harness h;
  auto target = h.target(4, 4, TextureFormat::RGBA8Unorm, 1, TextureUsage::TextureBinding);
  auto pd = h.colorPipeline(TextureFormat::RGBA8Unorm, "vs_color", "fs_sample_texture");
  auto pipeline = h.device->createRenderPipeline(pd);
  SamplerDescriptor sd;
  sd.magFilter = FilterMode::Linear;
  BindGroupEntry te, se;
  te.binding = 0, te.textureView = target->createView();
  se.binding = 1, se.sampler = h.device->createSampler(sd);
  auto group = h.device->createBindGroup({"feedback", pipeline->getBindGroupLayout(0), {te, se}});
  auto enc = h.device->createCommandEncoder();
  RenderPassColorAttachment ca = clearStore(target);
  auto pass = enc->beginRenderPass({"p", {ca}, {}});
  pass->setBindGroup(0, group);
  pass->end();
  REQUIRE_THROWS_WITH(enc->finish(), Contains("'feedback'") && Contains("attachment"));
}

TEST_CASE("vertex and index buffers must hold what the draw reads", "[validation]") {
  Harness h;
  auto target = h.target(4, 4);
  auto pipeline = h.device->createRenderPipeline(h.colorPipeline(TextureFormat::RGBA8Unorm));
  auto vb = h.vertices(quad(-1, -1, 1, 1, 0, 1, 1, 1, 1)); // 6 vertices
  auto record = [&](auto&& body) {
    auto enc = h.device->createCommandEncoder();
    RenderPassColorAttachment ca = clearStore(target);
    auto pass = enc->beginRenderPass({"p", {ca}, {}});
    pass->setPipeline(pipeline);
    pass->setVertexBuffer(0, vb);
    body(*pass);
    pass->end();
    return enc->finish();
  };
  REQUIRE_NOTHROW(record([](RenderPassEncoder& p) { p.draw(6); }));
  REQUIRE_THROWS_WITH(record([](RenderPassEncoder& p) { p.draw(7); }), Contains("the draw needs"));
  uint16_t idx[4] = {0, 1, 2, 0};
  auto ib = h.buffer(idx, sizeof idx, BufferUsage::Index);
  REQUIRE_NOTHROW(record([&](RenderPassEncoder& p) {
    p.setIndexBuffer(ib, IndexFormat::Uint16);
    p.drawIndexed(3);
  }));
  REQUIRE_THROWS_WITH(record([&](RenderPassEncoder& p) {
                        p.setIndexBuffer(ib, IndexFormat::Uint16);
                        p.drawIndexed(6);
                      }),
                      Contains("index buffer"));
}

TEST_CASE("the pipeline's targets must match the pass's attachments", "[validation]") {
  Harness h;
  auto target = h.target(4, 4, TextureFormat::RGBA16Float);
  auto vb = h.vertices(quad(-1, -1, 1, 1, 0, 1, 1, 1, 1));
  REQUIRE_THROWS_WITH(h.draw(target, h.colorPipeline(TextureFormat::RGBA8Unorm), vb, 6),
                      Contains("rgba16float"));
}

TEST_CASE("copies follow WebGPU's 256-byte bytesPerRow rule", "[validation][copy]") {
  Harness h;
  auto t = h.target(10, 4);
  auto buf =
      h.device->createBuffer({"readback", 4096, BufferUsage::CopyDst | BufferUsage::MapRead});
  auto enc = h.device->createCommandEncoder();
  enc->copyTextureToBuffer({t}, {buf, 0, 40, 4}, {10, 4, 1});
  REQUIRE_THROWS_WITH(enc->finish(), Contains("multiple of 256"));
  auto enc2 = h.device->createCommandEncoder();
  enc2->copyTextureToBuffer({t}, {buf, 0, 256, 4}, {10, 4, 1});
  REQUIRE_NOTHROW(h.device->queue().submit({enc2->finish()}));
  // Too small a buffer for the rows.
  auto small = h.device->createBuffer({"small", 512, BufferUsage::CopyDst});
  auto enc3 = h.device->createCommandEncoder();
  enc3->copyTextureToBuffer({t}, {small, 0, 256, 4}, {10, 4, 1});
  REQUIRE_THROWS_WITH(enc3->finish(), Contains("'small'"));
}

TEST_CASE("buffer writes and mapping check usage and alignment", "[validation]") {
  Harness h;
  auto b = h.device->createBuffer({"ubo", 64, BufferUsage::Uniform | BufferUsage::CopyDst});
  uint8_t data[8] = {};
  REQUIRE_THROWS_WITH(h.device->queue().writeBuffer(*b, 2, data, 4), Contains("multiples of 4"));
  REQUIRE_THROWS_WITH(h.device->queue().writeBuffer(*b, 64, data, 4), Contains("outside"));
  REQUIRE_THROWS_WITH(b->mapAsync(MapMode::Read), Contains("MAP_READ"));
}

TEST_CASE("mismatched vertex attribute types are rejected", "[validation]") {
  Harness h;
  auto pd = h.colorPipeline(TextureFormat::RGBA8Unorm);
  pd.vertex.buffers[0].attributes[1].format = VertexFormat::Uint32x4; // shader declares vec4f
  REQUIRE_THROWS_WITH(h.device->createRenderPipeline(pd), Contains("@location(1)"));
  auto pd2 = h.colorPipeline(TextureFormat::RGBA8Unorm);
  pd2.vertex.buffers[0].attributes.pop_back();
  REQUIRE_THROWS_WITH(h.device->createRenderPipeline(pd2), Contains("no attribute"));
}

TEST_CASE("a vertex buffer bound for a full-screen pass warns once", "[validation][warning]") {
  Harness h;
  auto target = h.target(4, 4);
  RenderPipelineDescriptor pd;
  pd.label = "post";
  pd.vertex.module = h.module;
  pd.vertex.entryPoint = "vs_fullscreen";
  pd.fragment = FragmentState{h.module, "fs_ones", {{TextureFormat::RGBA8Unorm}}};
  auto vb = h.vertices(quad(-1, -1, 1, 1, 0, 1, 1, 1, 1));
  std::vector<Warning> seen;
  h.device->errors().setWarningCallback([&](const Warning& w) { seen.push_back(w); });
  for (int i = 0; i < 3; ++i) h.draw(target, pd, vb, 3);
  REQUIRE(seen.size() == 1);
  REQUIRE(seen[0].code == "vertex-buffer-unused");
  REQUIRE_THAT(seen[0].message, Contains("'post'"));
}

TEST_CASE("a layout-auto pipeline accepts only bind groups made from its own layouts",
          "[validation]") {
  Harness h;
  auto target = h.target(4, 4);
  auto pd = h.colorPipeline(TextureFormat::RGBA8Unorm, "vs_color", "fs_sample_texture");
  auto a = h.device->createRenderPipeline(pd);
  auto b = h.device->createRenderPipeline(pd); // same descriptor, its own derived layouts
  TextureDescriptor td;
  td.size = {2, 2, 1};
  td.format = TextureFormat::RGBA8Unorm;
  td.usage = TextureUsage::TextureBinding;
  BindGroupEntry te, se;
  te.binding = 0, te.textureView = h.device->createTexture(td)->createView();
  se.binding = 1, se.sampler = h.device->createSampler();
  auto group = h.device->createBindGroup({"made for a", a->getBindGroupLayout(0), {te, se}});
  auto record = [&](const std::shared_ptr<RenderPipeline>& p) {
    auto enc = h.device->createCommandEncoder();
    RenderPassColorAttachment ca = clearStore(target);
    auto pass = enc->beginRenderPass({"p", {ca}, {}});
    pass->setPipeline(p);
    pass->setBindGroup(0, group);
    pass->setVertexBuffer(0, h.vertices(quad(-1, -1, 1, 1, 0, 0, 0, 0, 1)));
    pass->draw(6);
    pass->end();
    return enc->finish();
  };
  REQUIRE_NOTHROW(record(a));
  REQUIRE_THROWS_WITH(record(b), Contains("'made for a'") && Contains("getBindGroupLayout"));
}
