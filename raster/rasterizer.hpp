// The tile-based rasterizer: a RenderBackend for core's Device. createDevice() is the usual way
// to get a device that renders.
#pragma once
#include "core/device.hpp"
#include "raster/options.hpp"
#include "raster/stats.hpp"

#include <memory>

namespace tessera {

class PixelHistoryRecorder;

class TileRasterizer : public RenderBackend {
public:
  explicit TileRasterizer(const RasterOptions& options);
  ~TileRasterizer() override;
  void executeRenderPass(Device& device, const RenderPassCommand& pass) override;
  bool exactTexelWeights() const override { return options_.exactTexelWeights; }
  RasterOptions& options() { return options_; }
  // Time and counts per stage, accumulated over every pass since the last reset.
  RasterStats& stats() { return stats_; }
  // Installs a pixel-history recorder (null removes it); tiles then run serially.
  void setPixelHistory(PixelHistoryRecorder* h) { history_ = h; }
  // Splits the tiles' time into rasterization, fragment shading and output merge (RasterStats),
  // from timestamps around the shader call and the merge of a sample of batches. Off by
  // default: the timestamps cost about 1% of a full-screen pass.
  void setStageTiming(bool on) { stageTiming_ = on; }

private:
  RasterOptions options_;
  RasterStats stats_;
  PixelHistoryRecorder* history_ = nullptr;
  bool stageTiming_ = false;
  struct Workers;
  std::unique_ptr<Workers> workers_;
  // Per-pass working memory (vertices, triangles, bins) kept between passes, so a frame does not
  // map and fault in tens of MiB again for every pass; it holds the largest pass's needs.
  struct Scratch;
  std::unique_ptr<Scratch> scratch_;
};

std::unique_ptr<Device> createDevice(const RasterOptions& options = {},
                                     const DeviceDescriptor& desc = {});
// The rasterizer behind a device made by createDevice (null for other backends).
TileRasterizer* rasterizerOf(Device& device);

} // namespace tessera
