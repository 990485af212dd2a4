#include "tools/scene_generator/kitchen_generator.hpp"

#include <algorithm>
#include <cmath>
#include <random>

#include <fmt/format.h>

#include "framework/common/error.hpp"
#include "tools/scene_generator/grasp_rules.hpp"
#include "tools/scene_generator/kitchen_checker.hpp"

namespace ambidex::scenegen {
namespace {

using Eigen::Vector3d;
using geometry::PlacedShape;
using geometry::Shape;
using geometry::ShapeType;

constexpr const char* kFamilyNames[] = {"open",   "cluttered",   "one_side_blocked",
                                        "narrow", "unreachable", "far"};
constexpr double kStartMargin = 0.02;   ///< the start keeps this far from every body [m]
constexpr double kReachMargin = 0.05;   ///< unreachable: beyond reach by at least this [m]
constexpr double kFootprintGap = 0.01;  ///< between two clutter footprints [m]

/// A portable uniform stream (the same numbers on every standard library).
class Draw {
 public:
  explicit Draw(std::uint64_t seed) : rng_(seed) {}
  double Uniform(double lo, double hi) {
    return lo + (hi - lo) * static_cast<double>(rng_() >> 11) * 0x1.0p-53;
  }
  int Int(int lo, int hi) {  // inclusive
    return lo + static_cast<int>(rng_() % static_cast<std::uint64_t>(hi - lo + 1));
  }
  bool Chance(double p) { return Uniform(0.0, 1.0) < p; }
  std::uint64_t Next() { return rng_(); }

 private:
  std::mt19937_64 rng_;
};

/// The sideboard's top, where the target and the clutter stand.
struct Top {
  double x_min, x_max, y_min, y_max, z;
};

/// Horizontal footprint of an upright shape: the radius of a circle that holds it.
double FootprintRadius(const Shape& s) {
  switch (s.type) {
    case ShapeType::kBox:
      return 0.5 * std::hypot(s.size.x(), s.size.y());
    case ShapeType::kCylinder:
    case ShapeType::kSphere:
    case ShapeType::kCapsule:
      return s.size.x();
  }
  return 0.0;
}

PlacedShape Upright(const Shape& s, double x, double y, double top_z, double yaw) {
  PlacedShape p{s, Eigen::Isometry3d::Identity()};
  p.pose.translation() = Vector3d(x, y, top_z + HalfHeight(s));
  p.pose.linear() = Eigen::AngleAxisd(yaw, Vector3d::UnitZ()).toRotationMatrix();
  return p;
}

Shape TargetShape(Draw& d) {
  if (d.Chance(0.6))
    return Shape::Box(d.Uniform(0.05, 0.09), d.Uniform(0.05, 0.11), d.Uniform(0.10, 0.20));
  return Shape::Cylinder(d.Uniform(0.03, 0.045), d.Uniform(0.10, 0.20));
}

Shape ClutterShape(Draw& d) {
  const int kind = d.Int(0, 2);
  if (kind == 0)
    return Shape::Box(d.Uniform(0.04, 0.12), d.Uniform(0.04, 0.12), d.Uniform(0.06, 0.30));
  if (kind == 1) return Shape::Cylinder(d.Uniform(0.025, 0.06), d.Uniform(0.06, 0.25));
  return Shape::Sphere(d.Uniform(0.03, 0.06));
}

/// Everything drawn for one scene, before the checks.
struct Kitchen {
  scene::Scene scene;
  Top top{};
  double target_radius = 0.0;
};

class Generator {
 public:
  Generator(Family family, const KitchenParams& params, KitchenChecker& checker, Draw& draw)
      : family_(family), p_(params), checker_(checker), d_(draw) {}

  /// One draw; true when the family's promise holds (then `out` is the scene).
  bool Try(GeneratedScene& out);

 private:
  Kitchen DrawSideboard();
  bool PlaceTarget(Kitchen& k);
  /// Places `shape` at `gap_lo`..`gap_hi` from the target's footprint, on the top and clear of
  /// the other bodies; `azimuth` < -10 draws the direction. Returns false when it does not fit.
  bool PlaceClutter(Kitchen& k, const Shape& shape, double gap_lo, double gap_hi,
                    double azimuth = -100.0);
  void AddClutter(Kitchen& k, int n, double gap_lo, double gap_hi);
  void AddSidePanel(Kitchen& k, bool left);
  void DrawStart(Kitchen& k);
  void AddGrasps(Kitchen& k);
  /// far: moves the kitchen's bodies further ahead and aside and lets the base drive; false when
  /// a grasp is still in reach from the start.
  bool MoveAway(Kitchen& k);
  std::map<std::string, std::vector<std::string>> Reachable(const scene::Scene& s);
  bool Narrow(Kitchen& k, std::map<std::string, std::vector<std::string>>& reachable);

  Family family_;
  const KitchenParams& p_;
  KitchenChecker& checker_;
  Draw& d_;
  int obstacle_count_ = 0;
};

Kitchen Generator::DrawSideboard() {
  Kitchen k;
  k.scene.robot = p_.robot;
  k.scene.end_effectors = p_.end_effectors;
  const double h = d_.Uniform(p_.sideboard_height_min, p_.sideboard_height_max);
  const double depth = family_ == Family::kUnreachable
                           ? d_.Uniform(1.1, 1.4)
                           : d_.Uniform(p_.sideboard_depth_min, p_.sideboard_depth_max);
  const double front = d_.Uniform(p_.sideboard_front_min, p_.sideboard_front_max);
  const double width = d_.Uniform(1.4, 2.0);
  const double y0 = d_.Uniform(-0.1, 0.1);
  k.scene.obstacles.push_back(
      {"sideboard", {Shape::Box(depth, width, h), Eigen::Isometry3d::Identity()}, {}});
  k.scene.obstacles.back().shape.pose.translation() = Vector3d(front + 0.5 * depth, y0, 0.5 * h);
  k.top = {front, front + depth, y0 - 0.5 * width, y0 + 0.5 * width, h};
  if (d_.Chance(0.3)) {  // the kitchen's wall behind the sideboard
    k.scene.obstacles.push_back(
        {"wall", {Shape::Box(0.05, width, 1.0), Eigen::Isometry3d::Identity()}, {}});
    k.scene.obstacles.back().shape.pose.translation() = Vector3d(front + depth + 0.03, y0, h + 0.5);
  }
  return k;
}

bool Generator::PlaceTarget(Kitchen& k) {
  const Shape shape = TargetShape(d_);
  const double r = FootprintRadius(shape);
  double x_lo = k.top.x_min + r + 0.03, x_hi = std::min(k.top.x_max - r - 0.03, k.top.x_min + 0.4);
  if (family_ == Family::kUnreachable) x_lo = std::max(x_lo, k.top.x_max - r - 0.25);
  if (family_ == Family::kUnreachable) x_hi = k.top.x_max - r - 0.03;
  const double y_lo = std::max(k.top.y_min + r + 0.05, -0.4);
  const double y_hi = std::min(k.top.y_max - r - 0.05, 0.4);
  if (x_hi <= x_lo || y_hi <= y_lo) return false;
  const double yaw = d_.Uniform(-0.5 * M_PI, 0.5 * M_PI);
  scene::Object target;
  target.name = "target";
  target.shape = Upright(shape, d_.Uniform(x_lo, x_hi), d_.Uniform(y_lo, y_hi), k.top.z, yaw);
  k.scene.objects.push_back(std::move(target));
  k.scene.target_index = 0;
  k.target_radius = r;
  return true;
}

bool Generator::PlaceClutter(Kitchen& k, const Shape& shape, double gap_lo, double gap_hi,
                             double azimuth) {
  const double r = FootprintRadius(shape);
  const Vector3d c = k.scene.target().shape.pose.translation();
  const double az = azimuth < -10.0 ? d_.Uniform(-M_PI, M_PI) : azimuth;
  const double dist = k.target_radius + r + d_.Uniform(gap_lo, gap_hi);
  const double x = c.x() + dist * std::cos(az), y = c.y() + dist * std::sin(az);
  if (x - r < k.top.x_min + 0.01 || x + r > k.top.x_max - 0.01 || y - r < k.top.y_min + 0.01 ||
      y + r > k.top.y_max - 0.01)
    return false;
  for (std::size_t i = 1; i < k.scene.obstacles.size(); ++i) {
    const scene::Obstacle& o = k.scene.obstacles[i];
    if (o.name == "wall") continue;
    const Vector3d oc = o.shape.pose.translation();
    if (std::hypot(oc.x() - x, oc.y() - y) < FootprintRadius(o.shape.shape) + r + kFootprintGap)
      return false;
  }
  k.scene.obstacles.push_back({fmt::format("clutter_{}", ++obstacle_count_),
                               Upright(shape, x, y, k.top.z, d_.Uniform(-M_PI, M_PI)),
                               {}});
  return true;
}

void Generator::AddClutter(Kitchen& k, int n, double gap_lo, double gap_hi) {
  for (int placed = 0, tries = 0; placed < n && tries < 40 * n; ++tries) {
    if (PlaceClutter(k, ClutterShape(d_), gap_lo, gap_hi)) ++placed;
  }
}

void Generator::AddSidePanel(Kitchen& k, bool left) {
  const Vector3d c = k.scene.target().shape.pose.translation();
  const double y = c.y() + (left ? 1.0 : -1.0) * (k.target_radius + d_.Uniform(0.02, 0.04) + 0.01);
  const double x0 = std::max(k.top.x_min - 0.04, c.x() - 0.15), x1 = k.top.x_max;
  const double height = d_.Uniform(0.5, 0.7);
  k.scene.obstacles.push_back(
      {"panel", {Shape::Box(x1 - x0, 0.02, height), Eigen::Isometry3d::Identity()}, {}});
  k.scene.obstacles.back().shape.pose.translation() =
      Vector3d(0.5 * (x0 + x1), y, k.top.z + 0.5 * height);
}

void Generator::DrawStart(Kitchen& k) {
  std::vector<scene::JointValue>& start = k.scene.start;
  const bool blind = d_.Chance(p_.blind_head_probability);
  if (!blind) {
    start.push_back({"neck_1_pitch", d_.Uniform(-0.5, -0.3), {}});
    start.push_back({"head_tilt", d_.Uniform(-0.5, -0.3), {}});
    start.push_back({"neck_3_yaw", d_.Uniform(-0.15, 0.15), {}});
  } else if (d_.Chance(0.5)) {  // straight ahead, over the sideboard
    start.push_back({"neck_1_pitch", d_.Uniform(-0.05, 0.1), {}});
    start.push_back({"head_tilt", d_.Uniform(-0.05, 0.1), {}});
  } else {  // looking down, turned away to one side
    start.push_back({"neck_1_pitch", d_.Uniform(-0.5, -0.3), {}});
    start.push_back({"head_tilt", d_.Uniform(-0.5, -0.3), {}});
    start.push_back({"neck_3_yaw", (d_.Chance(0.5) ? 1.0 : -1.0) * d_.Uniform(0.6, 0.78), {}});
  }
  if (!d_.Chance(p_.raised_arms_probability)) return;
  const model::KinematicTree& tree = checker_.tree();
  for (const char* side : {"left", "right"}) {
    for (const char* joint : {"shoulder_1", "shoulder_2", "upperarm", "elbow"}) {
      const std::string name = fmt::format("{}_{}", joint, side);
      const int dof = tree.DofIndex(name);
      const double lo = std::max(tree.lower_limits()[dof], -p_.raised_arms_max);
      const double hi = std::min(tree.upper_limits()[dof], p_.raised_arms_max);
      start.push_back({name, d_.Uniform(lo, hi), {}});
    }
  }
}

void Generator::AddGrasps(Kitchen& k) {
  scene::Object& target = k.scene.objects[k.scene.target_index];
  const Eigen::Isometry3d in_robot = k.scene.robot_pose.inverse() * target.shape.pose;
  for (const model::EndEffector& e : checker_.end_effectors().end_effectors()) {
    const HandSide side =
        e.name.find("right") != std::string::npos ? HandSide::kRight : HandSide::kLeft;
    target.grasps.push_back({e.name, GraspsForShape(target.shape.shape, in_robot, side), {}});
  }
}

std::map<std::string, std::vector<std::string>> Generator::Reachable(const scene::Scene& s) {
  std::map<std::string, std::vector<std::string>> out;
  for (const scene::GraspSet& set : s.target().grasps)
    out[set.end_effector] =
        checker_.ReachableGrasps(s, set.end_effector, p_.ik_attempts, d_.Next());
  return out;
}

std::size_t Count(const std::map<std::string, std::vector<std::string>>& reachable) {
  std::size_t n = 0;
  for (const auto& [eef, grasps] : reachable)
    n += grasps.size();
  return n;
}

}  // namespace

std::string_view ToString(Family family) {
  return kFamilyNames[static_cast<int>(family)];
}

Family ParseFamily(std::string_view name, std::string_view option) {
  for (Family f : kFamilies)
    if (ToString(f) == name) return f;
  throw InputError(fmt::format(
      "{}: unknown family '{}' (open, cluttered, one_side_blocked, narrow, unreachable, far)",
      option, name));
}

namespace {

bool Generator::Narrow(Kitchen& k, std::map<std::string, std::vector<std::string>>& reachable) {
  if (Count(reachable) == 0) return false;
  // Keep one reachable grasp and block the others one at a time with an object on their
  // approach line, undoing a blocker that also blocks the one kept.
  std::vector<std::pair<std::string, std::string>> all;
  for (const auto& [eef, grasps] : reachable)
    for (const std::string& g : grasps)
      all.emplace_back(eef, g);
  const auto keeper = all[static_cast<std::size_t>(d_.Int(0, static_cast<int>(all.size()) - 1))];
  const auto keeps = [&](const std::map<std::string, std::vector<std::string>>& r) {
    const auto it = r.find(keeper.first);
    return it != r.end() &&
           std::find(it->second.begin(), it->second.end(), keeper.second) != it->second.end();
  };
  const scene::Object& target = k.scene.target();
  for (int iter = 0; iter < 30 && Count(reachable) > 1; ++iter) {
    all.clear();
    for (const auto& [eef, grasps] : reachable)
      for (const std::string& g : grasps)
        if (eef != keeper.first || g != keeper.second) all.emplace_back(eef, g);
    const auto& [eef, name] =
        all[static_cast<std::size_t>(d_.Int(0, static_cast<int>(all.size()) - 1))];
    const scene::GraspSet* set = target.GraspsFor(eef);
    const auto g = std::find_if(set->grasps.begin(), set->grasps.end(),
                                [&](const scene::Grasp& x) { return x.name == name; });
    const Vector3d a = (target.shape.pose * g->tcp_in_object).linear().col(2);
    const double azimuth = std::atan2(-a.y(), -a.x());  // where the hand comes from
    const Shape blocker =
        d_.Chance(0.5)
            ? Shape::Cylinder(d_.Uniform(0.02, 0.04), d_.Uniform(0.2, 0.35))
            : Shape::Box(d_.Uniform(0.03, 0.07), d_.Uniform(0.03, 0.07), d_.Uniform(0.2, 0.35));
    if (!PlaceClutter(k, blocker, 0.03, 0.07, azimuth + d_.Uniform(-0.2, 0.2))) continue;
    auto next = Reachable(k.scene);
    if (!keeps(next)) {
      k.scene.obstacles.pop_back();
      continue;
    }
    reachable = std::move(next);
  }
  return Count(reachable) == 1;
}

bool Generator::MoveAway(Kitchen& k) {
  const Eigen::Translation3d shift(d_.Uniform(0.7, 1.4), d_.Uniform(-0.4, 0.4), 0.0);
  for (scene::Obstacle& o : k.scene.obstacles)
    o.shape.pose = shift * o.shape.pose;
  for (scene::Object& o : k.scene.objects)
    o.shape.pose = shift * o.shape.pose;
  k.scene.platform_free = true;
  return checker_.OutOfReach(k.scene, kReachMargin);
}

bool Generator::Try(GeneratedScene& out) {
  obstacle_count_ = 0;
  Kitchen k = DrawSideboard();
  if (!PlaceTarget(k)) return false;
  bool panel_left = false;
  switch (family_) {
    case Family::kOpen:
    case Family::kFar:
      AddClutter(k, d_.Int(0, 2), 0.15, 0.35);
      break;
    case Family::kCluttered:
      AddClutter(k, d_.Int(4, 6), 0.03, 0.10);
      break;
    case Family::kOneSideBlocked:
      AddClutter(k, d_.Int(1, 3), 0.05, 0.20);
      panel_left = d_.Chance(0.5);
      AddSidePanel(k, panel_left);
      break;
    case Family::kNarrow:
      AddClutter(k, d_.Int(2, 4), 0.03, 0.08);
      break;
    case Family::kUnreachable:
      AddClutter(k, d_.Int(2, 4), 0.03, 0.15);
      break;
  }
  DrawStart(k);
  AddGrasps(k);
  if (!checker_.StartIsFree(k.scene, kStartMargin)) return false;
  std::map<std::string, std::vector<std::string>> reachable;
  if (family_ == Family::kUnreachable) {
    if (!checker_.OutOfReach(k.scene, kReachMargin)) return false;
    for (const scene::GraspSet& set : k.scene.target().grasps)
      reachable[set.end_effector] = {};
  } else {
    reachable = Reachable(k.scene);
    if (Count(reachable) == 0) return false;
    if (family_ == Family::kOneSideBlocked) {
      const std::string blocked = panel_left ? "left" : "right";
      const std::string other = panel_left ? "right" : "left";
      if (!reachable[blocked].empty() || reachable[other].empty()) return false;
    }
    if (family_ == Family::kNarrow &&
        (!Narrow(k, reachable) || !checker_.StartIsFree(k.scene, kStartMargin)))
      return false;
    if (family_ == Family::kFar && !MoveAway(k)) return false;
  }
  out.scene = std::move(k.scene);
  out.reachable = std::move(reachable);
  out.target_in_view = checker_.TargetInView(out.scene);
  return true;
}

}  // namespace

GeneratedScene GenerateKitchen(Family family, std::uint64_t seed, const KitchenParams& params) {
  KitchenChecker checker(params.robot.string(), params.end_effectors.string());
  // One stream per family and seed, so that adding a family does not move the others' scenes.
  Draw draw(seed * 0x9E3779B97F4A7C15ull + static_cast<std::uint64_t>(family) + 1);
  Generator generator(family, params, checker, draw);
  GeneratedScene out;
  out.family = family;
  out.seed = seed;
  for (int d = 1; d <= params.max_draws; ++d) {
    if (generator.Try(out)) {
      out.draws = d;
      return out;
    }
  }
  throw InputError(fmt::format("scene generate: no {} scene for seed {} within {} draws",
                               ToString(family), seed, params.max_draws));
}

}  // namespace ambidex::scenegen
