// Binning: the only contract between setup and the tile kernel (as llvmpipe's bins are). Each
// tile lists the triangles that may cover it, in primitive order.
#pragma once
#include "raster/primitives.hpp"

#include <cstdint>
#include <span>
#include <vector>

namespace tessera::raster {

// Appends each of tris (one draw's, in primitive order) to the bins of the tiles its bounding box
// meets, except tiles wholly outside one of its edges (tested at the tile corner that maximises
// the edge function). bins holds tilesX tiles per row, row by row; drawn in the order the draws
// are binned, the lists keep primitive order across the pass.
void binTriangles(std::span<const Triangle> tris, int tilesX, uint32_t subpixelBits,
                  std::vector<std::vector<const Triangle*>>& bins);

} // namespace tessera::raster
