// The lane type shaders are written against: N floats processed together. N = 4 (one 2x2 quad) is
// the scalar reference path; N = 16 (four quads) is the SIMD path. Arithmetic, min/max, abs,
// comparisons and select use the compiler's vector types (see Lanes::elementwise); the other
// functions are fixed-length loops the compiler vectorises for the ISA the code is built for. With
// FP contraction off both paths round identically, which tests/shading checks.
#pragma once
#include <cmath>
#include <cstdint>
#include <cstring>
#include <type_traits>

namespace tessera {

// How a lane type evaluates sqrt, inverseSqrt, exp, exp2, log2 and pow (the shading-arithmetic
// knob): ExactMath is IEEE arithmetic with libm (sqrt correctly rounded, the rest within libm's
// ulp bounds), FastMath the documented approximations of shading/fast_math.hpp. Lanes of double
// with ExactMath are the double-precision reference.
struct ExactMath {};
struct FastMath {};

template <class T, int N, class Math = ExactMath>
struct Lanes {
  using Scalar = T;
  using MathPolicy = Math;
  static constexpr int kCount = N;
  T v[N];

  Lanes() = default;
  constexpr Lanes(T s) { // NOLINT: broadcast, as WGSL's scalar-vector arithmetic does
    if constexpr (kNative) {
      if (!std::is_constant_evaluated()) {
        // One vector broadcast and one store: a broadcast left in memory was built by GCC as N
        // scalar stores, which the vector loads that read it then waited on (store forwarding).
        typedef T V __attribute__((vector_size(sizeof(T) * N)));
        const V x = V{} + s;
        std::memcpy(v, &x, sizeof x);
        return;
      }
    }
    for (int i = 0; i < N; ++i) v[i] = s;
  }
  T& operator[](int i) { return v[i]; }
  T operator[](int i) const { return v[i]; }

  // Element-wise arithmetic through the compiler's vector type of N lanes (GCC/Clang vector
  // extensions): each operator is then one vector instruction per register's worth of lanes,
  // whatever the auto-vectorizer decides about a long shader body (fully unrolled lane loops it
  // often left scalar). The IEEE operations are the same, so results do not change. Vector
  // values stay local to these functions (never passed or returned: that ABI depends on the ISA).
  static constexpr bool kNative =
      (N & (N - 1)) == 0 && (std::is_same_v<T, float> || std::is_same_v<T, double>);
  enum class Op { Add, Sub, Mul, Div, Neg, Min, Max, Abs };
  // Vectors of more than 128 bytes (the 64 lanes of block invocations) are taken in pieces of
  // 64 bytes, one AVX-512 register: at 256 bytes GCC lowered the selects of min and max lane by
  // lane (the tone map's block form took 7.8 ms, against 5.4 ms as four batches of 16).
  static constexpr int kPiece = sizeof(T) * N > 128 ? int(64 / sizeof(T)) : N;
  template <Op op>
  [[gnu::always_inline]] static Lanes elementwise(const Lanes& a, const Lanes& b) {
    Lanes r;
    if constexpr (kNative)
      for (int at = 0; at < N; at += kPiece) pieceWise<op>(a.v + at, b.v + at, r.v + at);
    else
      for (int i = 0; i < N; ++i) {
        const T p = a.v[i], q = b.v[i];
        if constexpr (op == Op::Add)
          r.v[i] = p + q;
        else if constexpr (op == Op::Sub)
          r.v[i] = p - q;
        else if constexpr (op == Op::Mul)
          r.v[i] = p * q;
        else if constexpr (op == Op::Div)
          r.v[i] = p / q;
        else if constexpr (op == Op::Neg)
          r.v[i] = -p;
        else if constexpr (op == Op::Min)
          r.v[i] = p < q || q != q ? p : q;
        else if constexpr (op == Op::Max)
          r.v[i] = p > q || q != q ? p : q;
        else if constexpr (op == Op::Abs)
          r.v[i] = std::fabs(p);
      }
    return r;
  }
  // elementwise on kPiece lanes from a, b and r.
  template <Op op>
  [[gnu::always_inline]] static void pieceWise(const T* a, const T* b, T* r) {
    typedef T V __attribute__((vector_size(sizeof(T) * kPiece)));
    V x, y, z;
    std::memcpy(&x, a, sizeof x), std::memcpy(&y, b, sizeof y);
    if constexpr (op == Op::Add)
      z = x + y;
    else if constexpr (op == Op::Sub)
      z = x - y;
    else if constexpr (op == Op::Mul)
      z = x * y;
    else if constexpr (op == Op::Div)
      z = x / y;
    else if constexpr (op == Op::Neg)
      z = -x;
    // IEEE minNum / maxNum: a NaN operand yields the other one (as minNum / maxNum below).
    else if constexpr (op == Op::Min)
      z = ((x < y) | (y != y)) ? x : y;
    else if constexpr (op == Op::Max)
      z = ((x > y) | (y != y)) ? x : y;
    else if constexpr (op == Op::Abs) { // clear the sign bit, as fabs
      typedef std::conditional_t<sizeof(T) == 4, uint32_t, uint64_t> U;
      typedef U VU __attribute__((vector_size(sizeof(T) * kPiece)));
      VU bits;
      std::memcpy(&bits, &x, sizeof bits);
      bits &= ~(U(1) << (8 * sizeof(T) - 1));
      std::memcpy(&z, &bits, sizeof z);
    }
    std::memcpy(r, &z, sizeof z);
  }

  template <class Op>
  static Lanes map(const Lanes& a, Op op) {
    Lanes r;
    for (int i = 0; i < N; ++i) r.v[i] = op(a.v[i]);
    return r;
  }
  template <class Op>
  static Lanes zip(const Lanes& a, const Lanes& b, Op op) {
    Lanes r;
    for (int i = 0; i < N; ++i) r.v[i] = op(a.v[i], b.v[i]);
    return r;
  }
  friend Lanes operator+(const Lanes& a, const Lanes& b) { return elementwise<Op::Add>(a, b); }
  friend Lanes operator-(const Lanes& a, const Lanes& b) { return elementwise<Op::Sub>(a, b); }
  friend Lanes operator*(const Lanes& a, const Lanes& b) { return elementwise<Op::Mul>(a, b); }
  friend Lanes operator/(const Lanes& a, const Lanes& b) { return elementwise<Op::Div>(a, b); }
  friend Lanes operator-(const Lanes& a) { return elementwise<Op::Neg>(a, a); }
  Lanes& operator+=(const Lanes& b) { return *this = *this + b; }
  Lanes& operator-=(const Lanes& b) { return *this = *this - b; }
  Lanes& operator*=(const Lanes& b) { return *this = *this * b; }
  Lanes& operator/=(const Lanes& b) { return *this = *this / b; }
};

// The lane type of fragment shaders' inputs and outputs: float lanes with exact arithmetic.
template <int N>
using F32 = Lanes<float, N>;

// Converts lanes to another scalar or arithmetic policy (float inputs into the double reference,
// its results back to float outputs).
template <class To, class T, int N, class M>
To convertLanes(const Lanes<T, N, M>& a) {
  To r;
  for (int i = 0; i < N; ++i) r.v[i] = typename To::Scalar(a.v[i]);
  return r;
}

// Lane count of a scalar (1) or a lane type (N), for code generic over both.
template <class T>
constexpr int laneCount() {
  if constexpr (requires { T::kCount; })
    return T::kCount;
  else
    return 1;
}

// IEEE 754 minNum / maxNum (a NaN operand yields the other one, as std::fmin / std::fmax), as
// a compare and select: GCC calls libm's fminf / fmaxf out of line on x86, which also keeps the
// lane loops that use them from vectorizing.
template <class T>
T minNum(T a, T b) {
  return a < b || b != b ? a : b;
}
template <class T>
T maxNum(T a, T b) {
  return a > b || b != b ? a : b;
}
template <class T, int N, class M>
Lanes<T, N, M> minNum(const Lanes<T, N, M>& a, const Lanes<T, N, M>& b) {
  using L = Lanes<T, N, M>;
  return L::template elementwise<L::Op::Min>(a, b);
}
template <class T, int N, class M>
Lanes<T, N, M> maxNum(const Lanes<T, N, M>& a, const Lanes<T, N, M>& b) {
  using L = Lanes<T, N, M>;
  return L::template elementwise<L::Op::Max>(a, b);
}
template <class T, int N, class M>
Lanes<T, N, M> absLanes(const Lanes<T, N, M>& a) {
  using L = Lanes<T, N, M>;
  return L::template elementwise<L::Op::Abs>(a, a);
}

// A lane mask: bit i set means lane i is active. 32 bits: shaders run 4 or 16 lanes; the
// comparisons and select below are limited to that width.
using LaneMask = uint32_t;
// The mask of an invocation of N lanes: 64 bits for the 64-lane block invocations of entry points
// that use no mask (EntryPoint::fragmentBlock), which only the rasterizer sets.
template <int N>
using LaneMaskOf = std::conditional_t<(N > 32), uint64_t, LaneMask>;

// The vector types of N lanes of T and of same-sized integers, and lane i's bit of a mask
// (1 << i) per lane, for the vector forms of the comparisons and select below (the bit loops
// they replace stayed scalar in shader bodies). Vectors are filled through references and stay
// local to each function, as in Lanes::elementwise.
// The compiler's vector of N elements of T (GCC/Clang vector extensions; a typedef in a class
// template, where GCC accepts a dependent vector_size).
template <class T, int N>
struct VectorOf {
  typedef T type __attribute__((vector_size(sizeof(T) * N)));
};

template <class T, int N>
struct LaneVectors {
  using I = std::conditional_t<sizeof(T) == 4, int32_t, int64_t>;
  using V = typename VectorOf<T, N>::type;
  using VI = typename VectorOf<I, N>::type;
  static constexpr auto kBits = [] {
    struct {
      I v[N];
    } b{};
    for (int i = 0; i < N; ++i) b.v[i] = I(1) << i;
    return b;
  }();
  // x, y = the lanes of a and b; bits = lane i's mask bit.
  [[gnu::always_inline]] static void load(V& x, V& y, VI& bits, const T* a, const T* b) {
    std::memcpy(&x, a, sizeof x), std::memcpy(&y, b, sizeof y),
        std::memcpy(&bits, kBits.v, sizeof bits);
  }
};

// The OR of a vector's N lanes (each holding its own mask bit, or 0), by halving: each step ORs
// the vector with itself shifted by half its remaining width (a loop over the stored lanes
// measured as the SSAO shader's hottest line).
template <int N, class VI>
[[gnu::always_inline]] inline LaneMask orOfLanes(VI v) {
  if constexpr (N == 16) {
    v |= __builtin_shufflevector(v, v, 8, 9, 10, 11, 12, 13, 14, 15, 0, 1, 2, 3, 4, 5, 6, 7);
    v |= __builtin_shufflevector(v, v, 4, 5, 6, 7, 0, 1, 2, 3, 12, 13, 14, 15, 8, 9, 10, 11);
    v |= __builtin_shufflevector(v, v, 2, 3, 0, 1, 6, 7, 4, 5, 10, 11, 8, 9, 14, 15, 12, 13);
    v |= __builtin_shufflevector(v, v, 1, 0, 3, 2, 5, 4, 7, 6, 9, 8, 11, 10, 13, 12, 15, 14);
    return LaneMask(v[0]);
  } else if constexpr (N == 4) {
    v |= __builtin_shufflevector(v, v, 2, 3, 0, 1);
    v |= __builtin_shufflevector(v, v, 1, 0, 3, 2);
    return LaneMask(v[0]);
  } else {
    LaneMask m = 0;
    for (int i = 0; i < N; ++i) m |= LaneMask(v[i]);
    return m;
  }
}

// The mask of a comparison's result (each lane all ones or zero), one bit per lane. For 16 int32
// lanes: narrowed to bytes and the bytes' sign bits taken by pmovmskb (SSE2, so every x86-64
// clone has it; AVX-512 clones narrow with one vpmovdb). Elsewhere each lane's own bit is ORed
// across the lanes (orOfLanes), which took 4 shuffles and 4 ORs per compare for 16 lanes and about
// a quarter of the SSAO shader's time.
template <int N, class VI>
[[gnu::always_inline]] inline LaneMask maskOfLanes(VI cmp, VI bits) {
#if defined(__x86_64__) && defined(__GNUC__)
  if constexpr (N == 16 && sizeof(cmp[0]) == 4) {
    typedef char V16QI __attribute__((vector_size(16)));
    const V16QI b = __builtin_convertvector(cmp, V16QI);
    return LaneMask(__builtin_ia32_pmovmskb128(b));
  }
#endif
  return orOfLanes<N>(VI(cmp & bits));
}

// The mask of the lanes where a < b (Strict) or a <= b holds.
template <bool Strict, class T, int N, class M>
[[gnu::always_inline]] inline LaneMask compareLanes(const Lanes<T, N, M>& a,
                                                    const Lanes<T, N, M>& b) {
  static_assert(N <= 32, "a LaneMask holds 32 lanes");
  LaneMask m = 0;
  if constexpr (Lanes<T, N, M>::kNative) {
    using LV = LaneVectors<T, N>;
    typename LV::V x, y;
    typename LV::VI bits;
    LV::load(x, y, bits, a.v, b.v);
    if constexpr (Strict)
      m = maskOfLanes<N>(typename LV::VI(x < y), bits);
    else
      m = maskOfLanes<N>(typename LV::VI(x <= y), bits);
  } else {
    for (int i = 0; i < N; ++i) m |= LaneMask(Strict ? a.v[i] < b.v[i] : a.v[i] <= b.v[i]) << i;
  }
  return m;
}
template <class T, int N, class M>
LaneMask lessThan(const Lanes<T, N, M>& a, const Lanes<T, N, M>& b) {
  return compareLanes<true>(a, b);
}
template <class T, int N, class M>
LaneMask greaterThan(const Lanes<T, N, M>& a, const Lanes<T, N, M>& b) {
  return lessThan(b, a);
}
// a <= b per lane (false where either is NaN, so not the complement of greaterThan).
template <class T, int N, class M>
LaneMask lessEqual(const Lanes<T, N, M>& a, const Lanes<T, N, M>& b) {
  return compareLanes<false>(a, b);
}

// select(f, t, cond) per lane with WGSL's argument order.
template <class T, int N, class M>
Lanes<T, N, M> select(const Lanes<T, N, M>& f, const Lanes<T, N, M>& t, LaneMask cond) {
  static_assert(N <= 32, "a LaneMask holds 32 lanes");
  Lanes<T, N, M> r;
  if constexpr (Lanes<T, N, M>::kNative) {
    using LV = LaneVectors<T, N>;
    typename LV::V x, y;
    typename LV::VI bits;
    LV::load(x, y, bits, f.v, t.v);
    const typename LV::V z = ((typename LV::VI{} + typename LV::I(cond)) & bits) != 0 ? y : x;
    std::memcpy(r.v, &z, sizeof z);
  } else {
    for (int i = 0; i < N; ++i) r.v[i] = (cond >> i) & 1u ? t.v[i] : f.v[i];
  }
  return r;
}
inline float select(float f, float t, bool cond) { return cond ? t : f; }
inline double select(double f, double t, bool cond) { return cond ? t : f; }

} // namespace tessera
