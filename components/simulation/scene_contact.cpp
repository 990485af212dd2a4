#include "components/simulation/scene_contact.hpp"

#include <ccd/ccd.h>

#include <algorithm>
#include <cmath>
#include <limits>

#include "framework/common/check.hpp"
#include "framework/common/error.hpp"

namespace ambidex::simulation {
namespace {

/// A shape in the world, as libccd's support and centre callbacks see it.
struct CcdShape {
  const geometry::Shape* shape;
  Eigen::Isometry3d pose;
};

void Support(const void* obj, const ccd_vec3_t* dir, ccd_vec3_t* out) {
  const auto& s = *static_cast<const CcdShape*>(obj);
  const Eigen::Vector3d d_world(dir->v[0], dir->v[1], dir->v[2]);
  const Eigen::Vector3d d = s.pose.linear().transpose() * d_world;  // in the shape frame
  const Eigen::Vector3d& size = s.shape->size;
  Eigen::Vector3d p = Eigen::Vector3d::Zero();
  auto sign = [](double x) { return x >= 0.0 ? 1.0 : -1.0; };
  switch (s.shape->type) {
    case geometry::ShapeType::kSphere:
      p = d.norm() > 0.0 ? Eigen::Vector3d(size.x() * d.normalized()) : Eigen::Vector3d::Zero();
      break;
    case geometry::ShapeType::kBox:
      p = Eigen::Vector3d(0.5 * size.x() * sign(d.x()), 0.5 * size.y() * sign(d.y()),
                          0.5 * size.z() * sign(d.z()));
      break;
    case geometry::ShapeType::kCylinder:
    case geometry::ShapeType::kCapsule: {
      const double r_xy = std::hypot(d.x(), d.y());
      const double half = 0.5 * size.y();
      if (s.shape->type == geometry::ShapeType::kCylinder) {
        if (r_xy > 0.0) p.head<2>() = size.x() * d.head<2>() / r_xy;
        p.z() = half * sign(d.z());
      } else {
        p = d.norm() > 0.0 ? Eigen::Vector3d(size.x() * d.normalized()) : Eigen::Vector3d::Zero();
        p.z() += half * sign(d.z());
      }
      break;
    }
  }
  const Eigen::Vector3d w = s.pose * p;
  out->v[0] = w.x();
  out->v[1] = w.y();
  out->v[2] = w.z();
}

void Center(const void* obj, ccd_vec3_t* out) {
  const auto& s = *static_cast<const CcdShape*>(obj);
  out->v[0] = s.pose.translation().x();
  out->v[1] = s.pose.translation().y();
  out->v[2] = s.pose.translation().z();
}

ccd_t MakeCcd() {
  ccd_t ccd;
  CCD_INIT(&ccd);
  ccd.support1 = Support;
  ccd.support2 = Support;
  ccd.center1 = Center;
  ccd.center2 = Center;
  ccd.max_iterations = 100;
  ccd.mpr_tolerance = 1e-6;
  return ccd;
}

/// Half extents of a box around the shape, in the shape frame.
Eigen::Vector3d BoxHalfExtents(const geometry::Shape& shape) {
  const Eigen::Vector3d& s = shape.size;
  switch (shape.type) {
    case geometry::ShapeType::kSphere:
      return Eigen::Vector3d::Constant(s.x());
    case geometry::ShapeType::kBox:
      return 0.5 * s;
    case geometry::ShapeType::kCylinder:
      return {s.x(), s.x(), 0.5 * s.y()};
    case geometry::ShapeType::kCapsule:
      return {s.x(), s.x(), 0.5 * s.y() + s.x()};
  }
  return Eigen::Vector3d::Zero();
}

/// True when the boxes around the two shapes are apart (separating axis test, 15 axes): then the
/// shapes do not touch and MPR (a few microseconds each) is skipped. Conservative: false does not
/// mean they touch.
bool BoxesApart(const CcdShape& a, const CcdShape& b) {
  const Eigen::Vector3d ha = BoxHalfExtents(*a.shape), hb = BoxHalfExtents(*b.shape);
  const Eigen::Matrix3d& Ra = a.pose.linear();
  // b's axes and the centre offset in a's frame.
  const Eigen::Matrix3d R = Ra.transpose() * b.pose.linear();
  const Eigen::Vector3d t = Ra.transpose() * (b.pose.translation() - a.pose.translation());
  Eigen::Matrix3d absR = R.cwiseAbs();
  absR.array() += 1e-9;  // near-parallel edges: the cross axes degenerate
  for (int i = 0; i < 3; ++i) {
    if (std::abs(t[i]) > ha[i] + absR.row(i).dot(hb)) return true;
  }
  for (int j = 0; j < 3; ++j) {
    if (std::abs(t.dot(R.col(j))) > absR.col(j).dot(ha) + hb[j]) return true;
  }
  for (int i = 0; i < 3; ++i) {
    const int i1 = (i + 1) % 3, i2 = (i + 2) % 3;
    for (int j = 0; j < 3; ++j) {
      const int j1 = (j + 1) % 3, j2 = (j + 2) % 3;
      const double ra = ha[i1] * absR(i2, j) + ha[i2] * absR(i1, j);
      const double rb = hb[j1] * absR(i, j2) + hb[j2] * absR(i, j1);
      if (std::abs(t[i2] * R(i1, j) - t[i1] * R(i2, j)) > ra + rb) return true;
    }
  }
  return false;
}

/// Calls f(robot shape, depth, unit normal, point) for every robot shape that penetrates the
/// scene body (`scene`, bounding radius `scene_radius`): moving the robot shape by depth along
/// the normal would just separate them, so the penalty force on the robot is along the normal.
template <typename F>
void ForEachPenetration(const ccd_t& ccd, const CcdShape& scene, double scene_radius,
                        const std::vector<RobotShape>& robot_shapes,
                        const std::vector<BodyPose>& body_poses, F&& f) {
  for (const RobotShape& r : robot_shapes) {
    if (!r.active) continue;
    const CcdShape robot{&r.shape.shape,
                         body_poses[static_cast<std::size_t>(r.body)].pose * r.shape.pose};
    const double reach = scene_radius + r.bounding_radius;
    if ((scene.pose.translation() - robot.pose.translation()).squaredNorm() > reach * reach)
      continue;
    if (BoxesApart(scene, robot)) continue;
    ccd_real_t depth = 0.0;
    ccd_vec3_t dir, pos;
    // obj2 (the robot shape) moved by depth along dir would just touch obj1 (the scene body).
    if (ccdMPRPenetration(&scene, &robot, &ccd, &depth, &dir, &pos) != 0 || depth <= 0.0) continue;
    f(r, static_cast<double>(depth), Eigen::Vector3d(dir.v[0], dir.v[1], dir.v[2]).normalized(),
      Eigen::Vector3d(pos.v[0], pos.v[1], pos.v[2]));
  }
}

}  // namespace

void SceneContact::Configure(std::vector<RobotShape> robot_shapes, double stiffness,
                             ObjectPush push) {
  robot_shapes_ = std::move(robot_shapes);
  for (RobotShape& s : robot_shapes_) {
    s.bounding_radius = s.shape.shape.BoundingRadius();
    s.active = s.phase != ShapePhase::kClosed;
  }
  closed_bodies_.clear();
  closed_bodies_.reserve(16);  // SetClosed() does not allocate for up to 16 closed hands
  stiffness_ = stiffness;
  push_ = push;
}

void SceneContact::SetClosed(int body, bool closed) {
  const auto it = std::find(closed_bodies_.begin(), closed_bodies_.end(), body);
  if (closed && it == closed_bodies_.end()) {
    closed_bodies_.push_back(body);
  } else if (!closed && it != closed_bodies_.end()) {
    closed_bodies_.erase(it);
  }
  for (RobotShape& s : robot_shapes_) {
    if (s.body != body || s.phase == ShapePhase::kAlways) continue;
    s.active = (s.phase == ShapePhase::kClosed) == closed;
  }
}

bool SceneContact::closed(int body) const {
  return std::find(closed_bodies_.begin(), closed_bodies_.end(), body) != closed_bodies_.end();
}

double SceneContact::Advance(const std::vector<BodyPose>& body_poses) {
  if (!push_.enabled) return 0.0;
  const ccd_t ccd = MakeCcd();
  const double g = push_.gravity.norm();
  const Eigen::Vector3d up =
      g > 0.0 ? Eigen::Vector3d(-push_.gravity / g) : Eigen::Vector3d::UnitZ();
  double moved = 0.0;
  for (Entry& e : bodies_) {
    if (!e.body.graspable || e.attached_body >= 0) continue;
    // The sum of the robot's penetrations: the penalty force on the robot is stiffness x this.
    Eigen::Vector3d penetration = Eigen::Vector3d::Zero();
    ForEachPenetration(ccd, CcdShape{&e.body.shape, e.body.pose}, e.bounding_radius, robot_shapes_,
                       body_poses,
                       [&](const RobotShape&, double depth, const Eigen::Vector3d& normal,
                           const Eigen::Vector3d&) { penetration += depth * normal; });
    // The object feels the opposite force; only its horizontal part can slide it.
    const Eigen::Vector3d horizontal = penetration - penetration.dot(up) * up;
    const double depth = horizontal.norm();
    const double held = push_.friction * e.body.mass * g / stiffness_;  // depth friction holds
    if (depth <= held) continue;
    const double slide = depth - held;
    e.body.pose.translation() -= slide * horizontal / depth;
    moved += slide;
  }
  return moved;
}

void SceneContact::AddBody(const SceneBody& body) {
  AMBIDEX_THROW_UNLESS(!body.name.empty(), InputError, "scene body: the name must not be empty");
  for (const Entry& e : bodies_) {
    AMBIDEX_THROW_UNLESS(e.body.name != body.name, InputError, "scene body '{}': duplicate name",
                         body.name);
  }
  const geometry::Shape& s = body.shape;
  const bool positive = s.size.x() > 0.0 &&
                        (s.type == geometry::ShapeType::kSphere || s.size.y() > 0.0) &&
                        (s.type != geometry::ShapeType::kBox || s.size.z() > 0.0);
  AMBIDEX_THROW_UNLESS(positive && s.size.allFinite(), InputError,
                       "scene body '{}': sizes must be > 0", body.name);
  AMBIDEX_THROW_UNLESS(body.mass >= 0.0 && std::isfinite(body.mass), InputError,
                       "scene body '{}': mass must be >= 0", body.name);
  Entry e;
  e.body = body;
  e.bounding_radius = s.BoundingRadius();
  bodies_.push_back(e);
}

void SceneContact::Compute(const std::vector<BodyPose>& body_poses,
                           std::vector<ContactForce>& out) const {
  out.clear();
  const ccd_t ccd = MakeCcd();
  for (const Entry& e : bodies_) {
    if (e.attached_body >= 0) continue;  // a held object moves with the hand
    ForEachPenetration(ccd, CcdShape{&e.body.shape, e.body.pose}, e.bounding_radius, robot_shapes_,
                       body_poses,
                       [&](const RobotShape& r, double depth, const Eigen::Vector3d& normal,
                           const Eigen::Vector3d& point) {
                         ContactForce f;
                         f.body = r.body;
                         f.point_world = point;
                         f.force_world = stiffness_ * depth * normal;
                         out.push_back(f);
                       });
  }
}

Eigen::Isometry3d SceneContact::Pose(std::size_t i, const std::vector<BodyPose>& body_poses) const {
  const Entry& e = bodies_.at(i);
  if (e.attached_body < 0) return e.body.pose;
  return body_poses[static_cast<std::size_t>(e.attached_body)].pose * e.X_B_object;
}

Eigen::Isometry3d SceneContact::Pose(const std::string& name,
                                     const std::vector<BodyPose>& body_poses) const {
  for (const Entry& e : bodies_) {
    if (e.body.name != name) continue;
    if (e.attached_body < 0) return e.body.pose;
    return body_poses[static_cast<std::size_t>(e.attached_body)].pose * e.X_B_object;
  }
  throw InputError(fmt::format("no scene body '{}'", name));
}

std::string SceneContact::Attach(int body, const Eigen::Isometry3d& body_pose,
                                 const Eigen::Vector3d& point, double max_distance) {
  Entry* best = nullptr;
  double best_distance = std::numeric_limits<double>::infinity();
  for (Entry& e : bodies_) {
    if (!e.body.graspable || e.attached_body >= 0) continue;
    const double d = PointDistance(e.body.shape, e.body.pose, point);
    if (d <= max_distance && d < best_distance) {
      best = &e;
      best_distance = d;
    }
  }
  if (best == nullptr) return "";
  best->attached_body = body;
  best->X_B_object = body_pose.inverse() * best->body.pose;
  return best->body.name;
}

std::string SceneContact::Detach(int body, const Eigen::Isometry3d& body_pose) {
  for (Entry& e : bodies_) {
    if (e.attached_body != body) continue;
    e.body.pose = body_pose * e.X_B_object;
    e.attached_body = -1;
    return e.body.name;
  }
  return "";
}

double SceneContact::PointDistance(const geometry::Shape& shape, const Eigen::Isometry3d& pose,
                                   const Eigen::Vector3d& point) {
  const Eigen::Vector3d p = pose.inverse() * point;
  const Eigen::Vector3d& s = shape.size;
  switch (shape.type) {
    case geometry::ShapeType::kSphere:
      return p.norm() - s.x();
    case geometry::ShapeType::kBox: {
      const Eigen::Vector3d q = p.cwiseAbs() - 0.5 * s;
      return q.cwiseMax(0.0).norm() + std::min(q.maxCoeff(), 0.0);
    }
    case geometry::ShapeType::kCylinder: {
      const Eigen::Vector2d q(std::hypot(p.x(), p.y()) - s.x(), std::abs(p.z()) - 0.5 * s.y());
      return q.cwiseMax(0.0).norm() + std::min(q.maxCoeff(), 0.0);
    }
    case geometry::ShapeType::kCapsule: {
      const double z = std::clamp(p.z(), -0.5 * s.y(), 0.5 * s.y());
      return (p - Eigen::Vector3d(0, 0, z)).norm() - s.x();
    }
  }
  return std::numeric_limits<double>::infinity();
}

}  // namespace ambidex::simulation
