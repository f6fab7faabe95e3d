// The tile kernel: one tile's triangles, in primitive order, walked in 8x8 blocks and 2x2
// quads, batched 16 lanes at a time and shaded and merged (quad_shading.hpp). The SIMD kernel is
// compiled per ISA; the scalar reference path (4-lane batches) stays baseline.
#include "raster/tile_kernel.hpp"
#include "raster/quad_shading.hpp"

#include <algorithm>
#include <bit>
#include <cstring>

namespace tessera::raster {

// The decisions shadeQuads' merge would otherwise make per batch (tile_kernel.hpp).
DrawData::MergePlan planMerge(const PassContext& pc, const RenderPipeline& pipe) {
  const auto& desc = pipe.descriptor();
  const DepthStencilState* ds = desc.depthStencil ? &*desc.depthStencil : nullptr;
  const auto* dsa = pc.pass->descriptor.depthStencilAttachment
                        ? &*pc.pass->descriptor.depthStencilAttachment
                        : nullptr;
  DrawData::MergePlan plan;
  plan.depth = ds && pc.depthAspect;
  plan.depthWrite = ds && ds->depthWriteEnabled && !(dsa && dsa->depthReadOnly);
  plan.stencil = ds && pc.stencilAspect;
  plan.stencilWriteMask =
      ds && !(dsa && dsa->stencilReadOnly) ? uint8_t(ds->stencilWriteMask) : uint8_t(0);
  const size_t nTargets = desc.fragment ? desc.fragment->targets.size() : 0;
  bool allPacked = true;
  for (size_t i = 0; i < nTargets && i < pc.colorCount; ++i) {
    const ColorTargetState& ts = desc.fragment->targets[i];
    if (!pc.colors[i].tex || ts.writeMask == 0) continue;
    if (ts.blend || ts.writeMask != ColorWrite::All || pc.history) {
      allPacked = false;
      continue;
    }
    plan.packed |= uint8_t(1u << i);
  }
  plan.direct = allPacked && pc.samples == 1 && !plan.stencil && !pc.history;
  // Early depth test: where a failing fragment can have no effect (no frag_depth, no stencil
  // writes, no pixel history), samples that fail the depth test are dropped before shading.
  bool stencilWrites = false;
  if (ds && pc.stencilAspect)
    for (const StencilFaceState* f : {&ds->stencilFront, &ds->stencilBack})
      stencilWrites |= f->failOp != StencilOperation::Keep ||
                       f->depthFailOp != StencilOperation::Keep ||
                       f->passOp != StencilOperation::Keep || f->compare != CompareFunction::Always;
  const EntryPoint* fs = pipe.fragmentEntry();
  plan.earlyDepth = pc.earlyDepth && !pc.history && plan.depth &&
                    ds->depthCompare != CompareFunction::Always && !stencilWrites &&
                    !(fs && fs->writesFragDepth);
  bool rowTexels = plan.packed != 0; // every written target's texels can be stored as rows
  for (uint32_t m = plan.packed; m; m &= m - 1) {
    const size_t bytes = pc.colors[std::countr_zero(m)].texelBytes;
    rowTexels &= bytes == 4 || bytes == 8; // storeWholeRows' two layouts
  }
  plan.wholeBlocks = pc.blockShading && plan.direct && !plan.depth && rowTexels && fs &&
                     fs->fragmentBlock && !fs->usesDiscard && (desc.multisample.mask & 1u);
  return plan;
}

namespace {

// Timed: the pass has stage timing on (see shadeQuads); each kernel below has an untimed and a
// timed instance.
template <int N, bool Timed>
[[gnu::always_inline]] inline void flushQuadsImpl(PassContext& pc, QuadBatch<N>& b) {
  if (b.nTris == 1)
    shadeQuads<N, true, Timed>(pc, b);
  else if (b.n)
    shadeQuads<N, false, Timed>(pc, b);
  resetBatch(b);
}
template <int N, bool Timed>
[[gnu::always_inline]] inline void rasterTriangleInTileImpl(PassContext& pc, QuadBatch<N>& batch,
                                                            const Triangle& t, int tx0, int ty0,
                                                            int tx1, int ty1);

// The tile kernel of the SIMD path, compiled per ISA and chosen at load time (see
// runFragmentSimd in core/shader.hpp); the reference path stays baseline. Shading has a
// function of its own, called where a batch is flushed; only a full batch of one triangle is
// shaded inline in the kernel (see its flush).
#if !defined(__clang__) // see runFragmentSimd in core/shader.hpp
[[gnu::target_clones("arch=x86-64-v4", "arch=x86-64-v3", "default")]]
#endif
void flushQuadsSimd(PassContext& pc, QuadBatch<16>& b) {
  flushQuadsImpl<16, false>(pc, b);
}
#if !defined(__clang__)
[[gnu::target_clones("arch=x86-64-v4", "arch=x86-64-v3", "default")]]
#endif
void flushQuadsSimdTimed(PassContext& pc, QuadBatch<16>& b) {
  flushQuadsImpl<16, true>(pc, b);
}
#if !defined(__clang__)
[[gnu::target_clones("arch=x86-64-v4", "arch=x86-64-v3", "default")]]
#endif
void rasterTriangleInTileSimd(PassContext& pc, QuadBatch<16>& batch, const Triangle& t, int tx0,
                              int ty0, int tx1, int ty1) {
  rasterTriangleInTileImpl<16, false>(pc, batch, t, tx0, ty0, tx1, ty1);
}
#if !defined(__clang__)
[[gnu::target_clones("arch=x86-64-v4", "arch=x86-64-v3", "default")]]
#endif
void rasterTriangleInTileSimdTimed(PassContext& pc, QuadBatch<16>& batch, const Triangle& t,
                                   int tx0, int ty0, int tx1, int ty1) {
  rasterTriangleInTileImpl<16, true>(pc, batch, t, tx0, ty0, tx1, ty1);
}
template <int N, bool Timed>
void flushQuads(PassContext& pc, QuadBatch<N>& b) {
  if constexpr (N == 16)
    Timed ? flushQuadsSimdTimed(pc, b) : flushQuadsSimd(pc, b);
  else
    flushQuadsImpl<N, Timed>(pc, b);
}

template <int N, bool Timed>
[[gnu::always_inline]] inline void rasterTriangleInTileImpl(PassContext& pc, QuadBatch<N>& batch,
                                                            const Triangle& t, int tx0, int ty0,
                                                            int tx1, int ty1) {
  const EdgeSetup es = edgesOf(t);
  const int64_t S = int64_t(1) << pc.subpixelBits;
  int x0 = std::max(t.minX, tx0), y0 = std::max(t.minY, ty0);
  int x1 = std::min(t.maxX, tx1), y1 = std::min(t.maxY, ty1);
  if (x0 > x1 || y0 > y1) return;
  // Early depth test (decided per draw, planMerge): the depth is computed exactly as the merge
  // computes it, so the results do not change.
  const DrawData& dd = pc.draws[t.draw];
  const auto& pdesc = dd.pipeline->descriptor();
  const DepthStencilState* dss = pdesc.depthStencil ? &*pdesc.depthStencil : nullptr;
  const bool earlyZ = dd.merge.earlyDepth;
  const Viewport& vpt = dd.cmd->viewport;
  // Whether sample s of pixel (px, py) passes the early depth test (the merge's depth, computed
  // the same way).
  const auto passesEarlyZ = [&](int px, int py, uint32_t s) __attribute__((always_inline)) {
    const float z =
        testedDepth(depthAt(es, t, px * S + pc.sampleX[s], py * S + pc.sampleY[s]), t, vpt);
    return compare(dss->depthCompare, z, storedDepth(pc.depth.format, pc.depth.at(px, py, s)));
  };
  // passesEarlyZ for the covered pixels of a quad at one sample per pixel, as bits. The four
  // depths are computed as vectors of the quad's four pixels, the same operations in the same
  // order as depthAt and testedDepth (pixel by pixel, their int64 edges, double weights and
  // NaN-aware clamps were the kernel's hottest lines in the PBR frame). The weights go to slot
  // of the batch (QuadBatch::lam), where the quad will be if it passes. Only covered pixels are
  // read (a quad's right column may lie past an odd-width target); a whole quad on depth32float
  // reads its two rows of two floats. The four compares are one vector compare. Against pixel by
  // pixel through storedDepth's and compare's switches: PBR frame 0.980 (5 alternated rounds).
  const bool depth32 = pc.depth.format == TextureFormat::Depth32Float;
  const CompareFunction depthCompare = dss ? dss->depthCompare : CompareFunction::Always;
  const auto earlyZQuad = [&](int qx, int qy, uint32_t covered, int slot)
      __attribute__((always_inline)) {
    using VL = VectorOf<int64_t, 4>::type;
    using VD = VectorOf<double, 4>::type;
    using VF = VectorOf<float, 4>::type;
    const VL X = (VL{0, 1, 0, 1} + qx) * S + pc.sampleX[0],
             Y = (VL{0, 0, 1, 1} + qy) * S + pc.sampleY[0];
    VF b[3];
    for (int i = 0; i < 3; ++i)
      b[i] = __builtin_convertvector(
          __builtin_convertvector(es.A[i] * X + es.B[i] * Y + es.C[i], VD) * es.invArea, VF);
    for (int i = 0; i < 3; ++i) std::memcpy(batch.lam[i] + 4 * slot, &b[i], sizeof b[i]);
    VF z = b[0] * t.z[0] + b[1] * t.z[1] + b[2] * t.z[2];
    z = z + t.depthBias;
    const VF lo = VF{} + vpt.minDepth, hi = VF{} + vpt.maxDepth;
    z = ((z > lo) | (lo != lo)) ? z : lo; // maxNum
    z = ((z < hi) | (hi != hi)) ? z : hi; // minNum
    VF stored;
    if (depth32 && covered == 0xFu) {
      // Each row as one 8-byte load, joined in registers (written into halves of a vector in
      // memory, the 16-byte load of it could not take the two stores forwarded).
      using VF2 = VectorOf<float, 2>::type;
      VF2 top, bottom;
      std::memcpy(&top, pc.depth.at(qx, qy, 0), sizeof top);
      std::memcpy(&bottom, pc.depth.at(qx, qy + 1, 0), sizeof bottom);
      stored = __builtin_shufflevector(top, bottom, 0, 1, 2, 3);
    } else {
      for (int p = 0; p < 4; ++p)
        stored[p] = (covered >> p) & 1u
                        ? storedDepth(pc.depth.format, pc.depth.at(qx + (p & 1), qy + (p >> 1), 0))
                        : 0.0f;
    }
    return covered & compareMask(depthCompare, z, stored);
  };
  // Sample offsets' extent (set once per pass), for the block tests below.
  const int64_t sxMin = pc.sampleMinX, sxMax = pc.sampleMaxX, syMin = pc.sampleMinY,
                syMax = pc.sampleMaxY;
  const uint16_t allSamples = uint16_t((1u << pc.samples) - 1u);
  // A batch holds one draw and one facing (the shader sees one front_facing, one binding table).
  if (batch.n && (batch.tris[0]->draw != t.draw || batch.tris[0]->front != t.front))
    flushQuads<N, Timed>(pc, batch);
  // The batch's quad count and lane mask live in registers while this triangle adds quads.
  int n = batch.n;
  uint32_t laneCover = batch.laneCover;
  int mine = -1;    // this triangle's index in batch.tris, once it has a quad there
  int ownFirst = n; // batch.quads[ownFirst..] are this triangle's; those before, earlier ones'
  // A full batch of one triangle (full-screen passes, large triangles) is shaded right here;
  // other flushes call the one out-of-line shading function (through that call the full-screen
  // pass measured 5% slower). Inlined, as every lambda here: a lambda left out of line is not
  // one of the kernel's ISA clones and runs baseline code (measured 2.5x slower).
  const auto flush = [&](bool full) __attribute__((always_inline)) {
    batch.n = n, batch.laneCover = laneCover;
    if (full && batch.nTris == 1) {
      shadeQuads<N, true, Timed>(pc, batch);
      resetBatch(batch);
    } else
      flushQuads<N, Timed>(pc, batch);
    n = 0, laneCover = 0, mine = -1, ownFirst = 0;
  };
  // 8x8-pixel blocks (llvmpipe's trivial accept / reject): each edge is evaluated at the block's
  // extreme sample positions; a block outside one edge is skipped, a block inside all three needs
  // no per-sample edge test. Blocks are quad-aligned, so no quad straddles two.
  constexpr int kBlock = 8;
  static_assert(kBlock * kBlock == kBlockLanes, "a block invocation is one block");
  // The block test's three edges as the lanes of one vector (lane 3 repeats edge 0): each edge's
  // least and greatest value over a block come from the corners its A and B signs pick. Edge by
  // edge (int64 products and selects), the block loop's lines took about 3% of the PBR frame.
  using VL4 = VectorOf<int64_t, 4>::type;
  const VL4 eA = {es.A[0], es.A[1], es.A[2], es.A[0]}, eB = {es.B[0], es.B[1], es.B[2], es.B[0]};
  const VL4 eC = {es.C[0] + t.edgeBias[0], es.C[1] + t.edgeBias[1], es.C[2] + t.edgeBias[2],
                  es.C[0] + t.edgeBias[0]};
  const VL4 aPositive = eA > 0, bPositive = eB > 0;
  // One block at (bx, by); small: the triangle's clipped box lies inside it (see below), so the
  // block test is skipped and the exact coverage decides.
  const auto visitBlock = [&](int bx, int by, bool small) __attribute__((always_inline)) {
    const int bxs = std::max(bx, x0), bys = std::max(by, y0);
    const int bxe = std::min(bx + kBlock - 1, x1), bye = std::min(by + kBlock - 1, y1);
    bool full = false;
    if (!small) {
      const int64_t Xlo = bxs * S + sxMin, Xhi = bxe * S + sxMax, Ylo = bys * S + syMin,
                    Yhi = bye * S + syMax;
      const VL4 xlo = VL4{} + Xlo, xhi = VL4{} + Xhi, ylo = VL4{} + Ylo, yhi = VL4{} + Yhi;
      const VL4 lo = eA * (aPositive ? xlo : xhi) + eB * (bPositive ? ylo : yhi) + eC;
      const VL4 hi = eA * (aPositive ? xhi : xlo) + eB * (bPositive ? yhi : ylo) + eC;
      const VL4 out = hi < 0, in = lo >= 0;                 // -1 in the lanes where it holds
      if ((out[0] | out[1] | out[2] | out[3]) != 0) return; // outside one edge: reject
      full = (in[0] & in[1] & in[2] & in[3]) != 0;          // inside all three: trivial accept
    }
    // One sample per pixel: the block's coverage as one mask (clipped to the bounding box,
    // scissor and tile), so empty quads cost a shift and a test.
    uint64_t cover = 0;
    if (pc.samples == 1) {
      cover = blockClip(bx, by, x0, y0, x1, y1);
      if (!full) {
#if defined(__GNUC__) && !defined(__clang__) && defined(__x86_64__)
        if (N == 16 && kCpuIsV4)
          cover &= blockCoverage8x8(es, t, bx, by, S, pc.sampleX[0], pc.sampleY[0]);
        else
#endif
          cover &= blockCoverage(es, t, bx, by, S, pc.sampleX[0], pc.sampleY[0]);
      }
      if (!cover) return;
    }
    // A whole block inside the triangle and the box, reached with an empty batch, with no early
    // depth test, at one sample per pixel (full-screen passes): each quad row is a full batch of
    // four quads side by side, built directly. The same batches, in the same order, as the loop
    // below would build.
    if (N == 16 && full && n == 0 && !earlyZ && pc.samples == 1 && cover == ~uint64_t(0)) {
      constexpr uint64_t kEveryPixel = 0x0001000100010001; // sample 0 of each of the four pixels
      // Packed fragments waiting on this block's pixels are merged first (see visitQuad).
      if (batch.pool.pendingInBlock(bx, by)) flushPool<Timed>(pc, batch);
      // A flush resets only the counts, so the triangle is entered once for the four batches.
      batch.depthTested = false, batch.tris[0] = &t, batch.edges[0] = es;
      // Each lane's edge steps from quad 0's first pixel, the same for the block's four
      // batches: lane 4 q + 2 r + c is 2 q + c columns and r rows away. (Vectors of the
      // columns and rows: the plain lane loop measured the full-screen pass 2-3% slower.)
      if constexpr (N == 16) {
        using VL8 = VectorOf<int64_t, 8>::type;
        const VL8 column = {0, 1, 0, 1, 2, 3, 2, 3}, row = {0, 0, 1, 1, 0, 0, 1, 1};
        for (int i = 0; i < 3; ++i) {
          const VL8 lo = column * (es.A[i] * S) + row * (es.B[i] * S);
          const VL8 hi = lo + 4 * es.A[i] * S; // quads 2 and 3: four columns on
          std::memcpy(batch.laneStep[i], &lo, sizeof lo);
          std::memcpy(batch.laneStep[i] + 8, &hi, sizeof hi);
        }
      }
      // An entry point with a block form shades the whole block as one invocation.
      if constexpr (N == 16)
        if (dd.merge.wholeBlocks) {
          shadeBlock<Timed>(pc, batch, t, es, bx, by);
          return;
        }
      for (int r = 0; r < kBlock; r += 2) {
        batch.nTris = 1;
        batch.rowLayout = true;
        for (int j = 0; j < N / 4; ++j) {
          QuadWork& qw = batch.quads[j];
          // Two 32-bit stores. Built as one 64-bit word (a memcpy of {x, y}), GCC reloaded the
          // row, kept in a 32-bit stack slot that the loop increments, with a 64-bit load, which
          // cannot take the value forwarded from the 32-bit store: a stall on every batch
          // (against that word: full-screen pass 0.923, PBR frame 0.987).
          qw.x = bx + 2 * j, qw.y = by + r;
          std::memcpy(qw.coverage, &kEveryPixel, sizeof kEveryPixel);
          batch.triOf[j] = 0;
        }
        n = N / 4, laneCover = 0xFFFFu;
        flush(true);
      }
      return;
    }
    // One quad with a covered sample: cov holds each pixel's covered-sample bits (MSAA only),
    // covered bit p whether pixel p has one.
    const auto visitQuad = [&](int qx, int qy, uint32_t covered, uint16_t(&cov)[4])
        __attribute__((always_inline)) {
      // A pixel an earlier triangle's pending quad covers: that quad is merged first (before
      // this quad's early depth test reads the depth it may write).
      for (int q = 0; q < ownFirst; ++q)
        if (batch.quads[q].x == qx && batch.quads[q].y == qy &&
            ((laneCover >> (4 * q)) & covered)) {
          flush(false);
          break;
        }
      // The same for a pixel a packed fragment waiting in the pool covers (after the flush
      // above, which may have put the batch's quads there).
      if constexpr (N == 16)
        if (batch.pool.pendingIn(qx, qy) & covered) {
          flush(false);
          flushPool<Timed>(pc, batch);
        }
      if (earlyZ) {
        if (pc.samples == 1)
          covered = earlyZQuad(qx, qy, covered, n);
        else
          for (int p = 0; p < 4; ++p) {
            for (uint32_t s = 0; s < pc.samples; ++s)
              if (((cov[p] >> s) & 1u) && !passesEarlyZ(qx + (p & 1), qy + (p >> 1), s))
                cov[p] &= uint16_t(~(1u << s));
            covered = (covered & ~(1u << p)) | uint32_t(cov[p] != 0) << p;
          }
        if (!covered) return;
      }
      // The four coverage words go in as one 8-byte store (four 2-byte stores stall the
      // 8-byte copy that follows).
      uint64_t covWords = 0;
      for (int p = 0; p < 4; ++p)
        covWords |= uint64_t(pc.samples == 1 ? (covered >> p) & 1u : cov[p]) << (16 * p);
      if (mine < 0) {
        batch.depthTested = earlyZ; // one draw per batch, and earlyZ is the draw's
        mine = batch.nTris++;
        batch.tris[mine] = &t, batch.edges[mine] = es;
      }
      // x and y go in as one 8-byte store: shadeQuads reads them as one 8-byte load, which
      // two 4-byte stores still in flight cannot forward to (measured: a stall on every batch).
      QuadWork& qw = batch.quads[n];
      const int xy[2] = {qx, qy};
      static_assert(offsetof(QuadWork, y) == offsetof(QuadWork, x) + sizeof(int));
      std::memcpy(&qw.x, xy, sizeof xy);
      static_assert(sizeof qw.coverage == sizeof covWords);
      std::memcpy(qw.coverage, &covWords, sizeof covWords);
      batch.triOf[n] = uint8_t(mine);
      laneCover |= covered << (4 * n);
      if (++n == N / 4) flush(true);
    };
    if (pc.samples == 1) {
      // The quads with a covered pixel are the set bits of a mask (bit 8 r + c for the quad at
      // column c and row r of the block, both even), visited in the order of the loop below
      // (rows, then columns) without a test of each empty quad.
      constexpr uint64_t kQuadCorners = 0x0055005500550055; // even columns of even rows
      uint64_t quads = (cover | cover >> 1 | cover >> 8 | cover >> 9) & kQuadCorners;
      uint16_t none[4] = {};
      while (quads) {
        const int sh = std::countr_zero(quads);
        quads &= quads - 1;
        const uint32_t covered = (uint32_t(cover >> sh) & 3u) | (uint32_t(cover >> (sh + 8)) & 3u)
                                                                    << 2;
        visitQuad(bx + (sh & 7), by + (sh >> 3), covered, none);
      }
      return;
    }
    for (int qy = bys & ~1; qy <= bye; qy += 2)
      for (int qx = bxs & ~1; qx <= bxe; qx += 2) {
        uint16_t cov[4] = {}; // per pixel: covered-sample bits
        uint32_t covered = 0; // bit p: pixel p has a covered sample
        for (int p = 0; p < 4; ++p) {
          int px = qx + (p & 1), py = qy + (p >> 1);
          if (px < x0 || px > x1 || py < y0 || py > y1) continue; // outside bbox/scissor/tile
          cov[p] = full ? allSamples : 0;
          if (!full)
            for (uint32_t s = 0; s < pc.samples; ++s) {
              int64_t X = px * S + pc.sampleX[s], Y = py * S + pc.sampleY[s];
              bool in = true;
              for (int i = 0; i < 3 && in; ++i)
                in = es.A[i] * X + es.B[i] * Y + es.C[i] + t.edgeBias[i] >= 0;
              cov[p] |= uint16_t(in) << s;
            }
          covered |= uint32_t(cov[p] != 0) << p;
        }
        if (covered) visitQuad(qx, qy, covered, cov);
      }
  };
  // A small triangle (PBR spheres: a few pixels each) whose clipped box fits in one 8x8 block
  // from its quad-aligned corner is visited as that one block: one exact coverage mask and no
  // block test (which seldom accepts such a triangle), instead of up to four blocks of the
  // 8-aligned grid. Quads stay aligned to even pixels: the same quads with the same coverage,
  // only their order can differ, and no result depends on it (a triangle's quads are distinct
  // pixels). A/B: forward PBR pass 64.3 -> 61.3 ms (medians of 6).
  // (One loop for both, so the block's code is inlined once.)
  const bool small = x1 - (x0 & ~1) < kBlock && y1 - (y0 & ~1) < kBlock;
  const int gridX = small ? x0 & ~1 : x0 & ~(kBlock - 1),
            gridY = small ? y0 & ~1 : y0 & ~(kBlock - 1);
  for (int by = gridY; by <= y1; by += kBlock)
    for (int bx = gridX; bx <= x1; bx += kBlock) visitBlock(bx, by, small);
  batch.n = n, batch.laneCover = laneCover;
}

// One tile with batches of N lanes (16: the SIMD kernel; 4: the reference path); Timed: with
// stage timing (see shadeQuads).
template <int N, bool Timed>
FragmentWork rasterizeTileWith(PassContext& pc, TileLists lists, int x0, int y0, int x1, int y1,
                               StageTicks& ticks) {
  QuadBatch<N> batch;
  batch.pool.tileX = x0, batch.pool.tileY = y0;
  for (const std::vector<const Triangle*>* list : lists)
    for (const Triangle* t : *list) {
      if constexpr (N == 16)
        Timed ? rasterTriangleInTileSimdTimed(pc, batch, *t, x0, y0, x1, y1)
              : rasterTriangleInTileSimd(pc, batch, *t, x0, y0, x1, y1);
      else
        rasterTriangleInTileImpl<N, Timed>(pc, batch, *t, x0, y0, x1, y1);
    }
  flushQuads<N, Timed>(pc, batch);
  if (batch.pool.n) flushPool<Timed>(pc, batch);
  ticks = batch.ticks;
  return batch.work;
}

} // namespace

FragmentWork rasterizeTile(PassContext& pc, TileLists lists, int x0, int y0, int x1, int y1,
                           StageTicks& ticks) {
  if (pc.simd)
    return pc.stageTiming ? rasterizeTileWith<16, true>(pc, lists, x0, y0, x1, y1, ticks)
                          : rasterizeTileWith<16, false>(pc, lists, x0, y0, x1, y1, ticks);
  return pc.stageTiming ? rasterizeTileWith<4, true>(pc, lists, x0, y0, x1, y1, ticks)
                        : rasterizeTileWith<4, false>(pc, lists, x0, y0, x1, y1, ticks);
}

} // namespace tessera::raster
