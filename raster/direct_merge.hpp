// The output merge's pieces shared by quad batches (quad_shading.hpp) and packed lanes
// (lane_pool.hpp): texel copies, the stored depth, and the depth step of the direct merge
// (DrawData::MergePlan::direct). Internal to the rasterizer.
#pragma once
#include "core/shader.hpp"
#include "raster/coverage.hpp"
#include "raster/output_merge.hpp"
#include "raster/pass_context.hpp"

#include <bit>
#include <cstring>

namespace tessera::raster {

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

// The depth stored at one sample of the depth attachment (what the depth test compares with).
[[gnu::always_inline]] inline float storedDepth(TextureFormat format, const std::byte* texel) {
  float stored[4];
  loadTexel(format, texel, stored);
  return stored[0];
}

// The direct merge's depth step: for each lane of `write`, the depth test (unless the early
// depth test ran it: depthTested) and the depth write; returns the lanes that pass. pixelOf(lane)
// is the lane's pixel, biasOf(lane) its triangle's depth bias. The lanes are distinct pixels, so
// their order does not change the result.
template <int N, class PixelOf, class BiasOf>
[[gnu::always_inline]] inline uint32_t
depthStep(const PassContext& pc, const DrawData& d, const FragmentInvocation<N>& inv,
          uint32_t write, bool depthTested, const PixelOf& pixelOf, const BiasOf& biasOf) {
  const DrawData::MergePlan& plan = d.merge;
  if (!plan.depth || (depthTested && !plan.depthWrite)) return write;
  const EntryPoint* fs = d.pipeline->fragmentEntry();
  const bool writesDepth = fs && fs->writesFragDepth;
  const CompareFunction depthCompare = d.pipeline->descriptor().depthStencil->depthCompare;
  for (uint32_t m = write; m; m &= m - 1) {
    const int lane = std::countr_zero(m);
    const auto [px, py] = pixelOf(lane);
    const float z = testedDepth(writesDepth ? inv.fragDepth[lane] : inv.position[2][lane],
                                biasOf(lane), d.cmd->viewport);
    std::byte* dsTexel = pc.depth.at(px, py, 0);
    if (!depthTested && !compare(depthCompare, z, storedDepth(pc.depth.format, dsTexel))) {
      write &= ~(1u << lane);
      continue;
    }
    if (plan.depthWrite) {
      const float nz[4] = {z, 0, 0, 0};
      storeTexel(pc.depth.format, nz, dsTexel);
    }
  }
  return write;
}

} // namespace tessera::raster
