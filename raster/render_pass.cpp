// Executes one render pass: load ops, vertex stage and setup per draw, binning into 64x64 tiles,
// tiles rasterized in parallel (each in primitive order, so results never depend on the thread
// count), then MSAA resolve and store ops.
#include "raster/output_merge.hpp"
#include "raster/pixel_history.hpp"
#include "raster/rasterizer.hpp"
#include "raster/stages.hpp"

#include <algorithm>
#include <bit>
#include <chrono>
#include <cstring>
#include <fmt/format.h>
#include <tbb/global_control.h>
#include <tbb/parallel_for.h>
#include <tbb/task_arena.h>
#include <thread>
#if defined(__x86_64__)
#include <x86intrin.h>
#endif

namespace tessera {

using namespace raster;

struct TileRasterizer::Workers {
  explicit Workers(uint32_t n) : threads(n), arena(int(n)) {}
  uint32_t threads;
  tbb::task_arena arena;
};

// Each draw's geometry: its triangles after clipping and setup, in primitive order.
namespace {
// A tile's timestamp sums (stage timing): its whole run, its clear, and the timed batches'
// shader calls and merges.
struct StageTicks {
  uint64_t tile = 0, clear = 0, shade = 0, merge = 0, timedBatches = 0;
};
} // namespace

struct DrawGeometry {
  std::vector<AssembledPrimitive> prims; // the vertex stage's output, reused from pass to pass
  std::vector<Triangle> tris;
  ScreenVertexCache screen; // the draw's vertices in framebuffer space, reused from pass to pass
  uint64_t clipped = 0, culled = 0, vertices = 0;
  double vertexMs = 0, setupMs = 0;
};
struct TileRasterizer::Scratch {
  std::vector<DrawData> draws;
  std::vector<DrawGeometry> geo;
  std::vector<std::vector<const Triangle*>> bins; // per tile, in primitive order
  std::vector<FragmentWork> tileWork;             // per tile, summed into the stats after
  std::vector<StageTicks> tileTicks;              // per tile, with stage timing on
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
// Adds the time from `start` to its end of scope to `merge` (the merge has several returns).
struct MergeClock {
  StageTicks* ticks;
  uint64_t start;
  ~MergeClock() {
    if (ticks) ticks->merge += stageTicks() - start;
  }
};

// WebGPU's standard 4x sample positions (spec "Multisampling"), in pixel units.
constexpr float kSamplePos4[4][2] = {
    {0.375f, 0.125f}, {0.875f, 0.375f}, {0.125f, 0.625f}, {0.625f, 0.875f}};

struct Attachment {
  Texture* tex = nullptr;
  uint32_t level = 0, layer = 0;
  TextureFormat format = TextureFormat::Undefined;
  bool unorm = false;
  // Addressing of the one subresource a pass writes, resolved at the pass start.
  std::byte* base = nullptr;
  size_t width = 0, samples = 1, texelBytes = 0;
  std::byte* at(int x, int y, uint32_t s) const {
    return base + ((size_t(y) * width + size_t(x)) * samples + s) * texelBytes;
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
  bool simd = true;
  PixelHistoryRecorder* history = nullptr;
  int debugPixel[2] = {-1, -1};
  bool stageTiming = false;
};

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

// The widest texel of any attachment format (rgba32float).
constexpr size_t kMaxTexelBytes = 16;

// Per-triangle values the quad loop needs, derived once per tile visit.
struct EdgeSetup {
  int64_t A[3], B[3], C[3];
  double invArea;
};

EdgeSetup edgesOf(const Triangle& t) {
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
[[gnu::always_inline]] inline float testedDepth(float z, const Triangle& t, const Viewport& vp) {
  return minNum(maxNum(z + t.depthBias, vp.minDepth), vp.maxDepth);
}

// A texel copy of a known-small size as a fixed-size move (a variable-size memcpy is a call).
[[gnu::always_inline]] inline void copyTexel(std::byte* dst, const std::byte* src, size_t bytes) {
  switch (bytes) {
  case 1:
    std::memcpy(dst, src, 1);
    return;
  case 2:
    std::memcpy(dst, src, 2);
    return;
  case 4:
    std::memcpy(dst, src, 4);
    return;
  case 8:
    std::memcpy(dst, src, 8);
    return;
  case 16:
    std::memcpy(dst, src, 16);
    return;
  case 32:
    std::memcpy(dst, src, 32);
    return;
  default:
    std::memcpy(dst, src, bytes);
  }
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

// The depth stored at one sample of the depth attachment (what the depth test compares with).
[[gnu::always_inline]] inline float storedDepth(TextureFormat format, const std::byte* texel) {
  float stored[4];
  loadTexel(format, texel, stored);
  return stored[0];
}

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
  // The tile's fragment work so far, and its stage timestamps (mutable: shadeQuads takes the
  // batch as const).
  mutable FragmentWork work;
  mutable StageTicks ticks;
};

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
  int qx[4], qy[4], tq[4]; // tq: each quad's index into b.tris
  for (int q = 0; q < 4; ++q) {
    const int u = q < nQuads && q < N / 4 ? q : 0;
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
  // One triangle: each lane's edge value straight from its sample point, A X + B Y + C at
  // X = x S + S/2 (and Y alike), three broadcasts per edge instead of per-quad values picked
  // onto their lanes; for four quads in a row (rowLayout), quad 0's value plus the lane's
  // precomputed step. The integer sums are exact, so each is the value the per-quad form below
  // adds up (edgeAt at the quad's first pixel plus the steps to the lane's). The row form
  // measured the 1080p full-screen pass 4-5% faster (B/A 0.950 and 0.958, sets of 6 alternated
  // runs) and the PBR frame's tone map 8.2 -> 7.7 ms (medians of 3).
  if constexpr (OneTri) {
    const EdgeSetup& es = b.edges[0];
    VFH piece[3][2];
    if (b.rowLayout) {
      const int64_t X0 = quads[0].x * S + S / 2, Y0 = quads[0].y * S + S / 2;
      for (int i = 0; i < 3; ++i) {
        const int64_t e0 = edgeAt(es, i, X0, Y0);
        for (int h = 0; h < N / H; ++h) {
          VLH step;
          std::memcpy(&step, b.laneStep[i] + h * H, sizeof step);
          piece[i][h] =
              __builtin_convertvector(__builtin_convertvector(step + e0, VDH) * es.invArea, VFH);
        }
      }
    } else {
      using VIH = typename VectorOf<int32_t, H>::type;
      for (int h = 0; h < N / H; ++h) {
        VIH hx, hy;
        std::memcpy(&hx, reinterpret_cast<const int32_t*>(&lx) + h * H, sizeof hx);
        std::memcpy(&hy, reinterpret_cast<const int32_t*>(&ly) + h * H, sizeof hy);
        const VLH X = __builtin_convertvector(hx, VLH) * S + S / 2,
                  Y = __builtin_convertvector(hy, VLH) * S + S / 2;
        for (int i = 0; i < 3; ++i) {
          const VLH e = X * es.A[i] + Y * es.B[i] + es.C[i];
          piece[i][h] = __builtin_convertvector(__builtin_convertvector(e, VDH) * es.invArea, VFH);
        }
      }
    }
    for (int i = 0; i < 3; ++i) {
      if constexpr (N == H)
        lam[i] = piece[i][0];
      else
        lam[i] = __builtin_shufflevector(piece[i][0], piece[i][1], 0, 1, 2, 3, 4, 5, 6, 7, 8, 9, 10,
                                         11, 12, 13, 14, 15);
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
  store(inv.position[2], lam[0] * z[0] + lam[1] * z[1] + lam[2] * z[2]);
  store(inv.position[3], lam[0] * invW[0] + lam[1] * invW[1] + lam[2] * invW[2]);
  // Perspective-correct weights once per lane: q_i = l_i / w_i, then one reciprocal of their
  // sum, as GPUs interpolate (a reciprocal per lane, a multiply per component).
  const VF pw[3] = {lam[0] * invW[0], lam[1] * invW[1], lam[2] * invW[2]};
  const VF rsum = 1.0f / (pw[0] + pw[1] + pw[2]);
  for (uint32_t loc = 0; loc < d.locations; ++loc) {
    const InterpolationType it = d.interpolation[loc];
    // Only the components the fragment stage declares; the rest read as 0.
    for (int c = 0; c < 4; ++c) {
      const int k = 4 + 4 * int(loc) + c;
      F32<N>& out = inv.inputs[loc][c];
      if (c >= d.components[loc]) {
        store(out, VF{} + 0.0f);
        continue;
      }
      if (it == InterpolationType::Flat) {
        VF v;
        spread(v, [&](int q) { return quadVertex[3][q][k]; });
        store(out, v);
        continue;
      }
      VF a0, a1, a2;
      spread(a0, [&](int q) { return quadVertex[0][q][k]; });
      spread(a1, [&](int q) { return quadVertex[1][q][k]; });
      spread(a2, [&](int q) { return quadVertex[2][q][k]; });
      if (it == InterpolationType::Linear)
        store(out, lam[0] * a0 + lam[1] * a1 + lam[2] * a2);
      else
        store(out, (pw[0] * a0 + pw[1] * a1 + pw[2] * a2) * rsum);
    }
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
  const MergeClock mergeClock{timed ? &b.ticks : nullptr, mergeStart};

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
    const bool writesDepth = fs && fs->writesFragDepth;
    // The lanes written: covered, not discarded, sample 0 in the pipeline's mask, and through
    // the depth test (in lane order; a batch's quads are distinct pixels).
    uint32_t write = (sampleMask & 1u) ? laneCover & ~inv.discardMask : 0u;
    if (hasDepth && (depthWrite || !b.depthTested))
      for (uint32_t m = write; m; m &= m - 1) {
        const int lane = std::countr_zero(m), q = lane / 4, p = lane % 4;
        const int px = quads[q].x + (p & 1), py = quads[q].y + (p >> 1);
        const float z = testedDepth(writesDepth ? inv.fragDepth[lane] : inv.position[2][lane],
                                    *b.tris[triOf(q)], cmd.viewport);
        std::byte* dsTexel = pc.depth.at(px, py, 0);
        if (!b.depthTested &&
            !compare(ds->depthCompare, z, storedDepth(pc.depth.format, dsTexel))) {
          write &= ~(1u << lane);
          continue;
        }
        if (depthWrite) {
          const float nz[4] = {z, 0, 0, 0};
          storeTexel(pc.depth.format, nz, dsTexel);
        }
      }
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

// The output merge's plan for one draw of the pass (see DrawData::MergePlan): the same
// decisions shadeQuads made per batch from the pipeline and the pass.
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
  return plan;
}

template <int N>
void resetBatch(QuadBatch<N>& b) {
  b.n = b.nTris = 0, b.laneCover = 0, b.rowLayout = false;
}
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
  // Early depth test: where a failing fragment can have no effect (no frag_depth, no stencil
  // writes, no pixel history), samples that fail the depth test are dropped before shading.
  // The depth is computed exactly as the merge computes it, so the results do not change.
  const DrawData& dd = pc.draws[t.draw];
  const auto& pdesc = dd.pipeline->descriptor();
  const EntryPoint* fsEntry = dd.pipeline->fragmentEntry();
  const DepthStencilState* dss = pdesc.depthStencil ? &*pdesc.depthStencil : nullptr;
  bool stencilWrites = false;
  if (dss && pc.stencilAspect)
    for (const StencilFaceState* f : {&dss->stencilFront, &dss->stencilBack})
      stencilWrites |= f->failOp != StencilOperation::Keep ||
                       f->depthFailOp != StencilOperation::Keep ||
                       f->passOp != StencilOperation::Keep || f->compare != CompareFunction::Always;
  const bool earlyZ = !pc.history && dss && pc.depthAspect &&
                      dss->depthCompare != CompareFunction::Always && !stencilWrites &&
                      !(fsEntry && fsEntry->writesFragDepth);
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
  // NaN-aware clamps were the kernel's hottest lines in the PBR frame). Only covered pixels are
  // read (a quad's right column may lie past an odd-width target).
  const auto earlyZQuad = [&](int qx, int qy, uint32_t covered) __attribute__((always_inline)) {
    using VL = VectorOf<int64_t, 4>::type;
    using VD = VectorOf<double, 4>::type;
    using VF = VectorOf<float, 4>::type;
    const VL X = (VL{0, 1, 0, 1} + qx) * S + pc.sampleX[0],
             Y = (VL{0, 0, 1, 1} + qy) * S + pc.sampleY[0];
    VF b[3];
    for (int i = 0; i < 3; ++i)
      b[i] = __builtin_convertvector(
          __builtin_convertvector(es.A[i] * X + es.B[i] * Y + es.C[i], VD) * es.invArea, VF);
    VF z = b[0] * t.z[0] + b[1] * t.z[1] + b[2] * t.z[2];
    z = z + t.depthBias;
    const VF lo = VF{} + vpt.minDepth, hi = VF{} + vpt.maxDepth;
    z = (z > lo) | (lo != lo) ? z : lo; // maxNum
    z = (z < hi) | (hi != hi) ? z : hi; // minNum
    float zs[4], stored[4];
    std::memcpy(zs, &z, sizeof zs);
    for (int p = 0; p < 4; ++p)
      stored[p] = (covered >> p) & 1u
                      ? storedDepth(pc.depth.format, pc.depth.at(qx + (p & 1), qy + (p >> 1), 0))
                      : 0.0f;
    uint32_t pass = 0;
    for (int p = 0; p < 4; ++p) pass |= uint32_t(compare(dss->depthCompare, zs[p], stored[p])) << p;
    return covered & pass;
  };
  // Sample offsets' extent, for the block tests below.
  int64_t sxMin = pc.sampleX[0], sxMax = sxMin, syMin = pc.sampleY[0], syMax = syMin;
  for (uint32_t s = 1; s < pc.samples; ++s) {
    sxMin = std::min(sxMin, pc.sampleX[s]), sxMax = std::max(sxMax, pc.sampleX[s]);
    syMin = std::min(syMin, pc.sampleY[s]), syMax = std::max(syMax, pc.sampleY[s]);
  }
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
      for (int r = 0; r < kBlock; r += 2) {
        batch.nTris = 1;
        batch.rowLayout = true;
        for (int j = 0; j < N / 4; ++j) {
          QuadWork& qw = batch.quads[j];
          const int xy[2] = {bx + 2 * j, by + r};
          std::memcpy(&qw.x, xy, sizeof xy);
          std::memcpy(qw.coverage, &kEveryPixel, sizeof kEveryPixel);
          batch.triOf[j] = 0;
        }
        n = N / 4, laneCover = 0xFFFFu;
        flush(true);
      }
      return;
    }
    for (int qy = bys & ~1; qy <= bye; qy += 2)
      for (int qx = bxs & ~1; qx <= bxe; qx += 2) {
        uint16_t cov[4] = {}; // per pixel: covered-sample bits
        uint32_t covered = 0; // bit p: pixel p has a covered sample
        if (pc.samples == 1) {
          const int sh = (qy - by) * 8 + (qx - bx);
          covered = (uint32_t(cover >> sh) & 3u) | (uint32_t(cover >> (sh + 8)) & 3u) << 2;
        } else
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
        if (!covered) continue;
        // A pixel an earlier triangle's pending quad covers: that quad is merged first (before
        // this quad's early depth test reads the depth it may write).
        for (int q = 0; q < ownFirst; ++q)
          if (batch.quads[q].x == qx && batch.quads[q].y == qy &&
              ((laneCover >> (4 * q)) & covered)) {
            flush(false);
            break;
          }
        if (earlyZ) {
          if (pc.samples == 1)
            covered = earlyZQuad(qx, qy, covered);
          else
            for (int p = 0; p < 4; ++p) {
              for (uint32_t s = 0; s < pc.samples; ++s)
                if (((cov[p] >> s) & 1u) && !passesEarlyZ(qx + (p & 1), qy + (p >> 1), s))
                  cov[p] &= uint16_t(~(1u << s));
              covered = (covered & ~(1u << p)) | uint32_t(cov[p] != 0) << p;
            }
          if (!covered) continue;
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
  auto t0 = std::chrono::steady_clock::now();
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
  SetupContext sctx{pass.width, pass.height, pc.subpixelBits, pc.depth.format, pc.history};
  // Draws run their geometry in parallel, each into its own triangle list (bins then see
  // submission order); with a pixel-history recorder, serially.
  std::vector<DrawGeometry>& geo = scratch_->geo;
  if (geo.size() < drawCount) geo.resize(drawCount);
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
    runVertexStage(d, workers_->threads, geo[i].prims);
    geo[i].vertexMs = msSince(tv);
    geo[i].vertices = d.vertices.size() / d.stride;
    auto ts = std::chrono::steady_clock::now();
    prepareScreenVertices(d, sctx, geo[i].screen);
    for (auto& p : geo[i].prims)
      clipAndSetup(d, uint32_t(i), p, sctx, geo[i].screen, geo[i].tris, geo[i].clipped,
                   geo[i].culled);
    geo[i].setupMs = msSince(ts);
  };
  auto tg = std::chrono::steady_clock::now();
  workers_->arena.execute([&] {
    if (workers_->threads > 1 && !pc.history && drawCount > 1)
      tbb::parallel_for(size_t(0), drawCount, [&](size_t i) { geometry(i); });
    else
      for (size_t i = 0; i < drawCount; ++i) geometry(i);
  });
  double geometryWall = msSince(tg), vsum = 0, ssum = 0;
  size_t total = 0;
  for (size_t i = 0; i < drawCount; ++i) {
    const DrawGeometry& g = geo[i];
    total += g.tris.size(), vsum += g.vertexMs, ssum += g.setupMs;
    stats_.trianglesClipped += g.clipped, stats_.trianglesCulled += g.culled,
        stats_.vertices += g.vertices;
    stats_.draws++;
  }
  // Stage times are the wall time of the geometry phase split by the stages' shares.
  double vertexMs = vsum + ssum > 0 ? geometryWall * vsum / (vsum + ssum) : 0,
         setupMs = geometryWall - vertexMs;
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
  stats_.triangles += total;

  // Binning: each tile lists its triangles in primitive order; a tile fully outside one edge
  // (tested at the tile corner that maximises the edge function) is skipped.
  auto tb = std::chrono::steady_clock::now();
  const int tilesX = int((pass.width + kTileSize - 1) / kTileSize);
  const int tilesY = int((pass.height + kTileSize - 1) / kTileSize);
  auto& bins = scratch_->bins;
  auto& tileWork = scratch_->tileWork;
  const size_t tileCount = size_t(tilesX) * tilesY;
  if (bins.size() < tileCount) bins.resize(tileCount); // grow only, as the per-draw lists
  if (tileWork.size() < tileCount) tileWork.resize(tileCount);
  auto& tileTicks = scratch_->tileTicks;
  if (pc.stageTiming && tileTicks.size() < tileCount) tileTicks.resize(tileCount);
  for (size_t ti = 0; ti < tileCount; ++ti) bins[ti].clear();
  for (size_t i = 0; i < drawCount; ++i)
    for (const Triangle& t : geo[i].tris) {
      int bx0 = t.minX >> kTileSizeLog2, bx1 = t.maxX >> kTileSizeLog2;
      int by0 = t.minY >> kTileSizeLog2, by1 = t.maxY >> kTileSizeLog2;
      bool single = bx0 == bx1 && by0 == by1;
      EdgeSetup es;
      if (!single) es = edgesOf(t);
      for (int by = by0; by <= by1; ++by)
        for (int bx = bx0; bx <= bx1; ++bx) {
          if (!single) {
            bool reject = false;
            for (int e = 0; e < 3 && !reject; ++e) {
              int64_t X = int64_t(es.A[e] > 0 ? (bx + 1) * kTileSize : bx * kTileSize) * S;
              int64_t Y = int64_t(es.B[e] > 0 ? (by + 1) * kTileSize : by * kTileSize) * S;
              reject = es.A[e] * X + es.B[e] * Y + es.C[e] < 0;
            }
            if (reject) continue;
          }
          bins[size_t(by) * tilesX + bx].push_back(&t);
        }
    }
  stats_.binMs += msSince(tb);

  // Tile rasterization.
  auto tr = std::chrono::steady_clock::now();
  auto doTile = [&](size_t ti) {
    int tx = int(ti % tilesX), ty = int(ti / tilesX);
    int x0 = tx * kTileSize, y0 = ty * kTileSize;
    int x1 = std::min<int>(x0 + kTileSize, int(pass.width)) - 1;
    int y1 = std::min<int>(y0 + kTileSize, int(pass.height)) - 1;
    const uint64_t start = pc.stageTiming ? stageTicks() : 0;
    for (const TileClear& c : tileClears) clearTile(c, x0, y0, x1, y1);
    const uint64_t cleared = pc.stageTiming ? stageTicks() : 0;
    StageTicks ticks;
    if (pc.simd) {
      QuadBatch<16> batch;
      if (pc.stageTiming) {
        for (const Triangle* t : bins[ti])
          rasterTriangleInTileSimdTimed(pc, batch, *t, x0, y0, x1, y1);
        flushQuads<16, true>(pc, batch);
      } else {
        for (const Triangle* t : bins[ti]) rasterTriangleInTileSimd(pc, batch, *t, x0, y0, x1, y1);
        flushQuads<16, false>(pc, batch);
      }
      tileWork[ti] = batch.work, ticks = batch.ticks;
    } else {
      QuadBatch<4> batch;
      if (pc.stageTiming) {
        for (const Triangle* t : bins[ti])
          rasterTriangleInTileImpl<4, true>(pc, batch, *t, x0, y0, x1, y1);
        flushQuads<4, true>(pc, batch);
      } else {
        for (const Triangle* t : bins[ti])
          rasterTriangleInTileImpl<4, false>(pc, batch, *t, x0, y0, x1, y1);
        flushQuads<4, false>(pc, batch);
      }
      tileWork[ti] = batch.work, ticks = batch.ticks;
    }
    if (pc.stageTiming) {
      ticks.tile = stageTicks() - start, ticks.clear = cleared - start;
      tileTicks[ti] = ticks;
    }
  };
  // Pixel history needs events in primitive order across the frame: run tiles serially then.
  if (workers_->threads > 1 && !pc.history)
    workers_->arena.execute(
        [&] { tbb::parallel_for(size_t(0), tileCount, [&](size_t ti) { doTile(ti); }); });
  else
    for (size_t ti = 0; ti < tileCount; ++ti) doTile(ti);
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
      total += double(k.tile), shade += net(k.shade, k.timedBatches) * scale;
      merge += net(k.merge, k.timedBatches) * scale + double(k.clear);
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
