#include "components/reactive/hand_load.hpp"

#include <cmath>

#include "framework/common/check.hpp"

namespace ambidex::reactive {

HandLoad::HandLoad(const model::KinematicTree& tree, std::string_view sensor_link) {
  sensor_link_ = tree.LinkIndex(sensor_link);
  // Links are stored parents first, so one forward pass collects the subtree.
  links_.push_back(sensor_link_);
  for (int i = sensor_link_ + 1; i < tree.num_links(); ++i) {
    if (tree.IsAncestor(sensor_link_, i)) links_.push_back(i);
  }
  for (int link : links_) {
    const model::Inertial& inertial = tree.link(link).inertial;
    link_mass_.push_back(inertial.mass);
    link_com_.push_back(inertial.com);
    mass_ += inertial.mass;
  }
  AMBIDEX_THROW_UNLESS(mass_ > 0.0, InputError,
                       "{}: the links below the F/T sensor link '{}' have no mass (give the hand "
                       "an <inertial>)",
                       tree.source(), sensor_link);
}

void HandLoad::SetHeldObject(double mass, const Eigen::Vector3d& com_in_sensor) {
  AMBIDEX_THROW_UNLESS(std::isfinite(mass) && mass >= 0.0 && com_in_sensor.allFinite(), InputError,
                       "held object: mass {} kg must be finite and >= 0, and its centre of mass "
                       "finite",
                       mass);
  held_mass_ = mass;
  held_com_ = com_in_sensor;
}

Eigen::Vector3d HandLoad::CenterOfMass(std::span<const Eigen::Isometry3d> poses) const {
  const Eigen::Isometry3d& sensor = poses[static_cast<std::size_t>(sensor_link_)];
  Eigen::Vector3d moment = Eigen::Vector3d::Zero();  // sum m_i * c_i in the base frame
  for (std::size_t k = 0; k < links_.size(); ++k) {
    if (link_mass_[k] == 0.0) continue;
    moment += link_mass_[k] * (poses[static_cast<std::size_t>(links_[k])] * link_com_[k]);
  }
  const Eigen::Vector3d com_base = moment / mass_;
  const Eigen::Vector3d hand_com = sensor.inverse() * com_base;
  return (mass_ * hand_com + held_mass_ * held_com_) / (mass_ + held_mass_);
}

Wrench6 HandLoad::SensorLoad(std::span<const Eigen::Isometry3d> poses,
                             const Eigen::Vector3d& gravity_base,
                             const Eigen::Vector3d& com_acceleration_base) const {
  const Eigen::Matrix3d& r_base_sensor = poses[static_cast<std::size_t>(sensor_link_)].linear();
  const Eigen::Vector3d specific =
      r_base_sensor.transpose() * (gravity_base - com_acceleration_base);
  Wrench6 load;
  load.force = (mass_ + held_mass_) * specific;
  load.torque = CenterOfMass(poses).cross(load.force);
  return load;
}

}  // namespace ambidex::reactive
