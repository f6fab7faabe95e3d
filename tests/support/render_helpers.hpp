// Test harness: a device, the test shader module, and short-hands for targets, vertex buffers,
// pipelines and readback (through copyTextureToBuffer + mapAsync, the WebGPU path).
#pragma once
#include "core/image.hpp"
#include "raster/rasterizer.hpp"
#include "shading/shaders/test_shaders.hpp"

#include <functional>
#include <memory>
#include <vector>

namespace tessera::test {

// 8 floats per vertex: clip position xyzw, colour rgba.
struct ColorVertex {
  float x, y, z, w, r, g, b, a;
};

struct Harness {
  std::unique_ptr<Device> device;
  std::shared_ptr<ShaderModule> module;

  explicit Harness(uint32_t threads = 1, bool simd = true);
  std::shared_ptr<Texture> target(uint32_t w, uint32_t h,
                                  TextureFormat f = TextureFormat::RGBA8Unorm, uint32_t samples = 1,
                                  uint32_t extraUsage = 0);
  std::shared_ptr<Buffer> vertices(const std::vector<ColorVertex>& v);
  std::shared_ptr<Buffer> buffer(const void* data, size_t bytes, uint32_t usage);
  // A pipeline with the colour vertex layout (buffer 0: position + colour).
  RenderPipelineDescriptor colorPipeline(TextureFormat format, const std::string& vs = "vs_color",
                                         const std::string& fs = "fs_color");
  // Renders `count` vertices of `vb` with `pd` into `color` (cleared to `clear`), optionally with
  // a depth attachment cleared to `depthClear`. `extra` can record more state before the draw.
  void draw(const std::shared_ptr<Texture>& color, const RenderPipelineDescriptor& pd,
            const std::shared_ptr<Buffer>& vb, uint32_t count, Color clear = {0, 0, 0, 0},
            const std::shared_ptr<Texture>& depth = nullptr, float depthClear = 1.0f,
            const std::function<void(RenderPassEncoder&)>& extra = {});
  // Renders `count` vertices of `vb` with `pd` into the multisampled `ms` (cleared to 0, then
  // discarded), resolved into `resolve`.
  void drawResolved(const std::shared_ptr<Texture>& ms, const std::shared_ptr<Texture>& resolve,
                    const RenderPipelineDescriptor& pd, const std::shared_ptr<Buffer>& vb,
                    uint32_t count);
  Image read(const std::shared_ptr<Texture>& t, uint32_t mip = 0);
  // Raw texel bytes of mip 0 through copyTextureToBuffer (rows unpadded).
  std::vector<uint8_t> readBytes(const std::shared_ptr<Texture>& t);
};

// A colour attachment on `t` that clears to `clear` and stores.
RenderPassColorAttachment clearStore(const std::shared_ptr<Texture>& t, Color clear = {0, 0, 0, 0});

// A quad of two triangles covering the clip-space rectangle [x0,x1]x[y0,y1] at depth z.
std::vector<ColorVertex> quad(float x0, float y0, float x1, float y1, float z, float r, float g,
                              float b, float a);

} // namespace tessera::test
