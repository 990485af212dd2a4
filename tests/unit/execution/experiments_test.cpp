// The execution experiments of issue 5 as tests (closed loops without DDS, deterministic):
// fig. 8 (a 1000 ms stall of the control loop) and robustness (loop-time jitter, sensor noise, a
// servo executing 80 % / 120 % of the command). Fig. 9 is fig9_test.cpp. Figures are printed
// for the closing note.
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <memory>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "tests/unit/execution/armar3_fixture.hpp"
#include "tests/unit/execution/closed_loop.hpp"

namespace ambidex::execution {
namespace {

using Eigen::Isometry3d;
using Eigen::Vector3d;
using Eigen::VectorXd;
using testing::ClosedLoop;
using testing::LoopConfig;
using testing::RunResult;

PathExecutorParams SimParams() {
  PathExecutorParams params;
  params.follower.cspace_velocity_limits = VectorXd::Constant(7, 0.4);
  params.follower.workspace_velocity_limit = 0.25;
  params.follower.position_gain = 0.5;  // the joint state is sampled behind the commands
  params.follower.goal_tolerance = 3e-3;
  params.sensor_timeout_s = 0.2;
  return params;
}

/// A right-arm path with a sharp corner at waypoint 1.
std::vector<VectorXd> CornerPath() {
  VectorXd a = testing::Armar3RightArm::Bent(), b = a, c = a;
  b[0] += 0.5;
  b[3] -= 0.3;
  c = b;
  c[1] += 0.4;
  c[2] -= 0.3;
  return {a, b, c};
}

class ArmExperiment : public ::testing::Test {
 protected:
  /// A simulator of the bare robot (no scene) with the right arm at `q`.
  std::unique_ptr<simulation::Simulator> MakeSim(const VectorXd& q, double noise_std,
                                                 std::uint64_t seed) {
    simulation::SimulatorParams p;
    p.seed = seed;
    p.watchdog_s = 0.0;  // the stalled loop's last command runs on (fig. 8)
    p.encoder_offset_std = 0.0;
    p.encoder_noise_std = noise_std;
    auto sim = std::make_unique<simulation::Simulator>(testing::kArmar3Dir + "/armar3.urdf", p);
    VectorXd q_sim = VectorXd::Zero(static_cast<Eigen::Index>(sim->num_joints()));
    testing::ScatterToSim(*sim, chain_, q, q_sim);
    sim->SetJointPositions(q_sim);
    sim->Step(0.01);
    return sim;
  }
  RunResult Run(const std::vector<VectorXd>& path, const LoopConfig& config,
                double noise_std = 1e-4, VectorXd encoder_offsets = {}) {
    auto sim = MakeSim(path.front(), noise_std, config.seed);
    ClosedLoop loop(robot_, *sim, chain_, "right", SimParams(), std::move(encoder_offsets),
                    nullptr);
    q_true_ = loop.True();
    RunResult r = loop.Run(path, std::nullopt, false, config);
    final_q_.resize(7);
    chain_.Gather(loop.True(), final_q_);
    return r;
  }
  std::vector<Vector3d> Workspace(const std::vector<VectorXd>& path) const {
    return testing::WorkspacePath(robot_.tree, chain_, path, q_true_, Isometry3d::Identity());
  }

  testing::Armar3Model robot_;
  model::Chain chain_ = testing::MakeChain(robot_, "right", false);
  VectorXd q_true_, final_q_;
};

// Fig. 8: the loop hangs for 1000 ms shortly before the corner; the servo runs the last
// velocities on, so the TCP overshoots the corner and leaves the path; after the stall the
// temporary goals pull it back onto the path and the path completes.
TEST_F(ArmExperiment, Fig8StallLeavesThePathThenRecoversAndCompletes) {
  const std::vector<VectorXd> path = CornerPath();
  LoopConfig config;
  const RunResult nominal = Run(path, config);
  ASSERT_EQ(nominal.state, ExecutionState::kSucceeded) << nominal.reason;
  const std::vector<Vector3d> ws = Workspace(path);
  const Vector3d corner = ws[100];  // the TCP at waypoint 1
  double nominal_max = 0.0, t_corner = 0.0, best = 1e9;
  for (const testing::LoopSample& s : nominal.samples) {
    nominal_max = std::max(nominal_max, testing::DistanceToPolyline(s.true_tcp, ws));
    const double d = (s.true_tcp - corner).norm();
    if (d < best) best = d, t_corner = s.time;
  }
  EXPECT_LT(nominal_max, 0.01) << "without a stall the TCP stays on the path";

  config.stall_start_s = t_corner - 0.3;
  config.stall_duration_s = 1.0;
  const RunResult stalled = Run(path, config);
  ASSERT_EQ(stalled.state, ExecutionState::kSucceeded) << stalled.reason;
  EXPECT_LE((final_q_ - path.back()).lpNorm<Eigen::Infinity>(), 5e-3);
  double stall_end = 0.0, max_off = 0.0, off_at_stall_end = 0.0;
  for (const testing::LoopSample& s : stalled.samples) {
    const double d = testing::DistanceToPolyline(s.true_tcp, ws);
    if (s.stalled) {
      stall_end = s.time;
      off_at_stall_end = d;
    }
    max_off = std::max(max_off, d);
  }
  EXPECT_GT(off_at_stall_end, 0.03) << "the TCP left the path during the stall";
  // Back on the path (within 5 mm) soon after the stall, and on it from then on.
  double returned_at = -1.0, max_after_return = 0.0;
  for (const testing::LoopSample& s : stalled.samples) {
    if (s.time <= stall_end) continue;
    const double d = testing::DistanceToPolyline(s.true_tcp, ws);
    if (returned_at < 0.0 && d < 0.005) returned_at = s.time;
    if (returned_at >= 0.0) max_after_return = std::max(max_after_return, d);
  }
  ASSERT_GE(returned_at, 0.0) << "never returned to the path";
  EXPECT_LT(returned_at - stall_end, 2.0);
  EXPECT_LT(max_after_return, 0.01);
  std::printf(
      "fig8: nominal %.2f s (max TCP off-path %.1f mm); 1000 ms stall at %.2f s: off-path %.1f mm "
      "at the stall's end (max %.1f mm), back within 5 mm after %.2f s, completed at %.2f s\n",
      nominal.time, nominal_max * 1e3, config.stall_start_s, off_at_stall_end * 1e3, max_off * 1e3,
      returned_at - stall_end, stalled.time);
}

// The demo's approach stall (kitchen seeds 3, 4, 7) on the Simbody ARMAR-III: the planned path
// puts a wrist next to its hard limit, and the encoder offset makes the robot believe the joint
// is short of it when it is at the limit. Case 1 (seed 4): wrist_1 reaches it mid-path, so the
// temporary goal stopped advancing at ~97 %. Case 2 (seeds 3, 7): wrist_2 at the path end, so
// the 3 mrad goal tolerance was never met. Both ran until the caller's timeout; now the joint is
// blocked, named, and the other joints complete the path.
TEST_F(ArmExperiment, AWristAtItsHardLimitBehindAnEncoderOffsetStillCompletes) {
  struct Case {
    int joint;  // chain index
    double planned, offset;
  };
  const double upper5 = chain_.upper_limits()[5], upper6 = chain_.upper_limits()[6];
  for (const Case c : {Case{5, upper5 - 0.002, -0.010}, Case{6, upper6 - 0.002, -0.008}}) {
    VectorXd a = testing::Armar3RightArm::Bent(), b = a, d = a;
    b[0] += 0.3;
    b[c.joint] = c.planned;
    d = b;
    d[3] -= 0.3;
    const std::vector<VectorXd> path =
        c.joint == 5 ? std::vector<VectorXd>{a, b, d} : std::vector<VectorXd>{a, d};
    VectorXd offsets = VectorXd::Zero(robot_.tree.num_dofs());
    const std::string& name = chain_.joint_names()[static_cast<size_t>(c.joint)];
    offsets[robot_.tree.DofIndex(name)] = c.offset;
    LoopConfig config;
    config.max_time_s = 10.0;
    const RunResult r = Run(path, config, 1e-4, offsets);
    ASSERT_EQ(r.state, ExecutionState::kSucceeded) << name << ": " << r.reason;
    EXPECT_NE(r.reason.find(name), std::string::npos) << r.reason;
    // The joint is at its true hard limit; the others reached the path end.
    EXPECT_NEAR(final_q_[c.joint], chain_.upper_limits()[c.joint], 2e-3) << name;
    for (int i = 0; i < 7; ++i) {
      if (i != c.joint) {
        EXPECT_NEAR(final_q_[i], path.back()[i], 5e-3) << "joint " << i;
      }
    }
    std::printf("blocked %s (believed limit %.1f mrad short of the plan): %s after %.2f s\n",
                name.c_str(), 1e3 * (c.planned - chain_.upper_limits()[c.joint] - c.offset),
                r.reason.c_str(), r.time);
  }
}

// Robustness (V-D): the loop time jitters between 5 and 50 ms, the encoders are 5x noisier than
// ARMAR-III's default, and the servo executes only 80 % or as much as 120 % of the command.
class RobustnessTest : public ArmExperiment, public ::testing::WithParamInterface<double> {};

TEST_P(RobustnessTest, JitterNoiseAndServoErrorStillComplete) {
  const std::vector<VectorXd> path = CornerPath();
  LoopConfig config;
  config.dt_min = 0.005;
  config.dt_max = 0.05;
  config.velocity_scale = GetParam();
  config.seed = 3;
  const RunResult r = Run(path, config, 5e-4);
  ASSERT_EQ(r.state, ExecutionState::kSucceeded) << r.reason;
  // Done is declared on the noisy, 10 ms old belief within the 3 mrad tolerance.
  EXPECT_LE((final_q_ - path.back()).lpNorm<Eigen::Infinity>(), 1e-2);
  const std::vector<Vector3d> ws = Workspace(path);
  double max_off = 0.0;
  for (const testing::LoopSample& s : r.samples)
    max_off = std::max(max_off, testing::DistanceToPolyline(s.true_tcp, ws));
  EXPECT_LT(max_off, 0.02) << "stays near the planned path";
  std::printf(
      "robustness: servo %.0f %%, loop 5-50 ms, noise 5e-4 rad: completed in %.2f s, max "
      "TCP off-path %.1f mm, final joint error %.2f mrad\n",
      GetParam() * 100.0, r.time, max_off * 1e3,
      (final_q_ - path.back()).lpNorm<Eigen::Infinity>() * 1e3);
}

INSTANTIATE_TEST_SUITE_P(ServoScale, RobustnessTest, ::testing::Values(0.8, 1.2),
                         [](const ::testing::TestParamInfo<double>& info) {
                           return info.param < 1.0 ? std::string("Under80") : "Over120";
                         });

}  // namespace
}  // namespace ambidex::execution
