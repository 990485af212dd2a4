#pragma once
/// @file
/// Random-shortcut path smoothing, as the paper does after planning (300 cycles in its
/// evaluation): each cycle picks two random points along the path (by arc length) and, if the
/// straight segment between them is valid, replaces the part of the path between them. A cycle
/// never makes the path longer (a chord is never longer than the arc, by the triangle
/// inequality, and only strict improvements are applied). Smoothing stops early after
/// `max_idle_cycles` cycles without an improvement, then drops redundant waypoints (a waypoint
/// whose neighbours see each other directly; skipped when a vertex pass that just ran to the end
/// has already found every such pair blocked). No segment is checked twice in one call.
#include <cstdint>
#include <vector>

#include "components/motion_planning/path.hpp"
#include "components/motion_planning/planner_status.hpp"
#include "components/motion_planning/random.hpp"
#include "components/motion_planning/state_space.hpp"
#include "components/motion_planning/termination_condition.hpp"
#include "components/motion_planning/validity.hpp"

namespace ambidex::planning {

/// Settings of ShortcutSmoother.
struct ShortcutParams {
  /// Shortcut attempts (the paper's "path smoothing cycles").
  int cycles = 300;
  /// Stop after this many consecutive cycles without a shortening; 0: run all cycles. 10: the
  /// idle tail cost more time than it saved length; see docs/decisions/003-smoother-idle-stop.md.
  int max_idle_cycles = 10;
  /// Remove redundant waypoints after the shortcut cycles.
  bool remove_redundant = true;
  /// Before the random cycles, join each waypoint to the farthest later waypoint it sees
  /// directly (greedy vertex reduction). Why: a planner's path has few waypoints, and the long
  /// vertex-to-vertex shortcuts give most of the shortening in a few edge checks without adding
  /// waypoints, so the random cycles that follow only polish.
  bool greedy_vertices = true;
  /// A random shortcut is only checked when it saves at least this fraction of the path length
  /// (checking a chord costs about its length; tiny savings are not worth the check; see
  /// docs/decisions/003-smoother-idle-stop.md).
  double min_relative_gain = 0.01;
  /// Chance per cycle that the shortcut is partial: only a random subset of the joints is
  /// interpolated between the two points, the other joints keep their course (Geraerts &
  /// Overmars' partial shortcut, OMPL's shortcutPath). Why: a full chord is blocked whenever the
  /// whole-arm straight line grazes an obstacle, but a path that detours in a few joints only
  /// (an elbow lifted around a box) still shortens in the others. Off by default: the small gain
  /// costs much simplification time; see docs/decisions/005-partial-shortcuts-off.md.
  double partial_probability = 0.0;
  /// After the random cycles, run the greedy vertex pass again on the shortened path (the
  /// shortcut points of the cycles are new vertices that may now see farther ones).
  bool final_vertex_pass = true;
  /// Seed of the smoother's random generator.
  std::uint64_t seed = 1;

  /// @throws ambidex::InputError naming the field if a value is out of range.
  void Validate() const;
};

/// What a smoothing call did.
struct SmoothResult {
  /// kExactSolution when it ran to the end; kTimeout / kCancelled if `ptc` stopped it early (the
  /// path is still valid and no longer than before).
  PlannerStatus status = PlannerStatus::kExactSolution;
  double raw_length = 0.0;
  double length = 0.0;
  int cycles = 0;
  int shortcuts = 0;
  std::size_t removed_waypoints = 0;
  std::size_t greedy_removed = 0;  ///< waypoints removed by the greedy vertex pass(es)
  int partial_shortcuts = 0;       ///< applied shortcuts that moved only a subset of the joints
  std::uint64_t edge_checks = 0;   ///< motion checker calls
  /// Of those, the calls whose end state is already known valid (a waypoint of the path): the
  /// vertex passes, the redundant-waypoint pass and a shortcut's last piece. Why count them: a
  /// MotionChecker checks the end state too, so each of these re-checks one valid state.
  std::uint64_t known_end_checks = 0;
};

/// Shortens valid paths with random shortcuts. Not thread-safe; one instance per thread.
class ShortcutSmoother final {
 public:
  /// @param motion_checker checks every shortcut; must outlive the smoother.
  /// @throws ambidex::InputError if params are invalid.
  ShortcutSmoother(const StateSpace& space, MotionChecker& motion_checker,
                   ShortcutParams params = {});

  /// Smooths `path` in place. @pre `path` is valid under the motion checker.
  /// @throws ambidex::InputError if the path's dimension differs from the space's.
  SmoothResult Smooth(Path& path, const TerminationCondition& ptc = {});

  /// Removes every waypoint whose two neighbours are joined by a valid segment, and repeated
  /// waypoints; returns how many were removed.
  std::size_t RemoveRedundantWaypoints(Path& path, const TerminationCondition& ptc = {});

  /// Greedy vertex reduction: from the first waypoint, joins each waypoint to the farthest later
  /// waypoint reachable by a valid segment (tried from the far end), dropping those between.
  /// Returns how many waypoints were removed. Allocation-free.
  std::size_t ReduceVertices(Path& path, const TerminationCondition& ptc = {});

  void Seed(std::uint64_t seed) { rng_.Seed(seed); }

 private:
  void UpdateCumulativeLengths(const Path& path);
  std::size_t SegmentAt(double s) const;
  /// Tries one partial shortcut between arc lengths s1 < s2 on segments i1 < i2 (qa_ and qb_
  /// hold the points at s1 and s2) over the joints set in mask_; applies it and returns true when
  /// it is shorter by more than `min_gain` and every new segment is valid.
  bool TryPartial(Path& path, double s1, double s2, std::size_t i1, std::size_t i2,
                  double min_gain);
  /// ReduceVertices; with `use_known`, skips the pairs of known_ waypoints (already found
  /// blocked). Sets `complete` when it ran to the end (not stopped by `ptc`).
  std::size_t VertexPass(Path& path, const TerminationCondition& ptc, bool use_known,
                         bool& complete);
  /// RemoveRedundantWaypoints; with `pairs_known_blocked` (the path is what a complete vertex
  /// pass left), only removes repeated waypoints unless that shifted the pairs.
  std::size_t RemoveRedundant(Path& path, const TerminationCondition& ptc,
                              bool pairs_known_blocked);

  StateSpace space_;
  MotionChecker& motion_checker_;
  ShortcutParams params_;
  Rng rng_;
  std::vector<double> cumulative_;
  std::vector<double> qa_;
  std::vector<double> qb_;
  std::vector<double> qc_;
  std::vector<char> mask_;
  Path scratch_;
  /// Per waypoint: 1 when it survived a complete first vertex pass. Why: that pass checked every
  /// pair of its survivors that are not neighbours and found it blocked; two survivors never
  /// become neighbours again (a shortcut only removes what lies between its ends), so the final
  /// vertex pass skips those pairs instead of checking them again (same answers, fewer checks).
  std::vector<char> known_;
  std::vector<char> known_scratch_;
  /// The motion checker, counted into `edge_checks_` (and `known_end_checks_` when `to` is a
  /// waypoint already known valid).
  bool Check(ConstState from, ConstState to, bool to_known) {
    ++edge_checks_;
    if (to_known) ++known_end_checks_;
    return motion_checker_.IsValid(from, to);
  }
  std::uint64_t edge_checks_ = 0;
  std::uint64_t known_end_checks_ = 0;
};

}  // namespace ambidex::planning
