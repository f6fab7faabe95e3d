// Executes one render pass: load ops, vertex stage and setup per draw, binning into 64x64 tiles,
// tiles rasterized in parallel (each in primitive order, so results never depend on the thread
// count), then MSAA resolve and store ops.
#include "raster/binning.hpp"
#include "raster/output_merge.hpp"
#include "raster/pass_context.hpp"
#include "raster/pixel_history.hpp"
#include "raster/rasterizer.hpp"
#include "raster/stages.hpp"
#include "raster/tile_kernel.hpp"

#include <algorithm>
#include <chrono>
#include <cstring>
#include <fmt/format.h>
#include <tbb/global_control.h>
#include <tbb/parallel_for.h>
#include <tbb/task_arena.h>
#include <thread>

namespace tessera {

using namespace raster;

struct TileRasterizer::Workers {
  explicit Workers(uint32_t n) : threads(n), arena(int(n)) {}
  uint32_t threads;
  tbb::task_arena arena;
};

// Each draw's geometry: its triangles after clipping and setup, in primitive order.
struct DrawGeometry {
  TriangleList tris;
  uint64_t clipped = 0, culled = 0, vertices = 0;
  double vertexMs = 0, setupMs = 0, binMs = 0;
};
struct TileRasterizer::Scratch {
  std::vector<DrawData> draws;
  std::vector<DrawGeometry> geo;
  // What a draw's setup needs only while it runs (the assembled primitives and the vertices in
  // framebuffer space), one per worker thread, reused draw after draw: one per draw held 5 MB of
  // screen vertices in the PBR frame (no time difference was measurable).
  // A worker waiting in a draw's vertex stage may run another draw's geometry whole, but these
  // are filled only after the vertex shading, so the two never hold them at once.
  struct SetupScratch {
    std::vector<AssembledPrimitive> prims;
    ScreenVertexCache screen;
  };
  std::vector<SetupScratch> setup;
  // Per chunk of consecutive draws (see the geometry phase), per tile: the chunk's triangles in
  // primitive order. A tile's list is its chunks' lists in chunk order.
  std::vector<std::vector<std::vector<const Triangle*>>> bins;
  std::vector<size_t> chunkEnd; // one past each chunk's last draw
  // Per worker: the tile's lists, one per chunk (tile_kernel.hpp's TileLists).
  std::vector<std::vector<const std::vector<const Triangle*>*>> tileLists;
  std::vector<FragmentWork> tileWork; // per tile, summed into the stats after
  std::vector<StageTicks> tileTicks;  // per tile, with stage timing on
};

TileRasterizer::TileRasterizer(const RasterOptions& o) : options_(o) {
  uint32_t n = o.threads ? o.threads : std::max(1u, std::thread::hardware_concurrency());
  options_.threads = n;
  workers_ = std::make_unique<Workers>(n);
  scratch_ = std::make_unique<Scratch>();
}
TileRasterizer::~TileRasterizer() = default;

std::unique_ptr<Device> createDevice(const RasterOptions& options, const DeviceDescriptor& desc) {
  return std::make_unique<Device>(std::make_unique<TileRasterizer>(options), desc);
}

TileRasterizer* rasterizerOf(Device& device) {
  return dynamic_cast<TileRasterizer*>(&device.backend());
}

namespace {

double msSince(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
}

// WebGPU's standard 4x sample positions (spec "Multisampling"), in pixel units.
constexpr float kSamplePos4[4][2] = {
    {0.375f, 0.125f}, {0.875f, 0.375f}, {0.125f, 0.625f}, {0.625f, 0.875f}};

bool isUnorm(TextureFormat f) {
  switch (f) {
  case TextureFormat::R8Unorm:
  case TextureFormat::RG8Unorm:
  case TextureFormat::RGBA8Unorm:
  case TextureFormat::RGBA8UnormSrgb:
  case TextureFormat::BGRA8Unorm:
  case TextureFormat::BGRA8UnormSrgb:
  case TextureFormat::RGB10A2Unorm:
    return true;
  default:
    return false;
  }
}

// Fills a subresource with one encoded texel: the texel is repeated into a block, the block
// copied over the storage (a per-texel call would cost as much as shading a simple pass).
void fillWithTexel(std::vector<std::byte>& sub, const std::byte* texel, size_t texelBytes) {
  constexpr size_t kBlockTexels = 1024; // a 4-16 KiB block: large copies, still in L1/L2
  std::vector<std::byte> block(kBlockTexels * texelBytes);
  for (size_t i = 0; i < kBlockTexels; ++i)
    std::memcpy(block.data() + i * texelBytes, texel, texelBytes);
  for (size_t off = 0; off < sub.size(); off += block.size())
    std::memcpy(sub.data() + off, block.data(), std::min(block.size(), sub.size() - off));
}

Attachment attachmentOf(const TextureView& v) {
  Attachment a;
  a.tex = &v.texture();
  a.level = v.baseMipLevel();
  a.layer = v.baseArrayLayer();
  a.format = v.format();
  a.unorm = isUnorm(v.format());
  a.base = a.tex->texel(a.level, a.layer, 0, 0);
  a.width = a.tex->mipWidth(a.level);
  a.samples = a.tex->sampleCount();
  a.texelBytes = a.tex->texelBytes();
  a.pixelBytes = a.samples * a.texelBytes, a.rowBytes = a.width * a.pixelBytes;
  return a;
}

// A clear load op deferred to the tiles: one tile row of the clear texel (every sample).
struct TileClear {
  Attachment att;
  std::vector<std::byte> row; // kTileSize pixels x samples texels
};
TileClear tileClearOf(const Attachment& a, const std::byte* texel) {
  TileClear c{a, std::vector<std::byte>(size_t(kTileSize) * a.samples * a.texelBytes)};
  for (size_t off = 0; off < c.row.size(); off += a.texelBytes)
    std::memcpy(c.row.data() + off, texel, a.texelBytes);
  return c;
}
// Fills the pixels [x0, x1] x [y0, y1] (within one tile) of the attachment with the clear texel.
void clearTile(const TileClear& c, int x0, int y0, int x1, int y1) {
  const size_t bytes = size_t(x1 - x0 + 1) * c.att.samples * c.att.texelBytes;
  for (int y = y0; y <= y1; ++y) std::memcpy(c.att.at(x0, y, 0), c.row.data(), bytes);
}

} // namespace

void TileRasterizer::executeRenderPass(Device& device, const RenderPassCommand& pass) {
  PassContext pc{&pass, scratch_->draws};
  pc.samples = pass.sampleCount;
  pc.subpixelBits = options_.subpixelBits;
  pc.simd = options_.simd;
  pc.packLanes = options_.packLanes;
  pc.blockShading = options_.blockShading;
  pc.earlyDepth = options_.earlyDepth;
  pc.history = history_;
  pc.debugPixel[0] = options_.debugPixelX, pc.debugPixel[1] = options_.debugPixelY;
  pc.stageTiming = stageTiming_;
  if (pc.debugPixel[0] >= 0) pc.simd = false; // the debugged pixel runs the scalar reference path
  const int64_t S = int64_t(1) << pc.subpixelBits;
  if (pc.samples == 1)
    pc.sampleX[0] = pc.sampleY[0] = S / 2;
  else
    for (int s = 0; s < 4; ++s)
      pc.sampleX[s] = int64_t(kSamplePos4[s][0] * S),
      pc.sampleY[s] = int64_t(kSamplePos4[s][1] * S);
  pc.sampleMinX = pc.sampleMaxX = pc.sampleX[0], pc.sampleMinY = pc.sampleMaxY = pc.sampleY[0];
  for (uint32_t s = 1; s < pc.samples; ++s) {
    pc.sampleMinX = std::min(pc.sampleMinX, pc.sampleX[s]);
    pc.sampleMaxX = std::max(pc.sampleMaxX, pc.sampleX[s]);
    pc.sampleMinY = std::min(pc.sampleMinY, pc.sampleY[s]);
    pc.sampleMaxY = std::max(pc.sampleMaxY, pc.sampleY[s]);
  }
  ++stats_.passes;
  if (pc.history) pc.history->beginPass(pass.descriptor.label);

  // Load ops. A clear covering a whole attachment is done tile by tile: each tile fills its own
  // rectangle just before rasterizing it, so clears run on every worker and leave the tile's
  // lines in cache for the fragments that follow. Attachments the tiles do not cover exactly
  // (never, for a valid pass) are cleared here.
  std::vector<TileClear> tileClears;
  const auto clearLater = [&](const Attachment& a, const std::byte* texel) {
    if (a.width == pass.width && a.tex->mipHeight(a.level) == pass.height) {
      tileClears.push_back(tileClearOf(a, texel));
      return;
    }
    fillWithTexel(a.tex->subresource(a.level, a.layer), texel, a.texelBytes);
  };
  const auto& desc = pass.descriptor;
  pc.colorCount = uint32_t(desc.colorAttachments.size());
  for (size_t i = 0; i < desc.colorAttachments.size(); ++i) {
    const auto& ca = desc.colorAttachments[i];
    if (!ca) continue;
    pc.colors[i] = attachmentOf(*ca->view);
    if (ca->loadOp == LoadOp::Clear) {
      Color c = ca->clearValue.value_or(Color{});
      float v[4] = {float(c.r), float(c.g), float(c.b), float(c.a)};
      std::byte texel[kMaxTexelBytes] = {};
      encodeTexel(pc.colors[i].format, v, texel);
      clearLater(pc.colors[i], texel);
    }
  }
  if (desc.depthStencilAttachment) {
    const auto& da = *desc.depthStencilAttachment;
    pc.depth = attachmentOf(*da.view);
    const FormatInfo& fi = formatInfo(pc.depth.format);
    pc.depthAspect = fi.isDepth, pc.stencilAspect = fi.hasStencil;
    Texture& t = *pc.depth.tex;
    bool clearDepth = fi.isDepth && da.depthLoadOp == LoadOp::Clear;
    bool clearStencil = fi.hasStencil && da.stencilLoadOp == LoadOp::Clear;
    auto& sub = t.subresource(pc.depth.level, pc.depth.layer);
    float v[4] = {da.depthClearValue, 0, 0, 0};
    if (clearDepth && (clearStencil || !fi.hasStencil)) {
      // Every aspect cleared: one texel pattern for the whole subresource.
      std::byte texel[kMaxTexelBytes] = {};
      encodeTexel(pc.depth.format, v, texel);
      if (clearStencil) encodeStencil(pc.depth.format, uint8_t(da.stencilClearValue), texel);
      clearLater(pc.depth, texel);
    } else if (clearDepth || clearStencil) {
      for (size_t off = 0; off < sub.size(); off += t.texelBytes()) {
        if (clearDepth) encodeTexel(pc.depth.format, v, sub.data() + off);
        if (clearStencil)
          encodeStencil(pc.depth.format, uint8_t(da.stencilClearValue), sub.data() + off);
      }
    }
  }

  // Vertex stage, clipping and setup, draw by draw (primitive order is submission order).
  // Per-draw buffers keep their capacity from pass to pass and frame to frame (the lists only
  // grow), so repeated frames neither reallocate nor fault in fresh pages; everything else of a
  // DrawData starts fresh.
  const size_t drawCount = pass.draws.size();
  if (pc.draws.size() < drawCount) pc.draws.resize(drawCount);
  for (size_t i = 0; i < drawCount; ++i) {
    DrawData& d = pc.draws[i];
    auto keep = std::move(d.vertices);
    keep.clear();
    d = DrawData{};
    d.vertices = std::move(keep);
  }
  SetupContext sctx{pass.width,    pass.height,   pc.subpixelBits, pc.depth.format, pc.history,
                    pc.sampleMinX, pc.sampleMaxX, pc.sampleMinY,   pc.sampleMaxY};
  // Draws run their geometry in chunks of consecutive draws, in parallel, each draw into its own
  // triangle list, which its chunk's task then bins into the chunk's bins (raster/binning.hpp)
  // while the triangles are still in cache; with a pixel-history recorder, serially, as one
  // chunk. Chunk lists joined in chunk order keep primitive order in each tile. Against binning
  // after the geometry on one thread (2% of the PBR spheres' frame, the other worker idle): PBR
  // frame 0.976 (5 alternated rounds).
  const int tilesX = int((pass.width + kTileSize - 1) / kTileSize);
  const int tilesY = int((pass.height + kTileSize - 1) / kTileSize);
  const size_t tileCount = size_t(tilesX) * tilesY;
  const bool parallelGeometry = workers_->threads > 1 && !pc.history && drawCount > 1;
  // Four chunks per worker: their costs are estimated (below), so a few per worker even out the
  // load; each chunk holds a list per tile, so not many more.
  const size_t chunkCount =
      parallelGeometry ? std::min(drawCount, size_t(4 * workers_->threads)) : 1;
  auto& bins = scratch_->bins;
  if (bins.size() < chunkCount) bins.resize(chunkCount);
  for (size_t c = 0; c < chunkCount; ++c) {
    if (bins[c].size() < tileCount) bins[c].resize(tileCount); // grow only, as the draw lists
    for (size_t ti = 0; ti < tileCount; ++ti) bins[c][ti].clear();
  }
  // Chunk boundaries at equal shares of the draws' vertex counts (each instance counted), the
  // geometry's cost as far as it is known before running it.
  std::vector<size_t>& chunkEnd = scratch_->chunkEnd;
  chunkEnd.assign(chunkCount, drawCount);
  {
    const auto cost = [&](size_t i) {
      const DrawCommand& c = pass.draws[i];
      return double(c.count) * double(c.instanceCount) + 1.0;
    };
    double total = 0, sum = 0;
    for (size_t i = 0; i < drawCount; ++i) total += cost(i);
    size_t c = 0;
    for (size_t i = 0; i < drawCount && c + 1 < chunkCount; ++i) {
      sum += cost(i);
      // Each chunk keeps at least one draw: the draws left fill the chunks left.
      if (sum >= total * double(c + 1) / double(chunkCount) ||
          drawCount - (i + 1) == chunkCount - (c + 1))
        chunkEnd[c++] = i + 1;
    }
  }
  std::vector<DrawGeometry>& geo = scratch_->geo;
  if (geo.size() < drawCount) geo.resize(drawCount);
  scratch_->setup.resize(size_t(workers_->arena.max_concurrency()));
  for (size_t i = 0; i < drawCount; ++i) {
    DrawGeometry& g = geo[i];
    g.tris.clear(), g.clipped = g.culled = g.vertices = 0, g.vertexMs = g.setupMs = 0;
  }
  auto geometry = [&](size_t i) {
    DrawData& d = pc.draws[i];
    d.cmd = &pass.draws[i];
    d.pipeline = pass.draws[i].pipeline.get();
    d.merge = planMerge(pc, *d.pipeline);
    auto tv = std::chrono::steady_clock::now();
    Scratch::SetupScratch& sc =
        scratch_->setup[size_t(tbb::this_task_arena::current_thread_index())];
    runVertexStage(d, workers_->threads, pc.simd, sc.prims);
    geo[i].vertexMs = msSince(tv);
    geo[i].vertices = d.vertices.size() / d.stride;
    auto ts = std::chrono::steady_clock::now();
    prepareScreenVertices(d, sctx, sc.screen);
    setupPrimitives(d, uint32_t(i), sc.prims, sctx, sc.screen, geo[i].tris, geo[i].clipped,
                    geo[i].culled);
    geo[i].setupMs = msSince(ts);
  };
  const auto chunk = [&](size_t c) {
    for (size_t i = c ? chunkEnd[c - 1] : 0; i < chunkEnd[c]; ++i) {
      geometry(i);
      auto tb = std::chrono::steady_clock::now();
      binTriangles(geo[i].tris, tilesX, pc.subpixelBits, bins[c]);
      geo[i].binMs = msSince(tb);
    }
  };
  auto tg = std::chrono::steady_clock::now();
  workers_->arena.execute([&] {
    if (chunkCount > 1)
      tbb::parallel_for(size_t(0), chunkCount, [&](size_t c) { chunk(c); });
    else
      chunk(0);
  });
  double geometryWall = msSince(tg), vsum = 0, ssum = 0, bsum = 0;
  size_t total = 0;
  for (size_t i = 0; i < drawCount; ++i) {
    const DrawGeometry& g = geo[i];
    total += g.tris.size(), vsum += g.vertexMs, ssum += g.setupMs, bsum += g.binMs;
    stats_.trianglesClipped += g.clipped, stats_.trianglesCulled += g.culled,
        stats_.vertices += g.vertices;
    stats_.draws++;
  }
  // Stage times are the wall time of the geometry phase split by the stages' shares.
  const double stagesSum = vsum + ssum + bsum;
  const double vertexMs = stagesSum > 0 ? geometryWall * vsum / stagesSum : 0,
               binMs = stagesSum > 0 ? geometryWall * bsum / stagesSum : 0,
               setupMs = geometryWall - vertexMs - binMs;
  for (size_t i = 0; i < drawCount; ++i)
    if (const DrawData& d = pc.draws[i];
        d.webglDepthTriangles && !d.pipeline->descriptor().primitive.unclippedDepth)
      device.errors().warnOnce(
          "near-plane-minus-one", d.pipeline->label(),
          fmt::format("draw with pipeline {} has {} triangles wholly at -w <= z < 0, which WebGPU "
                      "clips (clip-space Z is "
                      "[0, 1], not WebGL's [-1, 1]); if the projection came from a WebGL library, "
                      "build it with a "
                      "[0, 1]-depth helper such as glm::perspectiveRH_ZO (tessera::perspectiveZO)",
                      describe(d.pipeline->label()), d.webglDepthTriangles));
  stats_.vertexMs += vertexMs;
  stats_.setupMs += setupMs;
  stats_.binMs += binMs;
  stats_.triangles += total;

  auto& tileWork = scratch_->tileWork;
  if (tileWork.size() < tileCount) tileWork.resize(tileCount);
  auto& tileTicks = scratch_->tileTicks;
  if (pc.stageTiming && tileTicks.size() < tileCount) tileTicks.resize(tileCount);
  auto& tileLists = scratch_->tileLists;
  tileLists.resize(size_t(workers_->arena.max_concurrency()));

  // Tile rasterization.
  auto tr = std::chrono::steady_clock::now();
  // worker: the thread's slot in the arena (0 on the serial path, which runs outside it).
  auto doTile = [&](size_t ti, size_t worker) {
    int tx = int(ti % tilesX), ty = int(ti / tilesX);
    int x0 = tx * kTileSize, y0 = ty * kTileSize;
    int x1 = std::min<int>(x0 + kTileSize, int(pass.width)) - 1;
    int y1 = std::min<int>(y0 + kTileSize, int(pass.height)) - 1;
    const uint64_t start = pc.stageTiming ? stageTicks() : 0;
    for (const TileClear& c : tileClears) clearTile(c, x0, y0, x1, y1);
    const uint64_t cleared = pc.stageTiming ? stageTicks() : 0;
    // The tile's lists, in chunk order, read in place (joining them into one list measured the
    // same, and copied every pointer).
    auto& lists = tileLists[worker];
    lists.resize(chunkCount);
    for (size_t c = 0; c < chunkCount; ++c) lists[c] = &bins[c][ti];
    StageTicks ticks;
    tileWork[ti] = rasterizeTile(pc, lists, x0, y0, x1, y1, ticks);
    if (pc.stageTiming) {
      ticks.tile = stageTicks() - start, ticks.clear = cleared - start;
      tileTicks[ti] = ticks;
    }
  };
  // Pixel history needs events in primitive order across the frame: run tiles serially then.
  if (workers_->threads > 1 && !pc.history)
    workers_->arena.execute([&] {
      tbb::parallel_for(size_t(0), tileCount, [&](size_t ti) {
        doTile(ti, size_t(tbb::this_task_arena::current_thread_index()));
      });
    });
  else
    for (size_t ti = 0; ti < tileCount; ++ti) doTile(ti, 0);
  const double tilesMs = msSince(tr);
  stats_.rasterMs += tilesMs;
  for (size_t ti = 0; ti < tileCount; ++ti) stats_.fragments += tileWork[ti];
  if (pc.stageTiming) {
    // Each tile's timed batches stand for all of its batches; the rest of the tile's time is
    // rasterization. The tiles' wall time is then split by the threads' shares. Each timed
    // interval also holds one timestamp read, which is taken out (the least of 16 back-to-back
    // pairs): about 40 cycles, a tenth of a full-screen batch.
    uint64_t readCost = ~uint64_t(0);
    for (int i = 0; i < 16; ++i) {
      const uint64_t a = stageTicks(), b = stageTicks();
      readCost = std::min(readCost, b - a);
    }
    const auto net = [&](uint64_t ticks, uint64_t intervals) {
      const double reads = double(readCost) * double(intervals);
      return std::max(0.0, double(ticks) - reads);
    };
    double total = 0, shade = 0, merge = 0;
    for (size_t ti = 0; ti < tileCount; ++ti) {
      const StageTicks& k = tileTicks[ti];
      const double scale =
          k.timedBatches ? double(tileWork[ti].batches) / double(k.timedBatches) : 0.0;
      const double packedScale =
          k.timedPacked ? double(tileWork[ti].packedBatches) / double(k.timedPacked) : 0.0;
      total += double(k.tile);
      shade +=
          net(k.shade, k.timedBatches) * scale + net(k.packedShade, k.timedPacked) * packedScale;
      merge += net(k.merge, k.timedBatches) * scale +
               net(k.packedMerge, k.timedPacked) * packedScale + double(k.clear);
    }
    if (total > 0) {
      shade = std::min(shade, total), merge = std::min(merge, total - shade);
      stats_.shadeMs += tilesMs * shade / total, stats_.mergeMs += tilesMs * merge / total;
      stats_.coverageMs += tilesMs * (total - shade - merge) / total;
    }
  }

  // Resolve and store ops.
  auto tz = std::chrono::steady_clock::now();
  for (size_t i = 0; i < desc.colorAttachments.size(); ++i) {
    const auto& ca = desc.colorAttachments[i];
    if (!ca) continue;
    const Attachment& src = pc.colors[i];
    if (ca->resolveTarget) {
      Attachment dst = attachmentOf(*ca->resolveTarget);
      for (uint32_t y = 0; y < pass.height; ++y)
        for (uint32_t x = 0; x < pass.width; ++x) {
          float sum[4] = {0, 0, 0, 0};
          for (uint32_t s = 0; s < src.tex->sampleCount(); ++s) {
            float v[4];
            decodeTexel(src.format, src.tex->texel(src.level, src.layer, x, y, s), v);
            for (int c = 0; c < 4; ++c) sum[c] += v[c];
          }
          for (float& c : sum) c /= float(src.tex->sampleCount());
          encodeTexel(dst.format, sum, dst.tex->texel(dst.level, dst.layer, x, y));
        }
    }
    if (ca->storeOp == StoreOp::Discard) {
      auto& sub = src.tex->subresource(src.level, src.layer);
      std::fill(sub.begin(), sub.end(), std::byte{0});
    }
  }
  if (desc.depthStencilAttachment) {
    const auto& da = *desc.depthStencilAttachment;
    const FormatInfo& fi = formatInfo(pc.depth.format);
    bool discardDepth = fi.isDepth && da.depthStoreOp == StoreOp::Discard;
    bool discardStencil = fi.hasStencil && da.stencilStoreOp == StoreOp::Discard;
    if (discardDepth || discardStencil) {
      auto& sub = pc.depth.tex->subresource(pc.depth.level, pc.depth.layer);
      float zero[4] = {0, 0, 0, 0};
      for (size_t off = 0; off < sub.size(); off += pc.depth.tex->texelBytes()) {
        if (discardDepth) encodeTexel(pc.depth.format, zero, sub.data() + off);
        if (discardStencil) encodeStencil(pc.depth.format, 0, sub.data() + off);
      }
    }
  }
  stats_.resolveMs += msSince(tz);
  if (pc.history && uint32_t(pc.history->x()) < pass.width &&
      uint32_t(pc.history->y()) < pass.height) {
    float color[4], depth[4];
    const float* c = nullptr;
    const float* d = nullptr;
    if (!desc.colorAttachments.empty() && desc.colorAttachments[0]) {
      const auto& ca = *desc.colorAttachments[0];
      Attachment a = attachmentOf(ca.resolveTarget ? *ca.resolveTarget : *ca.view);
      decodeTexel(a.format, a.tex->texel(a.level, a.layer, pc.history->x(), pc.history->y()),
                  color);
      c = color;
    }
    if (pc.depth.tex && formatInfo(pc.depth.format).isDepth) {
      decodeTexel(
          pc.depth.format,
          pc.depth.tex->texel(pc.depth.level, pc.depth.layer, pc.history->x(), pc.history->y()),
          depth);
      d = depth;
    }
    pc.history->endPass(c, d);
  }
}

} // namespace tessera
