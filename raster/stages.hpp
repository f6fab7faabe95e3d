// The stages of a render pass, in order: vertex stage -> primitive assembly + clip -> setup ->
// bin -> tile rasterization (with fragment shading and output merge).
#pragma once
#include "raster/options.hpp"
#include "raster/pixel_history.hpp"
#include "raster/primitives.hpp"

#include <vector>

namespace tessera::raster {

// A primitive after assembly: 1, 2 or 3 vertex slots into DrawData.
struct AssembledPrimitive {
  uint32_t v[3];
  uint32_t count;
  uint32_t primitiveId;
};

// Resolves bind groups, fetches vertices and runs the vertex shader; fills d.vertices and
// replaces prims with the assembled primitives (strip restarts handled). prims is the caller's so
// its capacity survives from pass to pass.
void runVertexStage(DrawData& d, uint32_t threads, std::vector<AssembledPrimitive>& prims);

struct SetupContext {
  uint32_t targetWidth, targetHeight;
  uint32_t subpixelBits;
  TextureFormat depthFormat;        // Undefined when the pass has no depth attachment
  PixelHistoryRecorder* history;    // records primitives rejected at the watched pixel
};

// Clips one primitive in homogeneous space and appends the set-up triangles (lines and points
// become 1-pixel-wide quads of two triangles). Returns the number appended.
uint32_t clipAndSetup(DrawData& d, uint32_t drawIndex, const AssembledPrimitive& prim,
                      const SetupContext& ctx, std::vector<Triangle>& out, uint64_t& clippedCount,
                      uint64_t& culledCount);

// Resolves the bind groups of a draw into its table (dynamic offsets applied).
void resolveBindings(const DrawCommand& cmd, BindingTable& table);

} // namespace tessera::raster
