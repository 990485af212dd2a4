#pragma once
/// @file
/// The two robot-agnostic validity interfaces the planners use (after OMPL's StateValidityChecker
/// and MotionValidator). Planners, IK and smoothing only see these, never a robot, a scene or a
/// collision library, so ARMAR-III and the Panda go through the same planning code.
///
/// Both are stateful (they count checks and keep scratch buffers) and not thread-safe: every
/// planning thread uses its own instances (StateValidator::Clone()).
#include <cstdint>
#include <memory>
#include <span>

namespace ambidex::collision {

/// Answers whether one configuration of a fixed set of joints is valid (within the robot's
/// collision rules: no robot-world or self collision beyond the allowed ones).
class StateValidator {
 public:
  virtual ~StateValidator() = default;

  /// Checks one configuration. Counts one state check. Real-time safe (no allocation).
  /// @param q joint values, size dof(), in the validator's own joint order.
  /// @pre q.size() == dof().
  virtual bool IsValid(std::span<const double> q) = 0;

  /// Number of joints a configuration has.
  virtual std::size_t dof() const = 0;

  /// State checks (IsValid calls, including those made by a MotionValidator) since construction
  /// or the last ResetCounters().
  virtual std::uint64_t state_checks() const = 0;

  /// Sets state_checks() back to zero.
  virtual void ResetCounters() = 0;

  /// An independent copy (own scratch buffers and counters, same rules) for another thread.
  /// Not real-time safe.
  virtual std::unique_ptr<StateValidator> Clone() const = 0;
};

/// A StateValidator that can also prove a neighbourhood of a state free (clearance-aware edge
/// checking). Why: a backend that knows distances (spheres) can bound how far any robot point
/// moves per unit of joint motion, so one check of a state with clearance c proves every state
/// within c / (motion bound) along a direction free, and an edge validator can skip those states
/// instead of checking each one at the fixed resolution.
class ClearanceValidator : public StateValidator {
 public:
  /// Checks q exactly as IsValid does (one state check, same answer). When q is valid, also
  /// returns tau in [0, cap] such that every state q + s * d with |s| <= tau is free of the
  /// collisions IsValid checks (joint limits excluded: the caller stays inside a box of valid
  /// limits); a negative value when q is invalid. Real-time safe (no allocation).
  /// @param d a joint-space direction (size dof()), typically q_b - q_a of an edge.
  /// @param cap the largest tau of interest, >= 0 (the backend may stop looking beyond it).
  virtual double FreeRadius(std::span<const double> q, std::span<const double> d, double cap) = 0;
};

/// A StateValidator that checks the discrete states of one segment together. Why: neighbouring
/// states of an edge share most of the work (a robot-world backend culls the pairs that no state
/// of a block can touch once per block, VAMP-style), so a whole edge costs much less than its
/// states checked one by one. DiscreteMotionValidator uses it when the state validator has it.
class SegmentValidator : public StateValidator {
 public:
  /// True when every state q_k = q_a + (k / n) (q_b - q_a), k = 1..n, is valid, each with exactly
  /// IsValid's answer (q_k computed as `q_a[i] + (k * (1.0 / n)) * (q_b[i] - q_a[i])`, q_n = q_b).
  /// Checks q_b first and the other states coarse to fine or in blocks, and stops at the first
  /// invalid state. Counts every state it checks (state_checks()) and adds them to `checked`.
  /// Real-time safe (no allocation).
  /// @pre q_a.size() == q_b.size() == dof(); n >= 1.
  virtual bool SegmentValid(std::span<const double> q_a, std::span<const double> q_b, std::size_t n,
                            std::size_t& checked) = 0;
};

/// Answers whether the straight joint-space segment between two configurations is valid.
class MotionValidator {
 public:
  virtual ~MotionValidator() = default;

  /// Checks the segment from q_a to q_b, q_b included and q_a assumed valid (the planner checked
  /// it when it added it). Real-time safe (no allocation).
  /// @pre q_a.size() == q_b.size() == the validator's dof.
  virtual bool IsValid(std::span<const double> q_a, std::span<const double> q_b) = 0;
};

}  // namespace ambidex::collision
