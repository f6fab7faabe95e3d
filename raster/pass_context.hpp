// What the tiles of one render pass share: the attachments' addressing, the pass's sample
// positions and options (PassContext), and the stage-timing clock (TileRasterizer::
// setStageTiming). Internal to the rasterizer: render_pass.cpp fills it, the tile kernel reads it.
#pragma once
#include "core/commands.hpp"
#include "core/limits.hpp"
#include "core/resources.hpp"
#include "raster/pixel_history.hpp"
#include "raster/primitives.hpp"

#include <chrono>
#include <cstddef>
#include <cstdint>
#include <vector>
#if defined(__x86_64__)
#include <x86intrin.h>
#endif

namespace tessera::raster {

// A tile's timestamp sums (stage timing): its whole run, its clear, and the timed batches'
// shader calls and merges, for quad batches and for batches of packed lanes (lane_pool.hpp).
struct StageTicks {
  uint64_t tile = 0, clear = 0, shade = 0, merge = 0, timedBatches = 0;
  uint64_t packedShade = 0, packedMerge = 0, timedPacked = 0;
};

// Stage timing (TileRasterizer::setStageTiming): a cheap timestamp, used only as shares of the
// tiles' wall time, so its unit does not matter (the TSC on x86-64: a read costs tens of
// cycles, where a clock call costs about 20 ns).
inline uint64_t stageTicks() {
#if defined(__x86_64__)
  return __rdtsc();
#else
  return uint64_t(std::chrono::steady_clock::now().time_since_epoch().count());
#endif
}
// One batch in this many is timed (the first of a tile, then every 8th): three timestamps on
// every batch would add about a quarter to a full-screen pass's ~380 cycles per batch.
constexpr uint64_t kStageSampleEvery = 8;
// Adds the time from `start` to its end of scope to *sum, if set (the merge has several
// returns).
struct MergeClock {
  uint64_t* sum;
  uint64_t start;
  ~MergeClock() {
    if (sum) *sum += stageTicks() - start;
  }
};

struct Attachment {
  Texture* tex = nullptr;
  uint32_t level = 0, layer = 0;
  TextureFormat format = TextureFormat::Undefined;
  bool unorm = false;
  // Addressing of the one subresource a pass writes, resolved at the pass start.
  std::byte* base = nullptr;
  size_t width = 0, samples = 1, texelBytes = 0;
  // A row's and a pixel's bytes (width x samples x texelBytes, samples x texelBytes): the offset
  // is then two independent products, where ((y width + x) samples + s) texelBytes chained three
  // (the merge and the early depth test address a texel per lane).
  size_t rowBytes = 0, pixelBytes = 0;
  std::byte* at(int x, int y, uint32_t s) const {
    return base + size_t(y) * rowBytes + size_t(x) * pixelBytes + size_t(s) * texelBytes;
  }
};

struct PassContext {
  const RenderPassCommand* pass;
  std::vector<DrawData>& draws;
  Attachment colors[kMaxColorAttachments];
  uint32_t colorCount = 0;
  Attachment depth;
  bool depthAspect = false,
       stencilAspect = false; // the depth attachment has them (set once per pass)
  uint32_t samples = 1;
  uint32_t subpixelBits = 8;
  int64_t sampleX[4], sampleY[4]; // sample offsets within a pixel, fixed point
  // Their extent over the pass's samples, set with them: setup's bounding boxes and the tile
  // kernel's block tests use it.
  int64_t sampleMinX = 0, sampleMaxX = 0, sampleMinY = 0, sampleMaxY = 0;
  bool simd = true;
  PixelHistoryRecorder* history = nullptr;
  int debugPixel[2] = {-1, -1};
  bool stageTiming = false;
  bool packLanes = true;    // RasterOptions::packLanes
  bool blockShading = true; // RasterOptions::blockShading
  bool earlyDepth = true;   // RasterOptions::earlyDepth
};

// The widest texel of any attachment format (rgba32float).
constexpr size_t kMaxTexelBytes = 16;

} // namespace tessera::raster
