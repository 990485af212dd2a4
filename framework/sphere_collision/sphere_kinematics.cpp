#include "framework/sphere_collision/sphere_kinematics.hpp"

#include <algorithm>
#include <cmath>

#include "framework/sphere_collision/sphere_lanes.hpp"

namespace ambidex::sphere_collision {
namespace {

/// Horner evaluation of c[0] x^5 + ... + c[5].
AMBIDEX_LANE_INLINE double Poly5(double x, const double (&c)[6]) {
  return ((((c[0] * x + c[1]) * x + c[2]) * x + c[3]) * x + c[4]) * x + c[5];
}

/// Cephes' sin and cos polynomial coefficients on [-pi/4, pi/4], shared by the scalar and the
/// lane SinCos so that both evaluate the same polynomial.
constexpr double kSin[6] = {1.58962301576546568060E-10, -2.50507477628578072866E-8,
                            2.75573136213857245213E-6,  -1.98412698295895385996E-4,
                            8.33333333332211858878E-3,  -1.66666666666666307295E-1};
constexpr double kCos[6] = {-1.13585365213876817300E-11, 2.08757008419747316778E-9,
                            -2.75573141792967388112E-7,  2.48015872888517045348E-5,
                            -1.38888888888730564116E-3,  4.16666666666665929218E-2};

/// sin and cos of one angle, Cephes' polynomials after reduction by multiples of pi/4 (error of
/// a few 1e-16; std::sin / std::cos beyond |x| >= 1e6). Why not libm's sincos: this is plain
/// arithmetic the compiler can inline (and vectorise across lanes), and a lane computes it
/// exactly as a single state does.
AMBIDEX_LANE_INLINE void SinCos(double x, double& s, double& c) {
  const double ax = std::abs(x);
  if (!(ax < 1e6)) {
    s = std::sin(x);
    c = std::cos(x);
    return;
  }
  long j = static_cast<long>(ax * 1.27323954473516268615);  // 4 / pi
  j += j & 1;
  const double y = static_cast<double>(j);
  const double z = ((ax - y * 7.85398125648498535156E-1) - y * 3.77489470793079817668E-8) -
                   y * 2.69515142907905952645E-15;
  const double zz = z * z;
  const double ps = z + z * zz * Poly5(zz, kSin);
  const double pc = 1.0 - 0.5 * zz + zz * zz * Poly5(zz, kCos);
  const long q = j & 7;  // ax = q pi / 4 + z, q in {0, 2, 4, 6}
  const bool odd = (q & 2) != 0;
  double sv = odd ? pc : ps;
  double cv = odd ? ps : pc;
  if ((q & 4) != 0) sv = -sv;
  if (((q + 2) & 4) != 0) cv = -cv;
  s = x < 0.0 ? -sv : sv;
  c = cv;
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
    Step s;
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
    steps_.push_back(s);
  }
}

namespace {

/// SinCos on W lanes of layout Isa: the same operations as the scalar SinCos above, lane by lane
/// (the truncation to an integer is a 32-bit conversion, exact for |x| < 1e6 as the scalar long
/// cast). A lane outside that range sends the whole call through the scalar function.
template <class Isa, int W>
AMBIDEX_LANE_INLINE void SinCosVector(lanes::D<Isa, W> x, lanes::D<Isa, W>& s,
                                      lanes::D<Isa, W>& c) {
  using D = lanes::D<Isa, W>;
  using I = lanes::I<Isa, W>;
  using M = lanes::M<Isa, W>;
  using lanes::Convert;
  using lanes::Select;
  const D ax = lanes::Abs(x);
  if (lanes::Any(~(ax < lanes::Splat<D>(1e6)))) {
    double xs[W], ss[W], cs[W];
    lanes::Store(xs, x);
    for (int w = 0; w < W; ++w)
      SinCos(xs[w], ss[w], cs[w]);
    s = lanes::Load<D>(ss);
    c = lanes::Load<D>(cs);
    return;
  }
  I j = Convert<I>(ax * 1.27323954473516268615);
  j += j & 1;
  const D y = Convert<D>(j);
  const D z = ((ax - y * 7.85398125648498535156E-1) - y * 3.77489470793079817668E-8) -
              y * 2.69515142907905952645E-15;
  const D zz = z * z;
  D ps = lanes::Splat<D>(kSin[0]);
  D pc = lanes::Splat<D>(kCos[0]);
  for (int k = 1; k < 6; ++k) {
    ps = ps * zz + kSin[k];
    pc = pc * zz + kCos[k];
  }
  ps = z + z * zz * ps;
  pc = 1.0 - 0.5 * zz + zz * zz * pc;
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

template <class Isa, int W>
AMBIDEX_LANE_INLINE void SinCosLanes(lanes::D<Isa, W> x, lanes::D<Isa, W>& s, lanes::D<Isa, W>& c) {
  if constexpr (W == 1) {
    SinCos(x, s, c);
  } else {
    SinCosVector<Isa, W>(x, s, c);
  }
}

}  // namespace

template <class Isa, int W>
AMBIDEX_LANE_INLINE void SphereKinematics::ComputeBody(const double* q, double* out) const {
  using V = lanes::D<Isa, W>;
  using lanes::Load;
  using lanes::Store;
  // Frame 0: identity.
  for (std::size_t v = 0; v < kFrameValues; ++v)
    Store(out + v * W, lanes::Splat<V>((v == 0 || v == 4 || v == 8) ? 1.0 : 0.0));
  for (const Step& s : steps_) {
    const double* P = out + s.parent * kFrameValues * W;
    double* C = out + s.frame * kFrameValues * W;
    V p[12];
    for (std::size_t v = 0; v < kFrameValues; ++v)
      p[v] = Load<V>(P + v * W);
    V a[9];
    // a = P.R * R0, p = P.t + P.R * t0.
    for (int r = 0; r < 3; ++r) {
      for (int c = 0; c < 3; ++c) {
        a[r * 3 + c] = p[r * 3 + 0] * s.r0[0 * 3 + c] + p[r * 3 + 1] * s.r0[1 * 3 + c] +
                       p[r * 3 + 2] * s.r0[2 * 3 + c];
      }
    }
    V t[3];
    for (int r = 0; r < 3; ++r) {
      t[r] = p[9 + r] + p[r * 3 + 0] * s.t0[0] + p[r * 3 + 1] * s.t0[1] + p[r * 3 + 2] * s.t0[2];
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
        SinCosLanes<Isa, W>(s.sign * qv, sn, cs);
        for (int r = 0; r < 3; ++r) {
          const V ai = a[r * 3 + i], aj = a[r * 3 + j];
          R[r * 3 + i] = cs * ai + sn * aj;
          R[r * 3 + j] = cs * aj - sn * ai;
          R[r * 3 + k] = a[r * 3 + k];
        }
        break;
      }
      case Kind::kRotGeneral: {
        const double x = s.axis[0], y = s.axis[1], z = s.axis[2];
        V c, sn;
        SinCosLanes<Isa, W>(qv, sn, c);
        const V tt = 1.0 - c;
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

template <int W>
AMBIDEX_LANES_AVX2 void SphereKinematics::ComputeAvx2(const double* q, double* out) const {
  ComputeBody<lanes::AvxIsa, W>(q, out);
}

template <int W>
AMBIDEX_LANES_BASE void SphereKinematics::ComputeBase(const double* q, double* out) const {
  ComputeBody<lanes::BaseIsa, W>(q, out);
}

template void SphereKinematics::ComputeAvx2<1>(const double*, double*) const;
template void SphereKinematics::ComputeAvx2<kMaxLanes>(const double*, double*) const;
template void SphereKinematics::ComputeBase<1>(const double*, double*) const;
template void SphereKinematics::ComputeBase<kMaxLanes>(const double*, double*) const;

}  // namespace ambidex::sphere_collision
