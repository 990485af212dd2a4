#pragma once
/// @file
/// Runs MotionBenchMaker problems with Ambidex's planners on the sphere model: Bi-RRT
/// (RRTConnect, exact goal) then shortcut simplification, timed separately. Robot-agnostic: the
/// robot is a URDF plus an end-effector file, the planning joints are the end effector's chain.
/// One validator, one edge validator, one planner and one smoother serve the whole run (the
/// world is swapped per problem), so nothing is allocated per problem but the world and the path.
#include <cstdint>
#include <memory>
#include <span>
#include <string>
#include <vector>

#include "components/motion_planning/path.hpp"
#include "components/motion_planning/planner_status.hpp"
#include "components/motion_planning/rrt_connect.hpp"
#include "components/motion_planning/shortcut_smoother.hpp"
#include "components/motion_planning/state_space.hpp"
#include "framework/robotics/model/chain.hpp"
#include "framework/robotics/model/end_effector_set.hpp"
#include "framework/robotics/model/kinematic_tree.hpp"
#include "framework/robotics/sphere_collision/sphere_state_validator.hpp"
#include "tools/bench/mbm_problems.hpp"
#include "tools/bench/statistics.hpp"

namespace ambidex::bench {

/// Settings of a benchmark run.
struct MbmRunParams {
  double timeout_ms = 1000.0;  ///< planning budget per problem (steady clock)
  std::uint64_t seed = 1;      ///< problem k is planned with seed + k (order independent)
  double edge_spacing = sphere_collision::kDefaultEdgeSpacing;  ///< rad of joint-space L2
  double range = 1.0;  ///< RRTConnect extension step, rad (L2)
  int shortcut_cycles = 300;
  /// 5, not the smoother's 10: simplification was more than half of the total median, and the
  /// paths stay within 10 % of VAMP's published length; see
  /// docs/decisions/009-mbm-shortcut-idle.md.
  int shortcut_idle_cycles = 5;
};

/// The robot of a run: tree, end effectors, sphere model and planning chain.
struct MbmRobot {
  std::shared_ptr<const model::KinematicTree> tree;
  std::shared_ptr<const model::EndEffectorSet> eefs;
  std::shared_ptr<const sphere_collision::SphereRobotModel> spheres;
  std::shared_ptr<const model::Chain> chain;

  /// Loads a URDF and its end-effector file; `eef` empty: the file's first end effector.
  /// @throws ambidex::InputError from the loaders, or if the robot has no sphere model.
  static MbmRobot Load(const std::string& urdf, const std::string& eef_file,
                       const std::string& eef = {});
  /// The C-space of the chain (its joint limits, unweighted).
  planning::StateSpace Space() const;
  /// A validator of the chain's joints against `world`.
  std::unique_ptr<sphere_collision::SphereStateValidator> MakeValidator(
      std::shared_ptr<const sphere_collision::SphereWorld> world) const;
};

/// The outcome of one problem.
struct MbmRecord {
  std::string scene;
  int index = 0;
  bool valid = true;
  bool solved = false;
  planning::PlannerStatus status = planning::PlannerStatus::kTimeout;
  double planning_ms = 0.0;
  double simplify_ms = 0.0;
  double total_ms = 0.0;
  double raw_length = 0.0;  ///< unweighted joint-space L2 length
  double length = 0.0;      ///< after simplification
  std::uint64_t state_checks = 0;
  std::uint64_t planning_checks = 0;   ///< state checks while planning (all attempts)
  std::uint64_t smoothing_checks = 0;  ///< state checks of the shortcut smoother
  std::uint64_t recheck_checks = 0;    ///< state checks of the fine re-check and its repairs
  std::uint64_t planning_edges = 0;    ///< edge checks while planning (all attempts)
  std::uint64_t smoothing_edges = 0;   ///< edge checks of the shortcut smoother
  /// Smoother edge checks ending at a waypoint known valid (each re-checks that state first).
  std::uint64_t smoothing_known_end_edges = 0;
  /// Segments of the simplified path that failed the re-check at half the edge spacing and were
  /// repaired by a local re-plan between their two ends (the returned path always passes it).
  int repaired_segments = 0;
  /// Paths dropped and re-planned from scratch because a local repair failed.
  int rejected_paths = 0;
  planning::Path path;  ///< simplified, start to goal (empty unless solved)
};

/// Plans problems one after the other. Not thread-safe.
class MbmRunner final {
 public:
  /// @throws ambidex::InputError if params are out of range.
  MbmRunner(MbmRobot robot, MbmRunParams params);

  /// Plans `problem` (k is its position in the set, for the seed): Bi-RRT, shortcuts, then a
  /// re-check of the simplified path at half the edge spacing (discrete checking can miss a thin
  /// contact between two checked states). A segment that fails it is repaired in place: Bi-RRT
  /// between its two (valid) ends with edges checked at the fine spacing, spliced in, then a
  /// fine-spacing vertex reduction over the path. Why not re-plan: a failing segment is a near
  /// graze of one obstacle, and a re-plan from scratch costs a whole query and may graze again
  /// (about 2.3 re-plans per problem before). Only when a repair fails is the path dropped and
  /// the problem re-planned within the same budget. The re-check and repairs count as
  /// simplification time. An invalid problem is reported with valid = false and not planned.
  /// @throws ambidex::InputError if the problem's configurations do not fit the chain.
  MbmRecord Run(const MbmProblem& problem, std::size_t k);

  const MbmRobot& robot() const { return robot_; }
  const MbmRunParams& params() const { return params_; }

 private:
  MbmRobot robot_;
  MbmRunParams params_;
  planning::StateSpace space_;
  std::unique_ptr<sphere_collision::SphereStateValidator> states_;
  std::unique_ptr<collision::DiscreteMotionValidator> edges_;
  std::unique_ptr<collision::DiscreteMotionValidator> fine_edges_;  ///< half the spacing
  std::unique_ptr<planning::RRTConnect> planner_;
  std::unique_ptr<planning::ShortcutSmoother> smoother_;
  std::unique_ptr<planning::RRTConnect> repair_planner_;       ///< edges at half the spacing
  std::unique_ptr<planning::ShortcutSmoother> fine_smoother_;  ///< edges at half the spacing
  planning::Path repaired_;                                    ///< scratch of the repair
  std::vector<double> odd_a_, odd_b_;                          ///< scratch of FineValid

  /// True when q_a -> q_b is valid at half the edge spacing, given that it passed the coarse
  /// check (every segment of a smoothed path did): with n coarse steps, the 2n-step lattice
  /// (spacing <= half the edge spacing) holds the n coarse states, so only its n odd states
  /// (the midpoints between coarse states) are checked, as one segment of n steps shifted by half
  /// a step. Why: the fine re-check was a third of the state checks of a solved problem, half of
  /// them repeats of coarse states.
  bool FineValid(planning::ConstState q_a, planning::ConstState q_b);

  /// Repairs every segment of `path` that fails the fine check (see Run); false when a repair
  /// found no path before `ptc` (path then unchanged in meaning, but not fine-valid).
  bool RepairFine(planning::Path& path, const planning::TerminationCondition& ptc, MbmRecord& rec);
};

/// The figures of a group of records (a scene, or all).
struct MbmGroup {
  std::size_t problems = 0;
  std::size_t valid = 0;
  std::size_t solved = 0;
  std::size_t repaired_segments = 0;  ///< segments that failed the fine re-check (repaired)
  std::size_t rejected_paths = 0;     ///< paths whose repair failed (re-planned)
  Summary planning_ms, simplify_ms, total_ms, raw_path_length, path_length;
};

/// Summarises the solved records among `records` whose scene is `scene` (empty: all).
MbmGroup SummarizeGroup(std::span<const MbmRecord> records, const std::string& scene = {});

/// {"solved", "planning_ms", "simplify_ms", "total_ms", "raw_path_length", "path_length"}.
nlohmann::json ToJson(const MbmGroup& g);

}  // namespace ambidex::bench
