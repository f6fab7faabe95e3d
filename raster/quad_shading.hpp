// A batch of quads (up to 16 lanes) and what happens to it: interpolation of the inter-stage
// values, the fragment shader call and the output merge (shadeQuads). Internal to the
// rasterizer: only the tile kernel (tile_kernel.cpp) includes it, so that all of it inlines into
// the kernel's per-ISA clones.
#pragma once
#include "core/lanes.hpp"
#include "core/pipeline.hpp"
#include "core/shader.hpp"
#include "raster/coverage.hpp"
#include "raster/direct_merge.hpp"
#include "raster/lane_pool.hpp"
#include "raster/output_merge.hpp"
#include "raster/pass_context.hpp"
#include "raster/pixel_history.hpp"
#include "raster/stats.hpp"

#include <bit>
#include <cstring>

namespace tessera::raster {

// The 16 packed texels of four side-by-side quads (lane 4 q + 2 r + c is quad q's pixel (c, r))
// written as the two rows of 8 texels they form: quad q's row r is the 64-bit element 2 q + r of
// a 4-byte block, or elements 4 q + 2 r and 4 q + 2 r + 1 of an 8-byte one.
[[gnu::always_inline]] inline void storeWholeRows(const std::byte* packed, size_t bytes,
                                                  std::byte* row0, std::byte* row1) {
  using V8 = VectorOf<uint64_t, 8>::type;
  using V4 = VectorOf<uint64_t, 4>::type;
  if (bytes == 4) {
    V8 v;
    std::memcpy(&v, packed, sizeof v);
    const V4 r0 = __builtin_shufflevector(v, v, 0, 2, 4, 6),
             r1 = __builtin_shufflevector(v, v, 1, 3, 5, 7);
    std::memcpy(row0, &r0, sizeof r0), std::memcpy(row1, &r1, sizeof r1);
    return;
  }
  V8 a, b;
  std::memcpy(&a, packed, sizeof a), std::memcpy(&b, packed + sizeof a, sizeof b);
  const V8 r0 = __builtin_shufflevector(a, b, 0, 1, 4, 5, 8, 9, 12, 13);
  const V8 r1 = __builtin_shufflevector(a, b, 2, 3, 6, 7, 10, 11, 14, 15);
  std::memcpy(row0, &r0, sizeof r0), std::memcpy(row1, &r1, sizeof r1);
}

struct QuadWork {
  int x, y;             // top-left pixel of the 2x2 quad
  uint16_t coverage[4]; // per pixel: covered-sample bits
};

// Quads waiting to be shaded as one batch of N lanes: up to N/4 quads of consecutive triangles
// of one tile, all of one draw and one facing. Small triangles leave most of a batch empty when
// each is shaded alone (PBR spheres: 29% of lanes), and a batch costs the same full or not.
// No pixel is covered twice in a batch: a quad covering a pixel an earlier triangle's pending
// quad covers flushes the batch first, so every early depth test and merge sees the depth buffer
// it would see triangle by triangle, and the results do not change.
template <int N>
struct QuadBatch {
  static constexpr int kQuads = N / 4;
  QuadWork quads[kQuads];
  uint8_t triOf[kQuads];        // each quad's triangle: an index into tris and edges
  const Triangle* tris[kQuads]; // the batch's triangles in primitive order (each has a quad)
  EdgeSetup edges[kQuads];
  int n = 0, nTris = 0;
  uint32_t laneCover = 0; // bit 4 q + p: pixel p of quads[q] has a covered sample
  // The batch's draw ran the early depth test on every covered sample it holds. Nothing writes
  // those pixels between that test and the batch's merge (a quad covering one flushes the batch
  // first), and the test computes the merge's depth, so the merge's own test would pass.
  bool depthTested = false;
  // The batch is four quads side by side in one row (quads[j] at quads[0] + (2 j, 0)) of one
  // triangle, as the kernel's whole blocks build it; laneStep[i][lane] then holds edge i's
  // step from quad 0's first pixel to the lane's (A S columns + B S rows), set once per block
  // (computed per batch instead, the full-screen pass measured 4% slower).
  bool rowLayout = false;
  alignas(64) int64_t laneStep[3][N];
  // Every quad's barycentric weights at its four pixels, lam[i][4 q + p], kept from the early
  // depth test, which computes them exactly as shadeQuads would: the same int64 edge at the
  // pixel centre, times the triangle's double 1 / area, rounded to float. Set for every quad of
  // a depthTested batch at one sample per pixel (the test then runs per quad, earlyZQuad).
  alignas(64) float lam[3][N];
  // The tile's fragment work so far, and its stage timestamps (mutable: shadeQuads takes the
  // batch as const).
  mutable FragmentWork work;
  mutable StageTicks ticks;
  // The tile's covered fragments waiting to be shaded packed (lane_pool.hpp; SIMD path only).
  mutable LanePool pool;
};

// Shades and merges the batch's first m waiting packed fragments, all of them by default
// (shadePackedLanes).
template <bool Timed, int N>
void flushPool(PassContext& pc, const QuadBatch<N>& b, int m = -1) {
  shadePackedLanes(pc, b.pool, m < 0 ? b.pool.n : m, Timed, b.work, b.ticks);
}

// Two halves of H lanes (H = 8 for N = 16, a register of doubles' worth) as one vector of N
// (one piece for N = 4). Through a reference: vectors are never passed or returned by value,
// whose ABI depends on the ISA (lanes.hpp).
template <int N, class VFH>
[[gnu::always_inline]] inline void joinHalves(const VFH& lo, const VFH& hi,
                                              typename VectorOf<float, N>::type& out) {
  if constexpr (N == 4)
    out = lo;
  else
    out = __builtin_shufflevector(lo, hi, 0, 1, 2, 3, 4, 5, 6, 7, 8, 9, 10, 11, 12, 13, 14, 15);
}

// The barycentric weights of four quads side by side of one triangle (QuadBatch::rowLayout),
// whose first pixel centre is (X0, Y0) in fixed point: each lane's edge is quad 0's plus its
// step (laneStep), exact in int64, then float(double(edge) * invArea), as weightOf. In pieces of
// H lanes: a vector of 16 doubles has no register type, and GCC kept such values in memory,
// built element by element (a store-forwarding stall).
template <int N>
[[gnu::always_inline]] inline void rowWeights(const EdgeSetup& es, const int64_t (&laneStep)[3][N],
                                              int64_t X0, int64_t Y0,
                                              typename VectorOf<float, N>::type (&lam)[3]) {
  constexpr int H = N < 8 ? N : 8;
  using VDH = typename VectorOf<double, H>::type;
  using VLH = typename VectorOf<int64_t, H>::type;
  using VFH = typename VectorOf<float, H>::type;
  for (int i = 0; i < 3; ++i) {
    const int64_t e0 = edgeAt(es, i, X0, Y0);
    VFH piece[2];
    for (int h = 0; h < N / H; ++h) {
      VLH step;
      std::memcpy(&step, laneStep[i] + h * H, sizeof step);
      piece[h] = __builtin_convertvector(__builtin_convertvector(step + e0, VDH) * es.invArea, VFH);
    }
    joinHalves<N>(piece[0], piece[N / H - 1], lam[i]);
  }
}

// @builtin(position).z and .w of the lanes (stored to posZ and posW) from their weights and
// their vertices' z and 1/w, and the perspective-correct weights: pw_i = l_i / w_i, then one
// reciprocal of their sum (rsum), as GPUs interpolate (a reciprocal per lane, a multiply per
// component).
template <class VF>
[[gnu::always_inline]] inline void depthAndPerspective(const VF (&lam)[3], const VF (&z)[3],
                                                       const VF (&invW)[3], float* posZ,
                                                       float* posW, VF (&pw)[3], VF& rsum) {
  const VF depth = lam[0] * z[0] + lam[1] * z[1] + lam[2] * z[2];
  const VF w = lam[0] * invW[0] + lam[1] * invW[1] + lam[2] * invW[2];
  std::memcpy(posZ, &depth, sizeof depth), std::memcpy(posW, &w, sizeof w);
  for (int i = 0; i < 3; ++i) pw[i] = lam[i] * invW[i];
  rsum = 1.0f / (pw[0] + pw[1] + pw[2]);
}

// The draw's @location inputs of the lanes, from their weights (lam, and pw and rsum from
// depthAndPerspective): vertexValue(v, k, out) sets out to the lanes' component k of vertex v
// (0-2; 3 the provoking vertex, for flat inputs), dst(loc, c) is where component c of input loc
// goes. Only the components the fragment stage declares; the rest read as 0.
template <class VF, class VertexValue, class Dst>
[[gnu::always_inline]] inline void
interpolateLocations(const DrawData& d, const VF (&lam)[3], const VF (&pw)[3], const VF& rsum,
                     const VertexValue& vertexValue, const Dst& dst) {
  for (uint32_t loc = 0; loc < d.locations; ++loc) {
    const InterpolationType it = d.interpolation[loc];
    for (int c = 0; c < 4; ++c) {
      const int k = 4 + 4 * int(loc) + c;
      VF v;
      if (c >= d.components[loc]) {
        v = VF{} + 0.0f;
      } else if (it == InterpolationType::Flat) {
        vertexValue(3, k, v);
      } else {
        VF a0, a1, a2;
        vertexValue(0, k, a0), vertexValue(1, k, a1), vertexValue(2, k, a2);
        v = it == InterpolationType::Linear ? lam[0] * a0 + lam[1] * a1 + lam[2] * a2
                                            : (pw[0] * a0 + pw[1] * a1 + pw[2] * a2) * rsum;
      }
      std::memcpy(dst(loc, c), &v, sizeof v);
    }
  }
}

// Shades the batch's quads and merges their covered samples. OneTri: the batch holds one
// triangle (b.nTris == 1), whose values are broadcasts; compiled apart because the full-screen
// pass measured 14% slower through the general code's per-quad indexing.
// Timed: stage timing is on (TileRasterizer::setStageTiming); a separate instance, as are the
// kernels that call it, so that the untimed ones carry no timing code (with a run-time test in
// the one kernel, the full-screen pass measured 1.01-1.06 against the code before; with two
// instances, 1.000 and 1.012).
template <int N, bool OneTri, bool Timed = false>
[[gnu::always_inline]] inline void shadeQuads(PassContext& pc, const QuadBatch<N>& b) {
  const QuadWork* quads = b.quads;
  const int nQuads = b.n;
  const uint32_t laneCover = b.laneCover;
  const Triangle& t0 = *b.tris[0]; // the draw and the facing are the whole batch's
  const DrawData& d = pc.draws[t0.draw];
  const RenderPipeline& pipe = *d.pipeline;
  const auto& desc = pipe.descriptor();
  const EntryPoint* fs = pipe.fragmentEntry();
  const int64_t S = int64_t(1) << pc.subpixelBits;
  const bool timed = Timed && b.work.batches % kStageSampleEvery == 0;
  ++b.work.batches, b.work.quads += uint64_t(nQuads);
  b.work.coveredLanes += uint64_t(std::popcount(laneCover));

  // Quad q's triangle, an index into b.tris and b.edges.
  const auto triOf = [&](int q) __attribute__((always_inline)) {
    return OneTri ? 0 : int(b.triOf[q]);
  };
  FragmentInvocation<N> inv;
  inv.frontFacing = t0.front;
  for (int q = 0; q < nQuads; ++q) inv.primitiveIndex[q] = b.tris[triOf(q)]->primitiveId;
  inv.bindings = &d.bindings;
  inv.discardMask = 0;
  // Per-lane values are computed as whole vectors of N lanes (GCC vector extensions) and stored
  // whole: built lane by lane, GCC stored them one element at a time and the loops below loaded
  // them as vectors, a store-forwarding stall on every batch. The arithmetic is the same IEEE
  // operations lane by lane (no contraction), so both paths keep their results.
  using VF = typename VectorOf<float, N>::type;
  using VI = typename VectorOf<int32_t, N>::type;
  VI quadOf, px, py; // each lane's quad, and its pixel's offset within the quad
  for (int lane = 0; lane < N; ++lane)
    quadOf[lane] = lane / 4, px[lane] = lane & 1, py[lane] = (lane >> 1) & 1;
  // Unused quads repeat quad 0, so their arithmetic stays finite and their sampling joins quad
  // 0's runs (they are never merged).
  int qx[4], qy[4], tq[4], usedQuad[4]; // tq: each quad's index into b.tris
  for (int q = 0; q < 4; ++q) {
    const int u = usedQuad[q] = q < nQuads && q < N / 4 ? q : 0;
    qx[q] = quads[u].x, qy[q] = quads[u].y, tq[q] = triOf(u);
  }
  // A per-triangle value on every lane, valueOf(q) being quad q's triangle's: one broadcast for a
  // batch of one triangle, else each quad's value selected onto its lanes (each a broadcast
  // straight from the triangle's or the vertex's memory).
  const auto spread = [&](VF & out, const auto& valueOf) __attribute__((always_inline)) {
    out = VF{} + valueOf(0);
    if constexpr (!OneTri)
      for (int q = 1; q < N / 4; ++q) out = quadOf == q ? VF{} + valueOf(q) : out;
  };
  // Each quad's triangle's vertices (k = 0..2, then the provoking vertex), resolved once for all
  // the inter-stage components below.
  const float* quadVertex[4][4];
  if (d.locations)
    for (int q = 0; q < (OneTri ? 1 : 4); ++q) {
      const Triangle& tri = *b.tris[tq[q]];
      for (int k = 0; k < 3; ++k) quadVertex[k][q] = d.vertex(tri.v[k]);
      quadVertex[3][q] = d.vertex(tri.provoking);
    }
  inv.activeMask = LaneMask((uint64_t(1) << (4 * nQuads)) - 1); // nQuads <= 4: at most 16 lanes
  inv.helperMask = inv.activeMask & ~laneCover;
  // Each quad's value spread over its four lanes by selects of broadcasts (registers only).
  VI lx = VI{} + qx[0], ly = VI{} + qy[0];
  for (int q = 1; q < N / 4; ++q)
    lx = quadOf == q ? VI{} + qx[q] : lx, ly = quadOf == q ? VI{} + qy[q] : ly;
  lx += px, ly += py;
  // The double-precision part runs in pieces of H lanes: a vector of 16 doubles has no register
  // type, and GCC kept such values in memory, built element by element (the same stall).
  constexpr int H = N < 8 ? N : 8; // 8 doubles fill a 512-bit register
  static_assert(N == H || N == 2 * H);
  using VDH = typename VectorOf<double, H>::type;
  using VLH = typename VectorOf<int64_t, H>::type;
  using VFH = typename VectorOf<float, H>::type;
  VF lam[3];
  if (b.depthTested && pc.samples == 1) { // the early depth test left them in b.lam
    // One 16-byte load per quad (the early depth test stored each quad's four weights as one):
    // a 64-byte load of four such stores still in flight would not forward.
    using VF4 = typename VectorOf<float, 4>::type;
    for (int i = 0; i < 3; ++i) {
      VF4 part[4];
      for (int q = 0; q < N / 4; ++q)
        std::memcpy(&part[q], b.lam[i] + 4 * usedQuad[q], sizeof part[q]);
      if constexpr (N == 4) {
        lam[i] = part[0];
      } else {
        using VF8 = typename VectorOf<float, 8>::type;
        const VF8 lo = __builtin_shufflevector(part[0], part[1], 0, 1, 2, 3, 4, 5, 6, 7),
                  hi = __builtin_shufflevector(part[2], part[3], 0, 1, 2, 3, 4, 5, 6, 7);
        lam[i] =
            __builtin_shufflevector(lo, hi, 0, 1, 2, 3, 4, 5, 6, 7, 8, 9, 10, 11, 12, 13, 14, 15);
      }
    }
  } else
    // One triangle: each lane's edge value straight from its sample point, A X + B Y + C at
    // X = x S + S/2 (and Y alike), three broadcasts per edge instead of per-quad values picked
    // onto their lanes; for four quads in a row (rowLayout), quad 0's value plus the lane's
    // precomputed step. The integer sums are exact, so each is the value the per-quad form below
    // adds up (edgeAt at the quad's first pixel plus the steps to the lane's). The row form
    // measured the 1080p full-screen pass 4-5% faster (B/A 0.950 and 0.958, sets of 6 alternated
    // runs) and the PBR frame's tone map 8.2 -> 7.7 ms (medians of 3).
    if constexpr (OneTri) {
      const EdgeSetup& es = b.edges[0];
      if (b.rowLayout) {
        rowWeights<N>(es, b.laneStep, quads[0].x * S + S / 2, quads[0].y * S + S / 2, lam);
      } else {
        using VIH = typename VectorOf<int32_t, H>::type;
        VFH piece[3][2];
        for (int h = 0; h < N / H; ++h) {
          VIH hx, hy;
          std::memcpy(&hx, reinterpret_cast<const int32_t*>(&lx) + h * H, sizeof hx);
          std::memcpy(&hy, reinterpret_cast<const int32_t*>(&ly) + h * H, sizeof hy);
          const VLH X = __builtin_convertvector(hx, VLH) * S + S / 2,
                    Y = __builtin_convertvector(hy, VLH) * S + S / 2;
          for (int i = 0; i < 3; ++i) {
            const VLH e = X * es.A[i] + Y * es.B[i] + es.C[i];
            piece[i][h] =
                __builtin_convertvector(__builtin_convertvector(e, VDH) * es.invArea, VFH);
          }
        }
        for (int i = 0; i < 3; ++i) joinHalves<N>(piece[i][0], piece[i][1], lam[i]);
      }
    } else {
      VLH quadOfH, pxH, pyH;
      for (int lane = 0; lane < H; ++lane)
        quadOfH[lane] = lane / 4, pxH[lane] = lane & 1, pyH[lane] = (lane >> 1) & 1;
      for (int i = 0; i < 3; ++i) {
        int64_t e0[4], stepX[4], stepY[4];
        double invArea[4];
        for (int q = 0; q < 4; ++q) {
          const EdgeSetup& es = b.edges[tq[q]];
          e0[q] = edgeAt(es, i, qx[q] * S + S / 2, qy[q] * S + S / 2);
          stepX[q] = es.A[i] * S, stepY[q] = es.B[i] * S, invArea[q] = es.invArea;
        }
        VFH piece[2];
        for (int h = 0; h < N / H; ++h) {
          const int q0 = h * H / 4; // first quad of this piece
          VLH e = VLH{} + e0[q0], ax = VLH{} + stepX[q0], by = VLH{} + stepY[q0];
          VDH ia = VDH{} + invArea[q0];
          for (int q = 1; q < H / 4; ++q) {
            const auto mine = quadOfH == q;
            e = mine ? VLH{} + e0[q0 + q] : e, ax = mine ? VLH{} + stepX[q0 + q] : ax,
            by = mine ? VLH{} + stepY[q0 + q] : by, ia = mine ? VDH{} + invArea[q0 + q] : ia;
          }
          e += pxH * ax + pyH * by;
          // weightOf for every lane: float(double(edge) * invArea).
          piece[h] = __builtin_convertvector(__builtin_convertvector(e, VDH) * ia, VFH);
        }
        if constexpr (N == H)
          lam[i] = piece[0];
        else
          lam[i] = __builtin_shufflevector(piece[0], piece[1], 0, 1, 2, 3, 4, 5, 6, 7, 8, 9, 10, 11,
                                           12, 13, 14, 15);
      }
    }
  const auto store = [](F32<N>& dst, const VF& v) { std::memcpy(dst.v, &v, sizeof v); };
  store(inv.position[0], __builtin_convertvector(lx, VF) + 0.5f);
  store(inv.position[1], __builtin_convertvector(ly, VF) + 0.5f);
  // The triangles' per-vertex values on every lane.
  VF z[3], invW[3];
  for (int k = 0; k < 3; ++k) {
    spread(z[k], [&](int q) { return b.tris[tq[q]]->z[k]; });
    spread(invW[k], [&](int q) { return b.tris[tq[q]]->invW[k]; });
  }
  VF pw[3], rsum;
  depthAndPerspective(lam, z, invW, inv.position[2].v, inv.position[3].v, pw, rsum);
  interpolateLocations(
      d, lam, pw, rsum,
      [&](int v, int k, VF& out) __attribute__((always_inline)) {
        spread(out, [&](int q) { return quadVertex[v][q][k]; });
      },
      [&](uint32_t loc, int c) { return inv.inputs[loc][c].v; });
  // Entry points that allow it (EntryPoint::packsLanes) shade a batch that has helper lanes as
  // packed fragments (lane_pool.hpp): the quads were interpolated whole above, and the one
  // differentiated input's derivatives are taken over them here (wgsl::dpdxCoarse's differences),
  // so each covered lane keeps exactly the values the quad batch would shade it with. A batch
  // with no helper lane is shaded as it is.
  if constexpr (N == 16)
    if (laneCover != 0xFFFFu && fs && fs->packsLanes && pc.packLanes && d.merge.direct) {
      if (timed) ++b.ticks.timedBatches; // a timed batch whose shading and merge are 0
      LanePool& pool = b.pool;
      if (pool.n &&
          (pool.draw != t0.draw || pool.front != t0.front || pool.depthTested != b.depthTested))
        flushPool<Timed>(pc, b);
      pool.draw = t0.draw, pool.front = t0.front, pool.depthTested = b.depthTested;
      const int at = pool.n;
      VF bias;
      spread(bias, [&](int q) { return b.tris[tq[q]]->depthBias; });
      compressLanes(&lx, laneCover, pool.x + at), compressLanes(&ly, laneCover, pool.y + at);
      compressLanes(inv.position[2].v, laneCover, pool.z + at);
      compressLanes(inv.position[3].v, laneCover, pool.invW + at);
      compressLanes(&bias, laneCover, pool.depthBias + at);
      for (uint32_t loc = 0; loc < d.locations; ++loc)
        for (int c = 0; c < d.components[loc]; ++c)
          compressLanes(inv.inputs[loc][c].v, laneCover, pool.inputs[loc][c] + at);
      if (fs->derivativeInput >= 0)
        for (int c = 0; c < 4; ++c) {
          VF v;
          std::memcpy(&v, inv.inputs[fs->derivativeInput][c].v, sizeof v);
          // Each quad's lanes 1 and 2 less its lane 0, on all four of its lanes.
          const VF v0 = __builtin_shufflevector(v, v, 0, 0, 0, 0, 4, 4, 4, 4, 8, 8, 8, 8, 12, 12,
                                                12, 12),
                   v1 = __builtin_shufflevector(v, v, 1, 1, 1, 1, 5, 5, 5, 5, 9, 9, 9, 9, 13, 13,
                                                13, 13),
                   v2 = __builtin_shufflevector(v, v, 2, 2, 2, 2, 6, 6, 6, 6, 10, 10, 10, 10, 14,
                                                14, 14, 14);
          const VF dx = v1 - v0, dy = v2 - v0;
          compressLanes(&dx, laneCover, pool.ddx[c] + at);
          compressLanes(&dy, laneCover, pool.ddy[c] + at);
        }
      for (int q = 0; q < nQuads; ++q) {
        const uint32_t c = (laneCover >> (4 * q)) & 15u;
        const int col = quads[q].x - pool.tileX, row = quads[q].y - pool.tileY;
        pool.pending[row] |= uint64_t(c & 3u) << col;
        pool.pending[row + 1] |= uint64_t(c >> 2) << col;
      }
      pool.n += std::popcount(laneCover);
      if (pool.n >= LanePool::kBatch) flushPool<Timed>(pc, b, LanePool::kBatch);
      return;
    }
  const uint64_t shadeStart = timed ? stageTicks() : 0;
  if (fs) {
    if constexpr (N == 16) {
      fs->fragmentSimd(inv);
    } else {
      if (pc.debugPixel[0] >= 0 && quads[0].x == (pc.debugPixel[0] & ~1) &&
          quads[0].y == (pc.debugPixel[1] & ~1)) {
        FragmentDebugInfo info{pc.debugPixel[0],
                               pc.debugPixel[1],
                               (pc.debugPixel[0] & 1) | ((pc.debugPixel[1] & 1) << 1),
                               t0.draw,
                               t0.primitiveId,
                               pipe.label().c_str(),
                               fs->name.c_str()};
        tessera_debug_fragment(
            &info); // gdb: break tessera_debug_fragment, then step into the shader
      }
      fs->fragmentRef(inv);
    }
  }

  const uint64_t mergeStart = timed ? stageTicks() : 0;
  if (timed) b.ticks.shade += mergeStart - shadeStart, ++b.ticks.timedBatches;
  const MergeClock mergeClock{timed ? &b.ticks.merge : nullptr, mergeStart};

  // Output merge, per covered sample of every non-helper lane. Targets written without blending
  // or masks (and no pixel history, which needs each value) take the shader's output as is:
  // their texels are encoded for all lanes at once (loops across lanes), then copied.
  const DrawData::MergePlan& plan = d.merge;
  const auto& cmd = *d.cmd;
  const DepthStencilState* ds = desc.depthStencil ? &*desc.depthStencil : nullptr;
  const uint32_t sampleMask = desc.multisample.mask;
  const size_t nTargets = desc.fragment ? desc.fragment->targets.size() : 0;
  alignas(64) std::byte packed[kMaxColorAttachments][N * kMaxTexelBytes];
  for (uint32_t m = plan.packed; m; m &= m - 1) {
    const int i = std::countr_zero(m);
    encodeLanes<N>(pc.colors[i].format, inv.color[i], packed[i]);
  }
  const bool hasDepth = plan.depth, depthWrite = plan.depthWrite;

  // The common case: one sample per pixel, no stencil, no pixel history, every written target
  // pre-encoded. The same tests as the general loop below, without its per-sample branches.
  if (plan.direct) {
    // The lanes written: covered, not discarded, sample 0 in the pipeline's mask, and through
    // the depth test (in lane order; a batch's quads are distinct pixels).
    uint32_t write = (sampleMask & 1u) ? laneCover & ~inv.discardMask : 0u;
    write = depthStep(
        pc, d, inv, write, b.depthTested,
        [&](int lane) {
          const int q = lane / 4, p = lane % 4;
          return std::pair{quads[q].x + (p & 1), quads[q].y + (p >> 1)};
        },
        [&](int lane) { return b.tris[triOf(lane / 4)]->depthBias; });
    b.work.samplesWritten += uint64_t(std::popcount(write));
    if (!write) return;
    // Four quads side by side, written whole (full-screen passes, large triangles): each of the
    // two pixel rows is 8 adjacent texels, gathered from the packed block by one permute.
    bool wholeRows = false;
    if constexpr (N == 16)
      wholeRows = write == 0xFFFFu && quads[1].x == quads[0].x + 2 &&
                  quads[2].x == quads[0].x + 4 && quads[3].x == quads[0].x + 6 &&
                  quads[1].y == quads[0].y && quads[2].y == quads[0].y && quads[3].y == quads[0].y;
    for (uint32_t m = plan.packed; m; m &= m - 1) {
      const int i = std::countr_zero(m);
      const size_t bytes = pc.colors[i].texelBytes;
      if constexpr (N == 16)
        if (wholeRows && (bytes == 4 || bytes == 8)) {
          storeWholeRows(packed[i], bytes, pc.colors[i].at(quads[0].x, quads[0].y, 0),
                         pc.colors[i].at(quads[0].x, quads[0].y + 1, 0));
          continue;
        }
      // Each row of a quad is two adjacent texels in the target and two adjacent lanes in the
      // packed block: a row written whole is one copy.
      for (int q = 0; q < nQuads; ++q)
        for (int r = 0; r < 2; ++r) {
          const uint32_t row = (write >> (4 * q + 2 * r)) & 3u;
          if (!row) continue;
          std::byte* dst = pc.colors[i].at(quads[q].x, quads[q].y + r, 0);
          const std::byte* src = packed[i] + size_t(q * 4 + 2 * r) * bytes;
          if (row == 3u) {
            copyTexel(dst, src, 2 * bytes);
            continue;
          }
          if (row & 1u) copyTexel(dst, src, bytes);
          if (row & 2u) copyTexel(dst + bytes, src + bytes, bytes);
        }
    }
    return;
  }

  const float kConst[4] = {float(cmd.blendConstant.r), float(cmd.blendConstant.g),
                           float(cmd.blendConstant.b), float(cmd.blendConstant.a)};
  const bool hasStencil = plan.stencil;
  const StencilFaceState& sf =
      ds ? (t0.front ? ds->stencilFront : ds->stencilBack) : StencilFaceState{};
  const uint8_t sref = uint8_t(cmd.stencilReference);
  const uint8_t readMask = ds ? uint8_t(ds->stencilReadMask) : 0xFF;
  const uint8_t writeMaskS = plan.stencilWriteMask;
  for (int q = 0; q < nQuads; ++q)
    for (int p = 0; p < 4; ++p) {
      const Triangle& t = *b.tris[triOf(q)];
      const EdgeSetup& es = b.edges[triOf(q)];
      int lane = q * 4 + p;
      uint32_t cov = quads[q].coverage[p] & sampleMask;
      if (!cov) continue;
      int px = quads[q].x + (p & 1), py = quads[q].y + (p >> 1);
      PixelHistoryRecorder* hist = pc.history && pc.history->watches(px, py) ? pc.history : nullptr;
      if ((inv.discardMask >> lane) & 1u) {
        if (hist) hist->fragment(t, cmd, inv, lane, FragmentFate::Discarded);
        continue;
      }
      for (uint32_t s = 0; s < pc.samples; ++s) {
        if (!((cov >> s) & 1u)) continue;
        float z;
        if (fs && fs->writesFragDepth)
          z = inv.fragDepth[lane];
        else if (pc.samples == 1)
          z = inv.position[2][lane];
        else
          z = depthAt(es, t, px * S + pc.sampleX[s], py * S + pc.sampleY[s]);
        z = testedDepth(z, t, cmd.viewport);
        std::byte* dsTexel = pc.depth.tex ? pc.depth.at(px, py, s) : nullptr;
        const float storedZ = hasDepth ? storedDepth(pc.depth.format, dsTexel) : 0.0f;
        // Stencil test, then depth test, then the stencil op for the outcome.
        if (hasStencil) {
          uint8_t cur = decodeStencil(pc.depth.format, dsTexel);
          bool spass = compareU(sf.compare, sref & readMask, cur & readMask);
          bool dpass = spass && (!hasDepth || compare(ds->depthCompare, z, storedZ));
          StencilOperation op = !spass ? sf.failOp : (!dpass ? sf.depthFailOp : sf.passOp);
          uint8_t nv = stencilOp(op, cur, sref);
          encodeStencil(pc.depth.format, uint8_t((cur & ~writeMaskS) | (nv & writeMaskS)), dsTexel);
          if (!spass) {
            if (hist)
              hist->fragment(t, cmd, inv, lane, FragmentFate::StencilFailed, s, z, storedZ,
                             hasDepth);
            continue;
          }
          if (!dpass) {
            if (hist)
              hist->fragment(t, cmd, inv, lane, FragmentFate::DepthFailed, s, z, storedZ, true);
            continue;
          }
        } else if (hasDepth && !compare(ds->depthCompare, z, storedZ)) {
          if (hist)
            hist->fragment(t, cmd, inv, lane, FragmentFate::DepthFailed, s, z, storedZ, true);
          continue;
        }
        if (hasDepth && depthWrite) {
          float nz[4] = {z, 0, 0, 0};
          storeTexel(pc.depth.format, nz, dsTexel);
        }
        ++b.work.samplesWritten;
        bool anyWrite = false;
        for (size_t i = 0; i < nTargets && i < pc.colorCount; ++i) {
          const ColorTargetState& ts = desc.fragment->targets[i];
          const Attachment& att = pc.colors[i];
          if (!att.tex || ts.writeMask == 0) continue;
          anyWrite = true;
          std::byte* texel = att.at(px, py, s);
          if ((plan.packed >> i) & 1u) {
            copyTexel(texel, packed[i] + size_t(lane) * att.texelBytes, att.texelBytes);
            continue;
          }
          float src[4] = {inv.color[i][0][lane], inv.color[i][1][lane], inv.color[i][2][lane],
                          inv.color[i][3][lane]};
          float dst[4];
          bool needDst = ts.blend || ts.writeMask != ColorWrite::All;
          if (needDst) loadTexel(att.format, texel, dst);
          float before[4] = {dst[0], dst[1], dst[2], dst[3]};
          float result[4] = {src[0], src[1], src[2], src[3]};
          if (ts.blend) {
            blend(*ts.blend, att.unorm, src, dst, kConst);
            std::memcpy(result, dst, sizeof result);
          }
          if (ts.writeMask != ColorWrite::All)
            for (int c = 0; c < 4; ++c)
              if (!((ts.writeMask >> c) & 1u)) result[c] = before[c];
          storeTexel(att.format, result, texel);
          if (hist && i == 0 && hist->watchesSample(s)) {
            float stored4[4];
            decodeTexel(att.format, texel, stored4);
            hist->stored(src, needDst ? before : nullptr, stored4, ts.blend.has_value());
          }
        }
        if (hist)
          hist->fragment(t, cmd, inv, lane,
                         anyWrite || nTargets == 0 ? FragmentFate::Written
                                                   : FragmentFate::WriteMasked,
                         s, z, storedZ, hasDepth);
      }
    }
}

// An 8x8 block at (bx, by) that triangle t (edges es) covers whole, shaded as one invocation of
// the entry point's block form (EntryPoint::fragmentBlock; DrawData::MergePlan::wholeBlocks
// holds) and merged as the direct merge writes it: its lanes are the four batches of a row of
// quads each that the tile kernel would build (rowLayout, whose laneStep b holds), with the same
// weights, inputs and texels lane by lane, and every lane is written.
template <bool Timed>
[[gnu::always_inline]] inline void shadeBlock(PassContext& pc, const QuadBatch<16>& b,
                                              const Triangle& t, const EdgeSetup& es, int bx,
                                              int by) {
  constexpr int N = kBlockLanes, kRows = N / 16; // rows of four quads, 16 lanes each
  using VF = typename VectorOf<float, 16>::type;
  using VI = typename VectorOf<int32_t, 16>::type;
  const DrawData& d = pc.draws[t.draw];
  const int64_t S = int64_t(1) << pc.subpixelBits;
  const bool timed = Timed && b.work.batches % kStageSampleEvery == 0;
  b.work.batches += kRows, b.work.quads += N / 4, b.work.coveredLanes += N;
  b.work.samplesWritten += N, ++b.work.blocks;
  FragmentInvocation<N> inv;
  inv.frontFacing = t.front;
  for (int q = 0; q < N / 4; ++q) inv.primitiveIndex[q] = t.primitiveId;
  inv.bindings = &d.bindings;
  inv.activeMask = ~LaneMaskOf<N>(0), inv.helperMask = 0, inv.discardMask = 0;
  const float* vertex[4] = {};
  if (d.locations) {
    for (int k = 0; k < 3; ++k) vertex[k] = d.vertex(t.v[k]);
    vertex[3] = d.vertex(t.provoking);
  }
  VF z[3], invW[3];
  for (int k = 0; k < 3; ++k) z[k] = VF{} + t.z[k], invW[k] = VF{} + t.invW[k];
  // Lane 4 q + 2 y + x of a row is pixel (2 q + x, y) from the row's first.
  const VI column = {0, 1, 0, 1, 2, 3, 2, 3, 4, 5, 4, 5, 6, 7, 6, 7};
  const VI row = {0, 0, 1, 1, 0, 0, 1, 1, 0, 0, 1, 1, 0, 0, 1, 1};
  for (int r = 0; r < kRows; ++r) {
    const int y = by + 2 * r, at = 16 * r;
    VF lam[3];
    rowWeights<16>(es, b.laneStep, bx * S + S / 2, y * S + S / 2, lam);
    const VF px = __builtin_convertvector(column + bx, VF) + 0.5f,
             py = __builtin_convertvector(row + y, VF) + 0.5f;
    std::memcpy(inv.position[0].v + at, &px, sizeof px);
    std::memcpy(inv.position[1].v + at, &py, sizeof py);
    VF pw[3], rsum;
    depthAndPerspective(lam, z, invW, inv.position[2].v + at, inv.position[3].v + at, pw, rsum);
    interpolateLocations(
        d, lam, pw, rsum, [&](int v, int k, VF& out) { out = VF{} + vertex[v][k]; },
        [&](uint32_t loc, int c) { return inv.inputs[loc][c].v + at; });
  }
  const uint64_t shadeStart = timed ? stageTicks() : 0;
  d.pipeline->fragmentEntry()->fragmentBlock(inv);
  const uint64_t mergeStart = timed ? stageTicks() : 0;
  if (timed) b.ticks.shade += mergeStart - shadeStart, b.ticks.timedBatches += kRows;
  const MergeClock mergeClock{timed ? &b.ticks.merge : nullptr, mergeStart};
  // Each row's 16 lanes encoded as a batch's are, and stored as its two rows of 8 texels.
  for (uint32_t m = d.merge.packed; m; m &= m - 1) {
    const Attachment& att = pc.colors[std::countr_zero(m)];
    const F32<N>* color = inv.color[std::countr_zero(m)];
    for (int r = 0; r < kRows; ++r) {
      F32<16> lanes[4];
      for (int c = 0; c < 4; ++c) std::memcpy(lanes[c].v, color[c].v + 16 * r, sizeof lanes[c].v);
      alignas(64) std::byte packed[16 * kMaxTexelBytes];
      encodeLanes<16>(att.format, lanes, packed);
      storeWholeRows(packed, att.texelBytes, att.at(bx, by + 2 * r, 0),
                     att.at(bx, by + 2 * r + 1, 0));
    }
  }
}

template <int N>
void resetBatch(QuadBatch<N>& b) {
  b.n = b.nTris = 0, b.laneCover = 0, b.rowLayout = false;
}

} // namespace tessera::raster
