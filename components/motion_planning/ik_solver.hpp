#pragma once
/// @file
/// The probabilistic IK solver of IK-RRT (Vahrenkamp et al.): damped-least-squares iterations
/// from a given configuration, then random restarts within the joint limits until an attempt or
/// time budget runs out. A joint at a limit that a step would push further is held for that step
/// (its Jacobian column removed, the step solved again), so a descent towards a pose at the edge
/// of the workspace keeps moving the other joints instead of stalling at the stop
/// (docs/decisions/018-ik-holds-joints-at-limits.md). It returns only configurations inside the
/// joint limits that a validity callback (typically the collision checker) accepts, so every
/// solution can become a goal node of a planner directly.
///
/// Robot-agnostic: it works on any model::Chain (one arm of ARMAR-III, the hip plus an arm, a
/// Panda arm). Targets are TCP poses in the chain's root link frame; converting a world pose is
/// the caller's job (it knows where the chain root is). Allocation-free after construction.
#include <cstdint>
#include <vector>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "components/motion_planning/planner_status.hpp"
#include "components/motion_planning/random.hpp"
#include "components/motion_planning/state_space.hpp"
#include "components/motion_planning/termination_condition.hpp"
#include "components/motion_planning/validity.hpp"
#include "framework/robotics/model/chain.hpp"

namespace ambidex::planning {

/// Settings of IkSolver.
struct IkParams {
  double position_tolerance = 1e-3;     ///< m, distance of TCP origins
  double orientation_tolerance = 0.02;  ///< rad, angle of the relative rotation
  /// The first from the seed configuration, then restarts. 25: with held joints (see above) a
  /// reachable grasp of a generated kitchen needs one attempt nearly always and at most about 20;
  /// an unreachable one spends all (docs/decisions/018-ik-holds-joints-at-limits.md).
  int max_attempts = 25;
  int max_iterations = 60;          ///< DLS iterations per attempt
  double damping = 0.02;            ///< lambda of (J J^T + lambda^2 I)
  double max_step = 0.3;            ///< rad (or m), the largest joint change per iteration
  double orientation_weight = 0.3;  ///< m per rad: how orientation errors count against position
  /// Solutions keep this far inside every finite joint limit (a joint with a narrower range: its
  /// middle) [rad], >= 0. Why: a goal at a joint stop leaves an execution that corrects the goal
  /// in joint space (visual correction's Delta q) no room on that side, and the joint stalls
  /// (docs/decisions/021-ik-limit-margin.md).
  double limit_margin = 0.0;
  std::uint64_t seed = 1;

  /// @throws ambidex::InputError naming the field if a value is out of range.
  void Validate() const;
};

/// The outcome of one IK query.
struct IkResult {
  /// kExactSolution, kNoIkSolution (budget spent), kTimeout or kCancelled.
  PlannerStatus status = PlannerStatus::kNoIkSolution;
  std::vector<double> q;  ///< chain-local solution when status is kExactSolution
  int attempts = 0;
  int iterations = 0;
  /// Attempts that converged but were rejected by the validity callback.
  int rejected = 0;
  double position_error = 0.0;     ///< m, of the returned solution
  double orientation_error = 0.0;  ///< rad, of the returned solution
};

/// Damped-least-squares IK with random restarts for one chain. Not thread-safe; one per thread.
class IkSolver final {
 public:
  /// @param chain the chain; must outlive the solver.
  /// @param validity optional checker of chain-local configurations; must outlive the solver.
  /// @throws ambidex::InputError if params are invalid.
  explicit IkSolver(const model::Chain& chain, IkParams params = {},
                    StateChecker* validity = nullptr);

  /// Finds a configuration whose TCP pose (chain root frame) matches `target` within the
  /// tolerances, starting from `start` (chain-local), within limits and valid.
  /// @throws ambidex::InputError if start has the wrong size.
  IkResult Solve(const Eigen::Isometry3d& target, ConstState start,
                 const TerminationCondition& ptc = {});

  /// As Solve(), but writes the solution into `out` (chain-local) and leaves IkResult::q empty:
  /// allocation-free, for planner loops. `out` is unspecified unless the status is success.
  /// @pre out.size() == chain().size().
  IkResult SolveInto(const Eigen::Isometry3d& target, ConstState start, MutableState out,
                     const TerminationCondition& ptc = {});

  /// As SolveInto(), but makes only the attempts with indices [first_attempt, first_attempt +
  /// count) of the max_attempts budget (clipped to it): attempt 0 descends from `start`, every
  /// other one from a random restart. SolveInto() is SolveAttempts(..., 0, max_attempts). Why:
  /// a caller that has other targets to try (IK-RRT's grasps) can make the cheap descent from the
  /// start first and spend the restarts on a target only when the others failed too.
  IkResult SolveAttempts(const Eigen::Isometry3d& target, ConstState start, MutableState out,
                         const TerminationCondition& ptc, int first_attempt, int count);

  /// Position (m) and orientation (rad) error of `q` against `target`.
  std::pair<double, double> PoseError(const Eigen::Isometry3d& target, ConstState q) const;

  void Seed(std::uint64_t seed) { rng_.Seed(seed); }
  const IkParams& params() const { return params_; }
  const model::Chain& chain() const { return chain_; }
  void set_validity(StateChecker* validity) { validity_ = validity; }

 private:
  /// DLS from q_; true when it converged within the tolerances (q_ stays within limits).
  bool Descend(const Eigen::Isometry3d& target, const TerminationCondition& ptc, int* iterations);

  const model::Chain& chain_;
  IkParams params_;
  StateChecker* validity_;
  Rng rng_;
  Eigen::VectorXd lower_;
  Eigen::VectorXd upper_;
  Eigen::VectorXd q_;
  Eigen::VectorXd dq_;
  Eigen::Matrix<double, 6, Eigen::Dynamic> jacobian_;
};

}  // namespace ambidex::planning
