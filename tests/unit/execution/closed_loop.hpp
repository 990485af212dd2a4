#pragma once
// The closed-loop harness of the execution experiments (issue 5, "Experiments as tests"): the
// Simbody Simulator, optionally the simulated stereo head (marker tracking and target
// localization through the believed head pose), and a PathExecutor, stepped together without
// DDS, deterministically for a seed. Shared by the fig. 8 / robustness / fig. 9 tests.
#include <cstdint>
#include <memory>
#include <optional>
#include <random>
#include <string>
#include <vector>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "components/execution/path_executor.hpp"
#include "components/perception/hand_marker_tracker.hpp"
#include "components/perception/scene_localizer.hpp"
#include "components/perception/stereo_head.hpp"
#include "components/simulation/simulator.hpp"
#include "framework/robotics/model/end_effector_set.hpp"
#include "framework/robotics/model/kinematic_tree.hpp"
#include "framework/robotics/scene/scene.hpp"

namespace ambidex::execution::testing {

/// How the control loop runs.
struct LoopConfig {
  /// Each loop's time is drawn uniformly from [dt_min, dt_max] [s] (equal: a fixed rate).
  double dt_min = 0.01;
  double dt_max = 0.01;
  /// The robot executes this fraction of the commanded velocity (servo gain error).
  double velocity_scale = 1.0;
  /// The control loop stalls for stall_duration_s at this time [s] (< 0: never); the
  /// simulator keeps running the last command meanwhile.
  double stall_start_s = -1.0;
  double stall_duration_s = 0.0;
  /// Camera frames per second of the head (marker + target); 0 disables perception.
  double camera_rate_hz = 30.0;
  double max_time_s = 30.0;
  std::uint64_t seed = 1;  ///< loop-time jitter and camera noise
};

/// One loop's record.
struct LoopSample {
  double time = 0.0;
  Eigen::Vector3d true_tcp = Eigen::Vector3d::Zero();  ///< world frame
  double cspace_deviation = 0.0;                       ///< executor: |q - dq - path|
  bool stalled = false;
};

/// What one run did.
struct RunResult {
  ExecutionState state = ExecutionState::kIdle;
  std::string reason;
  double time = 0.0;
  std::vector<LoopSample> samples;
  long marker_frames = 0;  ///< camera frames with the marker visible
  long camera_frames = 0;
  long corrections = 0;
  int settle_frames = 0;               ///< frames the final alignment averaged
  double settle_standard_error = 0.0;  ///< standard error of their mean [m]
  Eigen::Isometry3d true_tcp = Eigen::Isometry3d::Identity();  ///< world, at the end
  /// The error analysis at the end of a perceiving run (base_link, noise-free): the part of the
  /// final TCP error that the hybrid hand pose makes unavoidable, (R_believed - R_head R_true) *
  /// marker_in_tcp (the believed hand orientation against the true one seen through the
  /// believed head), and the visual error e the correction saw at the end without pixel noise
  /// (what the loop left uncorrected).
  Eigen::Vector3d hybrid_bias = Eigen::Vector3d::Zero();
  Eigen::Vector3d final_noise_free_error = Eigen::Vector3d::Zero();
  Eigen::Vector3d final_filtered_error = Eigen::Vector3d::Zero();  ///< the executor's filtered e
  /// Noise-free vision relation at the end minus the planned relation at the path's end: what
  /// the correction left (final TCP error ~ hybrid_bias - relation_residual).
  Eigen::Vector3d relation_residual = Eigen::Vector3d::Zero();
  /// Believed TCP at q - Delta q minus the believed TCP of the path's last waypoint (the
  /// follower's end tolerance in the workspace).
  Eigen::Vector3d end_tolerance_offset = Eigen::Vector3d::Zero();
  double last_marker_frame_s = -1.0;  ///< run time of the last frame with the marker visible
  /// The online orientation estimate (MarkerCalibration) at the end: used in the last loop,
  /// frames accepted / rejected, its posterior/prior std ratio, and the hybrid bias left with
  /// the calibrated orientation ((R_calibrated - R_head R_true) * marker_in_tcp; = hybrid_bias
  /// when the estimate is not used).
  bool calibrated = false;
  int calibration_frames = 0, calibration_rejected = 0;
  double calibration_std_ratio = 1.0;
  Eigen::Vector3d calibrated_bias = Eigen::Vector3d::Zero();
};

/// The robot model shared by a test: ARMAR-III's tree and end effectors.
struct Armar3Model {
  model::KinematicTree tree;
  model::EndEffectorSet eefs;
  Armar3Model();
};

/// Sim + optional perception + executor for one end effector's chain.
class ClosedLoop final {
 public:
  /// @param sim the simulator (already at the start configuration), @param chain the executed
  /// joints (ending at the eef's TCP), @param encoder_offsets added to every encoder reading
  /// (tree dof order; empty = none), @param truth the true scene (for the cameras; nullptr: no
  /// perception).
  ClosedLoop(const Armar3Model& robot, simulation::Simulator& sim, const model::Chain& chain,
             const std::string& eef, PathExecutorParams params, Eigen::VectorXd encoder_offsets,
             const scene::Scene* truth);

  /// Runs `path` (chain-local) until the executor leaves RUNNING/PAUSED or max_time_s.
  RunResult Run(const std::vector<Eigen::VectorXd>& path,
                std::optional<Eigen::Isometry3d> planned_target, bool visual_correction,
                const LoopConfig& config);

  /// The believed full configuration (encoders + offsets) and the true one, tree dof order.
  Eigen::VectorXd Believed() const;
  Eigen::VectorXd True() const;
  /// Perceives the scene once through the head (for planning): every visible body.
  std::vector<perception::PerceivedBody> PerceiveScene(std::uint64_t seed);

  PathExecutor& executor() { return executor_; }

 private:
  const Armar3Model& robot_;
  simulation::Simulator& sim_;
  const model::Chain& chain_;
  std::string tcp_link_;
  PathExecutor executor_;
  Eigen::VectorXd offsets_;
  std::vector<int> sim_of_dof_;
  const scene::Scene* truth_;
  std::optional<perception::SceneLocalizer> localizer_;
  std::optional<perception::HandMarkerTracker> tracker_;
  int marker_index_ = -1;
};

/// A simulator of a scene (robot at its pose and start configuration, obstacles, objects); the
/// harness's own copy of simulation::MakeSimulator, so these tests need no DDS library.
std::unique_ptr<simulation::Simulator> MakeSceneSimulator(const scene::Scene& scene,
                                                          simulation::SimulatorParams params);

/// The chain of an end effector (prefix joints in front when `hip`).
model::Chain MakeChain(const Armar3Model& robot, const std::string& eef, bool hip);

/// The simulator joint-ordered configuration with `q_chain` placed into `q_sim`.
void ScatterToSim(const simulation::Simulator& sim, const model::Chain& chain,
                  const Eigen::VectorXd& q_chain, Eigen::VectorXd& q_sim);

/// Writes a copy of `scene_file` (docs/scene-format.md) with the perceived bodies at their
/// perceived poses (world = robot_pose * pose_in_base), the start configuration `start`
/// (tree dof order) and absolute robot paths, to `out_file`.
void WritePerceivedScene(const scene::Scene& truth, const model::KinematicTree& tree,
                         const std::vector<perception::PerceivedBody>& bodies,
                         const Eigen::VectorXd& start, const std::string& out_file);

/// Shortest distance from `point` to the polyline through `points`.
double DistanceToPolyline(const Eigen::Vector3d& point, const std::vector<Eigen::Vector3d>& points);
/// The true-world TCP polyline of a chain-local C-space path (dense samples of each segment),
/// with the other joints at `q_true` (tree dof order) and the robot at `robot_pose`.
std::vector<Eigen::Vector3d> WorkspacePath(const model::KinematicTree& tree,
                                           const model::Chain& chain,
                                           const std::vector<Eigen::VectorXd>& path,
                                           const Eigen::VectorXd& q_true,
                                           const Eigen::Isometry3d& robot_pose);

/// Median and max of a list.
double Median(std::vector<double> values);
double Max(const std::vector<double>& values);

}  // namespace ambidex::execution::testing
