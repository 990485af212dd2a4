#include "framework/robotics/sphere_collision/sphere_state_validator.hpp"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <initializer_list>
#include <limits>
#include <type_traits>

#include <fmt/format.h>

#include "framework/common/error.hpp"
#include "framework/robotics/sphere_collision/sphere_lanes.hpp"

namespace ambidex::sphere_collision {
namespace {

// FreeRadius shrinks its answer by this factor, so rounding in the interpolated states of an
// edge cannot turn a proven-free state into a touching one.
constexpr double kRadiusShrink = 1.0 - 1e-9;

template <class T>
inline T Sq(T v) {
  return v * v;
}

std::vector<int> LinksOf(const SphereRobotModel& robot) {
  std::vector<int> links;
  for (const LinkSpheres& l : robot.links())
    links.push_back(l.link);
  return links;
}

}  // namespace

Eigen::VectorXd SphereStateValidator::CheckedBase(const model::KinematicTree* tree,
                                                  const SphereRobotModel* robot,
                                                  const SphereWorld* world,
                                                  const std::vector<int>& dofs,
                                                  Eigen::VectorXd base) {
  if (tree == nullptr || robot == nullptr || world == nullptr)
    throw InputError("sphere validator: null tree, robot or world");
  for (int d : dofs) {
    if (d < 0 || d >= tree->num_dofs()) {
      throw InputError(fmt::format("sphere validator: dof index {} out of range (0..{})", d,
                                   tree->num_dofs() - 1));
    }
  }
  if (base.size() == 0) base = tree->NeutralConfiguration();
  if (base.size() != tree->num_dofs()) {
    throw InputError(fmt::format("sphere validator: base configuration has {} values, the tree {}",
                                 base.size(), tree->num_dofs()));
  }
  return base;
}

SphereStateValidator::SphereStateValidator(std::shared_ptr<const model::KinematicTree> tree,
                                           std::shared_ptr<const SphereRobotModel> robot,
                                           std::shared_ptr<const SphereWorld> world,
                                           std::vector<int> dofs, Eigen::VectorXd base,
                                           SphereStateValidatorParams params)
    : tree_(std::move(tree)),
      robot_(std::move(robot)),
      world_(std::move(world)),
      dofs_(std::move(dofs)),
      params_(params),
      q_full_(CheckedBase(tree_.get(), robot_.get(), world_.get(), dofs_, std::move(base))),
      kin_(*tree_, LinksOf(*robot_), dofs_, q_full_, params.simd),
      avx2_(kin_.avx2()),
      float_(params.precision == SpherePrecision::kFloat) {
  const std::vector<LinkSpheres>& links = robot_->links();
  for (const LinkSpheres& l : links)
    frame_of_group_.push_back(static_cast<std::size_t>(kin_.frame_of_link(l.link)));
  qlanes_.assign(dofs_.size() * kFloatLanes, 0.0);
  FillArrays<double>(0.0);
  FillArrays<float>(kFloatMargin);
  clear_pad_ = float_ ? 2.0 * kFloatMargin : 0.0;
  for (double r : robot_->radii())
    rc_.push_back(r + clear_pad_);
  stamp_.assign(links.size(), 0);
  bound_centers_.resize(links.size(), Eigen::Vector3d::Zero());
  rates_.assign(links.size(), 0.0);
  ComputeReach();
  IndexWorld();
}

// Why kFloatMargin = 5e-5 m covers the float error (u = 2^-24 = 6e-8, Panda-sized chain: 9 frames
// to the fingers, sum of joint offsets and |t| below 1.2 m, obstacles within 2 m of the origin):
//  - joint angles rounded to float: <= u |q| < 2e-7 rad each; sin/cos (Cephes sinf, |q| < 8192):
//    < 1e-7 absolute;
//  - each frame step (a = P.R R0, then the joint rotation) adds < 10 u to the rotation's error
//    norm; the errors add (multiplying by rotations keeps their norm): < 90 u = 5.4e-6 after 9
//    frames, the angle errors included;
//  - translations: sum_k err(R_k) |t0_k| + u (|t| + 3 |t0_k|) per step < 6.5e-6 + 1e-6 m; the
//    sphere centre transform adds err(R) |local| + 4 u |t| < 1e-6 m: centre error < 1e-5 m;
//  - the tests (squared distances of coordinates below 2 m, obstacle parameters rounded to
//    float, a box rotation that is orthonormal within 2 u): < 3e-6 m on the distance.
// So a float distance is within 1.5e-5 m of the double one, a third of the margin; the measured
// centre error is about 1e-6 m (mbm_simd_test FloatCentresStayWithinTheMargin). A self pair has
// two padded spheres for its two centre errors.
template <class T>
void SphereStateValidator::FillArrays(double pad) {
  // Float: every radius padded by kFloatMargin (rounded up to a float >= r + pad); the link
  // bounding radius too, so it still contains the padded spheres.
  auto padded = [&](double r) {
    T v = static_cast<T>(r + pad);
    if (pad > 0.0 && static_cast<double>(v) < r + pad) v = std::nextafter(v, T(1e30));
    return v;
  };
  Arrays<T>& S = arrays<T>();
  const std::vector<LinkSpheres>& links = robot_->links();
  const std::size_t ns = robot_->num_spheres();
  constexpr std::size_t kB = static_cast<std::size_t>(kBatchLanes<T>);
  S.frames.assign(kin_.num_frames() * kFrameValues * kB, T(0));
  S.q.assign(dofs_.size() * kB, T(0));
  for (std::size_t i = 0; i < ns; ++i) {
    const Eigen::Vector3d& c = robot_->local_centers()[i];
    S.lx.push_back(static_cast<T>(c.x()));
    S.ly.push_back(static_cast<T>(c.y()));
    S.lz.push_back(static_cast<T>(c.z()));
    S.r.push_back(padded(robot_->radii()[i]));
  }
  for (const LinkSpheres& l : links) {
    S.blx.push_back(static_cast<T>(l.bound_center.x()));
    S.bly.push_back(static_cast<T>(l.bound_center.y()));
    S.blz.push_back(static_cast<T>(l.bound_center.z()));
    // Float: the rounded bounding centre moves by at most 1e-7 m; pad it as much again.
    S.brad.push_back(padded(l.bound_radius + (pad > 0.0 ? pad : 0.0)));
  }
  S.wx.assign(ns * kB, T(0));
  S.wy.assign(ns * kB, T(0));
  S.wz.assign(ns * kB, T(0));
  S.bx.assign(links.size() * kB, T(0));
  S.by.assign(links.size() * kB, T(0));
  S.bz.assign(links.size() * kB, T(0));
}

void SphereStateValidator::ComputeReach() {
  const std::vector<LinkSpheres>& links = robot_->links();
  reach_.assign(links.size() * dofs_.size(), 0.0);
  std::vector<int> planning_index(static_cast<std::size_t>(tree_->num_dofs()), -1);
  for (std::size_t i = 0; i < dofs_.size(); ++i)
    planning_index[static_cast<std::size_t>(dofs_[i])] = static_cast<int>(i);
  const Eigen::VectorXd& lo = tree_->lower_limits();
  const Eigen::VectorXd& hi = tree_->upper_limits();
  for (std::size_t g = 0; g < links.size(); ++g) {
    // dist bounds the distance of every sphere centre of the link from the frame of the link
    // reached so far while walking to the root (triangle inequality over the joint offsets).
    double dist = 0.0;
    for (std::size_t i = links[g].begin; i < links[g].end; ++i) {
      dist = std::max(dist, robot_->local_centers()[i].norm());
    }
    for (int li = links[g].link; tree_->link(li).parent_joint >= 0;) {
      const model::Joint& j = tree_->joint(tree_->link(li).parent_joint);
      // The joint frame is the child link frame: a revolute joint turns about an axis through
      // its origin, so a point at distance <= dist moves at most dist per radian.
      if (j.movable()) {
        const int p = planning_index[static_cast<std::size_t>(j.dof)];
        const bool prismatic = j.type == model::JointType::kPrismatic;
        if (p >= 0) reach_[g * dofs_.size() + static_cast<std::size_t>(p)] = prismatic ? 1.0 : dist;
        if (prismatic) {
          const double travel = p >= 0 ? std::max(std::abs(lo[j.dof]), std::abs(hi[j.dof]))
                                       : std::abs(q_full_[j.dof]);
          if (!std::isfinite(travel)) clearance_ok_ = false;
          dist += travel;
        }
      }
      dist += j.origin.translation().norm();
      li = j.parent_link;
    }
  }
}

template <class T, class Isa, int W>
AMBIDEX_LANE_INLINE void SphereStateValidator::Transform(std::size_t g) {
  if (stamp_[g] == epoch_) return;
  stamp_[g] = epoch_;
  using V = lanes::Vec<Isa, T, W>;
  Arrays<T>& S = arrays<T>();
  const LinkSpheres& l = robot_->links()[g];
  const T* F = S.frames.data() + frame_of_group_[g] * kFrameValues * W;
  V f[kFrameValues];
  for (std::size_t v = 0; v < kFrameValues; ++v)
    f[v] = lanes::Load<V>(F + v * W);
  for (std::size_t i = l.begin; i < l.end; ++i) {
    const T x = S.lx[i], y = S.ly[i], z = S.lz[i];
    lanes::Store(S.wx.data() + i * W, f[0] * x + f[1] * y + f[2] * z + f[9]);
    lanes::Store(S.wy.data() + i * W, f[3] * x + f[4] * y + f[5] * z + f[10]);
    lanes::Store(S.wz.data() + i * W, f[6] * x + f[7] * y + f[8] * z + f[11]);
  }
}

namespace {

// The closed-form squared distances of the tests (sphere_tests.hpp), written on scalars so the
// lane loops and the clearance code compute the same values. Sphere and capsule distances are
// to the centre / the segment; box and cylinder distances to the solid.
struct CylinderDist {
  double cx, cy, cz, ax, ay, az, rad, hl;
  explicit CylinderDist(const SphereWorld::Cylinder& o)
      : cx(o.center.x()),
        cy(o.center.y()),
        cz(o.center.z()),
        ax(o.axis.x()),
        ay(o.axis.y()),
        az(o.axis.z()),
        rad(o.radius),
        hl(o.half_length) {}
  double operator()(double px, double py, double pz) const {
    const double vx = px - cx, vy = py - cy, vz = pz - cz;
    const double h = vx * ax + vy * ay + vz * az;
    const double rho = std::sqrt(std::max(0.0, vx * vx + vy * vy + vz * vz - h * h));
    const double dh = std::max(0.0, std::abs(h) - hl);
    const double dr = std::max(0.0, rho - rad);
    return dh * dh + dr * dr;
  }
};

// The obstacle parameters of the lane tests, kParams values per obstacle slot in precision T
// (IndexWorldIn): the values the double code of LinkClearance uses, rounded to T.
//  sphere:   cx cy cz radius
//  box:      cx cy cz r[9] (row major, box frame -> world) hx hy hz
//  capsule:  ax ay az ux uy uz inv radius (u = b - a, inv = 1 / |u|^2 or 0)
//  cylinder: cx cy cz ax ay az radius half_length

/// The lane versions of the distances above (and of LinkClearance's), operation for operation.
template <class V, class T>
struct SphereDistLanes {
  const T* p;
  AMBIDEX_LANE_INLINE V operator()(V px, V py, V pz) const {
    const V dx = px - p[0], dy = py - p[1], dz = pz - p[2];
    return dx * dx + dy * dy + dz * dz;
  }
};

template <class V, class T>
struct BoxDistLanes {
  const T* p;
  AMBIDEX_LANE_INLINE V operator()(V px, V py, V pz) const {
    using lanes::Abs;
    using lanes::Max0;
    const T* r = p + 3;
    const V dx = px - p[0], dy = py - p[1], dz = pz - p[2];
    const V u = Max0(Abs(r[0] * dx + r[3] * dy + r[6] * dz) - p[12]);
    const V v = Max0(Abs(r[1] * dx + r[4] * dy + r[7] * dz) - p[13]);
    const V w = Max0(Abs(r[2] * dx + r[5] * dy + r[8] * dz) - p[14]);
    return u * u + v * v + w * w;
  }
};

template <class V, class T>
struct CapsuleDistLanes {
  const T* p;
  AMBIDEX_LANE_INLINE V operator()(V px, V py, V pz) const {
    const T ux = p[3], uy = p[4], uz = p[5];
    const V vx = px - p[0], vy = py - p[1], vz = pz - p[2];
    const V t = lanes::Clamp01((vx * ux + vy * uy + vz * uz) * p[6]);
    const V ex = vx - t * ux, ey = vy - t * uy, ez = vz - t * uz;
    return ex * ex + ey * ey + ez * ez;
  }
};

template <class V, class T>
struct CylinderDistLanes {
  const T* p;
  AMBIDEX_LANE_INLINE V operator()(V px, V py, V pz) const {
    const V vx = px - p[0], vy = py - p[1], vz = pz - p[2];
    const V h = vx * p[3] + vy * p[4] + vz * p[5];
    const V rho = lanes::Sqrt(lanes::Max0(vx * vx + vy * vy + vz * vz - h * h));
    const V dh = lanes::Max0(lanes::Abs(h) - p[7]);
    const V dr = lanes::Max0(rho - p[6]);
    return dh * dh + dr * dr;
  }
};

}  // namespace

template <class T, class Isa, int W>
AMBIDEX_LANE_INLINE bool SphereStateValidator::HitsObstacle(std::size_t g, std::size_t slot) {
  // Broad phase per lane: the link's bounding sphere against the obstacle's bounding sphere,
  // then against the obstacle (the same exact test); only lanes whose bounding sphere touches it
  // test the link's spheres (`near` masks the answer, so a lane answers as it would alone).
  using V = lanes::Vec<Isa, T, W>;
  using Mask = lanes::Msk<Isa, T, W>;
  Arrays<T>& S = arrays<T>();
  const LinkSpheres& l = robot_->links()[g];
  const T br = S.brad[g];
  const V bx = lanes::Load<V>(S.bx.data() + g * W);
  const V by = lanes::Load<V>(S.by.data() + g * W);
  const V bz = lanes::Load<V>(S.bz.data() + g * W);
  const V ex = bx - S.ox[slot], ey = by - S.oy[slot], ez = bz - S.oz[slot];
  const T rb = Sq(br + S.orad[slot]);
  const Mask pre = ex * ex + ey * ey + ez * ez <= rb;
  if (!lanes::Any(pre)) return false;
  // always_inline: a lambda or functor left out of line would be compiled for the baseline.
  auto run = [&](auto&& dist2, T ro) __attribute__((always_inline)) {
    const Mask near = pre & (dist2(bx, by, bz) <= Sq(br + ro));
    if (!lanes::Any(near)) return false;
    Transform<T, Isa, W>(g);
    // One state: branch-free over the spheres. A batch: stop at the first sphere some lane hits
    // (measured faster each way).
    Mask hit{};
    for (std::size_t i = l.begin; i < l.end; ++i) {
      const T rr = Sq(S.r[i] + ro);
      const V d2 = dist2(lanes::Load<V>(S.wx.data() + i * W), lanes::Load<V>(S.wy.data() + i * W),
                         lanes::Load<V>(S.wz.data() + i * W));
      hit |= near & (d2 <= rr);
      if constexpr (W > 1) {
        if (lanes::Any(hit)) return true;
      }
    }
    return lanes::Any(hit);
  };
  const T* p = S.oparam.data() + slot * kParams;
  switch (okind_[slot]) {
    case 0:
      return run(SphereDistLanes<V, T>{p}, p[3]);
    case 1:
      return run(BoxDistLanes<V, T>{p}, T(0));
    case 2:
      return run(CapsuleDistLanes<V, T>{p}, p[7]);
    default:
      return run(CylinderDistLanes<V, T>{p}, T(0));
  }
}

template <class T, class Isa, int W>
AMBIDEX_LANE_INLINE bool SphereStateValidator::LinkHitsWorld(std::size_t g) {
  // The candidates (obstacles whose bounding sphere the link bound touches), one 32-byte vector
  // of obstacles at a time (the arrays are padded with far-away dummies), then the candidates in
  // index order through HitsObstacle. One state: with the arithmetic of HitsObstacle's first
  // test, so no lane loses an obstacle it would test alone. A batch: against one sphere around
  // every lane's link bound (centred at lane 0, its radius and the test widened by 1e-5 relative
  // and absolute, far above float rounding), a filter only: an obstacle it drops fails every
  // lane's first test, so the answers (and the hint) are those of testing every obstacle.
  constexpr int K = lanes::kBatch<T>;
  using VK = lanes::Vec<Isa, T, K>;
  using MK = lanes::Msk<Isa, T, K>;
  Arrays<T>& S = arrays<T>();
  const std::size_t padded = S.ox.size();
  T br = S.brad[g];
  const T bx = S.bx[g * W], by = S.by[g * W], bz = S.bz[g * W];
  T widen = T(1);
  if constexpr (W > 1) {
    using V = lanes::Vec<Isa, T, W>;
    const V ex = lanes::Load<V>(S.bx.data() + g * W) - bx;
    const V ey = lanes::Load<V>(S.by.data() + g * W) - by;
    const V ez = lanes::Load<V>(S.bz.data() + g * W) - bz;
    T d2[W];
    lanes::Store(d2, ex * ex + ey * ey + ez * ez);
    T m = d2[0];
    for (int w = 1; w < W; ++w)
      m = std::max(m, d2[w]);
    br = br + std::sqrt(m) * T(1.00001) + T(1e-5);
    widen = T(1.00001);
  }
  auto* cand = S.candidate.data();
  for (std::size_t j = 0; j < padded; j += K) {
    const VK ox = lanes::Load<VK>(S.ox.data() + j);
    const VK oy = lanes::Load<VK>(S.oy.data() + j);
    const VK oz = lanes::Load<VK>(S.oz.data() + j);
    const VK rs = (br + lanes::Load<VK>(S.orad.data() + j)) * widen;
    const VK rr = rs * rs;
    const VK dx = bx - ox, dy = by - oy, dz = bz - oz;
    const MK c = dx * dx + dy * dy + dz * dz <= rr;
    lanes::Store(cand + j, c);
  }
  const std::size_t no = okind_.size();
  for (std::size_t j = 0; j < no; ++j) {
    if (cand[j] != 0 && HitsObstacle<T, Isa, W>(g, j)) {
      hint_ = {static_cast<int>(g), j};
      return true;
    }
  }
  return false;
}

template <class T>
void SphereStateValidator::IndexWorldIn() {
  Arrays<T>& S = arrays<T>();
  S.ox.clear();
  S.oy.clear();
  S.oz.clear();
  S.orad.clear();
  S.oparam.clear();
  auto add = [&](const Eigen::Vector3d& c, double r, std::initializer_list<double> param) {
    S.ox.push_back(static_cast<T>(c.x()));
    S.oy.push_back(static_cast<T>(c.y()));
    S.oz.push_back(static_cast<T>(c.z()));
    S.orad.push_back(static_cast<T>(r));
    std::size_t k = 0;
    for (double v : param) {
      S.oparam.push_back(static_cast<T>(v));
      ++k;
    }
    for (; k < kParams; ++k)
      S.oparam.push_back(T(0));
  };
  for (const SphereWorld::Sphere& o : world_->spheres())
    add(o.center, o.radius, {o.center.x(), o.center.y(), o.center.z(), o.radius});
  for (const SphereWorld::Box& o : world_->boxes()) {
    const Eigen::Matrix3d& R = o.rotation;
    add(o.center, o.bounding_radius,
        {o.center.x(), o.center.y(), o.center.z(), R(0, 0), R(0, 1), R(0, 2), R(1, 0), R(1, 1),
         R(1, 2), R(2, 0), R(2, 1), R(2, 2), o.half.x(), o.half.y(), o.half.z()});
  }
  for (const SphereWorld::Capsule& o : world_->capsules()) {
    const double ax = o.a.x(), ay = o.a.y(), az = o.a.z();
    const double ux = o.b.x() - ax, uy = o.b.y() - ay, uz = o.b.z() - az;
    const double len2 = ux * ux + uy * uy + uz * uz;
    const double inv = len2 > 0.0 ? 1.0 / len2 : 0.0;
    add(o.center, o.bounding_radius, {ax, ay, az, ux, uy, uz, inv, o.radius});
  }
  for (const SphereWorld::Cylinder& o : world_->cylinders()) {
    add(o.center, o.bounding_radius,
        {o.center.x(), o.center.y(), o.center.z(), o.axis.x(), o.axis.y(), o.axis.z(), o.radius,
         o.half_length});
  }
  // Padding for LinkHitsWorld's one-vector pass: far away (finite when squared in float),
  // never a candidate.
  while (S.ox.size() % 8 != 0) {
    S.ox.push_back(T(1e18));
    S.oy.push_back(T(1e18));
    S.oz.push_back(T(1e18));
    S.orad.push_back(T(0));
  }
  S.candidate.assign(S.ox.size(), 0);
}

void SphereStateValidator::IndexWorld() {
  okind_.clear();
  oindex_.clear();
  auto add = [&](int kind, std::size_t n) {
    for (std::size_t i = 0; i < n; ++i) {
      okind_.push_back(kind);
      oindex_.push_back(i);
    }
  };
  add(0, world_->spheres().size());
  add(1, world_->boxes().size());
  add(2, world_->capsules().size());
  add(3, world_->cylinders().size());
  IndexWorldIn<double>();
  IndexWorldIn<float>();
}

template <class T, class Isa, int W>
AMBIDEX_LANE_INLINE bool SphereStateValidator::SelfHits() {
  using V = lanes::Vec<Isa, T, W>;
  using Mask = lanes::Msk<Isa, T, W>;
  Arrays<T>& S = arrays<T>();
  const std::vector<LinkSpheres>& links = robot_->links();
  for (const auto& [ga, gb] : robot_->self_pairs()) {
    const std::size_t a = static_cast<std::size_t>(ga), b = static_cast<std::size_t>(gb);
    const T rs = Sq(S.brad[a] + S.brad[b]);
    const V bx = lanes::Load<V>(S.bx.data() + b * W);
    const V by = lanes::Load<V>(S.by.data() + b * W);
    const V bz = lanes::Load<V>(S.bz.data() + b * W);
    const V dx = lanes::Load<V>(S.bx.data() + a * W) - bx;
    const V dy = lanes::Load<V>(S.by.data() + a * W) - by;
    const V dz = lanes::Load<V>(S.bz.data() + a * W) - bz;
    const Mask near = dx * dx + dy * dy + dz * dz <= rs;
    if (!lanes::Any(near)) continue;
    Transform<T, Isa, W>(a);
    Transform<T, Isa, W>(b);
    // Each sphere of a against b's bounding sphere first; only spheres near it meet b's spheres.
    const T brb = S.brad[b];
    for (std::size_t i = links[a].begin; i < links[a].end; ++i) {
      const V xi = lanes::Load<V>(S.wx.data() + i * W);
      const V yi = lanes::Load<V>(S.wy.data() + i * W);
      const V zi = lanes::Load<V>(S.wz.data() + i * W);
      const V ux = xi - bx, uy = yi - by, uz = zi - bz;
      const Mask near_i = near & (ux * ux + uy * uy + uz * uz <= Sq(S.r[i] + brb));
      if (!lanes::Any(near_i)) continue;
      Mask hit{};
      for (std::size_t j = links[b].begin; j < links[b].end; ++j) {
        const V vx = xi - lanes::Load<V>(S.wx.data() + j * W);
        const V vy = yi - lanes::Load<V>(S.wy.data() + j * W);
        const V vz = zi - lanes::Load<V>(S.wz.data() + j * W);
        hit |= near_i & (vx * vx + vy * vy + vz * vz <= Sq(S.r[i] + S.r[j]));
        if constexpr (W > 1) {
          if (lanes::Any(hit)) return true;
        }
      }
      if (lanes::Any(hit)) return true;
    }
  }
  return false;
}

template <class T, class Isa, int W>
AMBIDEX_LANE_INLINE void SphereStateValidator::Prepare(const T* q) {
  Arrays<T>& S = arrays<T>();
  kin_.Compute<W>(q, S.frames.data());
  ++epoch_;
  last_lanes_ = W;
  last_float_ = sizeof(T) == 4;
  using V = lanes::Vec<Isa, T, W>;
  const std::size_t ng = robot_->links().size();
  for (std::size_t g = 0; g < ng; ++g) {
    const T* F = S.frames.data() + frame_of_group_[g] * kFrameValues * W;
    V f[kFrameValues];
    for (std::size_t v = 0; v < kFrameValues; ++v)
      f[v] = lanes::Load<V>(F + v * W);
    const T x = S.blx[g], y = S.bly[g], z = S.blz[g];
    lanes::Store(S.bx.data() + g * W, f[0] * x + f[1] * y + f[2] * z + f[9]);
    lanes::Store(S.by.data() + g * W, f[3] * x + f[4] * y + f[5] * z + f[10]);
    lanes::Store(S.bz.data() + g * W, f[6] * x + f[7] * y + f[8] * z + f[11]);
  }
}

template <class T, int W>
AMBIDEX_LANES_AVX2 bool SphereStateValidator::AnyInvalidAvx2(const double* q) {
  return AnyInvalidBody<T, lanes::AvxIsa, W>(q);
}

template <class T, int W>
AMBIDEX_LANES_BASE bool SphereStateValidator::AnyInvalidBase(const double* q) {
  return AnyInvalidBody<T, lanes::BaseIsa, W>(q);
}

template <class T, int W>
bool SphereStateValidator::AnyInvalid(const double* q) {
  return avx2_ ? AnyInvalidAvx2<T, W>(q) : AnyInvalidBase<T, W>(q);
}

template <class T, class Isa, int W>
AMBIDEX_LANE_INLINE bool SphereStateValidator::AnyInvalidBody(const double* q) {
  const std::size_t nd = dofs_.size();
  // Joint limits on the double states (a float state rounded into the limits must not pass).
  if (params_.check_limits) {
    const Eigen::VectorXd& lo = tree_->lower_limits();
    const Eigen::VectorXd& hi = tree_->upper_limits();
    for (std::size_t i = 0; i < nd; ++i) {
      const double l = lo[dofs_[i]], h = hi[dofs_[i]];
      bool out = false;
      for (int w = 0; w < W; ++w)
        out |= !(q[i * W + w] >= l && q[i * W + w] <= h);
      if (out) return true;
    }
  }
  if constexpr (std::is_same_v<T, double>) {
    Prepare<T, Isa, W>(q);
  } else {
    T* qt = arrays<T>().q.data();
    for (std::size_t v = 0; v < nd * W; ++v)
      qt[v] = static_cast<T>(q[v]);
    Prepare<T, Isa, W>(qt);
  }
  const std::size_t ng = robot_->links().size();
  // The last rejecting pair first: the order of the tests does not change the answer.
  if (hint_.group >= 0 &&
      HitsObstacle<T, Isa, W>(static_cast<std::size_t>(hint_.group), hint_.slot)) {
    return true;
  }
  // Distal links first: on reaching problems the hand meets the clutter first.
  for (std::size_t g = ng; g-- > 0;) {
    if (LinkHitsWorld<T, Isa, W>(g)) return true;
  }
  return params_.self_collision && SelfHits<T, Isa, W>();
}

bool SphereStateValidator::IsValid(std::span<const double> q) {
  ++state_checks_;
  return !(float_ ? AnyInvalid<float, 1>(q.data()) : AnyInvalid<double, 1>(q.data()));
}

bool SphereStateValidator::SegmentValid(std::span<const double> q_a, std::span<const double> q_b,
                                        std::size_t n, std::size_t& checked) {
  return float_ ? SegmentValidIn<float>(q_a, q_b, n, checked)
                : SegmentValidIn<double>(q_a, q_b, n, checked);
}

template <class T>
bool SphereStateValidator::SegmentValidIn(std::span<const double> q_a, std::span<const double> q_b,
                                          std::size_t n, std::size_t& checked) {
  // q_b alone first (the state an extension most often fails at), then the others in bisection
  // order, kBatchLanes<T> at a time; a partial last batch repeats its last state in the free
  // lanes. The states are interpolated in double (then rounded to T by the check).
  constexpr int kB = kBatchLanes<T>;
  ++state_checks_;
  ++checked;
  if (AnyInvalid<T, 1>(q_b.data())) return false;
  if (n <= 1) return true;
  const std::size_t nd = dofs_.size();
  const double inv_n = 1.0 / static_cast<double>(n);
  std::size_t ks[kB];
  std::size_t used = 0;
  auto flush = [&]() {
    for (int w = 0; w < kB; ++w) {
      const std::size_t k = ks[std::min(static_cast<std::size_t>(w), used - 1)];
      const double t = static_cast<double>(k) * inv_n;
      for (std::size_t i = 0; i < nd; ++i)
        qlanes_[i * kB + static_cast<std::size_t>(w)] = q_a[i] + t * (q_b[i] - q_a[i]);
    }
    state_checks_ += used;
    checked += used;
    used = 0;
    return !AnyInvalid<T, kB>(qlanes_.data());
  };
  const bool ok = collision::ForEachCoarseToFine(n, [&](std::size_t k) {
    if (k == n) return true;  // checked above
    ks[used++] = k;
    return used < kB || flush();
  });
  if (!ok) return false;
  return used == 0 || flush();
}

double SphereStateValidator::FreeRadius(std::span<const double> q, std::span<const double> d,
                                        double cap) {
  if (!clearance_ok_) return IsValid(q) ? 0.0 : -1.0;
  if (!float_) return EvaluateClearance(q, d, std::max(0.0, cap));
  // Float: validity from the float check (so FreeRadius >= 0 exactly when IsValid); the radius
  // from the double clearances with radii padded by 2 kFloatMargin, so every state it proves free
  // is free for the float check too (0 when the padded spheres touch).
  if (AnyInvalid<float, 1>(q.data())) {
    ++state_checks_;
    return -1.0;
  }
  return std::max(0.0, EvaluateClearance(q, d, std::max(0.0, cap)));
}

double SphereStateValidator::LinkClearance(std::size_t g, double cap) const {
  constexpr bool kClearance = true;
  // Returns a negative value on an overlap; otherwise (clearance mode) the smallest distance of
  // the link's spheres to an obstacle when it is below cap, else cap. Obstacles whose distance
  // to the link's bounding sphere exceeds the current best cannot matter and are skipped.
  const LinkSpheres& l = robot_->links()[g];
  const std::size_t b = l.begin, e = l.end;
  const double* x = d_.wx.data();
  const double* y = d_.wy.data();
  const double* z = d_.wz.data();
  const double* r = rc_.data();
  const Eigen::Vector3d& bc = bound_centers_[g];
  const double br = l.bound_radius + clear_pad_;
  double best = cap;
  // Broad phase: true when the bounding sphere is within `best` of an obstacle whose squared
  // distance from the bounding centre is d2 (minus the obstacle's own radius `ro`).
  auto near = [&](double d2, double ro) {
    if constexpr (kClearance) {
      return std::sqrt(d2) - ro - br <= best;
    } else {
      return d2 <= Sq(br + ro);
    }
  };
  for (const SphereWorld::Sphere& o : world_->spheres()) {
    if (!near((bc - o.center).squaredNorm(), o.radius)) continue;
    const double ox = o.center.x(), oy = o.center.y(), oz = o.center.z(), ro = o.radius;
    bool hit = false;
    double m = best;
    for (std::size_t i = b; i < e; ++i) {
      const double d2 = Sq(x[i] - ox) + Sq(y[i] - oy) + Sq(z[i] - oz);
      hit |= d2 <= Sq(r[i] + ro);
      if constexpr (kClearance) m = std::min(m, std::sqrt(d2) - r[i] - ro);
    }
    if (hit) return -1.0;
    best = m;
  }
  for (const SphereWorld::Box& o : world_->boxes()) {
    const Eigen::Matrix3d& R = o.rotation;
    const double cx = o.center.x(), cy = o.center.y(), cz = o.center.z();
    const double hx = o.half.x(), hy = o.half.y(), hz = o.half.z();
    auto box_d2 = [&](double px, double py, double pz) {
      const double dx = px - cx, dy = py - cy, dz = pz - cz;
      const double u = std::max(0.0, std::abs(R(0, 0) * dx + R(1, 0) * dy + R(2, 0) * dz) - hx);
      const double v = std::max(0.0, std::abs(R(0, 1) * dx + R(1, 1) * dy + R(2, 1) * dz) - hy);
      const double w = std::max(0.0, std::abs(R(0, 2) * dx + R(1, 2) * dy + R(2, 2) * dz) - hz);
      return u * u + v * v + w * w;
    };
    if (!near(box_d2(bc.x(), bc.y(), bc.z()), 0.0)) continue;
    bool hit = false;
    double m = best;
    for (std::size_t i = b; i < e; ++i) {
      const double d2 = box_d2(x[i], y[i], z[i]);
      hit |= d2 <= r[i] * r[i];
      if constexpr (kClearance) m = std::min(m, std::sqrt(d2) - r[i]);
    }
    if (hit) return -1.0;
    best = m;
  }
  for (const SphereWorld::Capsule& o : world_->capsules()) {
    const double ax = o.a.x(), ay = o.a.y(), az = o.a.z();
    const double ux = o.b.x() - ax, uy = o.b.y() - ay, uz = o.b.z() - az;
    const double len2 = ux * ux + uy * uy + uz * uz;
    const double inv = len2 > 0.0 ? 1.0 / len2 : 0.0;
    const double ro = o.radius;
    auto seg_d2 = [&](double px, double py, double pz) {
      const double vx = px - ax, vy = py - ay, vz = pz - az;
      const double t = std::clamp((vx * ux + vy * uy + vz * uz) * inv, 0.0, 1.0);
      return Sq(vx - t * ux) + Sq(vy - t * uy) + Sq(vz - t * uz);
    };
    if (!near(seg_d2(bc.x(), bc.y(), bc.z()), ro)) continue;
    bool hit = false;
    double m = best;
    for (std::size_t i = b; i < e; ++i) {
      const double d2 = seg_d2(x[i], y[i], z[i]);
      hit |= d2 <= Sq(r[i] + ro);
      if constexpr (kClearance) m = std::min(m, std::sqrt(d2) - r[i] - ro);
    }
    if (hit) return -1.0;
    best = m;
  }
  for (const SphereWorld::Cylinder& o : world_->cylinders()) {
    const CylinderDist cyl_d2{o};
    if (!near(cyl_d2(bc.x(), bc.y(), bc.z()), 0.0)) continue;
    bool hit = false;
    double m = best;
    for (std::size_t i = b; i < e; ++i) {
      const double d2 = cyl_d2(x[i], y[i], z[i]);
      hit |= d2 <= r[i] * r[i];
      if constexpr (kClearance) m = std::min(m, std::sqrt(d2) - r[i]);
    }
    if (hit) return -1.0;
    best = m;
  }
  return best;
}

double SphereStateValidator::EvaluateClearance(std::span<const double> q, std::span<const double> d,
                                               double cap) {
  constexpr bool kClearance = true;
  ++state_checks_;
  const Eigen::VectorXd& lo = tree_->lower_limits();
  const Eigen::VectorXd& hi = tree_->upper_limits();
  for (std::size_t i = 0; i < dofs_.size(); ++i) {
    const int k = dofs_[i];
    if (params_.check_limits && !(q[i] >= lo[k] && q[i] <= hi[k])) return -1.0;
  }
  // The same kinematics and sphere transform as IsValid (lane count 1), so both see the same
  // world centres and agree on validity.
  Prepare<double, lanes::BaseIsa, 1>(q.data());
  for (std::size_t g = 0; g < robot_->links().size(); ++g) {
    Transform<double, lanes::BaseIsa, 1>(g);
    bound_centers_[g] = {d_.bx[g], d_.by[g], d_.bz[g]};
  }

  const std::vector<LinkSpheres>& links = robot_->links();
  const std::size_t nd = dofs_.size();
  // tau: the free radius proven so far (clearance mode); each link lowers it to its clearance
  // divided by its motion rate, and the shrinking tau tightens the broad phase of the next links.
  double tau = cap;
  for (std::size_t g = 0; g < links.size(); ++g) {
    double rate = 0.0;
    if constexpr (kClearance) {
      for (std::size_t j = 0; j < nd; ++j)
        rate += reach_[g * nd + j] * std::abs(d[j]);
      rates_[g] = rate;
    }
    const double c = LinkClearance(g, kClearance ? tau * rate : 0.0);
    if (c < 0.0) return -1.0;
    if constexpr (kClearance) {
      if (rate > 0.0) tau = std::min(tau, c / rate);
    }
  }
  if (params_.self_collision) {
    const double* x = d_.wx.data();
    const double* y = d_.wy.data();
    const double* z = d_.wz.data();
    const double* r = rc_.data();
    for (const auto& [ga, gb] : robot_->self_pairs()) {
      const LinkSpheres& a = links[static_cast<std::size_t>(ga)];
      const LinkSpheres& b = links[static_cast<std::size_t>(gb)];
      const double d2 = (bound_centers_[ga] - bound_centers_[gb]).squaredNorm();
      const double rs = a.bound_radius + b.bound_radius + 2.0 * clear_pad_;
      double rate = 0.0, best = 0.0;
      if constexpr (kClearance) {
        rate = rates_[static_cast<std::size_t>(ga)] + rates_[static_cast<std::size_t>(gb)];
        best = tau * rate;
        if (std::sqrt(d2) - rs > best) continue;
      } else {
        if (d2 > rs * rs) continue;
      }
      bool hit = false;
      double m = best;
      for (std::size_t i = a.begin; i < a.end; ++i) {
        const double xi = x[i], yi = y[i], zi = z[i], ri = r[i];
        for (std::size_t j = b.begin; j < b.end; ++j) {
          const double e2 = Sq(xi - x[j]) + Sq(yi - y[j]) + Sq(zi - z[j]);
          hit |= e2 <= Sq(ri + r[j]);
          if constexpr (kClearance) m = std::min(m, std::sqrt(e2) - ri - r[j]);
        }
      }
      if (hit) return -1.0;
      if constexpr (kClearance) {
        if (rate > 0.0) tau = std::min(tau, m / rate);
      }
    }
  }
  if constexpr (kClearance) {
    return std::max(0.0, tau * kRadiusShrink);
  } else {
    return 0.0;
  }
}

template <class T>
void SphereStateValidator::WorldCentersIn(std::vector<Eigen::Vector3d>& out) const {
  // Lane 0 of the last evaluation, every sphere (the check itself moves only the spheres of
  // links near an obstacle), with Transform's arithmetic.
  const Arrays<T>& S = arrays<T>();
  const std::size_t W = static_cast<std::size_t>(last_lanes_);
  for (std::size_t g = 0; g < robot_->links().size(); ++g) {
    const LinkSpheres& l = robot_->links()[g];
    const T* F = S.frames.data() + frame_of_group_[g] * kFrameValues * W;
    for (std::size_t i = l.begin; i < l.end; ++i) {
      const T x = S.lx[i], y = S.ly[i], z = S.lz[i];
      out[i] = {static_cast<double>(F[0 * W] * x + F[1 * W] * y + F[2 * W] * z + F[9 * W]),
                static_cast<double>(F[3 * W] * x + F[4 * W] * y + F[5 * W] * z + F[10 * W]),
                static_cast<double>(F[6 * W] * x + F[7 * W] * y + F[8 * W] * z + F[11 * W])};
    }
  }
}

std::vector<Eigen::Vector3d> SphereStateValidator::world_centers() const {
  std::vector<Eigen::Vector3d> out(robot_->num_spheres());
  if (last_float_) {
    WorldCentersIn<float>(out);
  } else {
    WorldCentersIn<double>(out);
  }
  return out;
}

void SphereStateValidator::SetWorld(std::shared_ptr<const SphereWorld> world) {
  if (!world) throw InputError("sphere validator: null world");
  world_ = std::move(world);
  hint_ = {};
  IndexWorld();
}

std::unique_ptr<collision::StateValidator> SphereStateValidator::Clone() const {
  return std::make_unique<SphereStateValidator>(tree_, robot_, world_, dofs_, q_full_, params_);
}

SphereClearanceValidator::SphereClearanceValidator(std::unique_ptr<SphereStateValidator> states)
    : owned_(std::move(states)), states_(owned_.get()) {
  if (states_ == nullptr) throw InputError("sphere clearance validator: null validator");
}

std::unique_ptr<collision::StateValidator> SphereClearanceValidator::Clone() const {
  auto copy = states_->Clone();
  return std::make_unique<SphereClearanceValidator>(
      std::unique_ptr<SphereStateValidator>(static_cast<SphereStateValidator*>(copy.release())));
}

std::unique_ptr<collision::DiscreteMotionValidator> MakeEdgeValidator(
    collision::StateValidator& states, double spacing) {
  collision::DiscreteMotionValidatorParams p{spacing, collision::StepMetric::kL2};
  return std::make_unique<collision::DiscreteMotionValidator>(states, p);
}

}  // namespace ambidex::sphere_collision
