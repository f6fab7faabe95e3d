// Internal data of one render pass as it flows through the stages: shaded vertices per draw,
// then set-up triangles (the bin contract: everything tile rasterization needs, nothing more).
#pragma once
#include "core/commands.hpp"
#include "core/device.hpp"

#include <cstdint>
#include <memory>
#include <type_traits>
#include <utility>
#include <vector>

namespace tessera::raster {

// An allocator whose construct without a value leaves the element default-initialized (for a
// float: unwritten), so resize() does not zero-fill. The vertex stage sizes each draw's vertex
// array and then writes every float of it; zero-filling it first cost a pass over 8 MB per PBR
// frame.
template <typename T>
struct DefaultInitAllocator : std::allocator<T> {
  template <typename U>
  struct rebind {
    using other = DefaultInitAllocator<U>;
  };
  using std::allocator<T>::allocator;
  template <typename U>
  void construct(U* p) noexcept(std::is_nothrow_default_constructible_v<U>) {
    ::new (static_cast<void*>(p)) U;
  }
  template <typename U, typename... Args>
  void construct(U* p, Args&&... args) {
    std::construct_at(p, std::forward<Args>(args)...);
  }
};

// One draw after the vertex stage: its resolved state and its vertices, each `stride` floats:
// clip position (4) then 4 floats per inter-stage location 0..locations-1.
struct DrawData {
  const DrawCommand* cmd = nullptr;
  const RenderPipeline* pipeline = nullptr;
  BindingTable bindings;
  uint32_t locations = 0;
  uint32_t stride = 4;
  std::vector<float, DefaultInitAllocator<float>>
      vertices; // every float written by the vertex stage
  InterpolationType interpolation[kMaxInterStageLocations]{};
  uint8_t components
      [kMaxInterStageLocations]{}; // of each location the fragment stage reads (0: not read)
  // How the output merge writes this draw's fragments, decided once per draw
  // (raster/tile_kernel.cpp, planMerge) rather than per batch of 16 lanes.
  struct MergePlan {
    uint8_t packed = 0;  // bit i: target i takes the shader's output as is (encoded for all lanes)
    bool direct = false; // the merge's fast path: every written target packed, one sample per
                         // pixel, no stencil, no pixel history
    bool depth = false, depthWrite = false; // the depth test runs; it writes the depth it tests
    bool earlyDepth = false;      // the depth test runs before shading (tile_kernel.cpp, planMerge)
    bool stencil = false;         // the stencil test runs
    uint8_t stencilWriteMask = 0; // the bits the stencil op writes (0: read-only attachment)
    // Whole 8x8 blocks of one triangle run the entry point's block form (EntryPoint::
    // fragmentBlock, quad_shading.hpp's shadeBlock): the direct merge with no depth test, every
    // lane written (no discard, sample 0 in the mask) and every target 4 or 8 bytes a texel.
    bool wholeBlocks = false;
  } merge;
  // Triangles wholly inside the x/y frustum with -w <= z < 0: visible under WebGL's [-1, 1] clip depth,
  // clipped by WebGPU's [0, 1]; counted for the "WebGL projection" diagnostic.
  uint32_t webglDepthTriangles = 0;
  const float* vertex(uint32_t i) const { return vertices.data() + size_t(i) * stride; }
  uint32_t addVertex(const float* v) {
    vertices.insert(vertices.end(), v, v + stride);
    return uint32_t(vertices.size() / stride - 1);
  }
};

// A triangle after clipping and setup, in fixed-point framebuffer coordinates with
// `subpixelBits` fractional bits; oriented so every edge function is positive inside.
// 104 bytes: setup writes every frame's triangles (the PBR spheres: 92k, 9.6 MB) and binning
// and the tiles read them back, so narrow fields are kept narrow (at 152 bytes the stores of
// setup stalled on memory).
struct Triangle {
  // Fixed-point positions fit in 29 bits (the guard band, raster/options.hpp); edge functions
  // are computed from them in int64.
  int32_t x[3], y[3];
  double
      invArea2;  // 1 / twice the area (> 0, fixed-point units squared): edge * invArea2 is a weight
  uint32_t v[3]; // vertex indices into the draw's DrawData
  uint32_t provoking;             // flat interpolation source (the first vertex of the primitive)
  float z[3];                     // framebuffer depth per vertex (after the viewport transform)
  float invW[3];                  // 1 / clip w
  float depthBias;                // constant + slope bias, clamped, per the spec's formula
  // Pixel bounding box, inclusive, clipped to scissor: the pixels with a sample position inside
  // the vertices' extent (setupTriangle).
  int32_t minX, minY, maxX, maxY;
  uint32_t draw;
  uint32_t primitiveId;
  int8_t edgeBias[3]; // 0 for top-left edges, -1 otherwise (the fill rule)
  bool front;
};
static_assert(sizeof(Triangle) == 104, "the size the comment above gives");
// A draw's set-up triangles. emplace_back() leaves the new one unwritten (DefaultInitAllocator):
// setup writes each of its fields in place, where a value-initialized one was first zeroed with
// a `rep stos` per triangle.
using TriangleList = std::vector<Triangle, DefaultInitAllocator<Triangle>>;

// Edge function of edge a->b at point p: positive on the interior side of a triangle oriented
// so that twice the area, edge(v0, v1, v2), is > 0 (clockwise on screen, framebuffer Y down).
inline int64_t edgeFunction(int64_t ax, int64_t ay, int64_t bx, int64_t by, int64_t px,
                            int64_t py) {
  return (bx - ax) * (py - ay) - (by - ay) * (px - ax);
}

} // namespace tessera::raster
