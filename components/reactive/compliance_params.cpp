#include "components/reactive/compliance_params.hpp"

#include <cmath>

#include "framework/common/check.hpp"

namespace ambidex::reactive {

const char* ToString(WrenchReference reference) {
  switch (reference) {
    case WrenchReference::kSensor:
      return "sensor";
    case WrenchReference::kTcp:
      return "tcp";
  }
  return "unknown";
}

const char* ToString(JointMapping mapping) {
  switch (mapping) {
    case JointMapping::kDampedPseudoinverse:
      return "pseudoinverse";
    case JointMapping::kTranspose:
      return "transpose";
  }
  return "unknown";
}

namespace {
void RequireNonNegative(double value, const char* field) {
  AMBIDEX_THROW_UNLESS(std::isfinite(value) && value >= 0.0, InputError,
                       "ComplianceParams.{} = {}: must be finite and >= 0", field, value);
}
void RequirePositive(double value, const char* field) {
  AMBIDEX_THROW_UNLESS(std::isfinite(value) && value > 0.0, InputError,
                       "ComplianceParams.{} = {}: must be finite and > 0", field, value);
}
}  // namespace

void ComplianceParams::Validate(int num_joints) const {
  AMBIDEX_THROW_UNLESS(gravity_base.allFinite(), InputError,
                       "ComplianceParams.gravity_base: must be finite");
  RequireNonNegative(force_deadband, "force_deadband");
  RequireNonNegative(torque_deadband, "torque_deadband");
  AMBIDEX_THROW_UNLESS(std::isfinite(filter_cutoff_hz), InputError,
                       "ComplianceParams.filter_cutoff_hz = {}: must be finite (<= 0 disables it)",
                       filter_cutoff_hz);
  RequireNonNegative(sustain_s, "sustain_s");
  RequireNonNegative(force_gain, "force_gain");
  RequireNonNegative(torque_gain, "torque_gain");
  RequireNonNegative(max_linear_speed, "max_linear_speed");
  RequireNonNegative(max_angular_speed, "max_angular_speed");
  RequirePositive(damping, "damping");
  RequireNonNegative(transpose_gain, "transpose_gain");
  AMBIDEX_THROW_UNLESS(
      max_joint_velocity.size() == 0 || max_joint_velocity.size() == num_joints, InputError,
      "ComplianceParams.max_joint_velocity: {} entries for {} joints (give one per "
      "joint or none for the default)",
      max_joint_velocity.size(), num_joints);
  for (Eigen::Index i = 0; i < max_joint_velocity.size(); ++i) {
    AMBIDEX_THROW_UNLESS(std::isfinite(max_joint_velocity[i]) && max_joint_velocity[i] >= 0.0,
                         InputError,
                         "ComplianceParams.max_joint_velocity[{}] = {}: must be finite and >= 0", i,
                         max_joint_velocity[i]);
  }
  RequireNonNegative(default_max_joint_velocity, "default_max_joint_velocity");
  RequirePositive(collision_force, "collision_force");
  RequirePositive(collision_torque, "collision_torque");
  AMBIDEX_THROW_UNLESS(std::isfinite(collision_force_rate), InputError,
                       "ComplianceParams.collision_force_rate = {}: must be finite (<= 0 disables "
                       "it)",
                       collision_force_rate);
  AMBIDEX_THROW_UNLESS(
      collision_force > force_deadband && collision_torque > torque_deadband, InputError,
      "ComplianceParams: collision_force / collision_torque ({} N / {} Nm) must be "
      "above the deadbands ({} N / {} Nm)",
      collision_force, collision_torque, force_deadband, torque_deadband);
}

}  // namespace ambidex::reactive
