#include "components/motion_planning/ik_solver.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>

#include <Eigen/Cholesky>

#include "framework/common/check.hpp"

namespace ambidex::planning {

void IkParams::Validate() const {
  AMBIDEX_THROW_UNLESS(position_tolerance > 0.0, InputError,
                       "IkSolver: position_tolerance must be > 0, got {}", position_tolerance);
  AMBIDEX_THROW_UNLESS(orientation_tolerance > 0.0, InputError,
                       "IkSolver: orientation_tolerance must be > 0, got {}",
                       orientation_tolerance);
  AMBIDEX_THROW_UNLESS(max_attempts >= 1, InputError, "IkSolver: max_attempts must be >= 1, got {}",
                       max_attempts);
  AMBIDEX_THROW_UNLESS(max_iterations >= 1, InputError,
                       "IkSolver: max_iterations must be >= 1, got {}", max_iterations);
  AMBIDEX_THROW_UNLESS(damping >= 0.0, InputError, "IkSolver: damping must be >= 0, got {}",
                       damping);
  AMBIDEX_THROW_UNLESS(max_step > 0.0, InputError, "IkSolver: max_step must be > 0, got {}",
                       max_step);
  AMBIDEX_THROW_UNLESS(orientation_weight > 0.0, InputError,
                       "IkSolver: orientation_weight must be > 0, got {}", orientation_weight);
  AMBIDEX_THROW_UNLESS(std::isfinite(limit_margin) && limit_margin >= 0.0, InputError,
                       "IkSolver: limit_margin must be finite and >= 0 [rad], got {}",
                       limit_margin);
}

IkSolver::IkSolver(const model::Chain& chain, IkParams params, StateChecker* validity)
    : chain_(chain),
      params_((params.Validate(), params)),
      validity_(validity),
      rng_(params.seed),
      lower_(chain.lower_limits()),
      upper_(chain.upper_limits()),
      q_(chain.size()),
      dq_(chain.size()),
      jacobian_(6, chain.size()) {
  // Continuous joints: restarts sample one turn. Finite limits shrink by the margin.
  for (int i = 0; i < chain.size(); ++i) {
    if (!std::isfinite(lower_[i])) lower_[i] = -std::numbers::pi;
    if (!std::isfinite(upper_[i])) upper_[i] = std::numbers::pi;
    const double m = std::min(params_.limit_margin, 0.5 * (upper_[i] - lower_[i]));
    if (std::isfinite(chain.lower_limits()[i])) lower_[i] += m;
    if (std::isfinite(chain.upper_limits()[i])) upper_[i] -= m;
  }
}

namespace {
// The 6-vector pose error (position; rotation vector), both in the root frame.
Eigen::Matrix<double, 6, 1> Error(const Eigen::Isometry3d& target, const Eigen::Isometry3d& tip) {
  Eigen::Matrix<double, 6, 1> e;
  e.head<3>() = target.translation() - tip.translation();
  const Eigen::AngleAxisd rotation(target.linear() * tip.linear().transpose());
  e.tail<3>() = rotation.axis() * rotation.angle();
  return e;
}
}  // namespace

std::pair<double, double> IkSolver::PoseError(const Eigen::Isometry3d& target, ConstState q) const {
  const Eigen::Map<const Eigen::VectorXd> qm(q.data(), static_cast<Eigen::Index>(q.size()));
  const auto e = Error(target, chain_.TipPose(qm));
  return {e.head<3>().norm(), e.tail<3>().norm()};
}

bool IkSolver::Descend(const Eigen::Isometry3d& target, const TerminationCondition& ptc,
                       int* iterations) {
  const double w = params_.orientation_weight;
  const double lambda2 = params_.damping * params_.damping;
  double previous = std::numeric_limits<double>::infinity();
  int stalled = 0;
  for (int it = 0; it < params_.max_iterations; ++it) {
    if (it % 8 == 7 && ptc()) return false;
    Eigen::Isometry3d tip;
    chain_.Jacobian(q_, jacobian_, &tip);
    Eigen::Matrix<double, 6, 1> e = Error(target, tip);
    const double ep = e.head<3>().norm();
    const double eo = e.tail<3>().norm();
    if (ep <= params_.position_tolerance && eo <= params_.orientation_tolerance) return true;
    ++*iterations;
    // Orientation rows scaled to metres so that both halves of the error weigh alike.
    e.tail<3>() *= w;
    jacobian_.bottomRows<3>() *= w;
    // Joints at a limit that the step would push further are held (their columns removed) and
    // the step is solved again for the others, at most twice.
    for (int pass = 0; pass < 3; ++pass) {
      Eigen::Matrix<double, 6, 6> jjt;
      jjt.noalias() = jacobian_ * jacobian_.transpose();
      jjt.diagonal().array() += lambda2;
      const Eigen::Matrix<double, 6, 1> y = jjt.ldlt().solve(e);
      dq_.noalias() = jacobian_.transpose() * y;
      bool held = false;
      for (int i = 0; i < dq_.size(); ++i) {
        const bool at_low = q_[i] <= lower_[i] && dq_[i] < 0.0;
        const bool at_high = q_[i] >= upper_[i] && dq_[i] > 0.0;
        if ((at_low || at_high) && jacobian_.col(i).squaredNorm() > 0.0) {
          jacobian_.col(i).setZero();
          held = true;
        }
      }
      if (!held) break;
    }
    const double largest = dq_.cwiseAbs().maxCoeff();
    if (largest > params_.max_step) dq_ *= params_.max_step / largest;
    q_ = (q_ + dq_).cwiseMax(lower_).cwiseMin(upper_);
    const double error = ep + w * eo;
    stalled = error > 0.995 * previous ? stalled + 1 : 0;
    if (stalled >= 6) return false;  // stuck (often at a joint limit): restart instead
    previous = std::min(previous, error);
  }
  const auto e = Error(target, chain_.TipPose(q_));
  return e.head<3>().norm() <= params_.position_tolerance &&
         e.tail<3>().norm() <= params_.orientation_tolerance;
}

IkResult IkSolver::Solve(const Eigen::Isometry3d& target, ConstState start,
                         const TerminationCondition& ptc) {
  std::vector<double> q(static_cast<std::size_t>(chain_.size()));
  IkResult result = SolveInto(target, start, q, ptc);
  if (result.status == PlannerStatus::kExactSolution) result.q = std::move(q);
  return result;
}

IkResult IkSolver::SolveInto(const Eigen::Isometry3d& target, ConstState start, MutableState out,
                             const TerminationCondition& ptc) {
  return SolveAttempts(target, start, out, ptc, 0, params_.max_attempts);
}

IkResult IkSolver::SolveAttempts(const Eigen::Isometry3d& target, ConstState start,
                                 MutableState out, const TerminationCondition& ptc,
                                 int first_attempt, int count) {
  AMBIDEX_ASSERT(out.size() == static_cast<std::size_t>(chain_.size()));
  AMBIDEX_ASSERT(first_attempt >= 0 && count >= 0);
  AMBIDEX_THROW_UNLESS(start.size() == static_cast<std::size_t>(chain_.size()), InputError,
                       "IkSolver: start has {} joints but the chain has {}", start.size(),
                       chain_.size());
  IkResult result;
  const int end = first_attempt + std::min(count, params_.max_attempts - first_attempt);
  for (int attempt = first_attempt; attempt < end; ++attempt) {
    if (const StopReason reason = ptc.Check(); reason != StopReason::kNone) {
      result.status = StatusOf(reason);
      return result;
    }
    ++result.attempts;
    if (attempt == 0) {
      for (int i = 0; i < chain_.size(); ++i)
        q_[i] = std::clamp(start[i], lower_[i], upper_[i]);
    } else {
      for (int i = 0; i < chain_.size(); ++i)
        q_[i] = rng_.Uniform(lower_[i], upper_[i]);
    }
    if (!Descend(target, ptc, &result.iterations)) continue;
    const std::span<const double> q(q_.data(), static_cast<std::size_t>(q_.size()));
    if (validity_ != nullptr && !validity_->IsValid(q)) {
      ++result.rejected;
      continue;
    }
    result.status = PlannerStatus::kExactSolution;
    std::copy(q.begin(), q.end(), out.begin());
    std::tie(result.position_error, result.orientation_error) = PoseError(target, q);
    return result;
  }
  result.status = PlannerStatus::kNoIkSolution;
  return result;
}

}  // namespace ambidex::planning
