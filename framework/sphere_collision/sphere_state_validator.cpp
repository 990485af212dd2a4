#include "framework/sphere_collision/sphere_state_validator.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include <fmt/format.h>

#include "framework/common/error.hpp"

namespace ambidex::sphere_collision {
namespace {

// FreeRadius shrinks its answer by this factor, so rounding in the interpolated states of an
// edge cannot turn a proven-free state into a touching one.
constexpr double kRadiusShrink = 1.0 - 1e-9;

inline double Sq(double v) {
  return v * v;
}

}  // namespace

SphereStateValidator::SphereStateValidator(std::shared_ptr<const model::KinematicTree> tree,
                                           std::shared_ptr<const SphereRobotModel> robot,
                                           std::shared_ptr<const SphereWorld> world,
                                           std::vector<int> dofs, Eigen::VectorXd base,
                                           SphereStateValidatorParams params)
    : tree_(std::move(tree)),
      robot_(std::move(robot)),
      world_(std::move(world)),
      dofs_(std::move(dofs)),
      params_(params) {
  if (!tree_ || !robot_ || !world_) throw InputError("sphere validator: null tree, robot or world");
  for (int d : dofs_) {
    if (d < 0 || d >= tree_->num_dofs()) {
      throw InputError(fmt::format("sphere validator: dof index {} out of range (0..{})", d,
                                   tree_->num_dofs() - 1));
    }
  }
  if (base.size() == 0) base = tree_->NeutralConfiguration();
  if (base.size() != tree_->num_dofs()) {
    throw InputError(fmt::format("sphere validator: base configuration has {} values, the tree {}",
                                 base.size(), tree_->num_dofs()));
  }
  q_full_ = std::move(base);
  poses_.resize(static_cast<std::size_t>(tree_->num_links()), Eigen::Isometry3d::Identity());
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
  wx_.assign(ns, 0.0);
  wy_.assign(ns, 0.0);
  wz_.assign(ns, 0.0);
  bound_centers_.resize(robot_->links().size(), Eigen::Vector3d::Zero());
  rates_.assign(robot_->links().size(), 0.0);
  ComputeReach();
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

bool SphereStateValidator::IsValid(std::span<const double> q) {
  return Evaluate<false>(q, {}, 0.0) >= 0.0;
}

double SphereStateValidator::FreeRadius(std::span<const double> q, std::span<const double> d,
                                        double cap) {
  if (!clearance_ok_) return IsValid(q) ? 0.0 : -1.0;
  return Evaluate<true>(q, d, std::max(0.0, cap));
}

template <bool kClearance>
double SphereStateValidator::LinkVsWorld(std::size_t g, double cap) const {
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
    const double cx = o.center.x(), cy = o.center.y(), cz = o.center.z();
    const double ax = o.axis.x(), ay = o.axis.y(), az = o.axis.z();
    const double rad = o.radius, hl = o.half_length;
    auto cyl_d2 = [&](double px, double py, double pz) {
      const double vx = px - cx, vy = py - cy, vz = pz - cz;
      const double h = vx * ax + vy * ay + vz * az;
      const double rho = std::sqrt(std::max(0.0, vx * vx + vy * vy + vz * vz - h * h));
      const double dh = std::max(0.0, std::abs(h) - hl);
      const double dr = std::max(0.0, rho - rad);
      return dh * dh + dr * dr;
    };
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

template <bool kClearance>
double SphereStateValidator::Evaluate(std::span<const double> q, std::span<const double> d,
                                      double cap) {
  ++state_checks_;
  const Eigen::VectorXd& lo = tree_->lower_limits();
  const Eigen::VectorXd& hi = tree_->upper_limits();
  for (std::size_t i = 0; i < dofs_.size(); ++i) {
    const int k = dofs_[i];
    if (params_.check_limits && !(q[i] >= lo[k] && q[i] <= hi[k])) return -1.0;
    q_full_[k] = q[i];
  }
  tree_->ForwardKinematics(q_full_, poses_);

  const std::vector<LinkSpheres>& links = robot_->links();
  const std::size_t nd = dofs_.size();
  // tau: the free radius proven so far (clearance mode); each link lowers it to its clearance
  // divided by its motion rate, and the shrinking tau tightens the broad phase of the next links.
  double tau = cap;
  for (std::size_t g = 0; g < links.size(); ++g) {
    const LinkSpheres& l = links[g];
    const Eigen::Isometry3d& pose = poses_[static_cast<std::size_t>(l.link)];
    const Eigen::Matrix3d& R = pose.linear();
    const double tx = pose.translation().x(), ty = pose.translation().y(),
                 tz = pose.translation().z();
    for (std::size_t i = l.begin; i < l.end; ++i) {
      wx_[i] = R(0, 0) * lx_[i] + R(0, 1) * ly_[i] + R(0, 2) * lz_[i] + tx;
      wy_[i] = R(1, 0) * lx_[i] + R(1, 1) * ly_[i] + R(1, 2) * lz_[i] + ty;
      wz_[i] = R(2, 0) * lx_[i] + R(2, 1) * ly_[i] + R(2, 2) * lz_[i] + tz;
    }
    bound_centers_[g] = pose * l.bound_center;
    double rate = 0.0;
    if constexpr (kClearance) {
      for (std::size_t j = 0; j < nd; ++j)
        rate += reach_[g * nd + j] * std::abs(d[j]);
      rates_[g] = rate;
    }
    const double c = LinkVsWorld<kClearance>(g, kClearance ? tau * rate : 0.0);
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
  std::vector<Eigen::Vector3d> out(wx_.size());
  for (std::size_t i = 0; i < out.size(); ++i)
    out[i] = {wx_[i], wy_[i], wz_[i]};
  return out;
}

void SphereStateValidator::SetWorld(std::shared_ptr<const SphereWorld> world) {
  if (!world) throw InputError("sphere validator: null world");
  world_ = std::move(world);
}

std::unique_ptr<collision::StateValidator> SphereStateValidator::Clone() const {
  return std::make_unique<SphereStateValidator>(tree_, robot_, world_, dofs_, q_full_, params_);
}

std::unique_ptr<collision::DiscreteMotionValidator> MakeEdgeValidator(
    collision::StateValidator& states, double spacing) {
  collision::DiscreteMotionValidatorParams p{spacing, collision::StepMetric::kL2};
  return std::make_unique<collision::DiscreteMotionValidator>(states, p);
}

}  // namespace ambidex::sphere_collision
