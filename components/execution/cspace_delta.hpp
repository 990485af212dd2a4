#pragma once
/// @file
/// Algorithm 1 of the paper (section V-E), ComputeCSpaceDelta: the joint offset Delta q that moves
/// the TCP by a workspace displacement Delta x, by damped pseudoinverse iterations on the chain
/// with an iteration budget (a wall-clock cap only for safety) and the joint limits.
///
/// Why iterate instead of one J^+ step: the visual correction e can be a few centimetres, where
/// the linearisation error of a single step exceeds the millimetre accuracy the correction is for.
/// Why it may fail: near singularities or joint limits the iterations stall; the caller then keeps
/// the last valid Delta q (the paper's rule), so failure is a status, not an exception.
#include <chrono>

#include <Eigen/Core>

#include "framework/robotics/model/chain.hpp"

namespace ambidex::execution {

/// Parameters of ComputeCSpaceDelta.
struct CSpaceDeltaParams {
  /// Step gain k of Delta q = k J^+ (Delta x - achieved), (0, 1].
  double gain = 1.0;
  /// Damping lambda of J^+ = J^T (J J^T + lambda^2 I)^-1 [m]; > 0 keeps singular poses finite.
  double damping = 1e-3;
  /// Success when |achieved - Delta x| <= threshold [m].
  double threshold = 1e-4;
  /// The budget of the paper's TimeOut(), in iterations: deterministic, so the same inputs give
  /// the same Delta q on any machine and under any load (each iteration is one chain Jacobian
  /// and a 3x3 solve).
  int max_iterations = 100;
  /// Wall-clock safety cap only (steady clock) [s]: a loaded machine must not overrun the
  /// control loop. Set well above the iteration budget's time, so it does not decide results.
  double timeout_s = 0.02;

  /// @throws InputError naming the first bad field.
  void Validate() const;
};

/// Reusable solver with preallocated buffers: Compute() does not allocate.
class CSpaceDeltaSolver final {
 public:
  /// @pre `chain` outlives the solver. @throws InputError on invalid params.
  CSpaceDeltaSolver(const model::Chain& chain, CSpaceDeltaParams params = {});

  /// Finds delta_q with TCP(q + delta_q) - TCP(q) = delta_x (positions, in the chain root frame)
  /// within the threshold, keeping q + delta_q inside the joint limits. Locked joints (SetLocked)
  /// keep delta_q = 0: their Jacobian columns are left out of J^+. Real-time safe.
  /// @param q chain-local configuration (size chain.size())
  /// @param delta_x desired TCP displacement [m]
  /// @param delta_q written only on success
  /// @return true on success; false on timeout, iteration cap, or a non-finite input
  bool Compute(const Eigen::Ref<const Eigen::VectorXd>& q, const Eigen::Vector3d& delta_x,
               Eigen::Ref<Eigen::VectorXd> delta_q);

  /// Locks (or unlocks) joint i for the following Compute() calls: a joint the robot cannot move
  /// (blocked at its hard limit) must not be part of the solution, or the other joints would
  /// leave the displacement to it. Real-time safe. @pre 0 <= i < chain.size()
  void SetLocked(int i, bool locked);
  /// Unlocks every joint. Real-time safe.
  void UnlockAll();
  bool locked(int i) const { return locked_[i] != 0; }

  /// Iterations of the last Compute().
  int last_iterations() const { return last_iterations_; }
  /// Remaining |achieved - delta_x| of the last Compute() [m].
  double last_error() const { return last_error_; }
  const CSpaceDeltaParams& params() const { return params_; }

 private:
  const model::Chain* chain_;
  CSpaceDeltaParams params_;
  Eigen::VectorXd q_, step_;
  Eigen::Matrix<double, 6, Eigen::Dynamic> jacobian_;
  Eigen::VectorXi locked_;  ///< 1: joint locked (column removed)
  int num_locked_ = 0;
  int last_iterations_ = 0;
  double last_error_ = 0.0;
};

/// One-shot form of CSpaceDeltaSolver::Compute (allocates its buffers; not real-time safe).
bool ComputeCSpaceDelta(const model::Chain& chain, const Eigen::Ref<const Eigen::VectorXd>& q,
                        const Eigen::Vector3d& delta_x, const CSpaceDeltaParams& params,
                        Eigen::Ref<Eigen::VectorXd> delta_q);

}  // namespace ambidex::execution
