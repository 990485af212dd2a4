#include "components/execution/cspace_delta.hpp"

#include <cmath>
#include <limits>

#include <Eigen/Cholesky>
#include <Eigen/Geometry>

#include "framework/common/check.hpp"

namespace ambidex::execution {

void CSpaceDeltaParams::Validate() const {
  AMBIDEX_THROW_UNLESS(std::isfinite(gain) && gain > 0.0 && gain <= 1.0, InputError,
                       "CSpaceDeltaParams.gain = {}: must be in (0, 1]", gain);
  AMBIDEX_THROW_UNLESS(std::isfinite(damping) && damping >= 0.0, InputError,
                       "CSpaceDeltaParams.damping = {}: must be finite and >= 0", damping);
  AMBIDEX_THROW_UNLESS(std::isfinite(threshold) && threshold > 0.0, InputError,
                       "CSpaceDeltaParams.threshold = {}: must be finite and > 0", threshold);
  AMBIDEX_THROW_UNLESS(std::isfinite(timeout_s) && timeout_s > 0.0, InputError,
                       "CSpaceDeltaParams.timeout_s = {}: must be finite and > 0", timeout_s);
  AMBIDEX_THROW_UNLESS(max_iterations >= 1, InputError,
                       "CSpaceDeltaParams.max_iterations = {}: must be >= 1", max_iterations);
}

CSpaceDeltaSolver::CSpaceDeltaSolver(const model::Chain& chain, CSpaceDeltaParams params)
    : chain_(&chain), params_(params) {
  params_.Validate();
  q_ = Eigen::VectorXd::Zero(chain.size());
  step_ = Eigen::VectorXd::Zero(chain.size());
  jacobian_ = Eigen::Matrix<double, 6, Eigen::Dynamic>::Zero(6, chain.size());
  locked_ = Eigen::VectorXi::Zero(chain.size());
}

void CSpaceDeltaSolver::SetLocked(int i, bool locked) {
  AMBIDEX_ASSERT(i >= 0 && i < locked_.size());
  locked_[i] = locked ? 1 : 0;
  num_locked_ = locked_.sum();
}

void CSpaceDeltaSolver::UnlockAll() {
  locked_.setZero();
  num_locked_ = 0;
}

bool CSpaceDeltaSolver::Compute(const Eigen::Ref<const Eigen::VectorXd>& q,
                                const Eigen::Vector3d& delta_x,
                                Eigen::Ref<Eigen::VectorXd> delta_q) {
  using Clock = std::chrono::steady_clock;
  const auto deadline = Clock::now() + std::chrono::duration_cast<Clock::duration>(
                                           std::chrono::duration<double>(params_.timeout_s));
  last_iterations_ = 0;
  last_error_ = std::numeric_limits<double>::infinity();
  if (q.size() != chain_->size() || delta_q.size() != chain_->size() || !q.allFinite() ||
      !delta_x.allFinite())
    return false;
  const Eigen::VectorXd& lower = chain_->lower_limits();
  const Eigen::VectorXd& upper = chain_->upper_limits();
  const double lambda2 = params_.damping * params_.damping;

  Eigen::Isometry3d pose;
  // A locked joint's column is removed from J (J^+ then never moves it).
  const auto lock_columns = [this] {
    if (num_locked_ == 0) return;
    for (int i = 0; i < locked_.size(); ++i)
      if (locked_[i] != 0) jacobian_.col(i).setZero();
  };
  chain_->Jacobian(q, jacobian_, &pose);  // line 1: x_start = FK(q)
  lock_columns();
  const Eigen::Vector3d x_start = pose.translation();
  q_ = q;  // line 2
  Eigen::Vector3d achieved = Eigen::Vector3d::Zero();
  for (;;) {
    // Line 8 (checked first so a zero displacement succeeds at once).
    const Eigen::Vector3d residual = delta_x - achieved;
    last_error_ = residual.norm();
    if (last_error_ <= params_.threshold) {
      delta_q = q_ - q;
      return true;
    }
    if (last_iterations_ >= params_.max_iterations || Clock::now() >= deadline) return false;
    ++last_iterations_;
    // Line 4 on the remaining displacement: dq = k J^T (J J^T + lambda^2 I)^-1 residual.
    const auto linear = jacobian_.topRows<3>();
    Eigen::Matrix3d jjt = linear * linear.transpose();
    jjt.diagonal().array() += lambda2;
    const Eigen::Vector3d y = jjt.ldlt().solve(residual);
    step_.noalias() = params_.gain * (linear.transpose() * y);
    q_ += step_;  // line 5, inside the joint limits
    q_ = q_.cwiseMax(lower).cwiseMin(upper);
    if (num_locked_ > 0) {
      for (int i = 0; i < locked_.size(); ++i)
        if (locked_[i] != 0) q_[i] = q[i];  // exactly where it is, even outside the limits
    }
    chain_->Jacobian(q_, jacobian_, &pose);  // line 6
    lock_columns();
    achieved = pose.translation() - x_start;  // line 7
  }
}

bool ComputeCSpaceDelta(const model::Chain& chain, const Eigen::Ref<const Eigen::VectorXd>& q,
                        const Eigen::Vector3d& delta_x, const CSpaceDeltaParams& params,
                        Eigen::Ref<Eigen::VectorXd> delta_q) {
  CSpaceDeltaSolver solver(chain, params);
  return solver.Compute(q, delta_x, delta_q);
}

}  // namespace ambidex::execution
