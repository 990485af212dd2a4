#pragma once
/// @file
/// The OMPL peer of `ambidex bench mbm --peer ompl` (OMPL code: OmplRrtConnect, ompl_rrt.hpp):
/// OMPL's RRTConnect and PathSimplifier on the same problems, with Ambidex's own sphere
/// StateValidator and edge MotionValidator behind OMPL's interfaces, so the two planners differ
/// only in planning and simplification code.
///
/// Equal terms, on purpose: the state space is an ompl::base::RealVectorStateSpace with the
/// chain's joint limits (its distance is the same unweighted joint-space L2 as ours), the
/// RRTConnect range is MbmRunParams::range, edges go through our DiscreteMotionValidator at
/// MbmRunParams::edge_spacing (not OMPL's longest-valid-segment fraction), simplification is
/// reduceVertices() then shortcutPath() (OMPL's defaults; no B-spline smoothing, which would
/// change the path length the benchmark reports), and the simplified path gets the same re-check
/// at half the edge spacing as ours, counted as simplification time.
///
/// With OmplEdges::kOmplStates (`--peer ompl-states`) OMPL checks edges itself, state by state
/// through our StateValidator (ompl_rrt.hpp), as an OMPL user would; the re-check at half the
/// spacing stays ours (the same acceptance test for every planner).
///
/// Compiled only when OMPL is found (AMBIDEX_HAVE_OMPL). OMPL's headers stay in the .cpp.
#include <cstddef>
#include <memory>

#include "tools/bench/mbm_problems.hpp"
#include "tools/bench/mbm_runner.hpp"
#include "tools/bench/ompl_rrt.hpp"

namespace ambidex::bench {

/// Plans problems with OMPL, one after the other. Not thread-safe.
///
/// Determinism: OMPL draws every generator's seed from one process-wide sequence, set once per
/// process with ompl::RNG::setSeed(params.seed) before the first peer exists; a given command
/// (same problem list, same order, same seed) therefore gives the same paths, but unlike
/// MbmRunner a problem's result depends on the problems planned before it in the process.
class OmplPeer final {
 public:
  /// Silences OMPL's console output and seeds OMPL (first peer of the process only).
  /// @throws ambidex::InputError if params are out of range.
  OmplPeer(const MbmRobot& robot, MbmRunParams params, OmplEdges edges = OmplEdges::kOurs);
  ~OmplPeer();
  OmplPeer(const OmplPeer&) = delete;
  OmplPeer& operator=(const OmplPeer&) = delete;

  /// Plans `problem` (k: its position in the set) like MbmRunner::Run(): RRTConnect within
  /// params.timeout_ms (steady clock), simplification, re-check at half the edge spacing
  /// (a failing path is re-planned within the same budget). Invalid problems are not planned.
  /// @throws ambidex::InputError if the problem's configurations do not fit the chain.
  MbmRecord Run(const MbmProblem& problem, std::size_t k);

  /// The seed OMPL's process-wide generator got (from the first peer of the process).
  static std::uint64_t ProcessSeed();

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace ambidex::bench
