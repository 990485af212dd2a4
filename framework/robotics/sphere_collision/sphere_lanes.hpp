#pragma once
/// @file
/// Explicit SIMD for the sphere backend's lane loops: a batch of edge states as GCC vectors
/// (`__attribute__((vector_size))`): W = 4 lanes of double or W = 8 lanes of float (32 bytes
/// either way), a single state (W = 1) as plain scalars. Why vector types
/// and not intrinsics: the same source compiles in both instantiations picked at run time, and on
/// any other target GCC lowers it to scalars. Why not leave it to the auto-vectoriser: it kept
/// many of the per-lane loops (masks as bool arrays, per-lane sin/cos) scalar. Everything here is
/// always_inline: a helper left out of line would be compiled for the baseline and pass its
/// vectors through memory.
///
/// Two lane layouts, passed to the kernels as a template parameter `Isa` (lane types
/// Vec<Isa, T, W>, Msk<Isa, T, W>, Int<Isa, T, W> for T = double or float; D, M, I are the
/// double ones):
///  - Wide: the lanes in one 32-byte vector (one ymm register and one instruction per
///    operation under AVX2);
///  - Halves: the lanes as two 16-byte vectors (Pair), for the x86-64 baseline (SSE2). Why:
///    GCC keeps a 32-byte vector in memory when the target has no 32-byte registers, while a
///    struct of two xmm-sized vectors stays in registers
///    (docs/decisions/011-float-sphere-check.md).
/// The kernels use only the operators and helpers below, which exist for double, the native
/// vectors and Pair: arithmetic, comparisons (giving the mask type), bit operations on masks and
/// integers, Select (for `m ? a : b`, which cannot be overloaded), Convert (for
/// `__builtin_convertvector`), Load / Store / Splat / Any / Abs / Max0 / Max / Clamp01 / Sqrt.
///
/// Exactness: every helper is an elementwise IEEE operation (add, sub, mul, compare, select,
/// sqrt, truncating conversion), no reassociation and no contraction (-ffp-contract=off), so lane
/// w of a W = 4 (double) or W = 8 (float) computation gives bit for bit the W = 1 value of the
/// same element type, in either layout and either instantiation (AVX2 or baseline). Float
/// kernels take only float scalars (GCC rejects a double scalar that does not convert exactly).
/// Internal to framework/robotics/sphere_collision (not installed API).
#include <cstdint>
#include <cstring>
#include <limits>
#include <type_traits>
#include <utility>

namespace ambidex::sphere_collision::lanes {

#define AMBIDEX_LANE_INLINE [[gnu::always_inline]] inline

/// Native GCC vectors: two halves (16 bytes) and the wide layout (32 bytes).
/// A mask is the type a comparison gives: 64-bit integers per double lane (`long` in GCC, `long
/// long` in clang), 32-bit per float lane.
typedef double D2 __attribute__((vector_size(16)));
typedef decltype(D2{} < D2{}) M2;
typedef std::int32_t I2 __attribute__((vector_size(8)));
typedef double D4 __attribute__((vector_size(32)));
typedef decltype(D4{} < D4{}) M4;
typedef std::int32_t I4 __attribute__((vector_size(16)));
typedef float F4 __attribute__((vector_size(16)));
typedef decltype(F4{} < F4{}) N4;  // mask of F4 (and its integers)
typedef float F8 __attribute__((vector_size(32)));
typedef decltype(F8{} < F8{}) N8;

/// Four lanes as two native vectors (lanes 0, 1 in lo; 2, 3 in hi; the memory layout of the
/// four values). Every operator applies to both halves.
template <class H>
struct Pair {
  H lo, hi;
};

template <class T>
inline constexpr bool kIsPair = false;
template <class H>
inline constexpr bool kIsPair<Pair<H>> = true;

// Lane-wise operators of Pair, with a vector or a scalar (broadcast) on either side.
#define AMBIDEX_LANES_PAIR_BINARY(op)                                            \
  template <class H>                                                             \
  AMBIDEX_LANE_INLINE auto operator op(Pair<H> a, Pair<H> b) {                   \
    return Pair<decltype(a.lo op b.lo)>{a.lo op b.lo, a.hi op b.hi};             \
  }                                                                              \
  template <class H, class S, class = std::enable_if_t<std::is_arithmetic_v<S>>> \
  AMBIDEX_LANE_INLINE auto operator op(Pair<H> a, S s) {                         \
    return Pair<decltype(a.lo op s)>{a.lo op s, a.hi op s};                      \
  }                                                                              \
  template <class H, class S, class = std::enable_if_t<std::is_arithmetic_v<S>>> \
  AMBIDEX_LANE_INLINE auto operator op(S s, Pair<H> b) {                         \
    return Pair<decltype(s op b.lo)>{s op b.lo, s op b.hi};                      \
  }
AMBIDEX_LANES_PAIR_BINARY(+)
AMBIDEX_LANES_PAIR_BINARY(-)
AMBIDEX_LANES_PAIR_BINARY(*)
AMBIDEX_LANES_PAIR_BINARY(/)
AMBIDEX_LANES_PAIR_BINARY(&)
AMBIDEX_LANES_PAIR_BINARY(|)
AMBIDEX_LANES_PAIR_BINARY(^)
AMBIDEX_LANES_PAIR_BINARY(<)
AMBIDEX_LANES_PAIR_BINARY(<=)
AMBIDEX_LANES_PAIR_BINARY(>)
AMBIDEX_LANES_PAIR_BINARY(>=)
AMBIDEX_LANES_PAIR_BINARY(==)
AMBIDEX_LANES_PAIR_BINARY(!=)
#undef AMBIDEX_LANES_PAIR_BINARY

#define AMBIDEX_LANES_PAIR_ASSIGN(op)                                   \
  template <class H, class B>                                           \
  AMBIDEX_LANE_INLINE Pair<H>& operator op##=(Pair<H>& a, const B& b) { \
    a = a op b;                                                         \
    return a;                                                           \
  }
AMBIDEX_LANES_PAIR_ASSIGN(+)
AMBIDEX_LANES_PAIR_ASSIGN(-)
AMBIDEX_LANES_PAIR_ASSIGN(*)
AMBIDEX_LANES_PAIR_ASSIGN(&)
AMBIDEX_LANES_PAIR_ASSIGN(|)
#undef AMBIDEX_LANES_PAIR_ASSIGN

template <class H>
AMBIDEX_LANE_INLINE Pair<H> operator-(Pair<H> a) {
  return {-a.lo, -a.hi};
}
template <class H>
AMBIDEX_LANE_INLINE Pair<H> operator~(Pair<H> a) {
  return {~a.lo, ~a.hi};
}

/// The two layouts of a batch (see the file comment): four doubles (D, mask M, int32 I) or
/// eight floats (F, mask and int32 N).
struct Wide {
  using D = D4;
  using M = M4;
  using I = I4;
  using F = F8;
  using N = N8;
};
struct Halves {
  using D = Pair<D2>;
  using M = Pair<M2>;
  using I = Pair<I2>;
  using F = Pair<F4>;
  using N = Pair<N4>;
};

/// Lanes of a batch of element type T (32 bytes: 4 doubles or 8 floats).
template <class T>
inline constexpr int kBatch = static_cast<int>(32 / sizeof(T));

/// W lanes (1 or kBatch<T>) of T (double or float), their masks (bool for one lane) and 32-bit
/// integers, in layout Isa.
template <class Isa, class T, int W>
using Vec = std::conditional_t<
    W == 1, T, std::conditional_t<std::is_same_v<T, float>, typename Isa::F, typename Isa::D>>;
template <class Isa, class T, int W>
using Msk = std::conditional_t<
    W == 1, bool, std::conditional_t<std::is_same_v<T, float>, typename Isa::N, typename Isa::M>>;
template <class Isa, class T, int W>
using Int = std::conditional_t<
    W == 1, std::int32_t,
    std::conditional_t<std::is_same_v<T, float>, typename Isa::N, typename Isa::I>>;

/// W lanes (1 or 4) of doubles, masks (a comparison of D; all bits set where true; bool for one
/// lane) and 32-bit integers, in layout Isa.
template <class Isa, int W>
using D = std::conditional_t<W == 1, double, typename Isa::D>;
template <class Isa, int W>
using M = std::conditional_t<W == 1, bool, typename Isa::M>;
template <class Isa, int W>
using I = std::conditional_t<W == 1, std::int32_t, typename Isa::I>;

/// Element type of a lane type (the type itself for a scalar).
template <class Vt>
struct ElemOf {
  using type = std::remove_cvref_t<decltype(std::declval<Vt>()[0])>;
};
template <class H>
struct ElemOf<Pair<H>> {
  using type = typename ElemOf<H>::type;
};
template <>
struct ElemOf<double> {
  using type = double;
};
template <>
struct ElemOf<float> {
  using type = float;
};
template <class Vt>
using Elem = typename ElemOf<Vt>::type;

/// Number of lanes of a lane type.
template <class Vt>
inline constexpr int kWidth = static_cast<int>(sizeof(Vt) / sizeof(Elem<Vt>));

/// Runtime ISA selection (explicit, so tests can force the baseline): the lane kernels are
/// written once as always-inline bodies and instantiated twice, once in a function compiled for
/// AVX2 (AMBIDEX_LANES_AVX2, layout AvxIsa = Wide) and once for the x86-64 baseline (SSE2, layout
/// BaseIsa = Halves); CpuHasAvx2() picks one at construction. AVX2 without FMA and
/// -ffp-contract=off: both compute bit for bit the same values. Other compilers / targets: the
/// two instantiations are portable code.
#if defined(__GNUC__) && !defined(__clang__) && defined(__x86_64__)
#define AMBIDEX_LANES_AVX2 __attribute__((target("avx2"), flatten))
inline bool CpuHasAvx2() {
  return __builtin_cpu_supports("avx2");
}
#else
#define AMBIDEX_LANES_AVX2 __attribute__((flatten))
inline bool CpuHasAvx2() {
  return false;
}
#endif
#define AMBIDEX_LANES_BASE __attribute__((flatten))
using AvxIsa = Wide;
using BaseIsa = Halves;

/// The lanes of V from consecutive values of its element type (doubles; int64 for a mask), no
/// alignment needed. A Pair loads and stores half by half (one memcpy of the whole struct goes
/// through a stack temporary).
template <class V, class T>
AMBIDEX_LANE_INLINE V Load(const T* p) {
  if constexpr (kIsPair<V>) {
    using H = decltype(V::lo);
    return V{Load<H>(p), Load<H>(p + sizeof(H) / sizeof(T))};
  } else {
    V v;
    std::memcpy(&v, p, sizeof v);
    return v;
  }
}
template <class T, class V>
AMBIDEX_LANE_INLINE void Store(T* p, V v) {
  if constexpr (kIsPair<V>) {
    Store(p, v.lo);
    Store(p + sizeof(v.lo) / sizeof(T), v.hi);
  } else {
    std::memcpy(p, &v, sizeof v);
  }
}
/// s (converted to the element type) in every lane.
template <class V>
AMBIDEX_LANE_INLINE V Splat(double s) {
  if constexpr (std::is_arithmetic_v<V>) {
    return static_cast<V>(s);
  } else if constexpr (kIsPair<V>) {
    const auto h = Splat<decltype(V::lo)>(s);
    return V{h, h};
  } else {
    V v;
    for (int w = 0; w < kWidth<V>; ++w)
      v[w] = static_cast<Elem<V>>(s);
    return v;
  }
}
/// `m ? a : b` per lane (m a mask of the shape of a and b).
template <class Mk, class V>
AMBIDEX_LANE_INLINE V Select(Mk m, V a, V b) {
  if constexpr (kIsPair<V>) {
    return V{Select(m.lo, a.lo, b.lo), Select(m.hi, a.hi, b.hi)};
  } else {
    return m ? a : b;
  }
}
/// `__builtin_convertvector(x, To)` per lane (truncation towards zero to an integer; a mask to a
/// mask of other element width keeps all bits set; an integer to double is exact).
template <class To, class From>
AMBIDEX_LANE_INLINE To Convert(From x) {
  if constexpr (kIsPair<To>) {
    using H = decltype(To::lo);
    return To{Convert<H>(x.lo), Convert<H>(x.hi)};
  } else if constexpr (std::is_arithmetic_v<From>) {
    return static_cast<To>(x);
  } else {
    return __builtin_convertvector(x, To);
  }
}
/// True when some lane of m is set (a mask: each lane all bits or none). On x86-64 a 16-byte
/// mask is one pmovmskb (SSE2, so valid in both instantiations) and a 32-byte one first ORs its
/// two halves; why: the lane-by-lane OR was a chain of element extractions, a fifth of the batch
/// check's time (perf), as every sphere loop of a batch asks Any after each sphere.
template <class Mk>
AMBIDEX_LANE_INLINE bool Any(Mk m) {
  if constexpr (std::is_same_v<Mk, bool>) {
    return m;
  } else if constexpr (kIsPair<Mk>) {
    return Any(m.lo | m.hi);
  } else {
#if defined(__GNUC__) && !defined(__clang__) && defined(__x86_64__)
    typedef char C16 __attribute__((vector_size(16)));
    if constexpr (sizeof m == 16) {
      C16 c;
      std::memcpy(&c, &m, sizeof c);
      return __builtin_ia32_pmovmskb128(c) != 0;
    } else if constexpr (sizeof m == 32) {
      C16 lo, hi;
      std::memcpy(&lo, &m, sizeof lo);
      std::memcpy(&hi, reinterpret_cast<const char*>(&m) + 16, sizeof hi);
      return __builtin_ia32_pmovmskb128(lo | hi) != 0;
    }
#endif
    auto r = m[0];
    for (int w = 1; w < static_cast<int>(sizeof m / sizeof m[0]); ++w)
      r |= m[w];
    return r != 0;
  }
}
/// std::max(0.0, x) per lane (0 for NaN, as std::max).
template <class V>
AMBIDEX_LANE_INLINE V Max0(V x) {
  const V z = Splat<V>(0.0);
  return Select(z < x, x, z);
}
/// std::max(a, b) per lane.
template <class V>
AMBIDEX_LANE_INLINE V Max(V a, V b) {
  return Select(a < b, b, a);
}
/// |x| per lane (the sign bit cleared, as std::abs).
template <class V>
AMBIDEX_LANE_INLINE V Abs(V x) {
  if constexpr (std::is_same_v<V, double>) {
    return __builtin_fabs(x);
  } else if constexpr (std::is_same_v<V, float>) {
    return __builtin_fabsf(x);
  } else if constexpr (kIsPair<V>) {
    return V{Abs(x.lo), Abs(x.hi)};
  } else {
    using Bits = decltype(x < x);
    using B = std::remove_cvref_t<decltype(std::declval<Bits>()[0])>;
    Bits bits;
    std::memcpy(&bits, &x, sizeof x);
    bits &= Bits{} + std::numeric_limits<B>::max();
    V r;
    std::memcpy(&r, &bits, sizeof r);
    return r;
  }
}
/// std::clamp(x, 0.0, 1.0) per lane.
template <class V>
AMBIDEX_LANE_INLINE V Clamp01(V x) {
  const V z = Splat<V>(0.0), o = Splat<V>(1.0);
  const V lo = Select(x < z, z, x);
  return Select(o < x, o, lo);
}
/// Correctly rounded square root per lane.
template <class V>
AMBIDEX_LANE_INLINE V Sqrt(V x) {
  if constexpr (std::is_same_v<V, double>) {
    return __builtin_sqrt(x);
  } else if constexpr (std::is_same_v<V, float>) {
    return __builtin_sqrtf(x);
  } else if constexpr (kIsPair<V>) {
    return V{Sqrt(x.lo), Sqrt(x.hi)};
  } else {
    V r;
    for (int w = 0; w < kWidth<V>; ++w)
      r[w] = Sqrt(x[w]);
    return r;
  }
}

}  // namespace ambidex::sphere_collision::lanes
