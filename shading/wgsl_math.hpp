// WGSL's vector and matrix math in C++, generic over the scalar: `float` for uniforms and the
// vertex stage, F32<N> for fragment lanes. Names follow WGSL (vec3f, dot, mix, inverseSqrt, ...).
#pragma once
#include "core/lanes.hpp"
#include "shading/fast_math.hpp"

#include <cmath>

namespace tessera::wgsl {

// --- scalar functions, for float and for lanes -------------------------------------------------
inline float sqrt(float x) { return std::sqrt(x); }
inline float abs(float x) { return std::fabs(x); }
inline float floor(float x) { return std::floor(x); }
inline float fract(float x) { return x - std::floor(x); }
inline float exp(float x) { return std::exp(x); }
inline float exp2(float x) { return std::exp2(x); }
inline float log2(float x) { return std::log2(x); }
inline float pow(float x, float y) { return std::pow(x, y); }
inline float inverseSqrt(float x) { return 1.0f / std::sqrt(x); }
inline float sin(float x) { return std::sin(x); }
inline float cos(float x) { return std::cos(x); }
// WGSL min/max: IEEE minNum/maxNum semantics, so a NaN operand yields the other operand.
inline float min(float a, float b) { return minNum(a, b); }
inline float max(float a, float b) { return maxNum(a, b); }
inline float clamp(float x, float lo, float hi) { return min(max(x, lo), hi); }
inline float saturate(float x) { return clamp(x, 0.0f, 1.0f); }
inline float mix(float a, float b, float t) { return a * (1.0f - t) + b * t; }
inline float step(float edge, float x) { return x < edge ? 0.0f : 1.0f; }
inline float smoothstep(float lo, float hi, float x) {
  float t = clamp((x - lo) / (hi - lo), 0.0f, 1.0f);
  return t * t * (3.0f - 2.0f * t);
}
inline float sign(float x) { return x > 0 ? 1.0f : (x < 0 ? -1.0f : 0.0f); }

// The transcendental functions per arithmetic policy (see ExactMath / FastMath in core/lanes.hpp).
template <class M>
struct MathOf;
template <>
struct MathOf<ExactMath> {
  template <class T>
  static T sqrt(T v) {
    return std::sqrt(v);
  }
  template <class T>
  static T inverseSqrt(T v) {
    return T(1) / std::sqrt(v);
  }
  template <class T>
  static T exp(T v) {
    return std::exp(v);
  }
  template <class T>
  static T exp2(T v) {
    return std::exp2(v);
  }
  template <class T>
  static T log2(T v) {
    return std::log2(v);
  }
  template <class T>
  static T pow(T a, T b) {
    return std::pow(a, b);
  }
};
template <>
struct MathOf<FastMath> {
  static float sqrt(float v) { return fastSqrt(v); }
  static float inverseSqrt(float v) { return fastInverseSqrt(v); }
  static float exp(float v) { return fastExp(v); }
  static float exp2(float v) { return fastExp2(v); }
  static float log2(float v) { return fastLog2(v); }
  static float pow(float a, float b) { return fastPow(a, b); }
};

// Lane functions, for every scalar type and policy (L is Lanes<T, N, M>).
template <class T, int N, class M>
Lanes<T, N, M> sqrt(const Lanes<T, N, M>& x) {
  return Lanes<T, N, M>::map(x, [](T v) { return MathOf<M>::sqrt(v); });
}
template <class T, int N, class M>
Lanes<T, N, M> inverseSqrt(const Lanes<T, N, M>& x) {
  return Lanes<T, N, M>::map(x, [](T v) { return MathOf<M>::inverseSqrt(v); });
}
template <class T, int N, class M>
Lanes<T, N, M> exp(const Lanes<T, N, M>& x) {
  return Lanes<T, N, M>::map(x, [](T v) { return MathOf<M>::exp(v); });
}
template <class T, int N, class M>
Lanes<T, N, M> exp2(const Lanes<T, N, M>& x) {
  return Lanes<T, N, M>::map(x, [](T v) { return MathOf<M>::exp2(v); });
}
template <class T, int N, class M>
Lanes<T, N, M> log2(const Lanes<T, N, M>& x) {
  return Lanes<T, N, M>::map(x, [](T v) { return MathOf<M>::log2(v); });
}
template <class T, int N, class M>
Lanes<T, N, M> pow(const Lanes<T, N, M>& x, const Lanes<T, N, M>& y) {
  return Lanes<T, N, M>::zip(x, y, [](T a, T b) { return MathOf<M>::pow(a, b); });
}
template <class T, int N, class M>
Lanes<T, N, M> abs(const Lanes<T, N, M>& x) {
  return absLanes(x);
}
template <class T, int N, class M>
Lanes<T, N, M> floor(const Lanes<T, N, M>& x) {
  return Lanes<T, N, M>::map(x, [](T v) { return std::floor(v); });
}
template <class T, int N, class M>
Lanes<T, N, M> fract(const Lanes<T, N, M>& x) {
  return Lanes<T, N, M>::map(x, [](T v) { return v - std::floor(v); });
}
template <class T, int N, class M>
Lanes<T, N, M> sin(const Lanes<T, N, M>& x) {
  return Lanes<T, N, M>::map(x, [](T v) { return std::sin(v); });
}
template <class T, int N, class M>
Lanes<T, N, M> cos(const Lanes<T, N, M>& x) {
  return Lanes<T, N, M>::map(x, [](T v) { return std::cos(v); });
}
// sin and cos of N float lanes at once, as vectors: evaluated in double (Cody-Waite reduction by
// pi/2 with fdlibm's two-part constant, Taylor series to r^15 / r^16 on |r| <= pi/4, relative
// error about 3e-16) and rounded to float, so each result is the correctly rounded one unless the
// exact value lies within about 3e-16 of a float midpoint. tests/shading/arithmetic_test.cpp
// checks 2M arguments against double-precision sin and cos. Lanes with |x| > 1e5 (well inside
// |k| < 2^20, where k * P1 is exact) or non-finite x take std::sin and std::cos.
template <int N, class M>
void sinCos(const Lanes<float, N, M>& x, Lanes<float, N, M>& s, Lanes<float, N, M>& c) {
  constexpr int H = N < 8 ? N : 8; // 8 doubles fill a 512-bit register
  using VD = typename VectorOf<double, H>::type;
  using VL = typename VectorOf<int64_t, H>::type;
  constexpr double kTwoOverPi = 0.63661977236758134308,
                   kP1 = 1.57079632673412561417, // 33 bits of pi/2
      kP2 = 6.07710050650619224932e-11,          // pi/2 - kP1
      kRound = 6755399441055744.0; // 1.5 * 2^52: adding and subtracting it rounds to nearest
  for (int h = 0; h < N; h += H) {
    VD xd;
    for (int l = 0; l < H; ++l) xd[l] = double(x.v[h + l]);
    const VD k = (xd * kTwoOverPi + kRound) - kRound;
    const VD r = (xd - k * kP1) - k * kP2, r2 = r * r;
    const VD sr =
        r + r * r2 *
                (-1.0 / 6 +
                 r2 * (1.0 / 120 +
                       r2 * (-1.0 / 5040 +
                             r2 * (1.0 / 362880 +
                                   r2 * (-1.0 / 39916800 +
                                         r2 * (1.0 / 6227020800 + r2 * (-1.0 / 1307674368000)))))));
    const VD cr =
        1.0 +
        r2 * (-0.5 +
              r2 * (1.0 / 24 +
                    r2 * (-1.0 / 720 +
                          r2 * (1.0 / 40320 + r2 * (-1.0 / 3628800 +
                                                    r2 * (1.0 / 479001600 +
                                                          r2 * (-1.0 / 87178291200 +
                                                                r2 * (1.0 / 20922789888000))))))));
    // Quadrant q = k mod 4: sin x = sin r, cos r, -sin r, -cos r; cos x = cos r, -sin r, -cos r, sin r.
    const VL q = __builtin_convertvector(k, VL) & 3;
    VD sv = (q & 1) != 0 ? cr : sr, cv = (q & 1) != 0 ? sr : cr;
    sv = (q & 2) != 0 ? -sv : sv;
    cv = ((q + 1) & 2) != 0 ? -cv : cv;
    for (int l = 0; l < H; ++l) s.v[h + l] = float(sv[l]), c.v[h + l] = float(cv[l]);
  }
  for (int l = 0; l < N; ++l)
    if (!(std::fabs(x.v[l]) <= 1e5f)) s.v[l] = std::sin(x.v[l]), c.v[l] = std::cos(x.v[l]);
}

template <class T, int N, class M>
Lanes<T, N, M> min(const Lanes<T, N, M>& a, const Lanes<T, N, M>& b) {
  return minNum(a, b);
}
template <class T, int N, class M>
Lanes<T, N, M> max(const Lanes<T, N, M>& a, const Lanes<T, N, M>& b) {
  return maxNum(a, b);
}
template <class T, int N, class M>
Lanes<T, N, M> clamp(const Lanes<T, N, M>& x, const Lanes<T, N, M>& lo, const Lanes<T, N, M>& hi) {
  return min(max(x, lo), hi);
}
template <class T, int N, class M>
Lanes<T, N, M> saturate(const Lanes<T, N, M>& x) {
  return clamp(x, Lanes<T, N, M>(T(0)), Lanes<T, N, M>(T(1)));
}
template <class T, int N, class M>
Lanes<T, N, M> mix(const Lanes<T, N, M>& a, const Lanes<T, N, M>& b, const Lanes<T, N, M>& t) {
  return a * (Lanes<T, N, M>(T(1)) - t) + b * t;
}
template <class T, int N, class M>
Lanes<T, N, M> smoothstep(const Lanes<T, N, M>& lo, const Lanes<T, N, M>& hi,
                          const Lanes<T, N, M>& x) {
  using L = Lanes<T, N, M>;
  L t = clamp((x - lo) / (hi - lo), L(T(0)), L(T(1)));
  return t * t * (L(T(3)) - L(T(2)) * t);
}
template <class T, int N, class M>
Lanes<T, N, M> step(const Lanes<T, N, M>& e, const Lanes<T, N, M>& x) {
  using L = Lanes<T, N, M>; // a vector compare and select, as heaviside (brdf.hpp)
  return select(L(T(1)), L(T(0)), lessThan(x, e));
}

// --- vectors ----------------------------------------------------------------------------------
template <class T>
struct Vec2 {
  T x, y;
  Vec2() = default;
  constexpr Vec2(T a, T b) : x(a), y(b) {}
  explicit constexpr Vec2(T s) : x(s), y(s) {}
  template <class U>
  explicit Vec2(const Vec2<U>& o) : x(T(o.x)), y(T(o.y)) {}
};
template <class T>
struct Vec3 {
  T x, y, z;
  Vec3() = default;
  constexpr Vec3(T a, T b, T c) : x(a), y(b), z(c) {}
  explicit constexpr Vec3(T s) : x(s), y(s), z(s) {}
  template <class U>
  explicit Vec3(const Vec3<U>& o) : x(T(o.x)), y(T(o.y)), z(T(o.z)) {}
};
template <class T>
struct Vec4 {
  T x, y, z, w;
  Vec4() = default;
  constexpr Vec4(T a, T b, T c, T d) : x(a), y(b), z(c), w(d) {}
  constexpr Vec4(const Vec3<T>& v, T d) : x(v.x), y(v.y), z(v.z), w(d) {}
  explicit constexpr Vec4(T s) : x(s), y(s), z(s), w(s) {}
  template <class U>
  explicit Vec4(const Vec4<U>& o) : x(T(o.x)), y(T(o.y)), z(T(o.z)), w(T(o.w)) {}
  Vec3<T> xyz() const { return {x, y, z}; }
};
using vec2f = Vec2<float>;
using vec3f = Vec3<float>;
using vec4f = Vec4<float>;

template <class T>
Vec2<T> operator+(const Vec2<T>& a, const Vec2<T>& b) {
  return {a.x + b.x, a.y + b.y};
}
template <class T>
Vec2<T> operator-(const Vec2<T>& a, const Vec2<T>& b) {
  return {a.x - b.x, a.y - b.y};
}
template <class T>
Vec2<T> operator*(const Vec2<T>& a, const Vec2<T>& b) {
  return {a.x * b.x, a.y * b.y};
}
template <class T>
Vec2<T> operator/(const Vec2<T>& a, const Vec2<T>& b) {
  return {a.x / b.x, a.y / b.y};
}
template <class T>
Vec2<T> operator*(const Vec2<T>& a, const T& s) {
  return {a.x * s, a.y * s};
}
template <class T>
Vec2<T> operator*(const T& s, const Vec2<T>& a) {
  return {a.x * s, a.y * s};
}
template <class T>
Vec2<T> operator-(const Vec2<T>& a) {
  return {-a.x, -a.y};
}

template <class T>
Vec3<T> operator+(const Vec3<T>& a, const Vec3<T>& b) {
  return {a.x + b.x, a.y + b.y, a.z + b.z};
}
template <class T>
Vec3<T> operator-(const Vec3<T>& a, const Vec3<T>& b) {
  return {a.x - b.x, a.y - b.y, a.z - b.z};
}
template <class T>
Vec3<T> operator*(const Vec3<T>& a, const Vec3<T>& b) {
  return {a.x * b.x, a.y * b.y, a.z * b.z};
}
template <class T>
Vec3<T> operator/(const Vec3<T>& a, const Vec3<T>& b) {
  return {a.x / b.x, a.y / b.y, a.z / b.z};
}
template <class T>
Vec3<T> operator*(const Vec3<T>& a, const T& s) {
  return {a.x * s, a.y * s, a.z * s};
}
template <class T>
Vec3<T> operator*(const T& s, const Vec3<T>& a) {
  return {a.x * s, a.y * s, a.z * s};
}
template <class T>
Vec3<T> operator/(const Vec3<T>& a, const T& s) {
  return {a.x / s, a.y / s, a.z / s};
}
template <class T>
Vec3<T> operator-(const Vec3<T>& a) {
  return {-a.x, -a.y, -a.z};
}

template <class T>
Vec4<T> operator+(const Vec4<T>& a, const Vec4<T>& b) {
  return {a.x + b.x, a.y + b.y, a.z + b.z, a.w + b.w};
}
template <class T>
Vec4<T> operator-(const Vec4<T>& a, const Vec4<T>& b) {
  return {a.x - b.x, a.y - b.y, a.z - b.z, a.w - b.w};
}
template <class T>
Vec4<T> operator*(const Vec4<T>& a, const Vec4<T>& b) {
  return {a.x * b.x, a.y * b.y, a.z * b.z, a.w * b.w};
}
template <class T>
Vec4<T> operator*(const Vec4<T>& a, const T& s) {
  return {a.x * s, a.y * s, a.z * s, a.w * s};
}
template <class T>
Vec4<T> operator*(const T& s, const Vec4<T>& a) {
  return {a.x * s, a.y * s, a.z * s, a.w * s};
}

template <class T>
T dot(const Vec2<T>& a, const Vec2<T>& b) {
  return a.x * b.x + a.y * b.y;
}
template <class T>
T dot(const Vec3<T>& a, const Vec3<T>& b) {
  return a.x * b.x + a.y * b.y + a.z * b.z;
}
template <class T>
T dot(const Vec4<T>& a, const Vec4<T>& b) {
  return a.x * b.x + a.y * b.y + a.z * b.z + a.w * b.w;
}
template <class T>
Vec3<T> cross(const Vec3<T>& a, const Vec3<T>& b) {
  return {a.y * b.z - a.z * b.y, a.z * b.x - a.x * b.z, a.x * b.y - a.y * b.x};
}
template <class T>
T length(const Vec3<T>& a) {
  return sqrt(dot(a, a));
}
template <class T>
Vec3<T> normalize(const Vec3<T>& a) {
  return a * inverseSqrt(dot(a, a));
}
template <class T>
Vec3<T> mix(const Vec3<T>& a, const Vec3<T>& b, const T& t) {
  return {mix(a.x, b.x, t), mix(a.y, b.y, t), mix(a.z, b.z, t)};
}
template <class T>
Vec3<T> mix(const Vec3<T>& a, const Vec3<T>& b, const Vec3<T>& t) {
  return {mix(a.x, b.x, t.x), mix(a.y, b.y, t.y), mix(a.z, b.z, t.z)};
}
template <class T>
Vec3<T> clamp(const Vec3<T>& a, const T& lo, const T& hi) {
  return {clamp(a.x, lo, hi), clamp(a.y, lo, hi), clamp(a.z, lo, hi)};
}
template <class T>
Vec3<T> max(const Vec3<T>& a, const T& b) {
  return {max(a.x, b), max(a.y, b), max(a.z, b)};
}
template <class T>
Vec3<T> min(const Vec3<T>& a, const T& b) {
  return {min(a.x, b), min(a.y, b), min(a.z, b)};
}
template <class T>
Vec3<T> pow(const Vec3<T>& a, const T& e) {
  return {pow(a.x, e), pow(a.y, e), pow(a.z, e)};
}
template <class T>
Vec3<T> reflect(const Vec3<T>& i, const Vec3<T>& n) {
  return i - n * (T(2.0f) * dot(n, i));
}

// --- matrices (column-major like WGSL; uniform data, so float only) ---------------------------
struct mat4x4f {
  vec4f c[4]; // columns
  template <class T>
  Vec4<T> operator*(const Vec4<T>& v) const {
    return {T(c[0].x) * v.x + T(c[1].x) * v.y + T(c[2].x) * v.z + T(c[3].x) * v.w,
            T(c[0].y) * v.x + T(c[1].y) * v.y + T(c[2].y) * v.z + T(c[3].y) * v.w,
            T(c[0].z) * v.x + T(c[1].z) * v.y + T(c[2].z) * v.z + T(c[3].z) * v.w,
            T(c[0].w) * v.x + T(c[1].w) * v.y + T(c[2].w) * v.z + T(c[3].w) * v.w};
  }
};
// mat3x3f in a uniform buffer: three vec3f columns, each padded to 16 bytes (WGSL layout).
struct mat3x3f {
  vec4f c[3];
  template <class T>
  Vec3<T> operator*(const Vec3<T>& v) const {
    return {T(c[0].x) * v.x + T(c[1].x) * v.y + T(c[2].x) * v.z,
            T(c[0].y) * v.x + T(c[1].y) * v.y + T(c[2].y) * v.z,
            T(c[0].z) * v.x + T(c[1].z) * v.y + T(c[2].z) * v.z};
  }
};

} // namespace tessera::wgsl
