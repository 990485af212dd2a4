#pragma once
/// @file
/// Explicit SIMD for the sphere backend's lane loops: W doubles as one GCC vector
/// (`__attribute__((vector_size))`) for W = 4 (a batch of edge states), plain scalars for W = 1
/// (a single state). Why vector types and not intrinsics: the same source compiles in both
/// instantiations picked at run time (AVX2: one ymm instruction per operation; the x86-64
/// baseline: two SSE2 instructions), and on any other target GCC lowers it to scalars. Why not
/// leave it to the auto-vectoriser: it kept many of the per-lane loops (masks as bool arrays,
/// per-lane sin/cos) scalar. Everything here is always_inline: a helper left out of line would
/// be compiled for the baseline and pass its vectors through memory.
///
/// Known cost: GCC keeps 32-byte vectors in memory on the SSE2 baseline, so the baseline batch
/// check is about 3x slower than the AVX2 one and than the earlier auto-vectorised code
/// (sphere_collision_bench *Baseline); a two-register lane type for the baseline would fix it.
///
/// Exactness: every helper is an elementwise IEEE operation (add, sub, mul, compare, select,
/// sqrt, truncating conversion), no reassociation and no contraction (-ffp-contract=off), so lane
/// w of a W = 4 computation gives bit for bit the W = 1 value, in either instantiation (AVX2 or
/// baseline). Internal to framework/sphere_collision (not installed API).
#include <cstdint>
#include <cstring>
#include <limits>

namespace ambidex::sphere_collision::lanes {

template <int W>
struct Types;
/// One lane is plain scalar code (a comparison gives bool).
template <>
struct Types<1> {
  typedef double D;
  typedef bool M;
  typedef std::int32_t I;
};
template <>
struct Types<4> {
  typedef double D __attribute__((vector_size(32)));
  typedef std::int64_t M __attribute__((vector_size(32)));
  typedef std::int32_t I __attribute__((vector_size(16)));
};
/// W doubles (W = 1: a double); a comparison gives M (all bits set where true); I: W 32-bit
/// integers.
template <int W>
using D = typename Types<W>::D;
template <int W>
using M = typename Types<W>::M;
template <int W>
using I = typename Types<W>::I;

#define AMBIDEX_LANE_INLINE [[gnu::always_inline]] inline

/// Runtime ISA selection (explicit, so tests can force the baseline): the lane kernels are
/// written once as always-inline bodies and instantiated twice, once in a function compiled for
/// AVX2 (AMBIDEX_LANES_AVX2) and once for the x86-64 baseline (SSE2); CpuHasAvx2() picks one
/// at construction. AVX2 without FMA and -ffp-contract=off: both compute bit for bit the same
/// values. Other compilers / targets: one portable instantiation.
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

/// W consecutive doubles (no alignment needed).
template <int W>
AMBIDEX_LANE_INLINE D<W> Load(const double* p) {
  D<W> v;
  std::memcpy(&v, p, sizeof v);
  return v;
}
template <int W>
AMBIDEX_LANE_INLINE void Store(double* p, D<W> v) {
  std::memcpy(p, &v, sizeof v);
}
/// s in every lane.
template <int W>
AMBIDEX_LANE_INLINE D<W> Splat(double s) {
  if constexpr (W == 1) {
    return s;
  } else {
    D<W> v;
    for (int w = 0; w < W; ++w)
      v[w] = s;
    return v;
  }
}
/// True when some lane of m is set.
template <int W>
AMBIDEX_LANE_INLINE bool Any(M<W> m) {
  if constexpr (W == 1) {
    return m;
  } else {
    std::int64_t r = m[0];
    for (int w = 1; w < W; ++w)
      r |= m[w];
    return r != 0;
  }
}
/// std::max(0.0, x) per lane (0 for NaN, as std::max).
template <int W>
AMBIDEX_LANE_INLINE D<W> Max0(D<W> x) {
  const D<W> z = Splat<W>(0.0);
  return z < x ? x : z;
}
/// std::max(a, b) per lane.
template <int W>
AMBIDEX_LANE_INLINE D<W> Max(D<W> a, D<W> b) {
  return a < b ? b : a;
}
/// |x| per lane (the sign bit cleared, as std::abs).
template <int W>
AMBIDEX_LANE_INLINE D<W> Abs(D<W> x) {
  if constexpr (W == 1) {
    return __builtin_fabs(x);
  } else {
    M<W> bits;
    std::memcpy(&bits, &x, sizeof x);
    bits &= M<W>{} + std::numeric_limits<std::int64_t>::max();
    D<W> r;
    std::memcpy(&r, &bits, sizeof r);
    return r;
  }
}
/// std::clamp(x, 0.0, 1.0) per lane.
template <int W>
AMBIDEX_LANE_INLINE D<W> Clamp01(D<W> x) {
  const D<W> z = Splat<W>(0.0), o = Splat<W>(1.0);
  const D<W> lo = x < z ? z : x;
  return o < x ? o : lo;
}
/// Correctly rounded square root per lane.
template <int W>
AMBIDEX_LANE_INLINE D<W> Sqrt(D<W> x) {
  if constexpr (W == 1) {
    return __builtin_sqrt(x);
  } else {
    D<W> r;
    for (int w = 0; w < W; ++w)
      r[w] = __builtin_sqrt(x[w]);
    return r;
  }
}

}  // namespace ambidex::sphere_collision::lanes
