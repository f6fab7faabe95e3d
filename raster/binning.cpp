#include "raster/binning.hpp"
#include "raster/coverage.hpp"
#include "raster/options.hpp"

namespace tessera::raster {

void binTriangles(std::span<const Triangle> tris, int tilesX, uint32_t subpixelBits,
                  std::vector<std::vector<const Triangle*>>& bins) {
  const int64_t S = int64_t(1) << subpixelBits;
  for (const Triangle& t : tris) {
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
}

} // namespace tessera::raster
