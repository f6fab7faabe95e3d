// The lane type shaders are written against: N floats processed together. N = 4 (one 2x2 quad) is
// the scalar reference path; N = 16 (four quads) is the SIMD path. The loops are fixed-length so
// the compiler vectorises them for the ISA the translation unit is built for; with FP contraction
// off both paths round identically, which tests/shading checks.
#pragma once
#include <cmath>
#include <cstdint>

namespace tessera {

template <int N>
struct F32 {
  float v[N];

  F32() = default;
  constexpr F32(float s) { // NOLINT: broadcast, as WGSL's scalar-vector arithmetic does
    for (int i = 0; i < N; ++i) v[i] = s;
  }
  float& operator[](int i) { return v[i]; }
  float operator[](int i) const { return v[i]; }

  template <class Op>
  static F32 map(const F32& a, Op op) {
    F32 r;
    for (int i = 0; i < N; ++i) r.v[i] = op(a.v[i]);
    return r;
  }
  template <class Op>
  static F32 zip(const F32& a, const F32& b, Op op) {
    F32 r;
    for (int i = 0; i < N; ++i) r.v[i] = op(a.v[i], b.v[i]);
    return r;
  }
  friend F32 operator+(const F32& a, const F32& b) { return zip(a, b, [](float x, float y) { return x + y; }); }
  friend F32 operator-(const F32& a, const F32& b) { return zip(a, b, [](float x, float y) { return x - y; }); }
  friend F32 operator*(const F32& a, const F32& b) { return zip(a, b, [](float x, float y) { return x * y; }); }
  friend F32 operator/(const F32& a, const F32& b) { return zip(a, b, [](float x, float y) { return x / y; }); }
  friend F32 operator-(const F32& a) { return map(a, [](float x) { return -x; }); }
  F32& operator+=(const F32& b) { return *this = *this + b; }
  F32& operator-=(const F32& b) { return *this = *this - b; }
  F32& operator*=(const F32& b) { return *this = *this * b; }
  F32& operator/=(const F32& b) { return *this = *this / b; }
};

// IEEE 754 minNum / maxNum (a NaN operand yields the other one, as std::fmin / std::fmax), as
// a compare and select: GCC calls libm's fminf / fmaxf out of line on x86, which also keeps the
// lane loops that use them from vectorizing.
inline float minNum(float a, float b) { return a < b || b != b ? a : b; }
inline float maxNum(float a, float b) { return a > b || b != b ? a : b; }

// A lane mask: bit i set means lane i is active.
using LaneMask = uint32_t;

template <int N>
LaneMask lessThan(const F32<N>& a, const F32<N>& b) {
  LaneMask m = 0;
  for (int i = 0; i < N; ++i) m |= LaneMask(a.v[i] < b.v[i]) << i;
  return m;
}
template <int N>
LaneMask greaterThan(const F32<N>& a, const F32<N>& b) { return lessThan(b, a); }

// select(f, t, cond) per lane with WGSL's argument order.
template <int N>
F32<N> select(const F32<N>& f, const F32<N>& t, LaneMask cond) {
  F32<N> r;
  for (int i = 0; i < N; ++i) r.v[i] = (cond >> i) & 1u ? t.v[i] : f.v[i];
  return r;
}
inline float select(float f, float t, bool cond) { return cond ? t : f; }

} // namespace tessera
