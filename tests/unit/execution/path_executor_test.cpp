// PathExecutor on the ARMAR-III right arm with a kinematic robot (q_true += v dt): following to
// SUCCEEDED within per-joint limits, rejected paths, the sensor watchdog, the compliance modes,
// and the visual correction against an encoder bias (marker seen at its true position).
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <random>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "components/execution/path_executor.hpp"
#include "tests/unit/execution/armar3_fixture.hpp"

namespace ambidex::execution {
namespace {

using Eigen::Isometry3d;
using Eigen::Vector3d;
using Eigen::VectorXd;

std::vector<VectorXd> ArmPath() {
  VectorXd a = testing::Armar3RightArm::Bent(), b(7), c(7);
  b << 0.5, 0.6, -0.5, -1.2, 0.6, 0.25, 0.3;
  c << 0.3, 0.8, -0.1, -0.9, 0.2, 0.0, 0.2;
  return {a, b, c};
}

class PathExecutorTest : public ::testing::Test {
 protected:
  PathExecutorParams Params() const {
    PathExecutorParams params;
    params.follower.cspace_velocity_limits.resize(7);
    params.follower.cspace_velocity_limits << 0.5, 0.4, 0.6, 0.3, 0.8, 0.7, 0.9;
    params.follower.workspace_velocity_limit = 0.3;
    params.sensor_timeout_s = 0.1;
    return params;
  }
  PathExecutor Make(PathExecutorParams params) const {
    return PathExecutor(arm_.tree, arm_.chain, arm_.eefs.Get("right").marker, params);
  }

  testing::Armar3RightArm arm_;
};

TEST_F(PathExecutorTest, FollowsToSucceededWithinPerJointLimits) {
  PathExecutor executor = Make(Params());
  const std::vector<VectorXd> path = ArmPath();
  ASSERT_TRUE(executor.StartPath(path, std::nullopt));
  EXPECT_EQ(executor.status().state, ExecutionState::kRunning);
  VectorXd q = path.front(), v(7);
  const VectorXd& limits = Params().follower.cspace_velocity_limits;
  double last_progress = 0.0;
  int steps = 0;
  for (; steps < 5000; ++steps) {
    const ExecutorStatus& s = executor.Update(0.01, q, {}, v);
    if (s.state != ExecutionState::kRunning) break;
    for (int i = 0; i < 7; ++i)
      ASSERT_LE(std::abs(v[i]), limits[i] + 1e-12) << "joint " << i;
    EXPECT_GE(s.progress, last_progress);
    last_progress = s.progress;
    q += v * 0.01;
  }
  EXPECT_EQ(executor.status().state, ExecutionState::kSucceeded);
  EXPECT_DOUBLE_EQ(executor.status().progress, 1.0);
  EXPECT_LE((q - path.back()).lpNorm<Eigen::Infinity>(), 1e-3);
  // The slowest joint (index 3, 0.3 rad/s) moves 0.4 + 0.3 rad: at least 2.3 s.
  EXPECT_GT(steps * 0.01, 2.3);
  // Finished: zero command from now on.
  executor.Update(0.01, q, {}, v);
  EXPECT_EQ(v.norm(), 0.0);
}

// A wrist stops short of the path end (its hard limit, seen through an encoder offset): the
// path completes with the joint named as blocked; far short, the executor fails naming it
// instead of running until a caller's timeout.
TEST_F(PathExecutorTest, AJointShortOfThePathEndIsNamedAsBlockedOrStalled) {
  const std::vector<VectorXd> path = {ArmPath()[0], ArmPath()[1]};  // wrist_2_right ends at 0.3
  for (const double block : {0.29, 0.2}) {
    PathExecutor executor = Make(Params());
    ASSERT_TRUE(executor.StartPath(path, std::nullopt));
    VectorXd q = path.front(), v(7);
    for (int steps = 0; steps < 3000; ++steps) {
      if (executor.Update(0.01, q, {}, v).state != ExecutionState::kRunning) break;
      q += v * 0.01;
      q[6] = std::min(q[6], block);
    }
    const ExecutorStatus& s = executor.status();
    EXPECT_NE(s.reason.find("wrist_2_right"), std::string::npos) << s.reason;
    EXPECT_EQ(s.blocked_joints, 1) << block;
    if (block > 0.25) {
      EXPECT_EQ(s.state, ExecutionState::kSucceeded) << s.reason;
      EXPECT_LE((q - path.back()).head(6).lpNorm<Eigen::Infinity>(), 1e-3);
    } else {
      EXPECT_EQ(s.state, ExecutionState::kFailed);
      EXPECT_NE(s.reason.find("stalled"), std::string::npos) << s.reason;
    }
    executor.Update(0.01, q, {}, v);
    EXPECT_EQ(v.norm(), 0.0);
  }
}

TEST_F(PathExecutorTest, RejectsNanAndOutOfLimitWaypointsNamingThem) {
  PathExecutor executor = Make(Params());
  std::vector<VectorXd> path = ArmPath();
  path[1][2] = std::nan("");
  EXPECT_FALSE(executor.StartPath(path, std::nullopt));
  EXPECT_EQ(executor.status().state, ExecutionState::kFailed);
  EXPECT_NE(executor.status().reason.find("waypoint 1"), std::string::npos)
      << executor.status().reason;
  EXPECT_NE(executor.status().reason.find("upperarm_right"), std::string::npos)
      << executor.status().reason;

  path = ArmPath();
  path[2][3] = 10.0;
  EXPECT_FALSE(executor.StartPath(path, std::nullopt));
  EXPECT_NE(executor.status().reason.find("waypoint 2, joint elbow_right"), std::string::npos)
      << executor.status().reason;
  // Never executed: zero command.
  VectorXd v = VectorXd::Ones(7);
  executor.Update(0.01, path.front(), {}, v);
  EXPECT_EQ(v.norm(), 0.0);
  EXPECT_EQ(executor.status().state, ExecutionState::kFailed);

  EXPECT_FALSE(executor.StartPath({}, std::nullopt));
  EXPECT_FALSE(executor.StartPath({VectorXd::Zero(6)}, std::nullopt));
}

TEST_F(PathExecutorTest, LostJointStateStopsWithZeroCommand) {
  PathExecutor executor = Make(Params());
  const std::vector<VectorXd> path = ArmPath();
  ASSERT_TRUE(executor.StartPath(path, std::nullopt));
  VectorXd q = path.front(), v(7);
  ExecutorInputs inputs;
  for (int i = 0; i < 20; ++i) {
    executor.Update(0.01, q, inputs, v);
    q += v * 0.01;
  }
  EXPECT_GT(v.norm(), 0.0);
  inputs.joint_state_age_s = 0.05;  // within the timeout
  executor.Update(0.01, q, inputs, v);
  EXPECT_EQ(executor.status().state, ExecutionState::kRunning);
  inputs.joint_state_age_s = 0.11;
  executor.Update(0.01, q, inputs, v);
  EXPECT_EQ(v.norm(), 0.0);
  EXPECT_EQ(executor.status().state, ExecutionState::kFailed);
  EXPECT_EQ(executor.status().reason, "sensor stream lost");
  inputs.joint_state_age_s = 0.0;  // latched: the stream coming back does not resume
  executor.Update(0.01, q, inputs, v);
  EXPECT_EQ(v.norm(), 0.0);
  EXPECT_EQ(executor.status().state, ExecutionState::kFailed);
}

TEST_F(PathExecutorTest, YieldHoldsProgressThenResumesAndStopIsLatched) {
  PathExecutor executor = Make(Params());
  const std::vector<VectorXd> path = ArmPath();
  ASSERT_TRUE(executor.StartPath(path, std::nullopt));
  VectorXd q = path.front(), v(7);
  for (int i = 0; i < 50; ++i) {
    executor.Update(0.01, q, {}, v);
    q += v * 0.01;
  }
  const double progress = executor.status().progress;
  ASSERT_GT(progress, 0.0);
  // A push: the offset (joint 0 too fast) is scaled into v_c; the path does not advance.
  VectorXd offset = VectorXd::Zero(7);
  offset[0] = 2.0;
  offset[1] = -0.2;
  executor.SetCompliance(ComplianceMode::kYield, offset);
  const VectorXd before = q;
  for (int i = 0; i < 30; ++i) {
    executor.Update(0.01, q, {}, v);
    EXPECT_EQ(executor.status().state, ExecutionState::kPaused);
    EXPECT_NEAR(v[0], 0.5, 1e-12);
    EXPECT_NEAR(v[1], -0.05, 1e-12);
    EXPECT_DOUBLE_EQ(executor.status().progress, progress);
    q += v * 0.01;
  }
  EXPECT_NEAR(q[0] - before[0], 0.15, 1e-9);
  // The push ends: back onto the path and on to the end.
  executor.SetCompliance(ComplianceMode::kIdle, VectorXd::Zero(7));
  for (int i = 0; i < 5000 && executor.status().state != ExecutionState::kSucceeded; ++i) {
    executor.Update(0.01, q, {}, v);
    q += v * 0.01;
  }
  EXPECT_EQ(executor.status().state, ExecutionState::kSucceeded);

  // A collision force stops at once and stays stopped until a new path.
  ASSERT_TRUE(executor.StartPath(path, std::nullopt));
  executor.Update(0.01, path.front(), {}, v);
  executor.SetCompliance(ComplianceMode::kStop, VectorXd::Zero(7));
  executor.Update(0.01, path.front(), {}, v);
  EXPECT_EQ(executor.status().state, ExecutionState::kStopped);
  EXPECT_EQ(executor.status().reason, "collision force");
  EXPECT_EQ(v.norm(), 0.0);
  executor.SetCompliance(ComplianceMode::kIdle, VectorXd::Zero(7));
  executor.Update(0.01, path.front(), {}, v);
  EXPECT_EQ(executor.status().state, ExecutionState::kStopped);
  ASSERT_TRUE(executor.StartPath(path, std::nullopt));
  executor.Update(0.01, path.front(), {}, v);
  EXPECT_EQ(executor.status().state, ExecutionState::kRunning);
  EXPECT_GT(v.norm(), 0.0);
}

/// A kinematic robot whose encoders read q_true - offset; the marker is seen at its true
/// position (ideal cameras in the chain root frame); the target is where the plan put it.
struct BiasedRun {
  double final_error = 0.0;  ///< |true TCP - planned TCP| at the end [m]
  ExecutionState state = ExecutionState::kIdle;
  long corrections = 0;
};

BiasedRun RunBiased(const testing::Armar3RightArm& arm, PathExecutor& executor, bool correct,
                    const VectorXd& offset) {
  const std::vector<VectorXd> path = ArmPath();
  const Isometry3d target = arm.chain.TipPose(path.back());  // grasp = identity
  EXPECT_TRUE(executor.StartPath(path, target, correct));
  VectorXd q_true = path.front() + offset, v(7);
  ExecutorInputs inputs;
  inputs.target_in_base = target;
  inputs.marker = MarkerSample{};
  inputs.marker->visible = true;
  for (int i = 0; i < 5000; ++i) {
    const VectorXd q_believed = q_true - offset;
    inputs.marker->position_in_base = arm.chain.TipPose(q_true) * executor.marker_in_tcp();
    if (executor.Update(0.01, q_believed, inputs, v).state != ExecutionState::kRunning) break;
    q_true += v * 0.01;
  }
  BiasedRun run;
  run.final_error = (arm.chain.TipPose(q_true).translation() - target.translation()).norm();
  run.state = executor.status().state;
  run.corrections = executor.status().corrections;
  return run;
}

TEST_F(PathExecutorTest, VisualCorrectionCancelsAnEncoderBias) {
  VectorXd offset(7);
  const double deg = M_PI / 180.0;
  offset << 1.0 * deg, -1.0 * deg, 1.0 * deg, 1.0 * deg, -1.0 * deg, 1.0 * deg, -1.0 * deg;
  PathExecutorParams params = Params();
  params.correction_time_constant_s = 0.05;
  for (RelationFrame frame : {RelationFrame::kBase, RelationFrame::kTarget}) {
    params.relation_frame = frame;
    PathExecutor executor = Make(params);
    const BiasedRun with = RunBiased(arm_, executor, true, offset);
    const BiasedRun without = RunBiased(arm_, executor, false, offset);
    EXPECT_EQ(with.state, ExecutionState::kSucceeded);
    EXPECT_EQ(without.state, ExecutionState::kSucceeded);
    EXPECT_GT(with.corrections, 100);
    EXPECT_EQ(without.corrections, 0);
    EXPECT_GT(without.final_error, 0.01);
    // What remains is the hybrid pose's kinematic orientation error on the marker-TCP lever.
    EXPECT_LT(with.final_error, 0.25 * without.final_error);
    std::printf("bias 1 deg, frame %d: final TCP error %.2f mm with, %.2f mm without correction\n",
                static_cast<int>(frame), with.final_error * 1e3, without.final_error * 1e3);
  }
}

// The cameras' latency: each marker frame arrives 50 ms after its capture (age_s 0.05), while
// the hand moves. Exact encoders and target, so the true visual error is zero; compared with the
// belief at the capture time it is, compared with the current belief it reads the hand's own
// motion (v * 50 ms, millimetres: the demo's outliers when the marker then left the view and the
// last in-motion e stayed).
TEST_F(PathExecutorTest, ADelayedMarkerIsComparedWithTheBeliefAtItsCaptureTime) {
  PathExecutorParams params = Params();
  params.correction_time_constant_s = 0.0;  // e is each frame's raw value
  params.calibration.enabled = false;
  PathExecutor executor = Make(params);
  const std::vector<VectorXd> path = ArmPath();
  const Isometry3d target = arm_.chain.TipPose(path.back());
  ASSERT_TRUE(executor.StartPath(path, target));
  constexpr int kDelay = 5;  // loops of 10 ms
  std::vector<VectorXd> past;
  VectorXd q = path.front(), v(7);
  ExecutorInputs inputs;
  inputs.target_in_base = target;
  inputs.marker = MarkerSample{};
  double max_error = 0.0, max_speed = 0.0;
  for (int i = 0; i < 3000; ++i) {
    past.push_back(q);
    inputs.marker->visible = past.size() > kDelay;
    if (inputs.marker->visible) {
      const VectorXd& captured = past[past.size() - 1 - kDelay];
      inputs.marker->position_in_base = arm_.chain.TipPose(captured) * executor.marker_in_tcp();
      inputs.marker->age_s = kDelay * 0.01;
    }
    const ExecutorStatus& s = executor.Update(0.01, q, inputs, v);
    if (s.state != ExecutionState::kRunning) break;
    if (s.visual_correction_active && !s.settling) {
      max_error = std::max(max_error, s.visual_error.norm());
      const Vector3d before = arm_.chain.TipPose(q).translation();
      max_speed = std::max(max_speed,
                           (arm_.chain.TipPose(q + 0.01 * v).translation() - before).norm() / 0.01);
    }
    q += v * 0.01;
  }
  EXPECT_EQ(executor.status().state, ExecutionState::kSucceeded);
  EXPECT_GT(max_speed, 0.1);     // the hand did move fast: v * 50 ms > 5 mm
  EXPECT_LT(max_error, 0.2e-3);  // and no latency was read as a visual error
  EXPECT_LT((arm_.chain.TipPose(q).translation() - target.translation()).norm(), 0.5e-3);
}

TEST_F(PathExecutorTest, StaleMarkerAndSolverFailureKeepTheLastDeltaQ) {
  PathExecutorParams params = Params();
  params.correction_time_constant_s = 0.0;
  params.max_visual_error = 10.0;
  PathExecutor executor = Make(params);
  const std::vector<VectorXd> path = ArmPath();
  const Isometry3d target = arm_.chain.TipPose(path.back());
  ASSERT_TRUE(executor.StartPath(path, target));
  ASSERT_TRUE(executor.correcting());
  VectorXd q = path.front(), v(7);
  ExecutorInputs inputs;
  inputs.target_in_base = target;
  inputs.marker = MarkerSample{};
  inputs.marker->visible = true;
  // The hand is seen 1 cm off along x: e = (0.01, 0, 0) and Delta q moves the TCP by -e.
  inputs.marker->position_in_base =
      arm_.chain.TipPose(q) * executor.marker_in_tcp() + Vector3d(0.01, 0.0, 0.0);
  executor.Update(0.01, q, inputs, v);
  ASSERT_TRUE(executor.status().visual_correction_active);
  EXPECT_NEAR((executor.status().visual_error - Vector3d(0.01, 0, 0)).norm(), 0.0, 1e-12);
  const VectorXd delta = executor.status().cspace_delta;
  const Vector3d moved =
      arm_.chain.TipPose(q + delta).translation() - arm_.chain.TipPose(q).translation();
  EXPECT_LT((moved - Vector3d(-0.01, 0, 0)).norm(), 1e-4);

  inputs.marker->position_in_base += Vector3d(0.0, 0.02, 0.0);
  inputs.marker->age_s = 0.5;  // stale
  executor.Update(0.01, q, inputs, v);
  EXPECT_FALSE(executor.status().visual_correction_active);
  EXPECT_EQ(executor.status().cspace_delta, delta);
  inputs.marker->age_s = 0.0;
  inputs.marker->visible = false;
  executor.Update(0.01, q, inputs, v);
  EXPECT_EQ(executor.status().cspace_delta, delta);

  // Unreachable (2 m): Algorithm 1 fails and the last valid Delta q stays.
  inputs.marker->visible = true;
  inputs.marker->position_in_base += Vector3d(2.0, 0.0, 0.0);
  executor.Update(0.01, q, inputs, v);
  EXPECT_TRUE(executor.status().visual_correction_active);
  EXPECT_EQ(executor.status().correction_failures, 1);
  EXPECT_EQ(executor.status().cspace_delta, delta);
}

TEST_F(PathExecutorTest, RejectsMarkerNotOnTheTcpBody) {
  model::HandMarker marker{"upperarm_right_link", Vector3d::Zero()};
  EXPECT_THROW(PathExecutor(arm_.tree, arm_.chain, marker, Params()), InputError);
  PathExecutorParams params = Params();
  params.marker_max_age_s = 0.0;
  EXPECT_THROW(Make(params), InputError);
}

}  // namespace
}  // namespace ambidex::execution

namespace ambidex::execution {
namespace {

/// As RunBiased, but the marker is seen at 30 Hz (every third 100 Hz loop, its age growing in
/// between) with Gaussian noise of `noise` [m] per axis, and only while `marker_at_end` or the
/// path end is not reached yet. Returns the final true TCP error and the loops to the end.
struct NoisyRun {
  double final_error = 0.0;
  ExecutionState state = ExecutionState::kIdle;
  int loops = 0;
  int settle_frames = 0;
  bool settled = false;  ///< the status reported the final alignment at some loop
  int settle_loops = 0;
};

NoisyRun RunNoisy(const testing::Armar3RightArm& arm, PathExecutor& executor,
                  const VectorXd& offset, double noise, bool marker_at_end, std::uint64_t seed) {
  const std::vector<VectorXd> path = ArmPath();
  const Isometry3d target = arm.chain.TipPose(path.back());
  EXPECT_TRUE(executor.StartPath(path, target, true));
  std::mt19937_64 rng(seed);
  std::normal_distribution<double> gauss(0.0, noise);
  VectorXd q_true = path.front() + offset, v(7);
  ExecutorInputs inputs;
  inputs.target_in_base = target;
  inputs.marker = MarkerSample{};
  NoisyRun run;
  for (; run.loops < 20000; ++run.loops) {
    const VectorXd q_believed = q_true - offset;
    if (run.loops % 3 == 0) {
      inputs.marker->visible = marker_at_end || executor.status().progress < 1.0;
      inputs.marker->position_in_base = arm.chain.TipPose(q_true) * executor.marker_in_tcp() +
                                        Vector3d(gauss(rng), gauss(rng), gauss(rng));
      inputs.marker->age_s = 0.0;
    } else {
      inputs.marker->age_s += 0.01;
    }
    if (executor.Update(0.01, q_believed, inputs, v).state != ExecutionState::kRunning) break;
    run.settled = run.settled || executor.status().settling;
    if (executor.status().settling) ++run.settle_loops;
    q_true += v * 0.01;
  }
  run.final_error = (arm.chain.TipPose(q_true).translation() - target.translation()).norm();
  run.state = executor.status().state;
  run.settle_frames = executor.status().settle_frames;
  return run;
}

// The final visual alignment: at the path end the hand stands still, so averaging the frames
// (settle_frames) instead of low-passing them takes the stereo noise out of the final position.
TEST_F(PathExecutorTest, TheFinalAlignmentAveragesTheNoisyMarkerAtThePathEnd) {
  VectorXd offset(7);
  const double deg = M_PI / 180.0;
  offset << 1.0 * deg, -1.0 * deg, 1.0 * deg, 1.0 * deg, -1.0 * deg, 1.0 * deg, -1.0 * deg;
  PathExecutorParams params = Params();
  std::vector<double> with, without;
  for (std::uint64_t seed = 1; seed <= 40; ++seed) {
    params.settle_frames = 30;
    params.settle_standard_error = 0.0;  // exactly 30 frames
    PathExecutor settling = Make(params);
    const NoisyRun a = RunNoisy(arm_, settling, offset, 0.004, true, seed);
    EXPECT_EQ(a.state, ExecutionState::kSucceeded) << "seed " << seed;
    EXPECT_TRUE(a.settled);
    EXPECT_EQ(a.settle_frames, 30);
    params.settle_frames = 0;
    PathExecutor plain = Make(params);
    const NoisyRun b = RunNoisy(arm_, plain, offset, 0.004, true, seed);
    EXPECT_EQ(b.state, ExecutionState::kSucceeded) << "seed " << seed;
    EXPECT_FALSE(b.settled);
    EXPECT_GT(a.loops, b.loops + 80);  // 30 frames at 30 Hz take at least ~0.9 s
    with.push_back(a.final_error);
    without.push_back(b.final_error);
  }
  std::sort(with.begin(), with.end());
  std::sort(without.begin(), without.end());
  // 4 mm per axis and frame: the low-pass (0.3 s, ~10 frames) leaves ~2 mm, the mean of 31
  // frames ~1 mm (plus the hybrid pose's orientation bias, the same in both). 40 seeds: with
  // each frame compared to the belief at its capture, the low-pass has no latency bias left
  // either, and 8 seeds no longer separate the two (measured: median 1.86 vs 2.15 mm, max 3.54
  // vs 5.93 mm; before, 1.73 vs 3.28 mm).
  EXPECT_LT(with[20], without[20]);
  EXPECT_LT(with.back(), without.back());
  std::printf("final alignment: median %.2f mm with, %.2f mm without; max %.2f / %.2f mm\n",
              with[20] * 1e3, without[20] * 1e3, with.back() * 1e3, without.back() * 1e3);
}

// With a standard-error bound the averaging lasts as long as the noise needs: at least
// settle_frames frames, more for a noisier marker, until the standard error of the mean is
// within the bound, or until the timeout.
TEST_F(PathExecutorTest, TheFinalAlignmentAveragesUntilTheStandardErrorIsWithinItsBound) {
  VectorXd offset(7);
  const double deg = M_PI / 180.0;
  offset << 1.0 * deg, -1.0 * deg, 1.0 * deg, 1.0 * deg, -1.0 * deg, 1.0 * deg, -1.0 * deg;
  PathExecutorParams params = Params();
  params.settle_frames = 30;
  params.settle_standard_error = 1e-3;
  params.settle_timeout_s = 10.0;
  for (std::uint64_t seed = 1; seed <= 4; ++seed) {
    // 1 mm per axis: 30 frames give ~0.3 mm, so the minimum count decides.
    PathExecutor quiet = Make(params);
    const NoisyRun a = RunNoisy(arm_, quiet, offset, 0.001, true, seed);
    EXPECT_EQ(a.state, ExecutionState::kSucceeded) << "seed " << seed;
    EXPECT_EQ(a.settle_frames, 30) << "seed " << seed;
    EXPECT_LE(quiet.status().settle_standard_error, 1e-3);
    // 6 mm per axis (~10 mm per frame): about (10.4 / 1)^2 = 108 frames.
    PathExecutor noisy = Make(params);
    const NoisyRun b = RunNoisy(arm_, noisy, offset, 0.006, true, seed);
    EXPECT_EQ(b.state, ExecutionState::kSucceeded) << "seed " << seed;
    EXPECT_GT(b.settle_frames, 70) << "seed " << seed;
    EXPECT_LT(b.settle_frames, 200) << "seed " << seed;
    EXPECT_LE(noisy.status().settle_standard_error, 1e-3);
    EXPECT_GT(noisy.status().settle_standard_error, 0.7e-3);  // it stopped when it got there
    // Bounded by the timeout: 1 s at 33 Hz (every third 100 Hz loop) is at most 34 frames.
    PathExecutorParams bounded = params;
    bounded.settle_timeout_s = 1.0;
    PathExecutor cut = Make(bounded);
    const NoisyRun c = RunNoisy(arm_, cut, offset, 0.006, true, seed);
    EXPECT_EQ(c.state, ExecutionState::kSucceeded) << "seed " << seed;
    EXPECT_LE(c.settle_frames, 34) << "seed " << seed;
    EXPECT_GT(cut.status().settle_standard_error, 1e-3);
  }
}

/// A kinematic robot whose joint `joint` has a true hard stop at `stop` (reached from above,
/// lower bound), with encoder offsets and a marker seen at its true position every loop.
struct BlockedRun {
  ExecutionState state = ExecutionState::kIdle;
  std::string reason;
  double final_error = 0.0;  ///< true TCP to the planned target [m]
  int blocked_joints = 0;
  int settle_loops = 0;
  int pushes_into_stop = 0;       ///< settling loops that commanded the joint toward its stop
  double joint_below_stop = 0.0;  ///< how far the true joint was ever below its stop [rad]
};

BlockedRun RunBlocked(const testing::Armar3RightArm& arm, PathExecutor& executor,
                      const VectorXd& offset, int joint, double stop) {
  const std::vector<VectorXd> path = ArmPath();
  const Isometry3d target = arm.chain.TipPose(path.back());
  EXPECT_TRUE(executor.StartPath(path, target, true));
  VectorXd q_true = path.front() + offset, v(7);
  ExecutorInputs inputs;
  inputs.target_in_base = target;
  inputs.marker = MarkerSample{};
  inputs.marker->visible = true;
  BlockedRun run;
  for (int i = 0; i < 5000; ++i) {
    const VectorXd q_believed = q_true - offset;
    inputs.marker->position_in_base = arm.chain.TipPose(q_true) * executor.marker_in_tcp();
    if (executor.Update(0.01, q_believed, inputs, v).state != ExecutionState::kRunning) break;
    if (executor.status().settling) {
      ++run.settle_loops;
      if (v[joint] < 0.0) ++run.pushes_into_stop;
    }
    q_true += v * 0.01;
    run.joint_below_stop = std::max(run.joint_below_stop, stop - q_true[joint]);
    q_true[joint] = std::max(q_true[joint], stop);  // the hard stop
  }
  run.state = executor.status().state;
  run.reason = executor.status().reason;
  run.blocked_joints = executor.status().blocked_joints;
  run.final_error = (arm.chain.TipPose(q_true).translation() - target.translation()).norm();
  return run;
}

// A wrist at its hard limit behind an encoder offset (seed 18 of fig. 9) stops 30 mrad short of the
// path end: the follower blocks it, and the final alignment locks it in Algorithm 1 and servoes the
// vision relation with the other six joints, never commanding the wrist into its stop, and ends as
// close as the same alignment without the stop; without the alignment the wrist's shortfall
// (and the low-pass lag) stay in the final TCP position.
TEST_F(PathExecutorTest, TheFinalAlignmentWorksAroundAJointBlockedAtItsHardLimit) {
  VectorXd offset(7);
  const double deg = M_PI / 180.0;
  offset << 1.0 * deg, -1.0 * deg, 1.0 * deg, 1.0 * deg, -1.0 * deg, 1.0 * deg, -1.0 * deg;
  const int wrist = 5;  // wrist_1_right: 0.1 -> 0.25 -> 0.0, so the stop is met at the end only
  const double stop = ArmPath().back()[wrist] + offset[wrist] + 0.03;  // true position
  const std::string name = arm_.chain.joint_names()[wrist];
  PathExecutorParams params = Params();
  params.settle_frames = 30;
  params.settle_standard_error = 1e-3;
  PathExecutor aligned = Make(params);
  const BlockedRun a = RunBlocked(arm_, aligned, offset, wrist, stop);
  // The same alignment without the stop: what the hybrid pose's orientation bias leaves anyway.
  PathExecutor free = Make(params);
  const BlockedRun reference = RunBlocked(arm_, free, offset, wrist, -10.0);
  params.settle_frames = 0;  // the alignment off: what blocked paths got before
  PathExecutor plain = Make(params);
  const BlockedRun b = RunBlocked(arm_, plain, offset, wrist, stop);
  for (const BlockedRun* r : {&a, &b}) {
    EXPECT_EQ(r->state, ExecutionState::kSucceeded) << r->reason;
    EXPECT_EQ(r->blocked_joints, 1);
    EXPECT_NE(r->reason.find(name), std::string::npos) << r->reason;
  }
  EXPECT_GE(a.settle_loops, 29);  // the alignment ran (30 frames at one per loop)
  EXPECT_EQ(b.settle_loops, 0);
  EXPECT_EQ(a.pushes_into_stop, 0);
  // The stop only ever saw the follower's own push before it found the joint blocked.
  EXPECT_LT(a.joint_below_stop, 0.02);
  // Its corrected end is where it stands (believed), not beyond the stop.
  EXPECT_GE(ArmPath().back()[wrist] + aligned.status().cspace_delta[wrist],
            stop - offset[wrist] - 1e-9);
  EXPECT_EQ(reference.state, ExecutionState::kSucceeded);
  EXPECT_EQ(reference.blocked_joints, 0);
  // Measured: 2.41 mm blocked with the alignment, 2.45 mm unblocked (the hybrid pose's
  // orientation bias on the marker lever, which no correction sees), 3.49 mm without.
  EXPECT_LT(a.final_error, reference.final_error + 2e-4);
  EXPECT_GT(b.final_error, reference.final_error + 8e-4);
  std::printf(
      "blocked wrist: final TCP error %.2f mm with the alignment, %.2f mm without; %.2f mm "
      "unblocked with the alignment\n",
      a.final_error * 1e3, b.final_error * 1e3, reference.final_error * 1e3);
}

TEST_F(PathExecutorTest, TheFinalAlignmentEndsAfterItsTimeoutWhenTheMarkerIsOutOfView) {
  PathExecutorParams params = Params();
  params.settle_frames = 30;
  params.settle_timeout_s = 0.5;
  PathExecutor executor = Make(params);
  const NoisyRun run = RunNoisy(arm_, executor, VectorXd::Zero(7), 0.0, false, 1);
  EXPECT_EQ(run.state, ExecutionState::kSucceeded);
  EXPECT_TRUE(run.settled);
  EXPECT_LT(run.settle_frames, 30);
  // It held the end for the timeout (0.5 s at 100 Hz) with the Delta q it had (the marker's
  // latency while the arm moved), then succeeded.
  EXPECT_GE(run.settle_loops, 49);
  EXPECT_LE(run.settle_loops, 101);
  EXPECT_LT(run.final_error, 5e-3);
}

TEST_F(PathExecutorTest, BadFinalAlignmentParamsAreNamed) {
  PathExecutorParams params = Params();
  params.settle_frames = -1;
  EXPECT_THROW(params.Validate(7), InputError);
  params = Params();
  params.settle_timeout_s = 0.0;
  EXPECT_THROW(params.Validate(7), InputError);
  params = Params();
  params.settle_tcp_tolerance = std::nan("");
  EXPECT_THROW(params.Validate(7), InputError);
  params = Params();
  params.settle_standard_error = -1e-3;
  EXPECT_THROW(params.Validate(7), InputError);
}

}  // namespace
}  // namespace ambidex::execution
