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

// Resolves bind groups, fetches vertices and runs the vertex shader (16 vertices at a time with
// simd, where the entry point has that form); fills d.vertices and replaces prims with the
// assembled primitives (strip restarts handled). prims is the caller's so its capacity survives
// from pass to pass.
void runVertexStage(DrawData& d, uint32_t threads, bool simd,
                    std::vector<AssembledPrimitive>& prims);

struct SetupContext {
  uint32_t targetWidth, targetHeight;
  uint32_t subpixelBits;
  TextureFormat depthFormat;     // Undefined when the pass has no depth attachment
  PixelHistoryRecorder* history; // records primitives rejected at the watched pixel
  // The extent of the pass's sample offsets within a pixel (fixed point; PassContext::sampleMinX):
  // a triangle's bounding box holds only pixels with a sample inside its vertices' extent.
  int64_t sampleMinX, sampleMaxX, sampleMinY, sampleMaxY;
};

// A vertex in framebuffer space: its position in pixels, snapped to fixed point, its depth after
// the viewport transform and 1 / w.
struct ScreenVertex {
  double fx, fy; // framebuffer position (pixels)
  int64_t x, y;  // fx, fy in fixed point (subpixelBits fractional bits), rounded to nearest
  float z, invW;
  uint32_t slot;
};
// Each shaded vertex's clip test and, where it is inside, its ScreenVertex: computed once per
// vertex instead of once per triangle using it (a mesh vertex is shared by about six). Vertices
// that clipping appends lie past the cache and are computed where used.
struct ScreenVertexCache {
  std::vector<ScreenVertex> screen;
  std::vector<uint8_t> inside; // inside every clip plane (and w above its minimum)
  // The pixels a triangle of the draw may cover (inclusive): target, scissor and viewport,
  // intersected once per draw rather than once per triangle.
  int64_t clipMinX = 0, clipMinY = 0, clipMaxX = -1, clipMaxY = -1;
};
void prepareScreenVertices(const DrawData& d, const SetupContext& ctx, ScreenVertexCache& cache);

// Clips a draw's primitives in homogeneous space, in order, and appends the set-up triangles
// (lines and points become 1-pixel-wide quads of two triangles).
void setupPrimitives(DrawData& d, uint32_t drawIndex, const std::vector<AssembledPrimitive>& prims,
                     const SetupContext& ctx, const ScreenVertexCache& cache, TriangleList& out,
                     uint64_t& clippedCount, uint64_t& culledCount);

// Resolves the bind groups of a draw into its table (dynamic offsets applied).
void resolveBindings(const DrawCommand& cmd, BindingTable& table);

} // namespace tessera::raster
