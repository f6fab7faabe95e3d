// Coverage: a triangle's edge functions in fixed point (exact int64 sums), the barycentric
// weights and depth they give at a sample, and the 8x8-block masks the tile kernel tests
// (trivial accept / reject as llvmpipe's rasterizer does). Internal to the rasterizer.
#pragma once
#include "core/cpu_features.hpp"
#include "core/lanes.hpp"
#include "raster/primitives.hpp"

#include <algorithm>
#include <cstdint>
#if defined(__x86_64__)
#include <immintrin.h>
#endif

namespace tessera::raster {

// Per-triangle values the quad loop needs, derived once per tile visit.
struct EdgeSetup {
  int64_t A[3], B[3], C[3];
  double invArea;
};

inline EdgeSetup edgesOf(const Triangle& t) {
  EdgeSetup e;
  for (int i = 0; i < 3; ++i) {
    int a = (i + 1) % 3, b = (i + 2) % 3;
    e.A[i] = -(int64_t(t.y[b]) - t.y[a]);
    e.B[i] = int64_t(t.x[b]) - t.x[a];
    e.C[i] = -(e.A[i] * t.x[a] + e.B[i] * t.y[a]);
  }
  e.invArea = t.invArea2;
  return e;
}

// Edge function i at the fixed-point point (X, Y), and the barycentric weight it gives.
[[gnu::always_inline]] inline int64_t edgeAt(const EdgeSetup& es, int i, int64_t X, int64_t Y) {
  return es.A[i] * X + es.B[i] * Y + es.C[i];
}
[[gnu::always_inline]] inline float weightOf(const EdgeSetup& es, int64_t edge) {
  return float(double(edge) * es.invArea);
}
[[gnu::always_inline]] inline float barycentric(const EdgeSetup& es, int i, int64_t X, int64_t Y) {
  return weightOf(es, edgeAt(es, i, X, Y));
}
// Interpolated depth at (X, Y) (the z of @builtin(position) at a pixel centre).
[[gnu::always_inline]] inline float depthAt(const EdgeSetup& es, const Triangle& t, int64_t X,
                                            int64_t Y) {
  return barycentric(es, 0, X, Y) * t.z[0] + barycentric(es, 1, X, Y) * t.z[1] +
         barycentric(es, 2, X, Y) * t.z[2];
}
// The depth the depth test sees: biased, then clamped to the viewport's range.
[[gnu::always_inline]] inline float testedDepth(float z, float depthBias, const Viewport& vp) {
  return minNum(maxNum(z + depthBias, vp.minDepth), vp.maxDepth);
}
[[gnu::always_inline]] inline float testedDepth(float z, const Triangle& t, const Viewport& vp) {
  return testedDepth(z, t.depthBias, vp);
}

// The coverage of an 8x8-pixel block at one sample position per pixel (offset sx, sy in fixed
// point) as a 64-bit mask, bit 8 * row + column: each edge is evaluated for a row of 8 pixels at
// once (a fixed-length loop across lanes, in int64 like the per-sample test).
[[gnu::always_inline]] inline uint64_t blockCoverage(const EdgeSetup& es, const Triangle& t, int bx,
                                                     int by, int64_t S, int64_t sx, int64_t sy) {
  // A x for the block's 8 columns, once per block; each row adds B y + C + bias (the same sums).
  int64_t ax[3][8];
  for (int i = 0; i < 3; ++i)
    for (int c = 0; c < 8; ++c) ax[i][c] = es.A[i] * ((bx + c) * S + sx);
  uint64_t mask = 0;
  for (int r = 0; r < 8; ++r) {
    const int64_t Y = (by + r) * S + sy;
    bool in[8];
    for (int c = 0; c < 8; ++c) in[c] = true;
    for (int i = 0; i < 3; ++i) {
      const int64_t rowC = es.B[i] * Y + es.C[i] + t.edgeBias[i];
      for (int c = 0; c < 8; ++c) in[c] &= ax[i][c] + rowC >= 0;
    }
    uint64_t bits = 0;
    for (int c = 0; c < 8; ++c) bits |= uint64_t(in[c]) << c;
    mask |= bits << (8 * r);
  }
  return mask;
}
#if defined(__GNUC__) && !defined(__clang__) && defined(__x86_64__)
// blockCoverage on x86-64-v4 CPUs: each edge's A x for the 8 columns in one register of int64,
// each row's B y + C + bias added as a broadcast (the row sum advances by B S, exact in int64),
// and the row's bits straight from the compare masks. GCC's form of the lane loops above
// computed each row's sum with scalar multiplies and broadcasts, and built the bits one by one
// (about 3% of the PBR frame). Same integer sums, so the same mask. Only called where kCpuIsV4
// holds, from the tile kernel's x86-64-v4 clone (GCC keeps it out of line there; the call cost
// did not show in the measurements).
[[gnu::target("avx512f,avx512dq,avx512bw,avx512vl")]] inline uint64_t
blockCoverage8x8(const EdgeSetup& es, const Triangle& t, int bx, int by, int64_t S, int64_t sx,
                 int64_t sy) {
  const __m512i columnX = _mm512_add_epi64(
      _mm512_set1_epi64(int64_t(bx) * S + sx),
      _mm512_mullo_epi64(_mm512_set_epi64(7, 6, 5, 4, 3, 2, 1, 0), _mm512_set1_epi64(S)));
  const int64_t Y0 = int64_t(by) * S + sy;
  __m512i ax[3];
  int64_t rowSum[3];
  for (int i = 0; i < 3; ++i)
    ax[i] = _mm512_mullo_epi64(columnX, _mm512_set1_epi64(es.A[i])),
    rowSum[i] = es.B[i] * Y0 + es.C[i] + t.edgeBias[i];
  const __m512i zero = _mm512_setzero_si512();
  uint64_t mask = 0;
  for (int r = 0; r < 8; ++r) {
    __mmask8 in = 0xff;
    for (int i = 0; i < 3; ++i) {
      in &= _mm512_cmpge_epi64_mask(_mm512_add_epi64(ax[i], _mm512_set1_epi64(rowSum[i])), zero);
      rowSum[i] += es.B[i] * S;
    }
    mask |= uint64_t(in) << (8 * r);
  }
  return mask;
}
#endif
// The pixels of the 8x8 block at (bx, by) inside [x0, x1] x [y0, y1], as a blockCoverage mask.
inline uint64_t blockClip(int bx, int by, int x0, int y0, int x1, int y1) {
  const int cs = std::max(x0 - bx, 0), ce = std::min(x1 - bx, 7), rs = std::max(y0 - by, 0),
            re = std::min(y1 - by, 7);
  if (cs > ce || rs > re) return 0;
  const uint64_t row = ((uint64_t(1) << (ce - cs + 1)) - 1) << cs;
  uint64_t mask = 0;
  for (int r = rs; r <= re; ++r) mask |= row << (8 * r);
  return mask;
}

} // namespace tessera::raster
