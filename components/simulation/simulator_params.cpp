#include <cerrno>
#include <cmath>
#include <cstdlib>

#include "components/simulation/simulator_params.hpp"
#include "framework/common/check.hpp"
#include "framework/common/error.hpp"

namespace ambidex::simulation {
namespace {

bool IsMultiple(double rate, double sub_rate) {
  const double ratio = rate / sub_rate;
  return ratio >= 1.0 - 1e-9 && std::abs(ratio - std::round(ratio)) < 1e-6;
}

}  // namespace

void SimulatorParams::Validate() const {
  AMBIDEX_THROW_UNLESS(std::isfinite(servo_rate_hz) && servo_rate_hz > 0.0, InputError,
                       "SimulatorParams.servo_rate_hz must be > 0 (got {})", servo_rate_hz);
  AMBIDEX_THROW_UNLESS(gravity.allFinite(), InputError, "SimulatorParams.gravity must be finite");
  AMBIDEX_THROW_UNLESS(std::isfinite(watchdog_s), InputError,
                       "SimulatorParams.watchdog_s must be finite");
  AMBIDEX_THROW_UNLESS(std::isfinite(max_acceleration), InputError,
                       "SimulatorParams.max_acceleration must be finite");
  AMBIDEX_THROW_UNLESS(std::isfinite(default_velocity_limit) && default_velocity_limit > 0.0,
                       InputError, "SimulatorParams.default_velocity_limit must be > 0 (got {})",
                       default_velocity_limit);
  AMBIDEX_THROW_UNLESS(std::isfinite(default_effort_limit) && default_effort_limit > 0.0,
                       InputError, "SimulatorParams.default_effort_limit must be > 0 (got {})",
                       default_effort_limit);
  AMBIDEX_THROW_UNLESS(
      std::isfinite(servo_damping) && servo_damping > 0.0 && servo_damping <= servo_rate_hz,
      InputError, "SimulatorParams.servo_damping must be in (0, servo_rate_hz = {}] (got {})",
      servo_rate_hz, servo_damping);
  AMBIDEX_THROW_UNLESS(std::isfinite(servo_stiffness) && servo_stiffness >= 0.0 &&
                           servo_stiffness <= 0.25 * servo_rate_hz * servo_rate_hz,
                       InputError,
                       "SimulatorParams.servo_stiffness must be in [0, servo_rate_hz^2 / 4 = {}] "
                       "(got {})",
                       0.25 * servo_rate_hz * servo_rate_hz, servo_stiffness);
  AMBIDEX_THROW_UNLESS(std::isfinite(servo_max_position_error) && servo_max_position_error >= 0.0,
                       InputError, "SimulatorParams.servo_max_position_error must be >= 0 (got {})",
                       servo_max_position_error);
  AMBIDEX_THROW_UNLESS(joint_state_rate_hz > 0.0 && IsMultiple(servo_rate_hz, joint_state_rate_hz),
                       InputError,
                       "SimulatorParams.joint_state_rate_hz ({}) must divide servo_rate_hz ({})",
                       joint_state_rate_hz, servo_rate_hz);
  AMBIDEX_THROW_UNLESS(wrench_rate_hz > 0.0 && IsMultiple(servo_rate_hz, wrench_rate_hz),
                       InputError,
                       "SimulatorParams.wrench_rate_hz ({}) must divide servo_rate_hz ({})",
                       wrench_rate_hz, servo_rate_hz);
  AMBIDEX_THROW_UNLESS(encoder_offset_std >= 0.0, InputError,
                       "SimulatorParams.encoder_offset_std must be >= 0");
  for (const auto& [joint, offset] : encoder_offsets) {
    AMBIDEX_THROW_UNLESS(!joint.empty(), InputError,
                         "SimulatorParams.encoder_offsets: a joint name is empty");
    AMBIDEX_THROW_UNLESS(std::isfinite(offset), InputError,
                         "SimulatorParams.encoder_offsets[{}] must be finite (got {})", joint,
                         offset);
  }
  for (std::size_t i = 0; i < hand_contact.size(); ++i) {
    const HandContactSpec& h = hand_contact[i];
    AMBIDEX_THROW_UNLESS(!h.link.empty(), InputError,
                         "SimulatorParams.hand_contact[{}]: the link name is empty", i);
    for (std::size_t j = i + 1; j < hand_contact.size(); ++j) {
      AMBIDEX_THROW_UNLESS(hand_contact[j].link != h.link, InputError,
                           "SimulatorParams.hand_contact: link '{}' is given twice", h.link);
    }
    for (const auto* shapes : {&h.open, &h.closed}) {
      for (const geometry::PlacedShape& s : *shapes) {
        const Eigen::Vector3d& d = s.shape.size;
        const bool box = s.shape.type == geometry::ShapeType::kBox;
        const bool sphere = s.shape.type == geometry::ShapeType::kSphere;
        AMBIDEX_THROW_UNLESS(d.allFinite() && d.x() > 0.0 && (sphere || d.y() > 0.0) &&
                                 (!box || d.z() > 0.0) && s.pose.matrix().allFinite(),
                             InputError,
                             "SimulatorParams.hand_contact[{}] ('{}'): shape sizes must be > 0 "
                             "and poses finite",
                             i, h.link);
      }
    }
  }
  AMBIDEX_THROW_UNLESS(encoder_noise_std >= 0.0, InputError,
                       "SimulatorParams.encoder_noise_std must be >= 0");
  AMBIDEX_THROW_UNLESS(std::isfinite(encoder_quantum), InputError,
                       "SimulatorParams.encoder_quantum must be finite");
  AMBIDEX_THROW_UNLESS(ft_force_noise_std >= 0.0 && ft_torque_noise_std >= 0.0, InputError,
                       "SimulatorParams.ft_force_noise_std and ft_torque_noise_std must be >= 0");
  AMBIDEX_THROW_UNLESS(contact_stiffness > 0.0 && std::isfinite(contact_stiffness), InputError,
                       "SimulatorParams.contact_stiffness must be > 0 (got {})", contact_stiffness);
  AMBIDEX_THROW_UNLESS(object_friction >= 0.0 && std::isfinite(object_friction), InputError,
                       "SimulatorParams.object_friction must be >= 0 (got {})", object_friction);
  AMBIDEX_THROW_UNLESS(command_lag_s >= 0.0 && std::isfinite(command_lag_s), InputError,
                       "SimulatorParams.command_lag_s must be >= 0 (got {})", command_lag_s);
  AMBIDEX_THROW_UNLESS(command_drop_probability >= 0.0 && command_drop_probability < 1.0,
                       InputError,
                       "SimulatorParams.command_drop_probability must be in [0, 1) (got {})",
                       command_drop_probability);
  AMBIDEX_THROW_UNLESS(min_body_mass > 0.0 && min_body_inertia > 0.0, InputError,
                       "SimulatorParams.min_body_mass and min_body_inertia must be > 0");
  AMBIDEX_THROW_UNLESS(realtime_factor >= 0.0 && std::isfinite(realtime_factor), InputError,
                       "SimulatorParams.realtime_factor must be >= 0 (got {})", realtime_factor);
  for (std::size_t i = 0; i < ft_sensors.size(); ++i) {
    AMBIDEX_THROW_UNLESS(!ft_sensors[i].name.empty() && !ft_sensors[i].joint.empty(), InputError,
                         "SimulatorParams.ft_sensors[{}]: name and joint must not be empty", i);
    for (std::size_t k = 0; k < i; ++k) {
      AMBIDEX_THROW_UNLESS(ft_sensors[k].name != ft_sensors[i].name, InputError,
                           "SimulatorParams.ft_sensors[{}]: duplicate sensor name '{}'", i,
                           ft_sensors[i].name);
    }
  }
}

std::map<std::string, double> ParseEncoderOffsets(const std::vector<std::string>& entries,
                                                  const std::string& field) {
  std::map<std::string, double> offsets;
  for (std::size_t i = 0; i < entries.size(); ++i) {
    const std::string& entry = entries[i];
    const std::size_t eq = entry.find('=');
    AMBIDEX_THROW_UNLESS(eq != std::string::npos && eq > 0 && eq + 1 < entry.size(), InputError,
                         "{}[{}]: '{}' is not JOINT=OFFSET (radians, e.g. elbow_right=0.02)", field,
                         i, entry);
    const std::string joint = entry.substr(0, eq);
    const std::string number = entry.substr(eq + 1);
    char* end = nullptr;
    errno = 0;
    const double value = std::strtod(number.c_str(), &end);
    AMBIDEX_THROW_UNLESS(
        end != number.c_str() && *end == '\0' && errno == 0 && std::isfinite(value), InputError,
        "{}[{}]: offset '{}' of joint '{}' is not a finite number", field, i, number, joint);
    AMBIDEX_THROW_UNLESS(offsets.emplace(joint, value).second, InputError,
                         "{}[{}]: joint '{}' is given twice", field, i, joint);
  }
  return offsets;
}

}  // namespace ambidex::simulation
