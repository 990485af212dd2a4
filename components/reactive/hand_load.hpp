#pragma once
/// @file
/// The load that a hand puts on the wrist F/T sensor by itself: its weight (and an optional held
/// object's) and its inertia, from the URDF masses and centres of mass of the links below the
/// sensor, placed with the believed forward kinematics.
///
/// Why a model instead of taring the sensor once: the sensor turns with the wrist, so the
/// hand's weight changes direction in the sensor frame with every arm motion (6.6 kg on
/// ARMAR-III, 65 N); only the model keeps the residual near zero in every configuration.
#include <span>
#include <vector>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "framework/robotics/model/kinematic_tree.hpp"

namespace ambidex::reactive {

/// A wrench in one frame: force [N] and torque [Nm] about that frame's origin.
struct Wrench6 {
  Eigen::Vector3d force = Eigen::Vector3d::Zero();
  Eigen::Vector3d torque = Eigen::Vector3d::Zero();
};

/// The static and inertial load of the links below a sensor. Immutable after construction
/// apart from the held object.
class HandLoad final {
 public:
  /// The subtree of `sensor_link` (the link itself included), whose frame is the sensor frame.
  /// @throws InputError when the link is unknown or the subtree has no mass.
  HandLoad(const model::KinematicTree& tree, std::string_view sensor_link);

  int sensor_link() const { return sensor_link_; }
  /// Links of the subtree (the sensor link first).
  const std::vector<int>& links() const { return links_; }
  /// URDF mass of the subtree [kg] (without the held object).
  double mass() const { return mass_; }

  /// Sets an object held by the hand: its mass [kg] and centre of mass in the sensor frame [m].
  /// mass 0 releases it. @throws InputError for a negative or non-finite value.
  void SetHeldObject(double mass, const Eigen::Vector3d& com_in_sensor);
  double held_mass() const { return held_mass_; }

  /// Centre of mass of the subtree (held object included) in the sensor frame.
  /// @param poses every link pose in the base frame (KinematicTree::ForwardKinematics).
  /// Real-time safe.
  Eigen::Vector3d CenterOfMass(std::span<const Eigen::Isometry3d> poses) const;

  /// What the sensor reads from the hand alone, in the sensor frame: the weight of the subtree
  /// (and held object) minus its inertial force, m (g - a), acting at the centre of mass.
  /// @param poses every link pose in the base frame.
  /// @param gravity_base gravity in the base frame [m/s^2].
  /// @param com_acceleration_base acceleration of the centre of mass in the base frame [m/s^2].
  /// Real-time safe.
  Wrench6 SensorLoad(std::span<const Eigen::Isometry3d> poses, const Eigen::Vector3d& gravity_base,
                     const Eigen::Vector3d& com_acceleration_base) const;

 private:
  int sensor_link_ = -1;
  std::vector<int> links_;
  std::vector<double> link_mass_;
  std::vector<Eigen::Vector3d> link_com_;  ///< in each link's frame
  double mass_ = 0.0;
  double held_mass_ = 0.0;
  Eigen::Vector3d held_com_ = Eigen::Vector3d::Zero();
};

}  // namespace ambidex::reactive
