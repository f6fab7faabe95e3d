#include "support/render_helpers.hpp"

#include <catch2/catch.hpp>
#include <cstring>

namespace tessera::test {

Harness::Harness(uint32_t threads, bool simd) {
  RasterOptions o;
  o.threads = threads;
  o.simd = simd;
  device = createDevice(o);
  module = device->createShaderModule(testShaderModule());
}

std::shared_ptr<Texture> Harness::target(uint32_t w, uint32_t h, TextureFormat f, uint32_t samples,
                                         uint32_t extra) {
  TextureDescriptor d;
  d.label = "test target";
  d.size = {w, h, 1};
  d.format = f;
  d.sampleCount = samples;
  d.usage = TextureUsage::RenderAttachment | (samples == 1 ? TextureUsage::CopySrc : 0u) | extra;
  return device->createTexture(d);
}

std::shared_ptr<Buffer> Harness::buffer(const void* data, size_t bytes, uint32_t usage) {
  auto b = device->createBuffer({"test buffer", (bytes + 3) / 4 * 4, usage | BufferUsage::CopyDst});
  std::vector<std::byte> tmp(b->size());
  std::memcpy(tmp.data(), data, bytes);
  device->queue().writeBuffer(*b, 0, tmp.data(), tmp.size());
  return b;
}

std::shared_ptr<Buffer> Harness::vertices(const std::vector<ColorVertex>& v) {
  return buffer(v.data(), v.size() * sizeof(ColorVertex), BufferUsage::Vertex);
}

RenderPipelineDescriptor Harness::colorPipeline(TextureFormat format, const std::string& vs,
                                                const std::string& fs) {
  RenderPipelineDescriptor pd;
  pd.label = "test " + vs + "/" + fs;
  pd.vertex.module = module;
  pd.vertex.entryPoint = vs;
  VertexBufferLayout l;
  l.arrayStride = sizeof(ColorVertex);
  l.attributes = {{VertexFormat::Float32x4, 0, 0}, {VertexFormat::Float32x4, 16, 1}};
  pd.vertex.buffers = {l};
  pd.fragment = FragmentState{module, fs, {{format}}};
  return pd;
}

void Harness::draw(const std::shared_ptr<Texture>& color, const RenderPipelineDescriptor& pd,
                   const std::shared_ptr<Buffer>& vb, uint32_t count, Color clear,
                   const std::shared_ptr<Texture>& depth, float depthClear,
                   const std::function<void(RenderPassEncoder&)>& extra) {
  auto pipeline = device->createRenderPipeline(pd);
  auto enc = device->createCommandEncoder();
  RenderPassDescriptor rp{"test pass", {clearStore(color, clear)}, {}};
  if (depth) {
    RenderPassDepthStencilAttachment da;
    da.view = depth->createView();
    da.depthClearValue = depthClear, da.depthLoadOp = LoadOp::Clear,
    da.depthStoreOp = StoreOp::Store;
    if (formatInfo(depth->format()).hasStencil)
      da.stencilLoadOp = LoadOp::Clear, da.stencilStoreOp = StoreOp::Store;
    rp.depthStencilAttachment = da;
  }
  auto pass = enc->beginRenderPass(rp);
  pass->setPipeline(pipeline);
  if (vb) pass->setVertexBuffer(0, vb);
  if (extra) extra(*pass);
  pass->draw(count);
  pass->end();
  device->queue().submit({enc->finish()});
}

void Harness::drawResolved(const std::shared_ptr<Texture>& ms,
                           const std::shared_ptr<Texture>& resolve,
                           const RenderPipelineDescriptor& pd, const std::shared_ptr<Buffer>& vb,
                           uint32_t count) {
  auto pipeline = device->createRenderPipeline(pd);
  auto enc = device->createCommandEncoder();
  RenderPassColorAttachment ca;
  ca.view = ms->createView();
  ca.resolveTarget = resolve->createView();
  ca.loadOp = LoadOp::Clear, ca.storeOp = StoreOp::Discard;
  auto pass = enc->beginRenderPass({"msaa", {ca}, {}});
  pass->setPipeline(pipeline);
  pass->setVertexBuffer(0, vb);
  pass->draw(count);
  pass->end();
  device->queue().submit({enc->finish()});
}

std::vector<uint8_t> Harness::readBytes(const std::shared_ptr<Texture>& t) {
  uint32_t tb = formatInfo(t->format()).bytesPerTexel;
  uint32_t row = t->width() * tb;
  uint32_t padded = (row + 255) / 256 * 256; // WebGPU's bytesPerRow alignment
  auto buf = device->createBuffer(
      {"readback", uint64_t(padded) * t->height(), BufferUsage::CopyDst | BufferUsage::MapRead});
  auto enc = device->createCommandEncoder();
  enc->copyTextureToBuffer({t, 0}, {buf, 0, padded, t->height()}, {t->width(), t->height(), 1});
  device->queue().submit({enc->finish()});
  buf->mapAsync(MapMode::Read);
  const std::byte* p = buf->getMappedRange();
  std::vector<uint8_t> out(size_t(row) * t->height());
  for (uint32_t y = 0; y < t->height(); ++y)
    std::memcpy(out.data() + size_t(y) * row, p + size_t(y) * padded, row);
  buf->unmap();
  return out;
}

Image Harness::read(const std::shared_ptr<Texture>& t, uint32_t mip) {
  if (mip != 0) return readTexture(*t, mip);
  auto bytes = readBytes(t);
  Image img;
  img.width = t->width(), img.height = t->height();
  img.rgba.resize(size_t(img.width) * img.height * 4);
  uint32_t tb = formatInfo(t->format()).bytesPerTexel;
  for (size_t i = 0; i < size_t(img.width) * img.height; ++i)
    decodeTexel(t->format(), reinterpret_cast<const std::byte*>(bytes.data() + i * tb),
                &img.rgba[i * 4]);
  return img;
}

RenderPassColorAttachment clearStore(const std::shared_ptr<Texture>& t, Color clear) {
  RenderPassColorAttachment ca;
  ca.view = t->createView();
  ca.loadOp = LoadOp::Clear, ca.storeOp = StoreOp::Store, ca.clearValue = clear;
  return ca;
}

std::vector<ColorVertex> quad(float x0, float y0, float x1, float y1, float z, float r, float g,
                              float b, float a) {
  return {{x0, y0, z, 1, r, g, b, a}, {x1, y0, z, 1, r, g, b, a}, {x1, y1, z, 1, r, g, b, a},
          {x0, y0, z, 1, r, g, b, a}, {x1, y1, z, 1, r, g, b, a}, {x0, y1, z, 1, r, g, b, a}};
}

} // namespace tessera::test
