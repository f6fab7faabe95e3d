// Rasterizer options: worker threads and the accuracy knobs that live in raster/.
#pragma once
#include <cstdint>

namespace tessera {

struct RasterOptions {
  // Worker threads for vertex shading and tile rasterization; 0 = all hardware threads. The output
  // is bit-identical for every value (tiles keep primitive order; vertices are independent).
  uint32_t threads = 0;
  // Subpixel precision of vertex positions: 8 bits as D3D11/Vulkan implementations and llvmpipe
  // use; 4 is offered as an accuracy knob (issue: accuracy versus time).
  uint32_t subpixelBits = 8;
  // Bilinear weights: false rounds each texel-space coordinate to 8 sub-texel bits before it is
  // split into taps and weights, as GPU samplers do (D3D11 requires 8 bits of sub-texel
  // precision; Vulkan implementations report subTexelPrecisionBits, 8 on the common ones), so a
  // coordinate within 1/512 of a texel centre reads that texel alone. true keeps the float
  // weight of the exact coordinate, offered as an accuracy knob (issue: accuracy versus time).
  bool exactTexelWeights = false;
  // Shade with the SIMD path (16 lanes); false runs the scalar reference path (4 lanes, one quad).
  bool simd = true;
  // Shade the covered fragments of entry points that allow it (EntryPoint::packsLanes) packed 16
  // to a batch, without the helper lanes their quads carry; false shades every quad batch as it
  // is. The images are the same either way (tests/raster/lane_packing_test.cpp).
  bool packLanes = true;
  // Shade an 8x8 block of one triangle that covers every pixel as one invocation of 64 lanes,
  // for entry points that have that form (EntryPoint::fragmentBlock); false shades it as four
  // batches of 16. The images are the same either way (tests/raster/whole_blocks_test.cpp).
  bool blockShading = true;
  // Drop the fragments that fail the depth test before shading them, where that cannot change the
  // result (no frag_depth, stencil writes or pixel history: DrawData::MergePlan::earlyDepth);
  // false leaves the test to the output merge. The images are the same either way
  // (tests/raster/early_depth_test.cpp).
  bool earlyDepth = true;
  // Fragment debugging (--debug-pixel): the quad containing this pixel runs the scalar reference
  // path and calls tessera_debug_fragment() first; -1 disables.
  int debugPixelX = -1, debugPixelY = -1;
};

// Screen tiles are 64x64 pixels: a tile of rgba16float colour plus depth32float is 48 KiB, which
// stays in L2 while its primitives are rasterized, and a 1080p frame still gives 510 tiles to
// spread over threads.
constexpr int kTileSizeLog2 = 6;
constexpr int kTileSize = 1 << kTileSizeLog2;

// Guard band: clip x and y at |x| <= kGuardBand * w so framebuffer coordinates stay within
// +-2^20 pixels; with 8 subpixel bits positions fit in 29 bits and edge products in 58 bits of
// an int64, for viewports up to the 16384 maximum.
constexpr float kGuardBand = 32.0f;

} // namespace tessera
