#pragma once
/// @file
/// Edge validation at a fixed resolution: the straight segment q_a -> q_b is cut into the fewest
/// equal steps that keep every step within `max_step`, and the states are checked coarse to fine
/// (q_b first, then the midpoint, then the quarter points, ...: bisection, a van der Corput-like
/// order of the step indices). A blocked edge is usually found after a handful of checks instead of
/// after walking up to the obstacle, and every state at the resolution is still checked before an
/// edge is accepted. A SegmentValidator (RobotStateValidator) gets the whole edge instead: it
/// checks q_b and the coarsest points first, then the rest in blocks, with the same answer.
#include <cstddef>
#include <cstdint>
#include <span>
#include <vector>

#include "framework/robotics/collision/validator.hpp"

namespace ambidex::collision {

/// How the length of one step is measured.
enum class StepMetric {
  kMaxAbs,  ///< the largest single-joint change (0.01 rad in grasp plans: docs/cli.md)
  kL2,      ///< the joint-space Euclidean length (MotionBenchMaker: 1/32 rad of L2 length)
};

/// Settings of a DiscreteMotionValidator.
struct DiscreteMotionValidatorParams {
  double max_step = 0.01;  ///< radians (or metres for prismatic joints), > 0
  StepMetric metric = StepMetric::kMaxAbs;
  /// Use the state validator's clearance when it is a ClearanceValidator. Off by default: in
  /// close clutter the configuration-free bound proves too little for its cost; see
  /// docs/decisions/010-clearance-edge-checks.md.
  bool use_clearance = false;
  /// The lattice is max_step / 2^refine_levels (0..8): each max_step interval is bisected this
  /// many times, so the checked states contain those of the plain max_step check.
  int refine_levels = 0;
  /// Hand whole edges to the state validator when it is a SegmentValidator (same answer, states
  /// checked in blocks that share the broad phase). Off: every state through IsValid.
  bool use_segments = true;
};

/// Calls f(k) for k = n, then for every k in 1..n-1 in bisection order: n/2, then the midpoints
/// of both halves, then of the four quarters, ... (the midpoints of level d are
/// floor((2i+1) n / 2^(d+1)); a midpoint equal to an end of its interval is skipped, being already
/// visited). Each index exactly once; stops early and returns false when f returns false.
/// O(n) time, no memory. Real-time safe.
template <typename F>
bool ForEachCoarseToFine(std::size_t n, F&& f) {
  if (n == 0) return true;
  if (!f(n)) return false;
  for (std::size_t intervals = 1; intervals < n; intervals *= 2) {
    for (std::size_t i = 0; i < intervals; ++i) {
      const std::size_t lo = i * n / intervals, hi = (i + 1) * n / intervals;
      const std::size_t mid = (2 * i + 1) * n / (2 * intervals);
      if (lo < mid && mid < hi && !f(mid)) return false;
    }
  }
  return true;
}

/// A MotionValidator that checks discrete states of the segment with a StateValidator.
class DiscreteMotionValidator final : public MotionValidator {
 public:
  /// @param states the state validator (not owned; must outlive this object, same thread).
  /// @throws ambidex::InputError if params.max_step is not > 0.
  explicit DiscreteMotionValidator(StateValidator& states,
                                   DiscreteMotionValidatorParams params = {});

  bool IsValid(std::span<const double> q_a, std::span<const double> q_b) override;

  /// Number of states IsValid(q_a, q_b) checks when the edge is free (steps of the segment).
  std::size_t Steps(std::span<const double> q_a, std::span<const double> q_b) const;

  /// True when IsValid uses the state validator's clearance.
  bool clearance_aware() const { return clearance_ != nullptr; }
  /// True when IsValid hands edges to the state validator's SegmentValid.
  bool segment_aware() const { return segments_ != nullptr; }

  /// Edges checked, and states checked by the last IsValid call.
  std::uint64_t motions_checked() const { return motions_checked_; }
  std::size_t last_states_checked() const { return last_states_checked_; }

  const DiscreteMotionValidatorParams& params() const { return params_; }

 private:
  bool IsValidWithClearance(std::span<const double> q_a, std::span<const double> q_b);

  StateValidator& states_;
  ClearanceValidator* clearance_ = nullptr;  // states_ when it supports clearance and it is used
  SegmentValidator* segments_ = nullptr;     // states_ when it checks segments and it is used
  DiscreteMotionValidatorParams params_;
  std::vector<double> d_;  // q_b - q_a
  std::vector<double> q_;  // interpolated state, size dof
  std::uint64_t motions_checked_ = 0;
  std::size_t last_states_checked_ = 0;
};

}  // namespace ambidex::collision
