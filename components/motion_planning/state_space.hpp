#pragma once
/// @file
/// The configuration space a planner searches: a box of joint intervals with an (optionally
/// weighted) Euclidean metric and straight-line interpolation. It knows nothing about robots:
/// a chain of any robot becomes a StateSpace from its joint limits, so ARMAR-III, the Panda or a
/// synthetic 2-D problem all go through the same planner code.
#include <cstddef>
#include <span>
#include <string>
#include <vector>

#include "components/motion_planning/random.hpp"

namespace ambidex::planning {

/// A configuration, as a read-only view of `dimension()` doubles.
using ConstState = std::span<const double>;
/// A configuration to write into.
using MutableState = std::span<double>;

/// A bounded real vector space with the metric d(a, b) = sqrt(sum_i w_i (a_i - b_i)^2).
class StateSpace final {
 public:
  /// A space with per-joint bounds [lower_i, upper_i] and weights (empty: all 1).
  /// @param names optional joint names (for messages and results); empty or one per joint.
  /// @throws ambidex::InputError if sizes differ, the dimension is 0, a bound is not finite,
  ///         lower_i > upper_i, or a weight is not > 0.
  StateSpace(std::vector<double> lower, std::vector<double> upper, std::vector<double> weights = {},
             std::vector<std::string> names = {});

  /// The cube [lo, hi]^dimension with unit weights.
  static StateSpace Cube(std::size_t dimension, double lo, double hi);

  std::size_t dimension() const { return lower_.size(); }
  const std::vector<double>& lower() const { return lower_; }
  const std::vector<double>& upper() const { return upper_; }
  /// Per-joint weights of the metric (all 1 when unweighted).
  const std::vector<double>& weights() const { return weights_; }
  bool weighted() const { return weighted_; }
  const std::vector<std::string>& names() const { return names_; }

  /// The squared metric distance. @pre a.size() == b.size() == dimension().
  double DistanceSquared(ConstState a, ConstState b) const;
  /// The metric distance.
  double Distance(ConstState a, ConstState b) const;
  /// max_i |a_i - b_i|, the joint step that edge checking resolves (unweighted).
  static double MaxJointDistance(ConstState a, ConstState b);

  /// out = a + t (b - a); `out` may alias `a` or `b`. @pre t in [0, 1].
  void Interpolate(ConstState a, ConstState b, double t, MutableState out) const;

  /// Draws a uniform configuration inside the bounds.
  void SampleUniform(Rng& rng, MutableState out) const;

  /// True when every coordinate is finite and within its bounds (inclusive).
  bool SatisfiesBounds(ConstState q) const;

  /// Clamps every coordinate into its bounds.
  void EnforceBounds(MutableState q) const;

  /// Throws ambidex::InputError naming `what` unless q has dimension() finite coordinates.
  void CheckDimension(ConstState q, const char* what) const;

 private:
  std::vector<double> lower_;
  std::vector<double> upper_;
  std::vector<double> weights_;
  std::vector<std::string> names_;
  bool weighted_ = false;
};

}  // namespace ambidex::planning
