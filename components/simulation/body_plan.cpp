#include <cmath>
#include <fstream>
#include <functional>
#include <set>

#include <urdf_model/model.h>
#include <urdf_parser/urdf_parser.h>
#include <Eigen/Eigenvalues>

#include "components/simulation/body_plan_internal.hpp"
#include "framework/common/check.hpp"
#include "framework/common/error.hpp"

namespace ambidex::simulation::internal {
namespace {

Eigen::Isometry3d ToIsometry(const urdf::Pose& pose) {
  Eigen::Isometry3d x = Eigen::Isometry3d::Identity();
  x.linear() =
      Eigen::Quaterniond(pose.rotation.w, pose.rotation.x, pose.rotation.y, pose.rotation.z)
          .normalized()
          .toRotationMatrix();
  x.translation() = Eigen::Vector3d(pose.position.x, pose.position.y, pose.position.z);
  return x;
}

std::vector<geometry::PlacedShape> CollisionShapes(const urdf::Link& link) {
  std::vector<geometry::PlacedShape> shapes;
  std::vector<urdf::CollisionSharedPtr> all = link.collision_array;
  if (all.empty() && link.collision) all.push_back(link.collision);
  for (const urdf::CollisionSharedPtr& c : all) {
    if (!c || !c->geometry) continue;
    geometry::PlacedShape placed;
    placed.pose = ToIsometry(c->origin);
    switch (c->geometry->type) {
      case urdf::Geometry::SPHERE:
        placed.shape =
            geometry::Shape::Sphere(static_cast<const urdf::Sphere&>(*c->geometry).radius);
        break;
      case urdf::Geometry::BOX: {
        const urdf::Vector3& d = static_cast<const urdf::Box&>(*c->geometry).dim;
        placed.shape = geometry::Shape::Box(d.x, d.y, d.z);
        break;
      }
      case urdf::Geometry::CYLINDER: {
        const auto& cyl = static_cast<const urdf::Cylinder&>(*c->geometry);
        placed.shape = geometry::Shape::Cylinder(cyl.radius, cyl.length);
        break;
      }
      default:
        continue;  // meshes take no part in contact
    }
    shapes.push_back(placed);
  }
  return shapes;
}

/// Adds a link's URDF inertial to a body whose frame is X_BL away.
void AddInertial(const urdf::Link& link, const Eigen::Isometry3d& X_BL, PlannedBody& body,
                 Eigen::Vector3d& first_moment) {
  if (!link.inertial || link.inertial->mass <= 0.0) return;
  const urdf::Inertial& in = *link.inertial;
  const Eigen::Isometry3d X_BC = X_BL * ToIsometry(in.origin);
  Eigen::Matrix3d I_C;
  I_C << in.ixx, in.ixy, in.ixz, in.ixy, in.iyy, in.iyz, in.ixz, in.iyz, in.izz;
  const Eigen::Matrix3d R = X_BC.linear();
  const Eigen::Vector3d c = X_BC.translation();
  // Central inertia re-expressed in B, then shifted to B's origin (parallel axis theorem).
  body.inertia += R * I_C * R.transpose() +
                  in.mass * (c.squaredNorm() * Eigen::Matrix3d::Identity() - c * c.transpose());
  body.mass += in.mass;
  first_moment += in.mass * c;
}

/// Finishes a body's mass properties: centre of mass, and the minimum mass/inertia for
/// massless links so Simbody never sees a singular body.
void FinishMass(PlannedBody& body, const Eigen::Vector3d& first_moment, const SimulatorParams& p) {
  if (body.kind == MobilizerKind::kGround) return;
  if (body.mass < p.min_body_mass) {
    body.mass = p.min_body_mass;
    body.com.setZero();
    body.inertia = p.min_body_inertia * Eigen::Matrix3d::Identity();
    return;
  }
  body.com = first_moment / body.mass;
  const Eigen::Vector3d& c = body.com;
  Eigen::Matrix3d central =
      body.inertia -
      body.mass * (c.squaredNorm() * Eigen::Matrix3d::Identity() - c * c.transpose());
  central = 0.5 * (central + central.transpose());
  const double smallest =
      Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d>(central).eigenvalues().minCoeff();
  if (smallest < p.min_body_inertia)
    central += (p.min_body_inertia - smallest) * Eigen::Matrix3d::Identity();
  body.inertia =
      central + body.mass * (c.squaredNorm() * Eigen::Matrix3d::Identity() - c * c.transpose());
}

}  // namespace

BodyPlan PlanBodies(const std::string& urdf_path, const SimulatorParams& params) {
  {
    std::ifstream probe(urdf_path);
    AMBIDEX_THROW_UNLESS(probe.good(), InputError, "{}: cannot open the URDF file", urdf_path);
  }
  const urdf::ModelInterfaceSharedPtr model = urdf::parseURDFFile(urdf_path);
  AMBIDEX_THROW_UNLESS(model != nullptr && model->getRoot() != nullptr, InputError,
                       "{}: not a valid URDF (urdfdom rejected it; its message is on stderr)",
                       urdf_path);

  // Sensor joints: explicit, or one per wrist of a humanoid that has them.
  std::vector<FtSensorSpec> sensors = params.ft_sensors;
  if (sensors.empty()) {
    for (const char* side : {"left", "right"}) {
      // Prefer the fixed joint above the hand link (a weld between forearm and hand, as on the
      // real robot); otherwise split the last wrist joint.
      const urdf::LinkConstSharedPtr hand = model->getLink(std::string("hand_") + side);
      const std::string wrist = std::string("wrist_2_") + side;
      if (hand && hand->parent_joint && hand->parent_joint->type == urdf::Joint::FIXED) {
        sensors.push_back({side, hand->parent_joint->name});
      } else if (model->getJoint(wrist)) {
        sensors.push_back({side, wrist});
      }
    }
  }
  std::map<std::string, std::string> sensor_of_joint;
  for (std::size_t i = 0; i < sensors.size(); ++i) {
    AMBIDEX_THROW_UNLESS(model->getJoint(sensors[i].joint) != nullptr, InputError,
                         "SimulatorParams.ft_sensors[{}].joint: no joint '{}' in {}", i,
                         sensors[i].joint, urdf_path);
    AMBIDEX_THROW_UNLESS(
        sensor_of_joint.emplace(sensors[i].joint, sensors[i].name).second, InputError,
        "SimulatorParams.ft_sensors[{}]: joint '{}' already carries a sensor", i, sensors[i].joint);
  }

  BodyPlan plan;
  plan.bodies.push_back(PlannedBody{"ground", -1, MobilizerKind::kGround,
                                    Eigen::Isometry3d::Identity(), Eigen::Vector3d::UnitZ(), -1,
                                    0.0, Eigen::Vector3d::Zero(), Eigen::Matrix3d::Zero()});
  std::vector<Eigen::Vector3d> first_moments(1, Eigen::Vector3d::Zero());
  std::vector<std::pair<int, std::string>> sensor_bodies;

  auto new_body = [&](PlannedBody body) {
    plan.bodies.push_back(std::move(body));
    first_moments.push_back(Eigen::Vector3d::Zero());
    return static_cast<int>(plan.bodies.size()) - 1;
  };

  // Depth first, so parents come before children and the joint order follows the tree.
  std::function<double(const urdf::Link&, int, const Eigen::Isometry3d&)> visit =
      [&](const urdf::Link& link, int body, const Eigen::Isometry3d& X_BL) -> double {
    const int link_id = static_cast<int>(plan.links.size());
    plan.links.push_back(PlannedLink{link.name, body, X_BL, 0.0, CollisionShapes(link)});
    plan.link_index[link.name] = link_id;
    AddInertial(link, X_BL, plan.bodies[body], first_moments[body]);
    double subtree = link.inertial ? std::max(0.0, link.inertial->mass) : 0.0;

    for (const urdf::JointSharedPtr& joint : link.child_joints) {
      const urdf::LinkConstSharedPtr child = model->getLink(joint->child_link_name);
      AMBIDEX_THROW_UNLESS(child != nullptr, InputError,
                           "{}: joint '{}' names an unknown child link '{}'", urdf_path,
                           joint->name, joint->child_link_name);
      const Eigen::Isometry3d X_BJ = X_BL * ToIsometry(joint->parent_to_joint_origin_transform);
      const auto sensor = sensor_of_joint.find(joint->name);
      const bool is_sensor = sensor != sensor_of_joint.end();

      if (joint->type == urdf::Joint::FIXED) {
        if (!is_sensor) {
          subtree += visit(*child, body, X_BJ);
          continue;
        }
        PlannedBody hand{child->name, body, MobilizerKind::kWeld, X_BJ, Eigen::Vector3d::UnitZ(),
                         -1};
        const int hand_id = new_body(hand);
        sensor_bodies.emplace_back(hand_id, sensor->second);
        subtree += visit(*child, hand_id, Eigen::Isometry3d::Identity());
        continue;
      }

      AMBIDEX_THROW_UNLESS(joint->type == urdf::Joint::REVOLUTE ||
                               joint->type == urdf::Joint::CONTINUOUS ||
                               joint->type == urdf::Joint::PRISMATIC,
                           InputError,
                           "{}: joint '{}' is floating or planar; the simulator supports revolute, "
                           "continuous, prismatic and fixed joints",
                           urdf_path, joint->name);
      Eigen::Vector3d axis(joint->axis.x, joint->axis.y, joint->axis.z);
      AMBIDEX_THROW_UNLESS(axis.norm() > 1e-9, InputError, "{}: joint '{}' has a zero axis",
                           urdf_path, joint->name);
      axis.normalize();

      PlannedJoint planned;
      planned.name = joint->name;
      planned.prismatic = joint->type == urdf::Joint::PRISMATIC;
      planned.lower = -INFINITY;
      planned.upper = INFINITY;
      planned.velocity = params.default_velocity_limit;
      if (joint->limits) {
        if (joint->type != urdf::Joint::CONTINUOUS) {
          planned.lower = joint->limits->lower;
          planned.upper = joint->limits->upper;
          AMBIDEX_THROW_UNLESS(planned.lower <= planned.upper, InputError,
                               "{}: joint '{}' has lower limit {} above upper limit {}", urdf_path,
                               joint->name, planned.lower, planned.upper);
        }
        if (joint->limits->velocity > 0.0) planned.velocity = joint->limits->velocity;
        planned.effort = joint->limits->effort;
      }
      const int joint_id = static_cast<int>(plan.joints.size());
      const MobilizerKind kind = planned.prismatic ? MobilizerKind::kSlider : MobilizerKind::kPin;

      int moved_body = 0;
      int child_body = 0;
      if (is_sensor) {
        // Split the joint: it moves a light flange, and the hand is welded to the flange so the
        // weld's reaction is the wrench between forearm and hand.
        PlannedBody flange{child->name + "#ft_flange", body, kind, X_BJ, axis, joint_id};
        moved_body = new_body(flange);
        PlannedBody hand{child->name,
                         moved_body,
                         MobilizerKind::kWeld,
                         Eigen::Isometry3d::Identity(),
                         Eigen::Vector3d::UnitZ(),
                         -1};
        child_body = new_body(hand);
        sensor_bodies.emplace_back(child_body, sensor->second);
      } else {
        PlannedBody moved{child->name, body, kind, X_BJ, axis, joint_id};
        moved_body = child_body = new_body(moved);
      }
      planned.body = moved_body;
      plan.joints.push_back(planned);
      subtree += visit(*child, child_body, Eigen::Isometry3d::Identity());
    }
    plan.links[link_id].subtree_mass = subtree;
    return subtree;
  };
  visit(*model->getRoot(), 0, params.robot_pose);

  for (std::size_t b = 0; b < plan.bodies.size(); ++b)
    FinishMass(plan.bodies[b], first_moments[b], params);
  for (const FtSensorSpec& spec : sensors) {
    for (const auto& [body, name] : sensor_bodies) {
      if (name == spec.name)
        plan.sensors.push_back(PlannedSensor{name, plan.bodies[body].name, body});
    }
  }
  return plan;
}

}  // namespace ambidex::simulation::internal
