// Per-stage time and work counts, for `tessera render --stats` and the benchmarks.
#pragma once
#include <cstdint>

namespace tessera {

// What the fragment stage did: batches of quads (16 lanes on the SIMD path, one quad on the
// reference path), their quads, the lanes of those quads that cover a sample (the rest are
// helper lanes, shaded only for derivatives), and the samples that passed every test and reached
// the colour write. Where the entry point allows it (EntryPoint::packsLanes), a quad batch with
// helper lanes is not shaded itself: its covered lanes are shaded packed 16 to a batch, counted
// in packedBatches.
struct FragmentWork {
  uint64_t batches = 0, quads = 0, coveredLanes = 0, samplesWritten = 0, packedBatches = 0;
  // 8x8 blocks shaded as one invocation of 64 lanes (EntryPoint::fragmentBlock), each also
  // counted as its four batches of 16.
  uint64_t blocks = 0;
  FragmentWork& operator+=(const FragmentWork& o) {
    batches += o.batches, quads += o.quads, coveredLanes += o.coveredLanes,
        samplesWritten += o.samplesWritten, packedBatches += o.packedBatches, blocks += o.blocks;
    return *this;
  }
  FragmentWork operator-(const FragmentWork& o) const {
    return {batches - o.batches,
            quads - o.quads,
            coveredLanes - o.coveredLanes,
            samplesWritten - o.samplesWritten,
            packedBatches - o.packedBatches,
            blocks - o.blocks};
  }
  // The share of shaded lanes that cover no sample, in [0, 1].
  double helperShare() const {
    return quads ? double(4 * quads - coveredLanes) / double(4 * quads) : 0.0;
  }
};

struct RasterStats {
  // rasterMs is the tiles' wall time: rasterization, fragment shading and output merge together.
  // With stage timing on (TileRasterizer::setStageTiming) it is also split into coverageMs
  // (coverage, early depth test, batching, interpolation), shadeMs (the fragment shader) and
  // mergeMs (depth/stencil, blend, encode, stores and the tiles' clear load ops), in proportion
  // to the time the tile threads spent in each; otherwise those stay 0.
  double vertexMs = 0, setupMs = 0, binMs = 0, rasterMs = 0, resolveMs = 0;
  double coverageMs = 0, shadeMs = 0, mergeMs = 0;
  uint64_t vertices = 0, triangles = 0, trianglesCulled = 0, trianglesClipped = 0;
  uint64_t passes = 0, draws = 0;
  FragmentWork fragments;
  void reset() { *this = RasterStats{}; }
};

} // namespace tessera
