#pragma once
/// @file
/// Internal: rigid-body dynamics of the planned body tree in Eigen, for the 1 kHz servo tick:
/// body poses and velocities, recursive Newton-Euler inverse dynamics (tau = M udot + C(q, u) -
/// gravity - J^T f_ext) and, for ticks where a joint saturates, M^-1 x through the joint-space
/// inertia. Same model as the Simbody multibody (same BodyPlan) and checked against Simbody's
/// inverse dynamics in tests; Simbody itself realizes the sensor samples (wrist reactions).
///
/// Why not Simbody's operators in the tick: in 3.7 each call of
/// calcResidualForceIgnoringConstraints/multiplyByMInv allocates temporaries (empty Vectors own
/// a heap rep); this code does not allocate after construction and is several times faster
/// (docs/decisions/015-own-servo-dynamics.md).
#include <vector>

#include <Eigen/Cholesky>
#include <Eigen/Core>
#include <Eigen/Geometry>

#include "components/simulation/body_plan_internal.hpp"
#include "components/simulation/scene_contact.hpp"

namespace ambidex::simulation::internal {

class TreeDynamics final {
 public:
  /// @param plan the bodies (parents before children; body 0 = ground = world frame)
  TreeDynamics(const BodyPlan& plan, const Eigen::Vector3d& gravity);

  /// Computes every body's pose and velocity for joint positions q and velocities u (order of
  /// plan.joints) and clears the external forces. Real-time safe.
  void SetState(const Eigen::VectorXd& q, const Eigen::VectorXd& u);
  /// World poses of the bodies after SetState (index = body index).
  const std::vector<BodyPose>& poses() const { return poses_; }
  /// Adds an external force [N] at a world point to a body until the next SetState.
  void AddForce(int body, const Eigen::Vector3d& point_world, const Eigen::Vector3d& force_world);

  /// Inverse dynamics at the state of SetState: the joint torques that give accelerations `udot`
  /// under gravity and the external forces. Real-time safe.
  void InverseDynamics(const Eigen::VectorXd& udot, Eigen::VectorXd& tau);
  /// x -> M(q)^-1 x at the state of SetState (builds M with one inertia-only inverse dynamics
  /// pass per joint and factors it). Real-time safe.
  void SolveMass(const Eigen::VectorXd& x, Eigen::VectorXd& out);

 private:
  struct Body {
    int parent = 0;
    MobilizerKind kind = MobilizerKind::kGround;
    int joint = -1;
    Eigen::Matrix3d R_PF = Eigen::Matrix3d::Identity();
    Eigen::Vector3d p_PF = Eigen::Vector3d::Zero();
    Eigen::Vector3d axis = Eigen::Vector3d::UnitZ();  ///< in B (= in F)
    double mass = 0.0;
    Eigen::Vector3d com = Eigen::Vector3d::Zero();    ///< in B
    Eigen::Matrix3d I_com = Eigen::Matrix3d::Zero();  ///< central inertia, in B
  };
  struct Work {
    Eigen::Matrix3d R = Eigen::Matrix3d::Identity();  ///< orientation in the world
    Eigen::Vector3d p = Eigen::Vector3d::Zero();      ///< origin in the world
    Eigen::Vector3d a = Eigen::Vector3d::Zero();      ///< joint axis in the world
    Eigen::Vector3d w = Eigen::Vector3d::Zero(), v = Eigen::Vector3d::Zero();  ///< velocity
    Eigen::Vector3d alpha = Eigen::Vector3d::Zero(), acc = Eigen::Vector3d::Zero();
    Eigen::Vector3d f = Eigen::Vector3d::Zero(), n = Eigen::Vector3d::Zero();  ///< about p
    Eigen::Vector3d f_ext = Eigen::Vector3d::Zero(), n_ext = Eigen::Vector3d::Zero();
  };
  /// One RNEA pass; `full` = with velocities, gravity and external forces (else M udot only).
  void Rnea(const Eigen::VectorXd& udot, bool full, Eigen::VectorXd& tau);

  std::vector<Body> bodies_;
  std::vector<Work> work_;
  std::vector<BodyPose> poses_;
  Eigen::VectorXd u_;
  Eigen::Vector3d gravity_;
  Eigen::MatrixXd mass_;
  Eigen::VectorXd unit_, column_;
  Eigen::LDLT<Eigen::MatrixXd> ldlt_;
};

}  // namespace ambidex::simulation::internal
