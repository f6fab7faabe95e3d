// Covered fragments packed 16 to a batch, with no helper lanes, for the fragment entry points
// that allow it (EntryPoint::packsLanes). A quad batch is interpolated as whole quads, the
// derivatives of the entry point's one differentiated input are taken over them, and then only
// its covered lanes come here (shadeQuads); every 16 of them are shaded and merged as one batch
// (shadePackedLanes, lane_pool.cpp). In the PBR spheres' forward pass 38% of the quads' lanes
// are helpers. Internal to the rasterizer: the tile kernel's.
#pragma once
#include "core/cpu_features.hpp"
#include "core/limits.hpp"
#include "raster/options.hpp"
#include "raster/pass_context.hpp"
#include "raster/stats.hpp"

#include <bit>
#include <cstdint>
#include <cstring>
#if defined(__GNUC__) && !defined(__clang__) && defined(__x86_64__)
#include <immintrin.h>
#endif

namespace tessera::raster {

struct LanePool {
  static constexpr int kBatch = 16;
  // At most 15 fragments wait between batches (16 are shaded as soon as they are there), and a
  // quad batch brings at most 16.
  static constexpr int kCapacity = 2 * kBatch;
  int n = 0; // waiting fragments
  // Their draw and facing (a batch has one binding table and one front_facing), and whether the
  // early depth test ran on them (QuadBatch::depthTested, the same for a whole draw).
  uint32_t draw = 0;
  bool front = true, depthTested = false;
  // The pixels of waiting fragments: bit x - tileX of pending[y - tileY]. A quad that covers one
  // has the pool shaded first, as a quad batch is when a later quad covers its pixels, so that
  // each early depth test and merge sees the depth buffer it would see triangle by triangle.
  static_assert(kTileSize == 64, "a tile row of pixels is one 64-bit word");
  int tileX = 0, tileY = 0;
  uint64_t pending[kTileSize] = {};
  // Per fragment: its pixel, @builtin(position).z and .w, its triangle's depth bias, its inputs,
  // and the derivatives of EntryPoint::derivativeInput (all four components).
  alignas(64) int32_t x[kCapacity], y[kCapacity];
  alignas(64) float z[kCapacity], invW[kCapacity], depthBias[kCapacity];
  alignas(64) float inputs[kMaxInterStageLocations][4][kCapacity];
  alignas(64) float ddx[4][kCapacity], ddy[4][kCapacity];

  // The waiting pixels among the quad at (qx, qy) (quads are aligned, so inside the tile), as
  // bit p for its pixel (p & 1, p >> 1).
  uint32_t pendingIn(int qx, int qy) const {
    const int col = qx - tileX, row = qy - tileY;
    return (uint32_t(pending[row] >> col) & 3u) | (uint32_t(pending[row + 1] >> col) & 3u) << 2;
  }
  // Whether a pixel of the 8x8 block at (bx, by), inside the tile, is waiting.
  bool pendingInBlock(int bx, int by) const {
    uint64_t rows = 0;
    for (int r = 0; r < 8; ++r) rows |= pending[by - tileY + r];
    return ((rows >> (bx - tileX)) & 0xFFu) != 0;
  }
};

// Shades and merges the first m waiting fragments (m = kBatch, or m = n for the last ones of a
// draw or before a quad that covers one) and moves the rest to the front; counts the batch in
// work.packedBatches and, with stage timing, samples its time as shadeQuads does. Compiled per
// ISA (lane_pool.cpp).
void shadePackedLanes(PassContext& pc, LanePool& pool, int m, bool stageTiming, FragmentWork& work,
                      StageTicks& ticks);

#if defined(__GNUC__) && !defined(__clang__) && defined(__x86_64__)
[[gnu::target("avx512f")]] inline void compressLanesV4(const void* src, uint32_t mask, void* dst) {
  _mm512_storeu_si512(dst, _mm512_maskz_compress_epi32(__mmask16(mask), _mm512_loadu_si512(src)));
}
#endif
// The 4-byte lanes of src (16 of them) whose bit is set in mask, in lane order, stored from dst
// on. On x86-64-v4 one compress writes all 16 lanes (those past the count are don't-care, and
// the pool has room for them); elsewhere a loop over the set bits.
[[gnu::always_inline]] inline void compressLanes(const void* src, uint32_t mask, void* dst) {
#if defined(__GNUC__) && !defined(__clang__) && defined(__x86_64__)
  if (kCpuIsV4) return compressLanesV4(src, mask, dst);
#endif
  uint32_t from[LanePool::kBatch], to[LanePool::kBatch];
  std::memcpy(from, src, sizeof from);
  int k = 0;
  for (uint32_t m = mask; m; m &= m - 1) to[k++] = from[std::countr_zero(m)];
  std::memcpy(dst, to, size_t(k) * sizeof to[0]);
}

} // namespace tessera::raster
