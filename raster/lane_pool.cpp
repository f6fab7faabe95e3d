// Shading and merging a batch of packed fragments (lane_pool.hpp).
#include "raster/lane_pool.hpp"
#include "raster/direct_merge.hpp"

#include <cstring>
#include <utility>

namespace tessera::raster {

#if !defined(__clang__) // see runFragmentSimd in core/shader.hpp
[[gnu::target_clones("arch=x86-64-v4", "arch=x86-64-v3", "default")]]
#endif
void shadePackedLanes(PassContext& pc, LanePool& pool, int m, bool stageTiming,
                      FragmentWork& work, StageTicks& ticks) {
  constexpr int N = LanePool::kBatch;
  const DrawData& d = pc.draws[pool.draw];
  const RenderPipeline& pipe = *d.pipeline;
  const EntryPoint& fs = *pipe.fragmentEntry(); // only packing entry points fill the pool
  const bool derivatives = fs.derivativeInput >= 0;
  const bool timed = stageTiming && work.packedBatches % kStageSampleEvery == 0;
  ++work.packedBatches;
  // Every per-fragment array the draw uses (the rest of the pool's are never read).
  const auto eachArray = [&](const auto& f) {
    f(pool.x), f(pool.y), f(pool.z), f(pool.invW), f(pool.depthBias);
    for (uint32_t loc = 0; loc < d.locations; ++loc)
      for (int c = 0; c < d.components[loc]; ++c) f(pool.inputs[loc][c]);
    if (derivatives)
      for (int c = 0; c < 4; ++c) f(pool.ddx[c]), f(pool.ddy[c]);
  };
  // In a short batch, lanes m.. repeat lane 0, so their arithmetic stays finite and their
  // sampling joins lane 0's runs; they are not merged.
  if (m < N)
    eachArray([&](auto* a) {
      for (int l = m; l < N; ++l) a[l] = a[0];
    });

  using VF = VectorOf<float, N>::type;
  using VI = VectorOf<int32_t, N>::type;
  const auto load = [](const auto* a, auto& v) { std::memcpy(&v, a, sizeof v); };
  const auto store = [](F32<N>& dst, const VF& v) { std::memcpy(dst.v, &v, sizeof v); };
  FragmentInvocation<N> inv;
  VI x, y;
  load(pool.x, x), load(pool.y, y);
  // The same operations as shadeQuads' for a quad's lanes, so the same values.
  store(inv.position[0], __builtin_convertvector(x, VF) + 0.5f);
  store(inv.position[1], __builtin_convertvector(y, VF) + 0.5f);
  std::memcpy(inv.position[2].v, pool.z, sizeof inv.position[2].v);
  std::memcpy(inv.position[3].v, pool.invW, sizeof inv.position[3].v);
  for (uint32_t loc = 0; loc < d.locations; ++loc)
    for (int c = 0; c < 4; ++c) {
      if (c < d.components[loc])
        std::memcpy(inv.inputs[loc][c].v, pool.inputs[loc][c], sizeof inv.inputs[loc][c].v);
      else
        store(inv.inputs[loc][c], VF{} + 0.0f); // undeclared components read as 0
    }
  InputDerivatives<N> deriv;
  if (derivatives)
    for (int c = 0; c < 4; ++c) {
      std::memcpy(deriv.ddx[c].v, pool.ddx[c], sizeof deriv.ddx[c].v);
      std::memcpy(deriv.ddy[c].v, pool.ddy[c], sizeof deriv.ddy[c].v);
    }
  inv.inputDerivatives = &deriv;
  inv.frontFacing = pool.front;
  inv.bindings = &d.bindings;
  inv.activeMask = LaneMask((uint64_t(1) << m) - 1); // m <= 16
  inv.helperMask = 0;
  inv.discardMask = 0;

  const uint64_t shadeStart = timed ? stageTicks() : 0;
  fs.fragmentSimd(inv);
  const uint64_t mergeStart = timed ? stageTicks() : 0;
  if (timed) ticks.packedShade += mergeStart - shadeStart, ++ticks.timedPacked;
  {
    // The direct merge (DrawData::MergePlan::direct: the pool is filled only under it), lane by
    // lane: each lane is its own pixel.
    const MergeClock mergeClock{timed ? &ticks.packedMerge : nullptr, mergeStart};
    const DrawData::MergePlan& plan = d.merge;
    uint32_t write =
        (pipe.descriptor().multisample.mask & 1u) ? inv.activeMask & ~inv.discardMask : 0u;
    write = depthStep(
        pc, d, inv, write, pool.depthTested,
        [&](int lane) {
          return std::pair{pool.x[lane], pool.y[lane]};
        },
        [&](int lane) { return pool.depthBias[lane]; });
    work.samplesWritten += uint64_t(std::popcount(write));
    alignas(64) std::byte packed[N * kMaxTexelBytes];
    for (uint32_t t = plan.packed; t && write; t &= t - 1) {
      const int target = std::countr_zero(t);
      const Attachment& att = pc.colors[target];
      encodeLanes<N>(att.format, inv.color[target], packed);
      for (uint32_t w = write; w; w &= w - 1) {
        const int lane = std::countr_zero(w);
        copyTexel(att.at(pool.x[lane], pool.y[lane], 0), packed + size_t(lane) * att.texelBytes,
                  att.texelBytes);
      }
    }
  }
  // What waits now is lanes m.. : the bitmap is cleared whole (a few wide stores) and their
  // pixels set again, rather than the m shaded lanes' bits cleared one by one (a chain of
  // read-modify-writes on the same few rows).
  std::memset(pool.pending, 0, sizeof pool.pending);
  for (int l = m; l < pool.n; ++l)
    pool.pending[pool.y[l] - pool.tileY] |= uint64_t(1) << (pool.x[l] - pool.tileX);
  pool.n -= m;
  if (pool.n) eachArray([&](auto* a) { std::memcpy(a, a + N, N * sizeof *a); });
}

} // namespace tessera::raster
