#pragma once
/// @file
/// The grasping problem of a scene file, ready for MultiEEF-RRT: the robot, its end effectors and
/// start configuration, and for every selected end effector a fresh EefTask (chain, its own
/// collision checker with the hand's contact geometry allowed to touch the target, edge
/// validator, grasp poses in the chain root frame). `ambidex plan` and `ambidex bench plan` both
/// set up their queries here, so a benchmark measures exactly what the plan command runs.
///
/// Why tasks are rebuilt per query: MultiEefRrt wants one owned clone per task, and a checker
/// counts its checks; building fresh ones keeps every query independent (same seed, same result,
/// whatever ran before). The setup is not part of the planner's timings.
///
/// This and grasp_check.hpp (which it uses to refuse palm-inside grasps) are the only files of
/// ambidex_planning that link collision and scene code; the planners themselves see validity
/// only through the interfaces of framework/robotics/collision/validator.hpp.
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "components/motion_planning/multi_eef_rrt.hpp"
#include "components/motion_planning/state_space.hpp"
#include "framework/robotics/model/end_effector_set.hpp"
#include "framework/robotics/model/kinematic_tree.hpp"
#include "framework/robotics/scene/scene.hpp"

namespace ambidex::planning {

/// How to turn a scene into a planning problem.
struct GraspProblemParams {
  std::string eef = "any";  ///< "any": every end effector with grasps; else one end effector
  std::string grasp;        ///< empty: all grasps; else only this one (needs one end effector)
  bool hip = false;         ///< chains with the hip joints in front of the arm
  /// Chains with the platform's joints in front of the hip and the arm (paper, section III: far
  /// objects): the robot is loaded with the end-effector file's planar base (planar_base.hpp),
  /// whose joints start at 0, so that odom is the base at the start. The platform's dofs weigh
  /// in the metric as the distance they move the hand (PlatformWeights).
  bool platform = false;
  /// Safety margins of the planner's checker (m). Edges are checked at edge_resolution steps; the
  /// margin keeps thin collisions between two checked states out of the result (an arm point
  /// moves a few mm per half step), so paths also pass a margin-free check at a finer resolution.
  double world_margin = 0.01;
  double self_margin = 0.005;
  /// Paths keep at least this distance from every body that is not the target (clearance.hpp:
  /// those bodies grow by clearance - world_margin) [m], >= world_margin. The default adds
  /// nothing to the margin: more lifted no more often and planned slower; see
  /// docs/decisions/008-clearance-default.md.
  double clearance = 0.01;
  double edge_resolution = 0.01;  ///< rad, max joint step of edge checks
  /// Paths end with a straight line of the TCP along its approach axis from a pre-grasp this far
  /// back from the grasp (approach_line.hpp; the tasks' EefTask::approach) [m], in [0, 0.3]; 0:
  /// no approach line, the path ends where the planner's tree reached the IK solution. See
  /// docs/decisions/020-pre-grasp-approach.md.
  double approach_distance = 0.05;
  /// IK solutions (the path's goal and its approach line) keep this far inside every joint limit
  /// (IkParams::limit_margin) [rad], in [0, 0.2]. See docs/decisions/021-ik-limit-margin.md.
  double ik_limit_margin = 0.05;
  /// Clearance-based edge checks (collision::ChainMotionBounds into the validator): states a
  /// checked state's clearance proves free are skipped. Same answers either way.
  bool clearance_edges = true;
  /// Refuse the grasps that no arm configuration reaches before any IK: beyond the chain's reach,
  /// or with the hand in another body (Refusal::kOutOfReach, kBlocked). The grasps inside the
  /// target (kInTarget) are refused either way. Conservative, allowing for the IK's default
  /// tolerances: the same grasps stay reachable either way (the plans of a seed may differ, as the
  /// planner draws from fewer grasps); off only to compare or to check the refusals
  /// (docs/decisions/017-refuse-unreachable-grasps.md).
  bool refuse_unreachable = true;

  /// @throws ambidex::InputError naming the field if a value is out of range.
  void Validate() const;
};

/// One query: seed, budget and planner settings.
struct GraspQuery {
  std::uint64_t seed = 1;
  double timeout_ms = 5000;  ///< steady wall clock
  int shortcuts = 300;       ///< smoothing cycles; 0: none
  /// Stop smoothing after this many cycles without a gain (ShortcutParams::max_idle_cycles),
  /// and check only shortcuts that save at least this fraction of the length
  /// (ShortcutParams::min_relative_gain). 20 and 0.03 for grasping (the smoother's defaults are
  /// 10 and 0.01): chords saving 1-3 % were most of the failed checks; see
  /// docs/decisions/004-grasp-smoothing-settings.md.
  int shortcut_idle = 20;
  double shortcut_min_gain = 0.03;
  /// Chance per smoothing cycle of a partial (joint-subset) shortcut (ShortcutParams).
  double partial_shortcuts = ShortcutParams{}.partial_probability;
  int threads = 0;  ///< TBB concurrency; 0: TBB's default
  /// Try every allowed grasp of the winning hand after smoothing (MultiEefParams::goal_choice).
  bool goal_choice = MultiEefParams{}.goal_choice;
  /// IK attempt rounds of each task (IkRrtParams::ik_attempts_growth).
  int ik_attempts_growth = IkRrtParams{}.ik_attempts_growth;

  /// @throws ambidex::InputError naming the option if a value is out of range.
  void Validate() const;
};

/// What one query returns: the planner's result plus the collision checks of all tasks.
struct GraspQueryResult {
  MultiEefResult plan;
  std::uint64_t collision_checks = 0;
};

/// Why the planner never tries a grasp. Each holds for every arm configuration, so no IK
/// solution of the grasp can be valid, and telling it before planning saves the IK restarts.
enum class Refusal {
  /// Non-contact hand geometry (the palm) comes within the world margin of the target: a mistake
  /// in the scene file (grasp_check.hpp). The hand moves rigidly with the TCP.
  kInTarget,
  /// The hand at the grasp comes within the world margin of another body (clutter, a wall).
  kBlocked,
  /// The grasp's TCP lies beyond the chain's reach (model::TipReach).
  kOutOfReach,
};

/// A grasp the planner never tries, and why.
struct RefusedGrasp {
  std::string eef;
  std::string grasp;
  Refusal why = Refusal::kInTarget;
  std::string shape;    ///< the hand shape that overlaps (HandShape::Label); kInTarget, kBlocked
  std::string body;     ///< the body it overlaps: the target or another one
  double depth = 0.0;   ///< kInTarget: [m] its penetration depth; 0 within the margin only
  double beyond = 0.0;  ///< kOutOfReach: [m] how far beyond the reach the TCP lies

  /// "l_center: palm 28 mm inside mashed_potatoes", "l_x: palm within 10 mm of mashed_potatoes",
  /// "l_a30: thumb within 10 mm of clutter_1" or "l_a90: 120 mm beyond the arm's reach".
  std::string Describe(double margin) const;
};

/// The checks of a scene file that every command runs before it plans or starts anything, so
/// that `ambidex plan`, `ambidex bench plan`, `ambidex demo` and the planning component of a
/// graph refuse the same scenes with the same message: every grasp set names an end effector
/// of the robot, every start joint is a joint of the robot within its limits, and the robot at
/// its start is clear of every obstacle and object of the scene and of itself (no margin). Why: a
/// start outside the limits or inside a body fails every plan (invalid_start); the demo, whose
/// planner repairs small start offsets and plans in the perceived scene, instead ran on such a
/// scene, or waited for a target perception could not see inside the robot.
/// @throws ambidex::InputError "<scene>:<line>:<col>: ..." at the grasp set, the start joint, or
///   the body the robot is in (naming the link); for a self collision at the start's location.
void CheckScene(const scene::Scene& scene, const model::KinematicTree& tree,
                const model::EndEffectorSet& eefs);

/// The weights of the C-space metric of `chain` (an end effector's chain with the platform in
/// front): 1 for the hip and arm joints; for the platform's, the hand's motion per unit in arm
/// radians (section V-B names a weighted metric as an extension: a platform metre is not an arm
/// radian). x and y: 1 / the arm's reach; yaw: the reach from the yaw axis / the arm's reach.
std::vector<double> PlatformWeights(const model::EndEffectorSet& eefs,
                                    const model::KinematicTree& tree, const std::string& eef,
                                    const model::Chain& chain);

/// One end effector's task and the C-space of its chain.
struct EefSetup {
  EefTask task;
  StateSpace space;
};

/// A loaded scene and its selected end effectors. Not copyable or movable: the tasks it builds
/// keep references to its kinematic tree.
class GraspPlanningProblem final {
 public:
  /// Loads the scene, the robot and its end effectors, checks the scene (CheckScene) and selects
  /// the end effectors.
  /// @param require_grasps false for exact-goal planning (an end effector needs no grasps then).
  /// @throws ambidex::InputError for a bad scene/robot file (file:line:col), a scene CheckScene
  ///         refuses, an unknown --eef, --grasp without exactly one end effector, or
  ///         (require_grasps) no grasp to plan for.
  GraspPlanningProblem(const std::string& scene_file, GraspProblemParams params,
                       bool require_grasps = true);
  /// As above, from a scene already in memory (the MotionPlanning component's perceived scene
  /// with the robot's current start); its robot and end-effector paths are used as they are.
  GraspPlanningProblem(scene::Scene scene, GraspProblemParams params, bool require_grasps = true);
  GraspPlanningProblem(const GraspPlanningProblem&) = delete;
  GraspPlanningProblem& operator=(const GraspPlanningProblem&) = delete;

  /// Builds a fresh task of end effector `eef` with the grasps that params().grasp selects,
  /// without the refused ones.
  EefSetup MakeSetup(const std::string& eef) const;
  /// Fresh tasks of every selected end effector that has goals (at least one).
  std::vector<EefTask> MakeTasks() const;
  /// Sets the planner settings this problem fixes: the IK's limit margin, which the tasks'
  /// approach lines keep too. Solve applies it; a caller running MultiEefRrt on MakeTasks()
  /// (the planning component, with its planner kept between requests) applies it as well.
  void ConfigurePlanner(MultiEefParams& params) const;
  /// Builds fresh tasks and runs MultiEEF-RRT (with smoothing) once. The planner (its tree
  /// pools) is kept between calls, so a series of queries allocates them once; hence not
  /// thread-safe: one Solve at a time per problem. When every grasp is refused no planner runs
  /// and the status is kNoIkSolution.
  /// @throws ambidex::InputError if `query` is invalid.
  GraspQueryResult Solve(const GraspQuery& query) const;

  /// The selected grasps of the selected end effectors that the planner refuses (RefusedGrasp),
  /// in the order of the end effectors and the scene file; the in-target check comes first.
  const std::vector<RefusedGrasp>& refused() const { return refused_; }
  /// The reason of a failed query: the status ("no_ik_solution"), followed by the refused grasps
  /// when there are any: those inside the target by name, the others counted, e.g.
  /// "no_ik_solution (grasps refused: l_center: palm 28 mm inside mashed_potatoes; 3 blocked by
  /// other bodies, first l_a30: thumb within 10 mm of clutter_1; 2 beyond reach)".
  std::string FailureReason(PlannerStatus status) const;

  const scene::Scene& scene() const { return scene_; }
  const model::KinematicTree& tree() const { return *tree_; }
  const model::EndEffectorSet& end_effectors() const { return *eefs_; }
  const std::vector<std::string>& selected() const { return selected_; }
  const GraspProblemParams& params() const { return params_; }

 private:
  /// `check_scene`: run CheckScene (a scene file; not a perceived scene, whose start is the
  /// robot's measured state).
  GraspPlanningProblem(scene::Scene scene, GraspProblemParams params, bool require_grasps,
                       bool check_scene);

  GraspProblemParams params_;
  scene::Scene scene_;
  std::unique_ptr<const model::KinematicTree> tree_;
  std::unique_ptr<const model::EndEffectorSet> eefs_;
  Eigen::VectorXd q_start_;            ///< full start configuration
  std::vector<std::string> selected_;  ///< end effectors to plan for, in the robot's order
  std::vector<RefusedGrasp> refused_;
  mutable std::unique_ptr<MultiEefRrt> planner_;  ///< reused by Solve (see there)
};

/// Whether a grasp of `scene_file` needs the platform, where the base may move (a scene's
/// `platform: free`, or --platform): the arm, with the hip when `params.hip`, comes first, and
/// the platform joins only when they reach no selected grasp and some lie beyond their reach
/// (Refusal::kOutOfReach; the others are refused wherever the base stands), as section III has
/// it for far objects. `params.platform` is ignored.
/// @throws ambidex::InputError as GraspPlanningProblem's constructor.
bool PlatformNeeded(const std::string& scene_file, GraspProblemParams params);

/// The joints a plan moves, by group: "arm", "hip + arm" or "platform + hip + arm".
std::string ChainName(const GraspProblemParams& params);

}  // namespace ambidex::planning
