#include "framework/sphere_collision/sphere_state_validator.hpp"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <limits>

#include <fmt/format.h>

#include "framework/common/error.hpp"
#include "framework/sphere_collision/sphere_lanes.hpp"

namespace ambidex::sphere_collision {
namespace {

// FreeRadius shrinks its answer by this factor, so rounding in the interpolated states of an
// edge cannot turn a proven-free state into a touching one.
constexpr double kRadiusShrink = 1.0 - 1e-9;

inline double Sq(double v) {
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
      avx2_(kin_.avx2()) {
  const std::vector<LinkSpheres>& links = robot_->links();
  for (const LinkSpheres& l : links)
    frame_of_group_.push_back(static_cast<std::size_t>(kin_.frame_of_link(l.link)));
  frames_.assign(kin_.num_frames() * kFrameValues * kMaxLanes, 0.0);
  qlanes_.assign(dofs_.size() * kMaxLanes, 0.0);
  const std::size_t ns = robot_->num_spheres();
  lx_.resize(ns);
  ly_.resize(ns);
  lz_.resize(ns);
  r_ = robot_->radii();
  for (std::size_t i = 0; i < ns; ++i) {
    const Eigen::Vector3d& c = robot_->local_centers()[i];
    lx_[i] = c.x();
    ly_[i] = c.y();
    lz_[i] = c.z();
  }
  wx_.assign(ns * kMaxLanes, 0.0);
  wy_.assign(ns * kMaxLanes, 0.0);
  wz_.assign(ns * kMaxLanes, 0.0);
  bx_.assign(links.size() * kMaxLanes, 0.0);
  by_.assign(links.size() * kMaxLanes, 0.0);
  bz_.assign(links.size() * kMaxLanes, 0.0);
  stamp_.assign(links.size(), 0);
  bound_centers_.resize(links.size(), Eigen::Vector3d::Zero());
  rates_.assign(links.size(), 0.0);
  ComputeReach();
  IndexWorld();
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

template <class Isa, int W>
AMBIDEX_LANE_INLINE void SphereStateValidator::Transform(std::size_t g) {
  if (stamp_[g] == epoch_) return;
  stamp_[g] = epoch_;
  using V = lanes::D<Isa, W>;
  const LinkSpheres& l = robot_->links()[g];
  const double* F = frames_.data() + frame_of_group_[g] * kFrameValues * W;
  V f[kFrameValues];
  for (std::size_t v = 0; v < kFrameValues; ++v)
    f[v] = lanes::Load<V>(F + v * W);
  for (std::size_t i = l.begin; i < l.end; ++i) {
    const double x = lx_[i], y = ly_[i], z = lz_[i];
    lanes::Store(wx_.data() + i * W, f[0] * x + f[1] * y + f[2] * z + f[9]);
    lanes::Store(wy_.data() + i * W, f[3] * x + f[4] * y + f[5] * z + f[10]);
    lanes::Store(wz_.data() + i * W, f[6] * x + f[7] * y + f[8] * z + f[11]);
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

/// The lane versions of the distances above (and of LinkClearance's), operation for operation.
template <class V>
struct SphereDistLanes {
  double ox, oy, oz;
  AMBIDEX_LANE_INLINE V operator()(V px, V py, V pz) const {
    const V dx = px - ox, dy = py - oy, dz = pz - oz;
    return dx * dx + dy * dy + dz * dz;
  }
};

template <class V>
struct BoxDistLanes {
  double cx, cy, cz, r[9], hx, hy, hz;  // r row major (box frame -> world)
  explicit BoxDistLanes(const SphereWorld::Box& o)
      : cx(o.center.x()),
        cy(o.center.y()),
        cz(o.center.z()),
        hx(o.half.x()),
        hy(o.half.y()),
        hz(o.half.z()) {
    for (int i = 0; i < 3; ++i)
      for (int j = 0; j < 3; ++j)
        r[i * 3 + j] = o.rotation(i, j);
  }
  AMBIDEX_LANE_INLINE V operator()(V px, V py, V pz) const {
    using lanes::Abs;
    using lanes::Max0;
    const V dx = px - cx, dy = py - cy, dz = pz - cz;
    const V u = Max0(Abs(r[0] * dx + r[3] * dy + r[6] * dz) - hx);
    const V v = Max0(Abs(r[1] * dx + r[4] * dy + r[7] * dz) - hy);
    const V w = Max0(Abs(r[2] * dx + r[5] * dy + r[8] * dz) - hz);
    return u * u + v * v + w * w;
  }
};

template <class V>
struct CapsuleDistLanes {
  double ax, ay, az, ux, uy, uz, inv;
  explicit CapsuleDistLanes(const SphereWorld::Capsule& o)
      : ax(o.a.x()),
        ay(o.a.y()),
        az(o.a.z()),
        ux(o.b.x() - ax),
        uy(o.b.y() - ay),
        uz(o.b.z() - az) {
    const double len2 = ux * ux + uy * uy + uz * uz;
    inv = len2 > 0.0 ? 1.0 / len2 : 0.0;
  }
  AMBIDEX_LANE_INLINE V operator()(V px, V py, V pz) const {
    const V vx = px - ax, vy = py - ay, vz = pz - az;
    const V t = lanes::Clamp01((vx * ux + vy * uy + vz * uz) * inv);
    const V ex = vx - t * ux, ey = vy - t * uy, ez = vz - t * uz;
    return ex * ex + ey * ey + ez * ez;
  }
};

template <class V>
struct CylinderDistLanes {
  CylinderDist c;
  AMBIDEX_LANE_INLINE V operator()(V px, V py, V pz) const {
    const V vx = px - c.cx, vy = py - c.cy, vz = pz - c.cz;
    const V h = vx * c.ax + vy * c.ay + vz * c.az;
    const V rho = lanes::Sqrt(lanes::Max0(vx * vx + vy * vy + vz * vz - h * h));
    const V dh = lanes::Max0(lanes::Abs(h) - c.hl);
    const V dr = lanes::Max0(rho - c.rad);
    return dh * dh + dr * dr;
  }
};

}  // namespace

template <class Isa, int W>
AMBIDEX_LANE_INLINE bool SphereStateValidator::HitsObstacle(std::size_t g, std::size_t slot) {
  // Broad phase per lane: the link's bounding sphere against the obstacle's bounding sphere,
  // then against the obstacle (the same exact test); only lanes whose bounding sphere touches it
  // test the link's spheres (`near` masks the answer, so a lane answers as it would alone).
  using V = lanes::D<Isa, W>;
  using Mask = lanes::M<Isa, W>;
  const LinkSpheres& l = robot_->links()[g];
  const double br = l.bound_radius;
  const V bx = lanes::Load<V>(bx_.data() + g * W);
  const V by = lanes::Load<V>(by_.data() + g * W);
  const V bz = lanes::Load<V>(bz_.data() + g * W);
  const V ex = bx - ox_[slot], ey = by - oy_[slot], ez = bz - oz_[slot];
  const double rb = Sq(br + orad_[slot]);
  const Mask pre = ex * ex + ey * ey + ez * ez <= rb;
  if (!lanes::Any(pre)) return false;
  // always_inline: a lambda or functor left out of line would be compiled for the baseline.
  auto run = [&](auto&& dist2, double ro) __attribute__((always_inline)) {
    const Mask near = pre & (dist2(bx, by, bz) <= Sq(br + ro));
    if (!lanes::Any(near)) return false;
    Transform<Isa, W>(g);
    // One state: branch-free over the spheres. A batch: stop at the first sphere some lane hits
    // (measured faster each way).
    Mask hit{};
    for (std::size_t i = l.begin; i < l.end; ++i) {
      const double rr = Sq(r_[i] + ro);
      const V d2 = dist2(lanes::Load<V>(wx_.data() + i * W), lanes::Load<V>(wy_.data() + i * W),
                         lanes::Load<V>(wz_.data() + i * W));
      hit |= near & (d2 <= rr);
      if constexpr (W > 1) {
        if (lanes::Any(hit)) return true;
      }
    }
    return lanes::Any(hit);
  };
  const std::size_t index = oindex_[slot];
  switch (okind_[slot]) {
    case 0: {
      const SphereWorld::Sphere& o = world_->spheres()[index];
      return run(SphereDistLanes<V>{o.center.x(), o.center.y(), o.center.z()}, o.radius);
    }
    case 1:
      return run(BoxDistLanes<V>(world_->boxes()[index]), 0.0);
    case 2: {
      const SphereWorld::Capsule& o = world_->capsules()[index];
      return run(CapsuleDistLanes<V>(o), o.radius);
    }
    default:
      return run(CylinderDistLanes<V>{CylinderDist(world_->cylinders()[index])}, 0.0);
  }
}

template <class Isa, int W>
AMBIDEX_LANE_INLINE bool SphereStateValidator::LinkHitsWorld(std::size_t g) {
  // One state: the candidates (obstacles whose bounding sphere the link bound touches), four
  // obstacles per vector (the arrays are padded with far-away dummies), with the arithmetic of
  // HitsObstacle's first test so no lane loses an obstacle it would test alone. Then the
  // candidates in index order.
  if constexpr (W > 1) {
    // A batch: each obstacle's bounding-sphere test on the four lanes at once, in index order.
    const std::size_t no = okind_.size();
    for (std::size_t j = 0; j < no; ++j) {
      if (HitsObstacle<Isa, W>(g, j)) {
        hint_ = {static_cast<int>(g), j};
        return true;
      }
    }
    return false;
  }
  using V4 = lanes::D<Isa, 4>;
  using M4 = lanes::M<Isa, 4>;
  const std::size_t padded = ox_.size();
  const double br = robot_->links()[g].bound_radius;
  std::int64_t* cand = candidate_.data();
  for (std::size_t j = 0; j < padded; j += 4) {
    const V4 ox = lanes::Load<V4>(ox_.data() + j);
    const V4 oy = lanes::Load<V4>(oy_.data() + j);
    const V4 oz = lanes::Load<V4>(oz_.data() + j);
    const V4 rs = br + lanes::Load<V4>(orad_.data() + j);
    const V4 rr = rs * rs;
    M4 c{};
    for (int w = 0; w < W; ++w) {
      const V4 dx = bx_[g * W + w] - ox, dy = by_[g * W + w] - oy, dz = bz_[g * W + w] - oz;
      c |= dx * dx + dy * dy + dz * dz <= rr;
    }
    lanes::Store(cand + j, c);
  }
  const std::size_t no = okind_.size();
  for (std::size_t j = 0; j < no; ++j) {
    if (cand[j] != 0 && HitsObstacle<Isa, W>(g, j)) {
      hint_ = {static_cast<int>(g), j};
      return true;
    }
  }
  return false;
}

void SphereStateValidator::IndexWorld() {
  ox_.clear();
  oy_.clear();
  oz_.clear();
  orad_.clear();
  okind_.clear();
  oindex_.clear();
  auto add = [&](const Eigen::Vector3d& c, double r, int kind, std::size_t index) {
    ox_.push_back(c.x());
    oy_.push_back(c.y());
    oz_.push_back(c.z());
    orad_.push_back(r);
    okind_.push_back(kind);
    oindex_.push_back(index);
  };
  for (std::size_t i = 0; i < world_->spheres().size(); ++i)
    add(world_->spheres()[i].center, world_->spheres()[i].radius, 0, i);
  for (std::size_t i = 0; i < world_->boxes().size(); ++i)
    add(world_->boxes()[i].center, world_->boxes()[i].bounding_radius, 1, i);
  for (std::size_t i = 0; i < world_->capsules().size(); ++i)
    add(world_->capsules()[i].center, world_->capsules()[i].bounding_radius, 2, i);
  for (std::size_t i = 0; i < world_->cylinders().size(); ++i)
    add(world_->cylinders()[i].center, world_->cylinders()[i].bounding_radius, 3, i);
  // Padding for LinkHitsWorld's four-wide pass: far away, never a candidate.
  while (ox_.size() % 4 != 0) {
    ox_.push_back(1e100);
    oy_.push_back(1e100);
    oz_.push_back(1e100);
    orad_.push_back(0.0);
  }
  candidate_.assign(ox_.size(), 0);
}

template <class Isa, int W>
AMBIDEX_LANE_INLINE bool SphereStateValidator::SelfHits() {
  using V = lanes::D<Isa, W>;
  using Mask = lanes::M<Isa, W>;
  const std::vector<LinkSpheres>& links = robot_->links();
  for (const auto& [ga, gb] : robot_->self_pairs()) {
    const std::size_t a = static_cast<std::size_t>(ga), b = static_cast<std::size_t>(gb);
    const double rs = Sq(links[a].bound_radius + links[b].bound_radius);
    const V bx = lanes::Load<V>(bx_.data() + b * W);
    const V by = lanes::Load<V>(by_.data() + b * W);
    const V bz = lanes::Load<V>(bz_.data() + b * W);
    const V dx = lanes::Load<V>(bx_.data() + a * W) - bx;
    const V dy = lanes::Load<V>(by_.data() + a * W) - by;
    const V dz = lanes::Load<V>(bz_.data() + a * W) - bz;
    const Mask near = dx * dx + dy * dy + dz * dz <= rs;
    if (!lanes::Any(near)) continue;
    Transform<Isa, W>(a);
    Transform<Isa, W>(b);
    // Each sphere of a against b's bounding sphere first; only spheres near it meet b's spheres.
    const double brb = links[b].bound_radius;
    for (std::size_t i = links[a].begin; i < links[a].end; ++i) {
      const V xi = lanes::Load<V>(wx_.data() + i * W);
      const V yi = lanes::Load<V>(wy_.data() + i * W);
      const V zi = lanes::Load<V>(wz_.data() + i * W);
      const V ux = xi - bx, uy = yi - by, uz = zi - bz;
      const Mask near_i = near & (ux * ux + uy * uy + uz * uz <= Sq(r_[i] + brb));
      if (!lanes::Any(near_i)) continue;
      Mask hit{};
      for (std::size_t j = links[b].begin; j < links[b].end; ++j) {
        const V vx = xi - lanes::Load<V>(wx_.data() + j * W);
        const V vy = yi - lanes::Load<V>(wy_.data() + j * W);
        const V vz = zi - lanes::Load<V>(wz_.data() + j * W);
        hit |= near_i & (vx * vx + vy * vy + vz * vz <= Sq(r_[i] + r_[j]));
        if constexpr (W > 1) {
          if (lanes::Any(hit)) return true;
        }
      }
      if (lanes::Any(hit)) return true;
    }
  }
  return false;
}

template <class Isa, int W>
AMBIDEX_LANE_INLINE void SphereStateValidator::Prepare(const double* q) {
  kin_.Compute<W>(q, frames_.data());
  ++epoch_;
  last_lanes_ = W;
  using V = lanes::D<Isa, W>;
  const std::vector<LinkSpheres>& links = robot_->links();
  const std::size_t ng = links.size();
  for (std::size_t g = 0; g < ng; ++g) {
    const double* F = frames_.data() + frame_of_group_[g] * kFrameValues * W;
    V f[kFrameValues];
    for (std::size_t v = 0; v < kFrameValues; ++v)
      f[v] = lanes::Load<V>(F + v * W);
    const double x = links[g].bound_center.x(), y = links[g].bound_center.y(),
                 z = links[g].bound_center.z();
    lanes::Store(bx_.data() + g * W, f[0] * x + f[1] * y + f[2] * z + f[9]);
    lanes::Store(by_.data() + g * W, f[3] * x + f[4] * y + f[5] * z + f[10]);
    lanes::Store(bz_.data() + g * W, f[6] * x + f[7] * y + f[8] * z + f[11]);
  }
}

template <int W>
AMBIDEX_LANES_AVX2 bool SphereStateValidator::AnyInvalidAvx2(const double* q) {
  return AnyInvalidBody<lanes::AvxIsa, W>(q);
}

template <int W>
AMBIDEX_LANES_BASE bool SphereStateValidator::AnyInvalidBase(const double* q) {
  return AnyInvalidBody<lanes::BaseIsa, W>(q);
}

template <int W>
bool SphereStateValidator::AnyInvalid(const double* q) {
  return avx2_ ? AnyInvalidAvx2<W>(q) : AnyInvalidBase<W>(q);
}

template <class Isa, int W>
AMBIDEX_LANE_INLINE bool SphereStateValidator::AnyInvalidBody(const double* q) {
  const std::size_t nd = dofs_.size();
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
  Prepare<Isa, W>(q);
  const std::size_t ng = robot_->links().size();
  // The last rejecting pair first: the order of the tests does not change the answer.
  if (hint_.group >= 0 && HitsObstacle<Isa, W>(static_cast<std::size_t>(hint_.group), hint_.slot)) {
    return true;
  }
  // Distal links first: on reaching problems the hand meets the clutter first.
  for (std::size_t g = ng; g-- > 0;) {
    if (LinkHitsWorld<Isa, W>(g)) return true;
  }
  return params_.self_collision && SelfHits<Isa, W>();
}

bool SphereStateValidator::IsValid(std::span<const double> q) {
  ++state_checks_;
  return !AnyInvalid<1>(q.data());
}

bool SphereStateValidator::SegmentValid(std::span<const double> q_a, std::span<const double> q_b,
                                        std::size_t n, std::size_t& checked) {
  // q_b alone first (the state an extension most often fails at), then the others in bisection
  // order, kMaxLanes at a time; a partial last batch repeats its last state in the free lanes.
  ++state_checks_;
  ++checked;
  if (AnyInvalid<1>(q_b.data())) return false;
  if (n <= 1) return true;
  const std::size_t nd = dofs_.size();
  const double inv_n = 1.0 / static_cast<double>(n);
  std::size_t ks[kMaxLanes];
  std::size_t used = 0;
  auto flush = [&]() {
    for (int w = 0; w < kMaxLanes; ++w) {
      const std::size_t k = ks[std::min(static_cast<std::size_t>(w), used - 1)];
      const double t = static_cast<double>(k) * inv_n;
      for (std::size_t i = 0; i < nd; ++i)
        qlanes_[i * kMaxLanes + static_cast<std::size_t>(w)] = q_a[i] + t * (q_b[i] - q_a[i]);
    }
    state_checks_ += used;
    checked += used;
    used = 0;
    return !AnyInvalid<kMaxLanes>(qlanes_.data());
  };
  const bool ok = collision::ForEachCoarseToFine(n, [&](std::size_t k) {
    if (k == n) return true;  // checked above
    ks[used++] = k;
    return used < kMaxLanes || flush();
  });
  if (!ok) return false;
  return used == 0 || flush();
}

double SphereStateValidator::FreeRadius(std::span<const double> q, std::span<const double> d,
                                        double cap) {
  if (!clearance_ok_) return IsValid(q) ? 0.0 : -1.0;
  return EvaluateClearance(q, d, std::max(0.0, cap));
}

double SphereStateValidator::LinkClearance(std::size_t g, double cap) const {
  constexpr bool kClearance = true;
  // Returns a negative value on an overlap; otherwise (clearance mode) the smallest distance of
  // the link's spheres to an obstacle when it is below cap, else cap. Obstacles whose distance
  // to the link's bounding sphere exceeds the current best cannot matter and are skipped.
  const LinkSpheres& l = robot_->links()[g];
  const std::size_t b = l.begin, e = l.end;
  const double* x = wx_.data();
  const double* y = wy_.data();
  const double* z = wz_.data();
  const double* r = r_.data();
  const Eigen::Vector3d& bc = bound_centers_[g];
  const double br = l.bound_radius;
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
  Prepare<lanes::BaseIsa, 1>(q.data());
  for (std::size_t g = 0; g < robot_->links().size(); ++g) {
    Transform<lanes::BaseIsa, 1>(g);
    bound_centers_[g] = {bx_[g], by_[g], bz_[g]};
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
    const double* x = wx_.data();
    const double* y = wy_.data();
    const double* z = wz_.data();
    const double* r = r_.data();
    for (const auto& [ga, gb] : robot_->self_pairs()) {
      const LinkSpheres& a = links[static_cast<std::size_t>(ga)];
      const LinkSpheres& b = links[static_cast<std::size_t>(gb)];
      const double d2 = (bound_centers_[ga] - bound_centers_[gb]).squaredNorm();
      const double rs = a.bound_radius + b.bound_radius;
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

std::vector<Eigen::Vector3d> SphereStateValidator::world_centers() const {
  // Lane 0 of the last evaluation, every sphere (the check itself moves only the spheres of
  // links near an obstacle).
  const std::size_t W = static_cast<std::size_t>(last_lanes_);
  const double* F0 = frames_.data();
  std::vector<Eigen::Vector3d> out(robot_->num_spheres());
  for (std::size_t g = 0; g < robot_->links().size(); ++g) {
    const LinkSpheres& l = robot_->links()[g];
    const double* F = F0 + frame_of_group_[g] * kFrameValues * W;
    for (std::size_t i = l.begin; i < l.end; ++i) {
      const double x = lx_[i], y = ly_[i], z = lz_[i];
      out[i] = {F[0 * W] * x + F[1 * W] * y + F[2 * W] * z + F[9 * W],
                F[3 * W] * x + F[4 * W] * y + F[5 * W] * z + F[10 * W],
                F[6 * W] * x + F[7 * W] * y + F[8 * W] * z + F[11 * W]};
    }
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
