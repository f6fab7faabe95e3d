// dpdx / dpdy / fwidth over 2x2 quads (lane order per quad: (0,0) (1,0) (0,1) (1,1)).
// Coarse: one difference per quad (top row / left column); fine: per row or column.
#pragma once
#include "core/lanes.hpp"
#include "core/shader.hpp"

#include <cmath>

namespace tessera::wgsl {

template <int N>
F32<N> dpdxCoarse(const F32<N>& v) {
  F32<N> r;
  for (int q = 0; q < N; q += 4) {
    float d = v[q + 1] - v[q];
    r[q] = r[q + 1] = r[q + 2] = r[q + 3] = d;
  }
  return r;
}
template <int N>
F32<N> dpdyCoarse(const F32<N>& v) {
  F32<N> r;
  for (int q = 0; q < N; q += 4) {
    float d = v[q + 2] - v[q];
    r[q] = r[q + 1] = r[q + 2] = r[q + 3] = d;
  }
  return r;
}
template <int N>
F32<N> dpdxFine(const F32<N>& v) {
  F32<N> r;
  for (int q = 0; q < N; q += 4) {
    r[q] = r[q + 1] = v[q + 1] - v[q];
    r[q + 2] = r[q + 3] = v[q + 3] - v[q + 2];
  }
  return r;
}
template <int N>
F32<N> dpdyFine(const F32<N>& v) {
  F32<N> r;
  for (int q = 0; q < N; q += 4) {
    r[q] = r[q + 2] = v[q + 2] - v[q];
    r[q + 1] = r[q + 3] = v[q + 3] - v[q + 1];
  }
  return r;
}
// dpdx/dpdy without a suffix may be coarse or fine; Tessera uses coarse, like SwiftShader.
template <int N>
F32<N> dpdx(const F32<N>& v) {
  return dpdxCoarse(v);
}
template <int N>
F32<N> dpdy(const F32<N>& v) {
  return dpdyCoarse(v);
}
template <int N>
F32<N> fwidth(const F32<N>& v) {
  return F32<N>::zip(dpdx(v), dpdy(v),
                     [](float a, float b) { return std::fabs(a) + std::fabs(b); });
}

// dpdx / dpdy of component c of the @location(location) input, as the implicit derivatives of
// textureSample at that input see it: from the quad's lanes, or on packed lanes
// (EntryPoint::packsLanes) from the derivatives taken over each lane's quad before packing (the
// same differences of the same values). location must be the entry point's derivativeInput.
template <int N>
F32<N> dpdxInput(const FragmentInvocation<N>& f, uint32_t location, int c) {
  return f.inputDerivatives ? f.inputDerivatives->ddx[c] : dpdx(f.inputs[location][c]);
}
template <int N>
F32<N> dpdyInput(const FragmentInvocation<N>& f, uint32_t location, int c) {
  return f.inputDerivatives ? f.inputDerivatives->ddy[c] : dpdy(f.inputs[location][c]);
}

} // namespace tessera::wgsl
