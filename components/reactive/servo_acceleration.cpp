#include "components/reactive/servo_acceleration.hpp"

#include <algorithm>
#include <cmath>

#include "framework/common/check.hpp"

namespace ambidex::reactive {

void EstimateServoAcceleration(const Eigen::Ref<const Eigen::VectorXd>& command,
                               const Eigen::Ref<const Eigen::VectorXd>& previous_velocity,
                               const Eigen::Ref<const Eigen::VectorXd>& velocity, double elapsed,
                               double max_acceleration, double servo_period,
                               Eigen::Ref<Eigen::VectorXd> acceleration) {
  AMBIDEX_ASSERT(command.size() == velocity.size() && previous_velocity.size() == velocity.size() &&
                 acceleration.size() == velocity.size());
  AMBIDEX_ASSERT(max_acceleration > 0.0 && servo_period > 0.0);
  const long ticks = std::max(1L, std::lround(elapsed / servo_period));
  const double step = max_acceleration * servo_period;
  for (Eigen::Index i = 0; i < velocity.size(); ++i) {
    double u = previous_velocity[i];
    for (long k = 0; k + 1 < ticks; ++k)
      u += std::clamp(command[i] - u, -step, step);
    acceleration[i] =
        std::clamp((velocity[i] - u) / servo_period, -max_acceleration, max_acceleration);
  }
}

}  // namespace ambidex::reactive
