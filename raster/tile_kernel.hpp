// The tile kernel's entry points (tile_kernel.cpp): what render_pass.cpp calls per draw and per
// tile. Internal to the rasterizer.
#pragma once
#include "raster/pass_context.hpp"
#include "raster/stats.hpp"

#include <span>
#include <vector>

namespace tessera::raster {

// The output merge's plan for one draw of the pass (see DrawData::MergePlan): the decisions
// the merge would otherwise make per batch from the pipeline and the pass.
DrawData::MergePlan planMerge(const PassContext& pc, const RenderPipeline& pipe);

// A tile's triangles in primitive order: its lists (one per chunk of draws) one after another.
using TileLists = std::span<const std::vector<const Triangle*>* const>;

// Rasterizes one tile's triangles inside [x0, x1] x [y0, y1], shading and merging their
// fragments: the SIMD kernel (16-lane batches, compiled per ISA) or, where pc.simd is off, the
// scalar reference path (4-lane batches). Returns the tile's fragment work; with
// pc.stageTiming, ticks gets its timed batches' shader and merge timestamps.
FragmentWork rasterizeTile(PassContext& pc, TileLists lists, int x0, int y0, int x1, int y1,
                           StageTicks& ticks);

} // namespace tessera::raster
