#include "framework/robotics/collision/collision_checker.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>
#include <set>

#include <fmt/format.h>

#include "framework/common/check.hpp"

namespace ambidex::collision {

CollisionChecker::CollisionChecker(RobotCollisionModel model, CollisionWorld world,
                                   CollisionCheckerParams params)
    : model_(std::move(model)), world_(std::move(world)), params_(params) {
  AMBIDEX_THROW_UNLESS(params_.world_margin >= 0.0 && params_.self_margin >= 0.0, InputError,
                       "collision checker: margins must not be negative (world {}, self {})",
                       params_.world_margin, params_.self_margin);
  const std::size_t n = model_.num_links;
  for (const LinkShape& ls : model_.shapes) {
    AMBIDEX_THROW_UNLESS(ls.link < n, InputError,
                         "collision model: a shape names link {}, but the robot has {} links",
                         ls.link, n);
  }
  // Sort shapes by link (stable: keeps the model's order within a link).
  std::vector<std::size_t> order(model_.shapes.size());
  std::iota(order.begin(), order.end(), 0);
  std::stable_sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) {
    return model_.shapes[a].link < model_.shapes[b].link;
  });
  link_first_.assign(n + 1, 0);
  for (const LinkShape& ls : model_.shapes)
    ++link_first_[ls.link + 1];
  for (std::size_t l = 0; l < n; ++l)
    link_first_[l + 1] += link_first_[l];
  for (std::size_t i : order) {
    shape_.push_back(model_.shapes[i].shape.shape);
    shape_local_.push_back(model_.shapes[i].shape.pose);
    shape_radius_.push_back(model_.shapes[i].shape.shape.BoundingRadius());
  }
  link_centre_local_.assign(n, Eigen::Vector3d::Zero());
  link_radius_.assign(n, 0.0);
  for (std::size_t l = 0; l < n; ++l) {
    const std::size_t first = link_first_[l], last = link_first_[l + 1];
    if (first == last) continue;
    active_links_.push_back(static_cast<std::uint32_t>(l));
    Eigen::Vector3d lo = shape_local_[first].translation(), hi = lo;
    for (std::size_t s = first; s < last; ++s) {
      lo = lo.cwiseMin(shape_local_[s].translation());
      hi = hi.cwiseMax(shape_local_[s].translation());
    }
    const Eigen::Vector3d c = 0.5 * (lo + hi);
    double r = 0.0;
    for (std::size_t s = first; s < last; ++s)
      r = std::max(r, (shape_local_[s].translation() - c).norm() + shape_radius_[s]);
    link_centre_local_[l] = c;
    link_radius_[l] = r;
  }
  std::set<std::pair<std::size_t, std::size_t>> ignored;
  for (auto [a, b] : model_.ignored_pairs) {
    AMBIDEX_THROW_UNLESS(
        a < n && b < n, InputError,
        "collision model: ignored pair ({}, {}) names a link outside the robot's {} links", a, b,
        n);
    ignored.insert({std::min(a, b), std::max(a, b)});
  }
  for (std::size_t i = 0; i < active_links_.size(); ++i) {
    for (std::size_t j = i + 1; j < active_links_.size(); ++j) {
      if (!ignored.count({active_links_[i], active_links_[j]}))
        self_pairs_.push_back({active_links_[i], active_links_[j]});
    }
  }
  moving_.assign(n, 1);
  ClearMovingLinks();
  for (const WorldBody& b : world_.bodies())
    body_radius_.push_back(b.shape.shape.BoundingRadius());
  allowed_.assign(n * world_.size(), kTouchNone);
  shape_allowed_.assign(model_.shapes.size() * world_.size(), 0);
  cover_first_.push_back(0);
  for (const geometry::Shape& shape : shape_) {
    const Eigen::Isometry3d& in_link = shape_local_[cover_first_.size() - 1];
    for (const CoverSphere& c :
         CoverWithSpheres(shape, params_.sphere_cover_tolerance, params_.max_cover_spheres)) {
      cover_local_.push_back(in_link * c.centre);  // in the link frame
      cover_radius_.push_back(c.radius);
    }
    cover_first_.push_back(cover_local_.size());
  }
  cover_world_.resize(cover_local_.size());
  cover_stamp_.assign(shape_.size(), 0);
  shape_world_.resize(shape_.size());
  shape_stamp_.assign(shape_.size(), 0);
  shape_centre_world_.resize(shape_.size());
  shape_centre_stamp_.assign(shape_.size(), 0);
  shape_static_.assign(shape_.size(), 0);
  centre_links_ = active_links_;
  link_centre_world_.assign(n, Eigen::Vector3d::Zero());
  block_centre_.assign(n, Eigen::Vector3d::Zero());
  block_radius_.assign(n, 0.0);
  world_candidates_.resize(active_links_.size() * world_.size());
  self_candidates_.resize(self_pairs_.size());
}

void CollisionChecker::AllowTouch(std::size_t link, std::size_t body, bool allowed) {
  AMBIDEX_THROW_UNLESS(link < model_.num_links && body < world_.size(), InputError,
                       "AllowTouch: link {} or body {} out of range ({} links, {} bodies)", link,
                       body, model_.num_links, world_.size());
  const std::size_t nb = world_.size();
  allowed_[link * nb + body] = allowed ? kTouchAll : kTouchNone;
  for (std::size_t s = link_first_[link]; s < link_first_[link + 1]; ++s)
    shape_allowed_[s * nb + body] = 0;
}

void CollisionChecker::AllowShapeTouch(std::size_t link, std::size_t shape, std::size_t body) {
  AMBIDEX_THROW_UNLESS(
      link < model_.num_links && body < world_.size() &&
          shape < link_first_[link + 1] - link_first_[link],
      InputError,
      "AllowShapeTouch: link {}, shape {} or body {} out of range ({} links, {} bodies)", link,
      shape, body, model_.num_links, world_.size());
  const std::size_t nb = world_.size();
  std::uint8_t& pair = allowed_[link * nb + body];
  if (pair == kTouchAll) return;
  shape_allowed_[(link_first_[link] + shape) * nb + body] = 1;
  bool all = true;
  for (std::size_t s = link_first_[link]; s < link_first_[link + 1]; ++s)
    all = all && shape_allowed_[s * nb + body] != 0;
  pair = all ? kTouchAll : kTouchSome;
}

void CollisionChecker::AllowTouch(std::span<const std::size_t> links, std::size_t body) {
  for (std::size_t l : links)
    AllowTouch(l, body, true);
}

void CollisionChecker::ClearAllowedTouches() {
  std::fill(allowed_.begin(), allowed_.end(), kTouchNone);
  std::fill(shape_allowed_.begin(), shape_allowed_.end(), 0);
}

void CollisionChecker::SetMovingLinks(std::span<const std::size_t> links) {
  std::vector<std::uint8_t> moving(model_.num_links, 0);
  for (std::size_t l : links) {
    AMBIDEX_THROW_UNLESS(l < model_.num_links, InputError,
                         "SetMovingLinks: link {} out of range ({} links)", l, model_.num_links);
    moving[l] = 1;
  }
  world_links_.clear();
  for (std::uint32_t l : active_links_) {
    if (moving[l]) world_links_.push_back(l);
  }
  checked_self_pairs_.clear();
  for (auto [a, b] : self_pairs_) {
    if (moving[a] || moving[b]) checked_self_pairs_.push_back({a, b});
  }
  centre_links_ = world_links_;
  moving_ = moving;
  ++moving_version_;
  for (std::size_t l = 0; l < model_.num_links; ++l) {
    for (std::size_t s = link_first_[l]; s < link_first_[l + 1]; ++s)
      shape_static_[s] = moving[l] ? 0 : 1;
  }
  std::fill(shape_stamp_.begin(), shape_stamp_.end(), 0);
  std::fill(shape_centre_stamp_.begin(), shape_centre_stamp_.end(), 0);
  std::fill(cover_stamp_.begin(), cover_stamp_.end(), 0);
  static_centres_valid_ = false;
}

void CollisionChecker::ClearMovingLinks() {
  world_links_ = active_links_;
  checked_self_pairs_ = self_pairs_;
  centre_links_ = active_links_;
  std::fill(moving_.begin(), moving_.end(), 1);
  ++moving_version_;
  std::fill(shape_static_.begin(), shape_static_.end(), 0);
  std::fill(shape_stamp_.begin(), shape_stamp_.end(), 0);
  std::fill(shape_centre_stamp_.begin(), shape_centre_stamp_.end(), 0);
  std::fill(cover_stamp_.begin(), cover_stamp_.end(), 0);
  static_centres_valid_ = true;
}

void CollisionChecker::SetBodyPose(std::size_t body, const Eigen::Isometry3d& pose) {
  world_.SetPose(body, pose);
}

const Eigen::Isometry3d& CollisionChecker::ShapeWorld(
    std::size_t s, std::size_t link, std::span<const Eigen::Isometry3d> link_poses) {
  if (shape_stamp_[s] != stamp_ && shape_stamp_[s] != kForever) {
    const Eigen::Isometry3d& l = link_poses[link];
    Eigen::Isometry3d& w = shape_world_[s];
    w.linear().noalias() = l.linear() * shape_local_[s].linear();
    w.translation().noalias() = l.linear() * shape_local_[s].translation();
    w.translation() += l.translation();
    shape_stamp_[s] = shape_static_[s] ? kForever : stamp_;
  }
  return shape_world_[s];
}

const Eigen::Vector3d& CollisionChecker::ShapeCentre(
    std::size_t s, std::size_t link, std::span<const Eigen::Isometry3d> link_poses) {
  if (shape_centre_stamp_[s] != stamp_ && shape_centre_stamp_[s] != kForever) {
    const Eigen::Isometry3d& l = link_poses[link];
    shape_centre_world_[s] = TransformPoint(l, shape_local_[s].translation());
    shape_centre_stamp_[s] = shape_static_[s] ? kForever : stamp_;
  }
  return shape_centre_world_[s];
}

void CollisionChecker::UpdateCover(std::size_t s, const Eigen::Isometry3d& link_pose) {
  if (cover_stamp_[s] != stamp_ && cover_stamp_[s] != kForever) {
    for (std::size_t k = cover_first_[s]; k < cover_first_[s + 1]; ++k)
      cover_world_[k] = TransformPoint(link_pose, cover_local_[k]);
    cover_stamp_[s] = shape_static_[s] ? kForever : stamp_;
  }
}

double CollisionChecker::CoverDistance(std::size_t s, const Eigen::Isometry3d& link_pose,
                                       const geometry::Shape& other,
                                       const Eigen::Isometry3d& pose) {
  UpdateCover(s, link_pose);
  const Eigen::Matrix3d rt = pose.linear().transpose();
  const Eigen::Vector3d& t = pose.translation();
  double d = std::numeric_limits<double>::infinity();
  for (std::size_t k = cover_first_[s]; k < cover_first_[s + 1]; ++k)
    d = std::min(d, PointShapeDistanceLocal(rt * (cover_world_[k] - t), other) - cover_radius_[k]);
  return d;
}

bool CollisionChecker::CoverTouches(std::size_t s, const Eigen::Isometry3d& link_pose,
                                    const geometry::Shape& other, const Eigen::Isometry3d& pose,
                                    double margin) {
  const std::size_t first = cover_first_[s], last = cover_first_[s + 1];
  UpdateCover(s, link_pose);
  const Eigen::Matrix3d rt = pose.linear().transpose();
  const Eigen::Vector3d& t = pose.translation();
  for (std::size_t k = first; k < last; ++k) {
    if (PointShapeDistanceLocal(rt * (cover_world_[k] - t), other) <= cover_radius_[k] + margin)
      return true;
  }
  return false;
}

bool CollisionChecker::LinkBody(std::size_t link, std::size_t body,
                                std::span<const Eigen::Isometry3d> link_poses) {
  const WorldBody& b = world_.bodies()[body];
  const double m = params_.world_margin;
  const Eigen::Vector3d& c = link_centre_world_[link];
  const double reach = link_radius_[link] + body_radius_[body] + m;
  if ((c - b.shape.pose.translation()).squaredNorm() > reach * reach) return false;
  if (!SphereIntersects(c, link_radius_[link], b.shape.shape, b.shape.pose, m)) return false;
  const std::size_t nb = world_.size();
  // A partly allowed pair (AllowShapeTouch): its allowed shapes are skipped.
  const std::uint8_t* skip =
      allowed_[link * nb + body] == kTouchSome ? &shape_allowed_[body] : nullptr;
  const std::size_t first = link_first_[link], last = link_first_[link + 1];
  for (std::size_t s = first; s < last; ++s) {
    if (skip != nullptr && skip[s * nb] != 0) continue;
    if (last - first > 1) {
      const Eigen::Vector3d& cs = ShapeCentre(s, link, link_poses);
      const double r = shape_radius_[s] + body_radius_[body] + m;
      if ((cs - b.shape.pose.translation()).squaredNorm() > r * r) continue;
      if (!SphereIntersects(cs, shape_radius_[s], b.shape.shape, b.shape.pose, m)) continue;
    }
    if (params_.sphere_cover &&
        !CoverTouches(s, link_poses[link], b.shape.shape, b.shape.pose, m)) {
      continue;
    }
    ++exact_tests_;
    const Eigen::Isometry3d& ps = ShapeWorld(s, link, link_poses);
    if (ShapesIntersect(shape_[s], ps, b.shape.shape, b.shape.pose, m, params_.convex)) return true;
  }
  return false;
}

bool CollisionChecker::LinkLink(std::size_t a, std::size_t b,
                                std::span<const Eigen::Isometry3d> link_poses) {
  const double m = params_.self_margin;
  const double reach = link_radius_[a] + link_radius_[b] + m;
  if ((link_centre_world_[a] - link_centre_world_[b]).squaredNorm() > reach * reach) return false;
  const std::size_t fa = link_first_[a], la = link_first_[a + 1];
  const std::size_t fb = link_first_[b], lb = link_first_[b + 1];
  for (std::size_t sa = fa; sa < la; ++sa) {
    const Eigen::Vector3d& ca = ShapeCentre(sa, a, link_poses);
    // Shape sphere of a vs link sphere of b.
    const double rb = shape_radius_[sa] + link_radius_[b] + m;
    if ((ca - link_centre_world_[b]).squaredNorm() > rb * rb) continue;
    for (std::size_t sb = fb; sb < lb; ++sb) {
      const Eigen::Vector3d& cb = ShapeCentre(sb, b, link_poses);
      const double r = shape_radius_[sa] + shape_radius_[sb] + m;
      if ((ca - cb).squaredNorm() > r * r) continue;
      const Eigen::Isometry3d& pa = ShapeWorld(sa, a, link_poses);
      const Eigen::Isometry3d& pb = ShapeWorld(sb, b, link_poses);
      if (params_.sphere_cover) {
        // Cover the shape with fewer spheres and test them against the other's exact shape.
        const bool a_fewer =
            cover_first_[sa + 1] - cover_first_[sa] <= cover_first_[sb + 1] - cover_first_[sb];
        if (a_fewer ? !CoverTouches(sa, link_poses[a], shape_[sb], pb, m)
                    : !CoverTouches(sb, link_poses[b], shape_[sa], pa, m)) {
          continue;
        }
      }
      ++exact_tests_;
      if (ShapesIntersect(shape_[sa], pa, shape_[sb], pb, m, params_.convex)) return true;
    }
  }
  return false;
}

void CollisionChecker::BeginCheck(std::span<const Eigen::Isometry3d> link_poses) {
  AMBIDEX_ASSERT(link_poses.size() == model_.num_links);
  ++checks_;
  ++stamp_;
  const auto centre = [&](std::uint32_t l) {
    link_centre_world_[l] = TransformPoint(link_poses[l], link_centre_local_[l]);
  };
  if (!static_centres_valid_) {  // first check after SetMovingLinks: static links too, once
    for (std::uint32_t l : active_links_)
      centre(l);
    static_centres_valid_ = true;
  }
  for (std::uint32_t l : centre_links_)
    centre(l);
}

double CollisionChecker::FreeTime(std::span<const Eigen::Isometry3d> link_poses,
                                  const LinkMotion& motion, double cap, double step) {
  const std::size_t stride = motion.stride;
  AMBIDEX_ASSERT(motion.linear.size() == model_.num_links * stride &&
                 (motion.quadratic.empty() || motion.quadratic.size() == motion.linear.size()) &&
                 (motion.depth.empty() || motion.depth.size() == model_.num_links) && cap >= 0.0 &&
                 step >= 0.0);
  BeginCheck(link_poses);
  // Rounding of the interpolated states and of the poses is far below this (metres).
  constexpr double kSlack = 1e-9;
  constexpr double kInf = std::numeric_limits<double>::infinity();
  const bool quadratic = !motion.quadratic.empty();
  const bool relative = !motion.depth.empty();
  // tau only decreases; once it is 0 (a pair without a positive bound, which the exact test
  // found free, or a bound below one lattice step), need is 0 and the remaining pairs are only
  // checked for this state's validity.
  double tau = cap;
  // The largest t with t * v + t^2 * w <= d (d > 0; v, w >= 0), in the stable form.
  const auto solve = [](double d, double v, double w) {
    if (w == 0.0) return d / v;
    return 2.0 * d / (v + std::sqrt(v * v + 4.0 * w * d));
  };
  const auto lower = [&](double t) {  // tau = min(tau, t), rounded down to the lattice
    if (t >= tau) return false;
    tau = step > 0.0 ? std::floor(t / step) * step : t;
    return true;
  };
  const std::size_t nb = world_.size();
  const double wm = params_.world_margin + kSlack;
  // One robot-world pair: false if it collides, else tau lowered to its bound.
  const auto world_pair = [&](std::uint32_t l, std::size_t b) {
    const double v = motion.linear[l * stride];
    const double w = quadratic ? motion.quadratic[l * stride] : 0.0;
    const Eigen::Vector3d& c = link_centre_world_[l];
    const geometry::PlacedShape& body = world_.bodies()[b].shape;
    const double need = tau * (v + tau * w);  // a pair at least this far apart cannot lower tau
    const double reach = link_radius_[l] + body_radius_[b] + wm + need;
    if ((c - body.pose.translation()).squaredNorm() > reach * reach) return true;
    const double d_link = PointShapeDistance(c, body.shape, body.pose) - link_radius_[l] - wm;
    if (d_link > need) return true;
    const std::uint8_t* skip =
        allowed_[l * nb + b] == kTouchSome ? &shape_allowed_[b] : nullptr;  // as LinkBody
    const std::size_t first = link_first_[l], last = link_first_[l + 1];
    double pair = kInf;  // min over the link's shapes (that may not touch the body)
    for (std::size_t s = first; s < last && pair > 0.0; ++s) {
      if (skip != nullptr && skip[s * nb] != 0) continue;
      double d = d_link;
      if (last - first > 1) {
        d = std::max(d, PointShapeDistance(ShapeCentre(s, l, link_poses), body.shape, body.pose) -
                            shape_radius_[s] - wm);
        if (d > need) continue;
      }
      if (params_.sphere_cover)
        d = std::max(d, CoverDistance(s, link_poses[l], body.shape, body.pose) - wm);
      pair = std::min(pair, d);
    }
    if (pair <= 0.0) {  // no proof for this pair: the exact test decides the state
      if (LinkBody(l, b, link_poses)) return false;
      tau = 0.0;
      hint_ = {CollisionKind::kWorld, l, b};
    } else if (pair < need && lower(solve(pair, v, w))) {
      hint_ = {CollisionKind::kWorld, l, b};
    }
    return true;
  };
  const double sm = params_.self_margin + kSlack;
  const auto self_pair = [&](std::uint32_t a, std::uint32_t b) {
    const std::size_t m = relative ? std::min(motion.depth[a], motion.depth[b]) : 0;
    const double v = motion.linear[a * stride + m] + motion.linear[b * stride + m];
    const double w =
        quadratic ? motion.quadratic[a * stride + m] + motion.quadratic[b * stride + m] : 0.0;
    const double need = tau * (v + tau * w);
    const double reach = link_radius_[a] + link_radius_[b] + sm + need;
    if ((link_centre_world_[a] - link_centre_world_[b]).squaredNorm() > reach * reach) return true;
    double pair = kInf;
    for (std::size_t sa = link_first_[a]; sa < link_first_[a + 1] && pair > 0.0; ++sa) {
      const Eigen::Vector3d& ca = ShapeCentre(sa, a, link_poses);
      const double reach_b = shape_radius_[sa] + link_radius_[b] + sm + need;
      if ((ca - link_centre_world_[b]).squaredNorm() > reach_b * reach_b) continue;
      for (std::size_t sb = link_first_[b]; sb < link_first_[b + 1] && pair > 0.0; ++sb) {
        const Eigen::Vector3d& cb = ShapeCentre(sb, b, link_poses);
        const double reach_s = shape_radius_[sa] + shape_radius_[sb] + sm + need;
        const double d2 = (ca - cb).squaredNorm();
        if (d2 > reach_s * reach_s) continue;
        double d = std::sqrt(d2) - shape_radius_[sa] - shape_radius_[sb] - sm;
        if (params_.sphere_cover) {
          // The shape with fewer covering spheres against the other's exact shape (as LinkLink).
          const bool a_fewer =
              cover_first_[sa + 1] - cover_first_[sa] <= cover_first_[sb + 1] - cover_first_[sb];
          d = std::max(
              d,
              (a_fewer
                   ? CoverDistance(sa, link_poses[a], shape_[sb], ShapeWorld(sb, b, link_poses))
                   : CoverDistance(sb, link_poses[b], shape_[sa], ShapeWorld(sa, a, link_poses))) -
                  sm);
        }
        pair = std::min(pair, d);
      }
    }
    if (pair <= 0.0) {
      if (LinkLink(a, b, link_poses)) return false;
      tau = 0.0;
      hint_ = {CollisionKind::kSelf, a, b};
    } else if (pair < need && lower(solve(pair, v, w))) {
      hint_ = {CollisionKind::kSelf, a, b};
    }
    return true;
  };
  // The pair that limited the last call first: neighbouring states of an edge are limited by
  // the same pair, and a small tau early makes the bounding-sphere tests drop most other pairs.
  // (Any order gives a sound tau and InCollision's answer: a collision is found by some pair.)
  const CollisionPair hint = hint_;
  if (hint.kind == CollisionKind::kWorld && moving_[hint.link] &&
      allowed_[hint.link * nb + hint.other] != kTouchAll) {
    if (!world_pair(static_cast<std::uint32_t>(hint.link), hint.other)) return -1.0;
  } else if (hint.kind == CollisionKind::kSelf && params_.check_self &&
             (moving_[hint.link] || moving_[hint.other])) {
    if (!self_pair(static_cast<std::uint32_t>(hint.link), static_cast<std::uint32_t>(hint.other)))
      return -1.0;
  }
  for (std::uint32_t l : world_links_) {
    const std::uint8_t* allowed = &allowed_[static_cast<std::size_t>(l) * nb];
    const bool hinted = hint.kind == CollisionKind::kWorld && hint.link == l;
    for (std::size_t b = 0; b < nb; ++b) {
      if (allowed[b] == kTouchAll || (hinted && hint.other == b)) continue;
      if (!world_pair(l, b)) return -1.0;
    }
  }
  if (!params_.check_self) return tau;
  for (auto [a, b] : checked_self_pairs_) {
    if (hint.kind == CollisionKind::kSelf && hint.link == a && hint.other == b) continue;
    if (!self_pair(a, b)) return -1.0;
  }
  return tau;
}

template <bool kAll, typename OnHit>
void CollisionChecker::Run(std::span<const Eigen::Isometry3d> link_poses, OnHit&& on_hit) {
  BeginCheck(link_poses);
  const std::size_t nb = world_.size();
  for (std::uint32_t l : world_links_) {
    const std::uint8_t* allowed = &allowed_[static_cast<std::size_t>(l) * nb];
    for (std::size_t b = 0; b < nb; ++b) {
      if (allowed[b] == kTouchAll) continue;
      if (LinkBody(l, b, link_poses)) {
        on_hit(CollisionPair{CollisionKind::kWorld, l, b});
        if constexpr (!kAll) return;
      }
    }
  }
  if (!params_.check_self) return;
  for (auto [a, b] : checked_self_pairs_) {
    if (LinkLink(a, b, link_poses)) {
      on_hit(CollisionPair{CollisionKind::kSelf, a, b});
      if constexpr (!kAll) return;
    }
  }
}

bool CollisionChecker::InCollision(std::span<const Eigen::Isometry3d> link_poses) {
  return FirstCollision(link_poses).kind != CollisionKind::kNone;
}

CollisionPair CollisionChecker::FirstCollision(std::span<const Eigen::Isometry3d> link_poses) {
  CollisionPair hit;
  Run<false>(link_poses, [&](const CollisionPair& p) { hit = p; });
  return hit;
}

std::size_t CollisionChecker::FirstCollidingState(std::span<const Eigen::Isometry3d> poses,
                                                  std::size_t count) {
  const std::size_t nl = model_.num_links;
  AMBIDEX_ASSERT(poses.size() >= count * nl);
  if (count <= 1) return count == 0 || !InCollision(poses.first(nl)) ? count : 0;
  const auto centre_of = [&](std::span<const Eigen::Isometry3d> state, std::uint32_t l) {
    return TransformPoint(state[l], link_centre_local_[l]);
  };
  if (!static_centres_valid_) {  // first check after SetMovingLinks: static links too, once
    for (std::uint32_t l : active_links_)
      link_centre_world_[l] = centre_of(poses.first(nl), l);
    static_centres_valid_ = true;
  }
  // Block sphere of each checked link: the box around its centre at every state, grown by the
  // link radius (plus a hair, so rounding never makes it smaller than a state's sphere). It holds
  // the link at every state, so a pair it clears is clear at every state of the block.
  constexpr double kSlack = 1e-9;
  for (std::uint32_t l : world_links_) {
    Eigen::Vector3d lo = centre_of(poses.first(nl), l), hi = lo;
    for (std::size_t s = 1; s < count; ++s) {
      const Eigen::Vector3d c = centre_of(poses.subspan(s * nl, nl), l);
      lo = lo.cwiseMin(c);
      hi = hi.cwiseMax(c);
    }
    block_centre_[l] = 0.5 * (lo + hi);
    block_radius_[l] = 0.5 * (hi - lo).norm() + link_radius_[l] + kSlack;
  }
  // The pairs whose block spheres pass the per-state tests' first two layers.
  std::size_t num_world = 0;
  const std::size_t nb = world_.size();
  const double wm = params_.world_margin;
  for (std::uint32_t l : world_links_) {
    const std::uint8_t* allowed = &allowed_[static_cast<std::size_t>(l) * nb];
    for (std::size_t b = 0; b < nb; ++b) {
      if (allowed[b] == kTouchAll) continue;
      const geometry::PlacedShape& body = world_.bodies()[b].shape;
      const double reach = block_radius_[l] + body_radius_[b] + wm;
      if ((block_centre_[l] - body.pose.translation()).squaredNorm() > reach * reach) continue;
      if (!SphereIntersects(block_centre_[l], block_radius_[l], body.shape, body.pose, wm))
        continue;
      world_candidates_[num_world++] = {l, static_cast<std::uint32_t>(b)};
    }
  }
  std::size_t num_self = 0;
  if (params_.check_self) {
    const double sm = params_.self_margin;
    for (const auto& [a, b] : checked_self_pairs_) {
      const Eigen::Vector3d& ca = moving_[a] ? block_centre_[a] : link_centre_world_[a];
      const Eigen::Vector3d& cb = moving_[b] ? block_centre_[b] : link_centre_world_[b];
      const double reach = (moving_[a] ? block_radius_[a] : link_radius_[a]) +
                           (moving_[b] ? block_radius_[b] : link_radius_[b]) + sm;
      if ((ca - cb).squaredNorm() > reach * reach) continue;
      self_candidates_[num_self++] = {a, b};
    }
  }
  // Each state in turn, with the pairs left (in Run's order: world first, then self).
  for (std::size_t s = 0; s < count; ++s) {
    const std::span<const Eigen::Isometry3d> state = poses.subspan(s * nl, nl);
    ++checks_;
    ++stamp_;
    for (std::uint32_t l : centre_links_)
      link_centre_world_[l] = centre_of(state, l);
    for (std::size_t i = 0; i < num_world; ++i) {
      if (LinkBody(world_candidates_[i].first, world_candidates_[i].second, state)) return s;
    }
    for (std::size_t i = 0; i < num_self; ++i) {
      if (LinkLink(self_candidates_[i].first, self_candidates_[i].second, state)) return s;
    }
  }
  return count;
}

std::vector<CollisionPair> CollisionChecker::AllCollisions(
    std::span<const Eigen::Isometry3d> link_poses) {
  std::vector<CollisionPair> hits;
  Run<true>(link_poses, [&](const CollisionPair& p) { hits.push_back(p); });
  return hits;
}

std::string CollisionChecker::Describe(const CollisionPair& pair) const {
  switch (pair.kind) {
    case CollisionKind::kNone:
      return "no collision";
    case CollisionKind::kWorld:
      return fmt::format("link '{}' vs body '{}'", model_.LinkName(pair.link),
                         world_.bodies()[pair.other].name);
    case CollisionKind::kSelf:
      return fmt::format("link '{}' vs link '{}'", model_.LinkName(pair.link),
                         model_.LinkName(pair.other));
  }
  return "";
}

}  // namespace ambidex::collision
