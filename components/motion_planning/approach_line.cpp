#include "components/motion_planning/approach_line.hpp"

#include <algorithm>
#include <cmath>
#include <utility>

#include "framework/common/check.hpp"

namespace ambidex::planning {

namespace {

bool Positive(double v) {
  return std::isfinite(v) && v > 0.0;
}

std::shared_ptr<const model::Chain> Checked(std::shared_ptr<const model::Chain> chain,
                                            const StateChecker* inner,
                                            const ApproachParams& params) {
  AMBIDEX_THROW_UNLESS(chain != nullptr && inner != nullptr, InputError,
                       "ApproachLine: no chain or no state checker");
  params.Validate();
  return chain;
}

IkParams LineIk(const ApproachParams& p) {
  IkParams ik;
  ik.position_tolerance = p.position_tolerance;
  ik.orientation_tolerance = p.orientation_tolerance;
  ik.max_attempts = 1;  // a descent from the waypoint before: never a random restart
  ik.max_iterations = 30;
  ik.limit_margin = p.limit_margin;
  return ik;
}

}  // namespace

void ApproachParams::Validate() const {
  AMBIDEX_THROW_UNLESS(Positive(distance), InputError,
                       "approach: distance must be finite and > 0 [m], got {}", distance);
  AMBIDEX_THROW_UNLESS(Positive(step), InputError,
                       "approach: step must be finite and > 0 [m], got {}", step);
  AMBIDEX_THROW_UNLESS(distance / step <= 1000.0, InputError,
                       "approach: distance / step must be at most 1000 waypoints, got {} / {}",
                       distance, step);
  AMBIDEX_THROW_UNLESS(Positive(edge_resolution), InputError,
                       "approach: edge_resolution must be finite and > 0 [rad], got {}",
                       edge_resolution);
  AMBIDEX_THROW_UNLESS(Positive(max_joint_step), InputError,
                       "approach: max_joint_step must be finite and > 0 [rad], got {}",
                       max_joint_step);
  AMBIDEX_THROW_UNLESS(std::isfinite(limit_margin) && limit_margin >= 0.0, InputError,
                       "approach: limit_margin must be finite and >= 0 [rad], got {}",
                       limit_margin);
  AMBIDEX_THROW_UNLESS(Positive(position_tolerance) && Positive(orientation_tolerance), InputError,
                       "approach: tolerances must be finite and > 0, got {} m / {} rad",
                       position_tolerance, orientation_tolerance);
}

ApproachLine::ApproachLine(std::shared_ptr<const model::Chain> chain,
                           std::unique_ptr<StateChecker> inner, ApproachParams params)
    : chain_(Checked(std::move(chain), inner.get(), params)),
      inner_(std::move(inner)),
      params_(params),
      edges_(*inner_, params.edge_resolution),
      ik_(*chain_, LineIk(params), inner_.get()),
      steps_(static_cast<int>(std::ceil(params.distance / params.step - 1e-9))),
      line_(static_cast<std::size_t>(steps_ + 1) * inner_->dof()) {
  AMBIDEX_THROW_UNLESS(inner_->dof() == static_cast<std::size_t>(chain_->size()), InputError,
                       "ApproachLine: the checker has {} joints but the chain {}", inner_->dof(),
                       chain_->size());
}

std::unique_ptr<StateChecker> ApproachLine::Clone() const {
  return std::make_unique<ApproachLine>(chain_, inner_->Clone(), params_);
}

ConstState ApproachLine::waypoint(int i) const {
  AMBIDEX_ASSERT(i >= 0 && i < waypoints_);
  return {line_.data() + static_cast<std::size_t>(i) * dof(), dof()};
}

bool ApproachLine::IsValid(ConstState grasp) {
  waypoints_ = 0;
  if (!inner_->IsValid(grasp)) return false;
  const std::size_t n = dof();
  std::copy(grasp.begin(), grasp.end(), line_.begin());
  const Eigen::Map<const Eigen::VectorXd> q0(grasp.data(), static_cast<Eigen::Index>(n));
  const Eigen::Isometry3d tcp = chain_->TipPose(q0);
  const Eigen::Vector3d axis = tcp.linear().col(2);
  for (int k = 1; k <= steps_; ++k) {
    Eigen::Isometry3d target = tcp;
    target.translation() -= axis * (params_.distance * k / steps_);
    const ConstState previous(line_.data() + static_cast<std::size_t>(k - 1) * n, n);
    const MutableState next(line_.data() + static_cast<std::size_t>(k) * n, n);
    // The IK's validity callback is the inner checker: a converged waypoint is a valid state.
    if (ik_.SolveAttempts(target, previous, next, {}, 0, 1).status !=
        PlannerStatus::kExactSolution) {
      return false;
    }
    for (std::size_t i = 0; i < n; ++i) {
      if (std::abs(next[i] - previous[i]) > params_.max_joint_step) return false;
    }
    if (!edges_.IsValid(previous, next)) return false;
  }
  waypoints_ = steps_ + 1;
  return true;
}

bool ApproachLine::AppendApproach(ConstState grasp, Path& path) {
  if (!IsValid(grasp)) return false;
  for (int k = waypoints_ - 2; k >= 0; --k)
    path.Append(waypoint(k));
  return true;
}

}  // namespace ambidex::planning
