#include "framework/robotics/sphere_collision/sphere_kinematics.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>

#include "framework/robotics/sphere_collision/sphere_lanes.hpp"

namespace ambidex::sphere_collision {
namespace {

/// Cephes' sin and cos polynomial coefficients on [-pi/4, pi/4] and its reduction by multiples
/// of pi/4, for double (sin.c: 6 terms, error of a few 1e-16, |x| < 1e6) and for float (sinf.c:
/// 3 terms, error of about 1e-7 absolute, |x| < 8192); shared by the scalar and the lane SinCos so
/// that both evaluate the same polynomial.
template <class T>
struct Trig;
template <>
struct Trig<double> {
  static constexpr int kTerms = 6;
  static constexpr double kSin[6] = {1.58962301576546568060E-10, -2.50507477628578072866E-8,
                                     2.75573136213857245213E-6,  -1.98412698295895385996E-4,
                                     8.33333333332211858878E-3,  -1.66666666666666307295E-1};
  static constexpr double kCos[6] = {-1.13585365213876817300E-11, 2.08757008419747316778E-9,
                                     -2.75573141792967388112E-7,  2.48015872888517045348E-5,
                                     -1.38888888888730564116E-3,  4.16666666666665929218E-2};
  static constexpr double kFourOverPi = 1.27323954473516268615;
  static constexpr double kDp1 = 7.85398125648498535156E-1;
  static constexpr double kDp2 = 3.77489470793079817668E-8;
  static constexpr double kDp3 = 2.69515142907905952645E-15;
  static constexpr double kRange = 1e6;
};
template <>
struct Trig<float> {
  static constexpr int kTerms = 3;
  static constexpr float kSin[3] = {-1.9515295891E-4f, 8.3321608736E-3f, -1.6666654611E-1f};
  static constexpr float kCos[3] = {2.443315711809948E-005f, -1.388731625493765E-003f,
                                    4.166664568298827E-002f};
  static constexpr float kFourOverPi = 1.27323954473516f;
  static constexpr float kDp1 = 0.78515625f;
  static constexpr float kDp2 = 2.4187564849853515625e-4f;
  static constexpr float kDp3 = 3.77489497744594108e-8f;
  static constexpr float kRange = 8192.0f;
};

/// sin and cos of one angle, Cephes' polynomials after reduction by multiples of pi/4 (beyond
/// Trig<T>::kRange: std::sin / std::cos in double, rounded to T). Why not libm's sincos: this is
/// plain arithmetic the compiler can inline (and vectorise across lanes), and a lane computes it
/// exactly as a single state does.
template <class T>
AMBIDEX_LANE_INLINE void SinCos(T x, T& s, T& c) {
  using K = Trig<T>;
  const T ax = lanes::Abs(x);
  if (!(ax < K::kRange)) {
    s = static_cast<T>(std::sin(static_cast<double>(x)));
    c = static_cast<T>(std::cos(static_cast<double>(x)));
    return;
  }
  std::int32_t j = static_cast<std::int32_t>(ax * K::kFourOverPi);
  j += j & 1;
  const T y = static_cast<T>(j);
  const T z = ((ax - y * K::kDp1) - y * K::kDp2) - y * K::kDp3;
  const T zz = z * z;
  T ps = K::kSin[0], pc = K::kCos[0];
  for (int k = 1; k < K::kTerms; ++k) {
    ps = ps * zz + K::kSin[k];
    pc = pc * zz + K::kCos[k];
  }
  ps = z + z * zz * ps;
  pc = T(1) - T(0.5) * zz + zz * zz * pc;
  const std::int32_t q = j & 7;  // ax = q pi / 4 + z, q in {0, 2, 4, 6}
  const bool odd = (q & 2) != 0;
  T sv = odd ? pc : ps;
  T cv = odd ? ps : pc;
  if ((q & 4) != 0) sv = -sv;
  if (((q + 2) & 4) != 0) cv = -cv;
  s = x < T(0) ? -sv : sv;
  c = cv;
}

/// The nonzero pattern of a step's R0 (per column, the rows) and t0, for ComputeBody.
void Sparsify(auto& s) {
  for (int c = 0; c < 3; ++c) {
    s.rn[c] = 0;
    for (int k = 0; k < 3; ++k) {
      if (s.r0[k * 3 + c] != 0) s.rk[c][s.rn[c]++] = static_cast<std::uint8_t>(k);
    }
  }
  s.tn = 0;
  for (int k = 0; k < 3; ++k) {
    if (s.t0[k] != 0) s.tk[s.tn++] = static_cast<std::uint8_t>(k);
  }
}

/// The float step of a double one. Rotation entries within 1e-12 of 0 (cos(pi / 2) of an rpy
/// origin) become 0, so the float products skip them (a change of the model below 1e-12 m).
template <class T>
void CopyStep(const auto& from, auto& to) {
  to.parent = from.parent;
  to.frame = from.frame;
  for (int e = 0; e < 9; ++e)
    to.r0[e] = std::abs(from.r0[e]) < 1e-12 ? T(0) : static_cast<T>(from.r0[e]);
  for (int e = 0; e < 3; ++e) {
    to.t0[e] = static_cast<T>(from.t0[e]);
    to.axis[e] = static_cast<T>(from.axis[e]);
  }
  to.kind = from.kind;
  to.sign = static_cast<T>(from.sign);
  to.input = from.input;
  to.value = static_cast<T>(from.value);
}

}  // namespace

SphereKinematics::SphereKinematics(const model::KinematicTree& tree, std::span<const int> links,
                                   std::span<const int> dofs, const Eigen::VectorXd& base,
                                   bool simd)
    : avx2_(simd && lanes::CpuHasAvx2()) {
  const std::size_t nl = static_cast<std::size_t>(tree.num_links());
  std::vector<bool> needed(nl, false);
  for (int l : links) {
    for (int li = l; li >= 0 && !needed[static_cast<std::size_t>(li)];
         li = tree.link(li).parent_link) {
      needed[static_cast<std::size_t>(li)] = true;
    }
  }
  std::vector<int> input_of_dof(static_cast<std::size_t>(tree.num_dofs()), -1);
  for (std::size_t i = 0; i < dofs.size(); ++i)
    input_of_dof[static_cast<std::size_t>(dofs[i])] = static_cast<int>(i);
  frame_of_link_.assign(nl, -1);
  // Parents have smaller indices than their children, so one pass in index order works; every
  // root-like link (no parent joint) is the identity frame 0.
  for (std::size_t li = 0; li < nl; ++li) {
    if (!needed[li]) continue;
    const model::Link& link = tree.link(static_cast<int>(li));
    if (link.parent_joint < 0) {
      frame_of_link_[li] = 0;
      continue;
    }
    const model::Joint& j = tree.joint(link.parent_joint);
    Step<double> s;
    s.parent = static_cast<std::size_t>(frame_of_link_[static_cast<std::size_t>(j.parent_link)]);
    s.frame = num_frames_++;
    frame_of_link_[li] = static_cast<int>(s.frame);
    for (int r = 0; r < 3; ++r) {
      for (int c = 0; c < 3; ++c)
        s.r0[r * 3 + c] = j.origin.linear()(r, c);
      s.t0[r] = j.origin.translation()[r];
      s.axis[r] = j.axis[r];
    }
    if (j.movable()) {
      s.input = input_of_dof[static_cast<std::size_t>(j.dof)];
      s.value = base[j.dof];
      if (j.type == model::JointType::kPrismatic) {
        s.kind = Kind::kPrismatic;
      } else {
        s.kind = Kind::kRotGeneral;
        for (int a = 0; a < 3; ++a) {
          const bool unit = std::abs(j.axis[a]) == 1.0 && j.axis[(a + 1) % 3] == 0.0 &&
                            j.axis[(a + 2) % 3] == 0.0;
          if (unit) {
            s.kind = a == 0 ? Kind::kRotX : (a == 1 ? Kind::kRotY : Kind::kRotZ);
            s.sign = j.axis[a];
          }
        }
      }
    }
    Sparsify(s);
    steps_.push_back(s);
    steps_f_.emplace_back();
    CopyStep<float>(s, steps_f_.back());
    Sparsify(steps_f_.back());
  }
}

namespace {

/// SinCos on W lanes of layout Isa: the same operations as the scalar SinCos above, lane by lane
/// (the truncation to an integer is a 32-bit conversion, as the scalar one). A lane outside the
/// polynomial's range sends the whole call through the scalar function.
template <class Isa, int W, class T>
AMBIDEX_LANE_INLINE void SinCosVector(lanes::Vec<Isa, T, W> x, lanes::Vec<Isa, T, W>& s,
                                      lanes::Vec<Isa, T, W>& c) {
  using K = Trig<T>;
  using D = lanes::Vec<Isa, T, W>;
  using I = lanes::Int<Isa, T, W>;
  using M = lanes::Msk<Isa, T, W>;
  using lanes::Convert;
  using lanes::Select;
  const D ax = lanes::Abs(x);
  if (lanes::Any(~(ax < lanes::Splat<D>(K::kRange)))) {
    T xs[W], ss[W], cs[W];
    lanes::Store(xs, x);
    for (int w = 0; w < W; ++w)
      SinCos<T>(xs[w], ss[w], cs[w]);
    s = lanes::Load<D>(ss);
    c = lanes::Load<D>(cs);
    return;
  }
  I j = Convert<I>(ax * K::kFourOverPi);
  j += j & 1;
  const D y = Convert<D>(j);
  const D z = ((ax - y * K::kDp1) - y * K::kDp2) - y * K::kDp3;
  const D zz = z * z;
  D ps = lanes::Splat<D>(K::kSin[0]);
  D pc = lanes::Splat<D>(K::kCos[0]);
  for (int k = 1; k < K::kTerms; ++k) {
    ps = ps * zz + K::kSin[k];
    pc = pc * zz + K::kCos[k];
  }
  ps = z + z * zz * ps;
  pc = T(1) - T(0.5) * zz + zz * zz * pc;
  const I q = j & 7;
  const M odd = Convert<M>((q & 2) != 0);
  const M neg_s = Convert<M>((q & 4) != 0);
  const M neg_c = Convert<M>(((q + 2) & 4) != 0);
  D sv = Select(odd, pc, ps);
  const D cv = Select(odd, ps, pc);
  sv = Select(neg_s, -sv, sv);
  s = Select(x < lanes::Splat<D>(0.0), -sv, sv);
  c = Select(neg_c, -cv, cv);
}

template <class Isa, int W, class T>
AMBIDEX_LANE_INLINE void SinCosLanes(lanes::Vec<Isa, T, W> x, lanes::Vec<Isa, T, W>& s,
                                     lanes::Vec<Isa, T, W>& c) {
  if constexpr (W == 1) {
    SinCos<T>(x, s, c);
  } else {
    SinCosVector<Isa, W, T>(x, s, c);
  }
}

}  // namespace

template <class Isa, int W, class T>
AMBIDEX_LANE_INLINE void SphereKinematics::ComputeBody(const T* q, T* out) const {
  using V = lanes::Vec<Isa, T, W>;
  using lanes::Load;
  using lanes::Store;
  // Frame 0: identity.
  for (std::size_t v = 0; v < kFrameValues; ++v)
    Store(out + v * W, lanes::Splat<V>((v == 0 || v == 4 || v == 8) ? 1.0 : 0.0));
  for (const Step<T>& s : steps<T>()) {
    const T* P = out + s.parent * kFrameValues * W;
    T* C = out + s.frame * kFrameValues * W;
    // a = P.R * R0, t = P.t + P.R * t0, summing only the nonzero terms of R0 and t0 (in index
    // order; a joint origin is mostly an axis permutation and one offset): the operations of the
    // full products less the additions of exact zeros (lanes and single states alike).
    V a[9];
    for (int c = 0; c < 3; ++c) {
      const int n = s.rn[c];
      for (int r = 0; r < 3; ++r) {
        V acc = lanes::Splat<V>(0.0);
        for (int m = 0; m < n; ++m) {
          const int k = s.rk[c][m];
          const V term = Load<V>(P + static_cast<std::size_t>(r * 3 + k) * W) * s.r0[k * 3 + c];
          acc = m == 0 ? term : acc + term;
        }
        a[r * 3 + c] = acc;
      }
    }
    V t[3];
    for (int r = 0; r < 3; ++r) {
      V acc = Load<V>(P + static_cast<std::size_t>(9 + r) * W);
      for (int m = 0; m < s.tn; ++m) {
        const int k = s.tk[m];
        acc = acc + Load<V>(P + static_cast<std::size_t>(r * 3 + k) * W) * s.t0[k];
      }
      t[r] = acc;
    }
    const V qv = s.input >= 0 ? Load<V>(q + static_cast<std::size_t>(s.input) * W)
                              : lanes::Splat<V>(s.value);
    V R[9];
    for (int e = 0; e < 9; ++e)
      R[e] = a[e];
    switch (s.kind) {
      case Kind::kFixed:
        break;
      case Kind::kPrismatic:
        for (int r = 0; r < 3; ++r) {
          t[r] +=
              (a[r * 3 + 0] * s.axis[0] + a[r * 3 + 1] * s.axis[1] + a[r * 3 + 2] * s.axis[2]) * qv;
        }
        break;
      case Kind::kRotX:
      case Kind::kRotY:
      case Kind::kRotZ: {
        // Rotation about column `k` of a: the other two columns (i, j) turn in their plane.
        const int k = s.kind == Kind::kRotX ? 0 : (s.kind == Kind::kRotY ? 1 : 2);
        const int i = (k + 1) % 3, j = (k + 2) % 3;
        V cs, sn;
        SinCosLanes<Isa, W, T>(s.sign * qv, sn, cs);
        for (int r = 0; r < 3; ++r) {
          const V ai = a[r * 3 + i], aj = a[r * 3 + j];
          R[r * 3 + i] = cs * ai + sn * aj;
          R[r * 3 + j] = cs * aj - sn * ai;
          R[r * 3 + k] = a[r * 3 + k];
        }
        break;
      }
      case Kind::kRotGeneral: {
        const T x = s.axis[0], y = s.axis[1], z = s.axis[2];
        V c, sn;
        SinCosLanes<Isa, W, T>(qv, sn, c);
        const V tt = T(1) - c;
        const V m[9] = {tt * x * x + c,      tt * x * y - sn * z, tt * x * z + sn * y,
                        tt * x * y + sn * z, tt * y * y + c,      tt * y * z - sn * x,
                        tt * x * z - sn * y, tt * y * z + sn * x, tt * z * z + c};
        for (int r = 0; r < 3; ++r) {
          for (int cc = 0; cc < 3; ++cc) {
            R[r * 3 + cc] = a[r * 3 + 0] * m[0 * 3 + cc] + a[r * 3 + 1] * m[1 * 3 + cc] +
                            a[r * 3 + 2] * m[2 * 3 + cc];
          }
        }
        break;
      }
    }
    for (int e = 0; e < 9; ++e)
      Store(C + e * W, R[e]);
    for (int r = 0; r < 3; ++r)
      Store(C + (9 + r) * W, t[r]);
  }
}

template <int W, class T>
AMBIDEX_LANES_AVX2 void SphereKinematics::ComputeAvx2(const T* q, T* out) const {
  ComputeBody<lanes::AvxIsa, W, T>(q, out);
}

template <int W, class T>
AMBIDEX_LANES_BASE void SphereKinematics::ComputeBase(const T* q, T* out) const {
  ComputeBody<lanes::BaseIsa, W, T>(q, out);
}

#define AMBIDEX_KIN_INSTANTIATE(W, T)                                    \
  template void SphereKinematics::ComputeAvx2<W, T>(const T*, T*) const; \
  template void SphereKinematics::ComputeBase<W, T>(const T*, T*) const;
AMBIDEX_KIN_INSTANTIATE(1, double)
AMBIDEX_KIN_INSTANTIATE(kMaxLanes, double)
AMBIDEX_KIN_INSTANTIATE(1, float)
AMBIDEX_KIN_INSTANTIATE(kFloatLanes, float)
#undef AMBIDEX_KIN_INSTANTIATE

}  // namespace ambidex::sphere_collision
