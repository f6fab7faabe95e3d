// Per-stage time and work counts, for `tessera render --stats` and the benchmarks.
#pragma once
#include <cstdint>

namespace tessera {

struct RasterStats {
  double vertexMs = 0, setupMs = 0, binMs = 0, rasterMs = 0, resolveMs = 0;
  uint64_t vertices = 0, triangles = 0, trianglesCulled = 0, trianglesClipped = 0;
  uint64_t quadsShaded = 0, fragmentsWritten = 0, passes = 0, draws = 0;
  void reset() { *this = RasterStats{}; }
};

} // namespace tessera
