#pragma once
/// @file
/// The report of one `ambidex demo` run: what the demo recorded on the topics (plan, execution
/// statuses, the simulated truth), the figures computed from it (true TCP-to-grasp error at the
/// moment the hand closed, object lift), and the report folder: SVG plots in the spirit of the
/// paper's figures 8 and 9 plus summary.json.
///
/// Why separate from the command: the analysis (forward kinematics of the plan, the temporary
/// goals and the true joint states, the grasp pose in the true world) and the plots are
/// testable without DDS, from a hand-made recording.
#include <array>
#include <cstdint>
#include <map>
#include <string>
#include <vector>

#include <Eigen/Geometry>
#include <nlohmann/json.hpp>

#include "tools/report/svg_plot.hpp"

namespace ambidex::model {
class KinematicTree;
class EndEffectorSet;
}  // namespace ambidex::model
namespace ambidex::scene {
struct Scene;
}

namespace ambidex::report {

/// One true joint state (sim/true_joint_state), names in DemoRecording::truth_names.
struct JointSample {
  double t = 0.0;  ///< simulation time [s]
  std::vector<double> position;
  std::vector<double> velocity;
};

/// One ExecutionStatus of the approach or the lift, names in DemoRecording::exec_names.
struct ExecSample {
  double t = 0.0;
  std::uint64_t id = 0;
  int state = 0;  ///< ambidex_msgs_ExecutionState
  double progress = 0.0;
  std::vector<double> temporary_goal;
  std::array<double, 3> visual_error{0, 0, 0};  ///< e of eq. 5, base_link [m]
  bool visual_correction_active = false;
};

/// The target's true world pose (sim/true_objects) at time t.
struct ObjectSample {
  double t = 0.0;
  Eigen::Isometry3d pose = Eigen::Isometry3d::Identity();
};

/// One hand-marker frame (perception/hand_markers): stamp = capture time.
struct MarkerFrame {
  double t = 0.0;
  std::string eef;
  bool visible = false;
};

/// Everything the demo saw.
struct DemoRecording {
  std::string scene_file;
  std::uint64_t seed = 1;
  bool visual_correction = true;
  double wall_s = 0.0;  ///< the whole run, wall clock

  bool plan_received = false;
  bool plan_success = false;
  std::string plan_reason;
  std::string eef;
  std::string grasp;
  std::vector<std::string> plan_joints;
  std::vector<double> plan_waypoints;  ///< row-major
  double planning_ms = 0.0;
  double smoothing_ms = 0.0;
  double plan_total_ms = 0.0;

  /// The last ExecuteRequest of a hand (not eef "head") toward a grasp: the approach that led to
  /// the close (after a recovery's back-off, the re-planned one).
  std::uint64_t approach_id = 0;
  std::uint64_t first_approach_id = 0;  ///< the first one (0: as approach_id)
  std::uint64_t lift_id = 0;            ///< a hand's request without a grasp after the close
  std::vector<std::string> exec_names;
  std::vector<ExecSample> exec;

  std::vector<std::string> truth_names;
  std::vector<JointSample> truth;
  std::vector<ObjectSample> target;
  std::vector<MarkerFrame> markers;  ///< every hand's marker frames

  /// The moment the task sent HAND_CLOSE: the latest truth then (time < 0: never closed).
  double close_time = -1.0;
  JointSample close_truth;
  Eigen::Isometry3d close_target = Eigen::Isometry3d::Identity();

  std::string task_state;            ///< the last task/status state
  std::string task_message;          ///< and its message
  std::vector<std::string> retries;  ///< the task's "retry k of n: ..." statuses, in order
  /// The last report of each fault injector of the graph (faults/status), by component name.
  std::map<std::string, std::string> faults;
  /// The task's latest "recovery k of n: <cause> ..." status of each attempt k, in order.
  std::vector<std::string> recoveries;
};

/// The figures of a run.
struct DemoAnalysis {
  bool success = false;  ///< task succeeded and the object was lifted
  bool object_lifted = false;
  double object_rise_m = 0.0;  ///< target height at the end minus at the start (truth)
  /// |TCP - grasp| in the true world when the hand closed [mm]; NaN when it never closed.
  double final_tcp_error_mm = 0.0;
  double approach_s = 0.0;  ///< simulated time of the approach execution (first status ->
                            ///< SUCCEEDED)
  double lift_s = 0.0;
  double max_velocity_ratio = 0.0;  ///< max |qdot| / limit over the chain joints (truth)
  double max_visual_error_mm = 0.0;
  /// Smallest true TCP-to-grasp distance from the approach's start to the hand closing (or the
  /// end of the run) [mm]; NaN without a grasp. Tells how close a failed approach came.
  double min_tcp_to_grasp_mm = 0.0;
  /// How far the target moved (truth, translation of its frame) from the first approach's start
  /// to the hand closing [mm] (the open hand pushing it); NaN when it never closed.
  double object_shift_mm = 0.0;
  /// |TCP - grasp| when the hand closed, with the grasp on the target where it stood when the
  /// approach started [mm] (final_tcp_error_mm minus the push, roughly); NaN when never closed.
  double final_tcp_error_start_object_mm = 0.0;
  /// TCP minus grasp when the hand closed, in the grasp (TCP goal) frame [mm].
  std::array<double, 3> final_tcp_error_in_grasp_mm{0, 0, 0};
  /// The planned hand's marker in the cameras' view at the last frame captured before the hand
  /// closed (the end of the final visual alignment); false without such a frame.
  bool marker_visible_at_close = false;
  /// Fraction of that hand's marker frames in view over the kMarkerEndWindowS before the close
  /// (NaN when it never closed or no frame came).
  double marker_visible_end_fraction = 0.0;
};

/// The window before HAND_CLOSE of DemoAnalysis::marker_visible_end_fraction [s].
inline constexpr double kMarkerEndWindowS = 1.0;

/// A rise of the target of at least this much counts as lifted [m].
inline constexpr double kLiftedThreshold = 0.02;

/// Computes the figures of `rec` with the robot model (URDF and end effectors of `scene`).
DemoAnalysis Analyze(const DemoRecording& rec, const scene::Scene& scene,
                     const model::KinematicTree& tree, const model::EndEffectorSet& eefs);

/// The summary object of docs/json-outputs.md ({"success", "eef", "grasp", "planning_ms",
/// "execution_s", "final_tcp_error_mm", "object_lifted", "seed"}) plus the report's extra fields.
nlohmann::json SummaryJson(const DemoRecording& rec, const DemoAnalysis& analysis);

/// The workspace figure (fig. 8/9 style): top and side views in base_link of the planned TCP
/// path (FK of the plan), the temporary goals, the executed TCP path (true joints) and the
/// visual correction's displacement vectors.
Figure WorkspaceFigure(const DemoRecording& rec, const scene::Scene& scene,
                       const model::KinematicTree& tree, const model::EndEffectorSet& eefs);
/// One panel per chain joint: true joint velocity over time with +-limit lines.
Figure JointVelocityFigure(const DemoRecording& rec, const model::KinematicTree& tree);
/// Visual error |e| and the true TCP-to-grasp distance over time.
Figure ErrorFigure(const DemoRecording& rec, const scene::Scene& scene,
                   const model::KinematicTree& tree, const model::EndEffectorSet& eefs);

/// Writes dir/{workspace.svg, joint_velocities.svg, errors.svg, summary.json} (creating dir).
/// Returns the files written. @throws Error when the folder or a file cannot be written.
std::vector<std::string> WriteReport(const std::string& dir, const DemoRecording& rec,
                                     const DemoAnalysis& analysis, const scene::Scene& scene,
                                     const model::KinematicTree& tree,
                                     const model::EndEffectorSet& eefs);

}  // namespace ambidex::report
