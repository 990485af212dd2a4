// Fig. 9 / the paper's claim (V-E) as a test: every arm, hip and neck encoder is off by +-1 deg
// (random signs per seed), and there is no hand-eye calibration. The robot perceives the kitchen
// through its believed head, plans MultiEEF-style (GraspPlanningProblem on the perceived scene,
// from its believed start), and executes the plan twice on the Simbody robot: with and without
// the visual correction. The measure is the final TCP-to-grasp position error in the TRUE
// world: |true TCP - true object pose * grasp|. Over 20 seeds (both hands) the correction keeps
// every seed below 5 mm, while without it the median error is several times larger.
// AMBIDEX_FIG9_SEED=N runs one seed; each seed prints its error analysis.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <random>
#include <string>
#include <vector>

#include <gtest/gtest.h>
#include <unistd.h>

#include "components/motion_planning/grasp_planning_problem.hpp"
#include "framework/robotics/scene/scene_loader.hpp"
#include "tests/support/temp_dir.hpp"
#include "tests/unit/execution/closed_loop.hpp"

namespace ambidex::execution {
namespace {

using Eigen::Isometry3d;
using Eigen::VectorXd;
using testing::ClosedLoop;
using testing::RunResult;

const std::string kKitchen = AMBIDEX_SOURCE_DIR "/scenes/kitchen.yaml";
constexpr double kDeg = M_PI / 180.0;

PathExecutorParams Fig9Params(int joints) {
  PathExecutorParams params;
  params.follower.cspace_velocity_limits = VectorXd::Constant(joints, 0.5);
  params.follower.workspace_velocity_limit = 0.2;
  params.follower.position_gain = 0.5;
  params.follower.goal_tolerance = 3e-3;
  params.sensor_timeout_s = 0.2;
  // AMBIDEX_FIG9_NO_CALIBRATION=1: the plain hybrid hand pose (for the before/after figures).
  if (getenv("AMBIDEX_FIG9_NO_CALIBRATION") != nullptr) params.calibration.enabled = false;
  // AMBIDEX_FIG9_STD_RATIO=r: the estimate's conditioning bound (MarkerCalibrationParams).
  if (const char* r = getenv("AMBIDEX_FIG9_STD_RATIO"))
    params.calibration.max_std_ratio = std::atof(r);
  return params;
}

/// +-1 deg on every arm, hip and neck joint (tree dof order), signs drawn from the seed.
VectorXd EncoderOffsets(const testing::Armar3Model& robot, std::uint64_t seed) {
  std::mt19937_64 rng(seed * 104729 + 1);
  std::bernoulli_distribution sign(0.5);
  VectorXd offsets = VectorXd::Zero(robot.tree.num_dofs());
  // ARMAR-III's neck: lower pitch, roll, yaw and the upper pitch (head_tilt); not the eyes.
  std::vector<std::string> joints = {"neck_1_pitch", "neck_2_roll", "neck_3_yaw", "head_tilt"};
  for (const model::EndEffector& e : robot.eefs.end_effectors()) {
    joints.insert(joints.end(), e.chain.begin(), e.chain.end());
    for (const std::string& j : e.prefix_joints) {
      if (std::find(joints.begin(), joints.end(), j) == joints.end()) joints.push_back(j);
    }
  }
  for (const std::string& j : joints)
    offsets[robot.tree.DofIndex(j)] = sign(rng) ? kDeg : -kDeg;
  return offsets;
}

struct SeedOutcome {
  bool planned = false;
  std::string eef, grasp;
  double error_with = 0.0, error_without = 0.0;
  ExecutionState state_with = ExecutionState::kIdle, state_without = ExecutionState::kIdle;
  long corrections = 0, marker_frames = 0, camera_frames = 0;
  int settle_frames = 0;
  double settle_standard_error = 0.0;
  double bias = 0.0, residual = 0.0, filtered = 0.0, last_marker_s = 0.0, time_with = 0.0;
  double unexplained = 0.0;  ///< |error vector - hybrid bias + relation residual|
  double relation_residual = 0.0, end_tolerance = 0.0, filter_lag = 0.0;
  std::string reason_with;  ///< the executor's reason (names blocked joints)
  bool calibrated = false;  ///< the final hybrid pose used the orientation estimate
  int calibration_frames = 0, calibration_rejected = 0;
  double calibration_std_ratio = 1.0, calibrated_bias = 0.0;
};

SeedOutcome RunSeed(const testing::Armar3Model& robot, const scene::Scene& truth,
                    std::uint64_t seed) {
  SeedOutcome out;
  out.eef = seed % 2 ? "left" : "right";
  const VectorXd offsets = EncoderOffsets(robot, seed);
  simulation::SimulatorParams sim_params;
  sim_params.seed = seed;
  sim_params.encoder_offset_std = 0.0;  // the offsets above are the calibration error
  // Positioning accuracy only: near-zero contact stiffness, so a hand brushing the true table
  // (the perceived one is a few cm off) does not push the torque-limited arm off the path.
  sim_params.contact_stiffness = 1.0;  // [N/m]
  const model::Chain chain = testing::MakeChain(robot, out.eef, false);

  // Perceive and plan in the virtual scene, from the believed start.
  const std::string file =
      (test_support::TestTempDir() / ("fig9_" + std::to_string(seed) + ".yaml")).string();
  Isometry3d planned_target = Isometry3d::Identity();
  std::vector<VectorXd> path;
  {
    auto sim = testing::MakeSceneSimulator(truth, sim_params);
    ClosedLoop loop(robot, *sim, chain, out.eef, Fig9Params(chain.size()), offsets, &truth);
    const std::vector<perception::PerceivedBody> bodies = loop.PerceiveScene(seed);
    bool seen = false;
    for (const perception::PerceivedBody& b : bodies) {
      if (b.kind == perception::BodyKind::kObject &&
          b.index == static_cast<int>(truth.target_index)) {
        planned_target = b.pose_in_base;
        seen = true;
      }
    }
    EXPECT_TRUE(seen) << "seed " << seed << ": the target is not in view";
    if (!seen) return out;
    testing::WritePerceivedScene(truth, robot.tree, bodies, loop.Believed(), file);
  }
  planning::GraspProblemParams problem_params;
  problem_params.eef = out.eef;
  problem_params.world_margin = 0.01;
  // The paper's experiment: the path ends where the planner reached the IK solution, without
  // the pre-grasp approach line (with the fixed head of this test, a line coming down onto a top
  // grasp can leave the marker out of view for most of the last stretch).
  problem_params.approach_distance = 0.0;
  const planning::GraspPlanningProblem problem(file, problem_params);
  if (getenv("AMBIDEX_KEEP_FIG9") == nullptr) std::filesystem::remove(file);
  planning::GraspQuery query;
  query.seed = seed;
  query.threads = 1;
  query.timeout_ms = 10000;
  const planning::GraspQueryResult result = problem.Solve(query);
  if (!planning::IsSuccess(result.plan.status)) {
    std::printf("fig9 seed %2d: not planned (%s)\n", static_cast<int>(seed),
                std::string(planning::ToString(result.plan.status)).c_str());
  }
  if (!planning::IsSuccess(result.plan.status)) return out;
  EXPECT_EQ(result.plan.joints, chain.joint_names());
  out.planned = true;
  out.grasp = result.plan.grasp;
  for (std::size_t i = 0; i < result.plan.path.size(); ++i) {
    const auto w = result.plan.path[i];
    path.emplace_back(Eigen::Map<const VectorXd>(w.data(), static_cast<Eigen::Index>(w.size())));
  }
  Isometry3d grasp = Isometry3d::Identity();
  for (const scene::Grasp& g : truth.target().GraspsFor(out.eef)->grasps) {
    if (g.name == out.grasp) grasp = g.tcp_in_object;
  }
  const Isometry3d true_grasp = truth.target().shape.pose * grasp;

  for (bool correct : {true, false}) {
    auto sim = testing::MakeSceneSimulator(truth, sim_params);
    ClosedLoop loop(robot, *sim, chain, out.eef, Fig9Params(chain.size()), offsets, &truth);
    testing::LoopConfig config;
    config.seed = seed;
    config.max_time_s = 20.0;
    const RunResult r = loop.Run(path, planned_target, correct, config);
    const double error = (r.true_tcp.translation() - true_grasp.translation()).norm();
    (correct ? out.error_with : out.error_without) = error;
    (correct ? out.state_with : out.state_without) = r.state;
    if (correct) {
      out.bias = r.hybrid_bias.norm();
      out.residual = r.final_noise_free_error.norm();
      out.filtered = r.final_filtered_error.norm();
      out.last_marker_s = r.last_marker_frame_s;
      out.time_with = r.time;
      const Eigen::Vector3d error_vector = truth.robot_pose.linear().transpose() *
                                           (r.true_tcp.translation() - true_grasp.translation());
      out.unexplained = (error_vector - r.calibrated_bias + r.relation_residual).norm();
      out.relation_residual = r.relation_residual.norm();
      out.end_tolerance = r.end_tolerance_offset.norm();
      out.filter_lag = (r.final_noise_free_error - r.final_filtered_error).norm();
      out.reason_with = r.reason;
      out.corrections = r.corrections;
      out.settle_frames = r.settle_frames;
      out.settle_standard_error = r.settle_standard_error;
      out.marker_frames = r.marker_frames;
      out.camera_frames = r.camera_frames;
      out.calibrated = r.calibrated;
      out.calibration_frames = r.calibration_frames;
      out.calibration_rejected = r.calibration_rejected;
      out.calibration_std_ratio = r.calibration_std_ratio;
      out.calibrated_bias = r.calibrated_bias.norm();
    }
  }
  return out;
}

// Asserted (measured 2026-12-21 with the online orientation estimate, MarkerCalibration, in the
// hybrid hand pose): with correction median 2.25 mm, max 4.55 mm (seed 6), all 20 seeds below
// 5 mm; without median 21.4 mm, max 38.7 mm. The estimate was used on every seed (std ratio
// 0.43-0.71 after 47-245 marker frames, none rejected) and cut the hybrid bias (R_believed -
// R_head R_true) x the 7.4 cm marker-to-TCP lever from a median 3.7 mm (max 5.0) to 1.8 mm (max
// 4.2); 16 seeds end closer, seeds 17 (0.80 -> 3.15 mm) and 18 (0.91 -> 2.40 mm; bias 0.39 ->
// 2.48 mm) farther, where the short approach leaves the orientation only partly constrained.
// Before (the plain hybrid pose, AMBIDEX_FIG9_NO_CALIBRATION=1): median 3.38 mm, max 5.49 mm
// (seed 20, bias 3.9 mm), 19 of 20 below 5 mm; before the final alignment: median 3.78, max
// 6.52 mm, 13 of 20. Every seed plans and completes, every seed's error is smaller with the
// correction than without, every corrected run ran the final alignment (also the blocked-joint
// seeds 3, 4, 5, 17, 18), every seed is below 5 mm with the median below 3 mm, and the median
// without is > 3x larger. What limits the rest (the per-seed analysis lines): the bias the
// estimate leaves, the averaged stereo noise (~1 mm rms) and, on blocked-joint seeds, the
// relation left uncorrected.
TEST(Fig9Test, VisualCorrectionReducesTheFinalTcpErrorWithOneDegreeEncoderOffsets) {
  const testing::Armar3Model robot;
  scene::Scene truth = scene::LoadScene(kKitchen);
  // The start posture, chosen so that every seed's BELIEVED start is valid for the planner
  // (1 cm world margin) and the cameras see the hand at the grasp:
  // - the head looks down at the sideboard mostly with the eye tilt ('cameras', which has no
  //   offset): with kitchen.yaml's neck -0.4 / head_tilt -0.4 the +-1 deg offsets put the
  //   believed head_tilt_link into the torso's self margin (the sum of the two pitches must
  //   stay below ~0.8 rad), which was half of the invalid starts;
  // - the elbows are bent by 0.2 rad: the neck and hip offsets tilt the perceived sideboard by
  //   up to 2.4 deg, which brought its front edge within the margin of a hanging hand (the
  //   other invalid starts, e.g. seed 4).
  truth.start.push_back({"neck_1_pitch", -0.3, {}});
  truth.start.push_back({"head_tilt", -0.3, {}});
  truth.start.push_back({"cameras", 0.35, {}});
  truth.start.push_back({"elbow_left", 0.2, {}});
  truth.start.push_back({"elbow_right", 0.2, {}});
  // AMBIDEX_FIG9_START="joint=value,..." overrides start joints (to explore other postures).
  if (const char* extra = getenv("AMBIDEX_FIG9_START")) {
    std::string list = extra;
    for (std::size_t at = 0; at < list.size();) {
      std::size_t end = list.find(',', at);
      if (end == std::string::npos) end = list.size();
      const std::string item = list.substr(at, end - at);
      const std::size_t eq = item.find('=');
      truth.start.push_back({item.substr(0, eq), std::stod(item.substr(eq + 1)), {}});
      at = end + 1;
    }
  }
  std::vector<double> with, without;
  int succeeded = 0;
  const char* one = getenv("AMBIDEX_FIG9_SEED");
  const std::uint64_t first = one ? std::atoi(one) : 1, last = one ? first : 20;
  for (std::uint64_t seed = first; seed <= last; ++seed) {
    const SeedOutcome o = RunSeed(robot, truth, seed);
    EXPECT_TRUE(o.planned) << "seed " << seed;
    if (!o.planned) continue;
    succeeded += o.state_with == ExecutionState::kSucceeded ? 1 : 0;
    EXPECT_LT(o.error_with, o.error_without) << "seed " << seed;
    EXPECT_GE(o.settle_frames, 30) << "seed " << seed << ": no final alignment";
    EXPECT_LT(o.error_with, 0.005) << "seed " << seed;
    if (getenv("AMBIDEX_FIG9_NO_CALIBRATION") == nullptr) {
      EXPECT_TRUE(o.calibrated) << "seed " << seed << ": the orientation estimate was not used";
    }
    with.push_back(o.error_with);
    without.push_back(o.error_without);
    std::printf(
        "fig9 seed %2d %-5s %-18s: error %5.2f mm with (%s), %5.2f mm without (%s) "
        "correction; %ld corrections, marker in %ld/%ld frames\n",
        static_cast<int>(seed), o.eef.c_str(), o.grasp.c_str(), o.error_with * 1e3,
        ToString(o.state_with), o.error_without * 1e3, ToString(o.state_without), o.corrections,
        o.marker_frames, o.camera_frames);
    std::printf(
        "fig9 seed %2d analysis: hybrid bias %5.2f mm, relation residual %5.2f mm (end tolerance "
        "%5.2f mm, e filter vs noise-free %5.2f mm), rest %5.2f mm; final alignment %d frames, "
        "standard error %.2f mm; last marker frame at %.2f s of %.2f s %s\n",
        static_cast<int>(seed), o.bias * 1e3, o.relation_residual * 1e3, o.end_tolerance * 1e3,
        o.filter_lag * 1e3, o.unexplained * 1e3, o.settle_frames, o.settle_standard_error * 1e3,
        o.last_marker_s, o.time_with, o.reason_with.c_str());
    std::printf(
        "fig9 seed %2d orientation estimate: %s, %d frames (%d rejected), std ratio %.2f, hybrid "
        "bias %5.2f -> %5.2f mm\n",
        static_cast<int>(seed), o.calibrated ? "used" : "not used", o.calibration_frames,
        o.calibration_rejected, o.calibration_std_ratio, o.bias * 1e3, o.calibrated_bias * 1e3);
  }
  const double median_with = testing::Median(with), median_without = testing::Median(without);
  std::printf(
      "fig9 over %zu planned seeds of %d: with correction median %.2f mm, max %.2f mm "
      "(%d succeeded); without median %.2f mm, max %.2f mm\n",
      with.size(), static_cast<int>(last - first + 1), median_with * 1e3, testing::Max(with) * 1e3,
      succeeded, median_without * 1e3, testing::Max(without) * 1e3);
  if (one) return;
  EXPECT_EQ(with.size(), 20u);
  EXPECT_EQ(succeeded, 20);
  EXPECT_LT(median_with, 0.003);
  EXPECT_LT(testing::Max(with), 0.005);
  EXPECT_GT(median_without, 3.0 * median_with);
}

}  // namespace
}  // namespace ambidex::execution
