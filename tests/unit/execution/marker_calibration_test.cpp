// MarkerCalibration: the online estimate of the chain's encoder offsets and the vision frame's
// error from marker frames, on synthetic observations of the ARMAR-III right arm.
#include <algorithm>
#include <cmath>
#include <optional>
#include <random>
#include <vector>

#include <gtest/gtest.h>

#include "components/execution/marker_calibration.hpp"
#include "components/execution/path_executor.hpp"
#include "framework/common/error.hpp"
#include "tests/unit/execution/armar3_fixture.hpp"

namespace ambidex::execution {
namespace {

using Eigen::Isometry3d;
using Eigen::Matrix3d;
using Eigen::Vector3d;
using Eigen::VectorXd;

constexpr double kDeg = M_PI / 180.0;

/// A synthetic robot: believed = true + offsets, and the cameras see the true marker through a
/// rigid vision-frame error (the head's offsets, no hand-eye calibration).
struct Synthetic {
  testing::Armar3RightArm arm;
  Vector3d marker;  ///< in the TCP frame (the right hand's marker)
  VectorXd offsets = VectorXd::Zero(7);
  Isometry3d vision_error = Isometry3d::Identity();
  Isometry3d root = Isometry3d::Identity();
  std::mt19937_64 rng{7};

  Synthetic()
      : marker(
            PathExecutor(arm.tree, arm.chain, arm.eefs.Get("right").marker, {}).marker_in_tcp()) {
    root.translation() = Vector3d(0.05, -0.2, 1.1);
    root.linear() = Eigen::AngleAxisd(0.3, Vector3d::UnitZ()).toRotationMatrix();
  }
  void SetErrors() {
    offsets << 1, -1, 1, 1, -1, -1, 1;
    offsets *= kDeg;
    vision_error = Eigen::AngleAxisd(1.5 * kDeg, Vector3d(0.3, 1.0, -0.2).normalized());
    vision_error.translation() = Vector3d(0.01, -0.02, 0.015);
  }
  /// A believed configuration, random around the bent pose (the arm moving through its range).
  VectorXd RandomBelieved() {
    std::uniform_real_distribution<double> u(-0.4, 0.4);
    VectorXd q = testing::Armar3RightArm::Bent();
    for (int i = 0; i < q.size(); ++i)
      q[i] += u(rng);
    return q.cwiseMax(arm.chain.lower_limits()).cwiseMin(arm.chain.upper_limits());
  }
  /// The marker seen at the believed q, with isotropic noise.
  Vector3d Observe(const VectorXd& believed, double noise) {
    std::normal_distribution<double> n(0.0, noise);
    const Vector3d truth = vision_error * (root * (arm.chain.TipPose(believed - offsets) * marker));
    return truth + Vector3d(n(rng), n(rng), n(rng));
  }
  /// A static point of the world (base_link) seen through the same vision error, with noise.
  Vector3d ObserveWorld(const Vector3d& point, double noise) {
    std::normal_distribution<double> n(0.0, noise);
    return vision_error * point + Vector3d(n(rng), n(rng), n(rng));
  }
  /// The true TCP orientation in the vision frame.
  Matrix3d TrueOrientation(const VectorXd& believed) const {
    return vision_error.linear() * root.linear() * arm.chain.TipPose(believed - offsets).linear();
  }
  Matrix3d BelievedOrientation(const VectorXd& believed) const {
    return root.linear() * arm.chain.TipPose(believed).linear();
  }
  /// The hybrid TCP's error from an orientation estimate [m].
  double TcpError(const Matrix3d& estimate, const VectorXd& believed) const {
    return ((estimate - TrueOrientation(believed)) * marker).norm();
  }
};

// The first joint's offset turns the whole arm about a fixed axis, exactly as a rotation of the
// vision frame about that axis does: the marker frames cannot tell the two apart (the prior
// splits them), but neither can the TCP orientation, so joint 0 and theta are not compared.
TEST(MarkerCalibrationTest, RecoversKnownOffsetsFromSyntheticObservations) {
  for (const double noise : {0.0, 1e-3}) {
    SCOPED_TRACE(noise);
    Synthetic s;
    s.SetErrors();
    MarkerCalibrationParams params;
    params.observation_std = std::max(noise, 1e-4);
    MarkerCalibration calibration(s.arm.chain, s.marker, params);
    for (int k = 0; k < 400; ++k) {
      const VectorXd q = s.RandomBelieved();
      calibration.Add(q, s.root, s.Observe(q, noise));
    }
    // The 4-sigma gate drops ~0.1 % of Gaussian frames.
    EXPECT_GE(calibration.accepted(), noise > 0.0 ? 395 : 400);
    EXPECT_FALSE(calibration.clamped());
    const double tolerance = noise > 0.0 ? 0.3 * kDeg : 0.02 * kDeg;  // the prior's pull
    for (int i = 1; i < 7; ++i)
      EXPECT_NEAR(calibration.joint_offsets()[i], s.offsets[i], tolerance) << "joint " << i;
    // At new configurations the corrected hybrid TCP is within 0.4 mm (0.05 mm without noise:
    // the MAP keeps a small pull of the prior); the
    // plain one is off by millimetres.
    for (int k = 0; k < 20; ++k) {
      const VectorXd q = s.RandomBelieved();
      Matrix3d rotation = Matrix3d::Zero();
      ASSERT_TRUE(calibration.TcpOrientation(q, s.root, rotation)) << calibration.std_ratio();
      EXPECT_LT(calibration.std_ratio(), 0.2);
      EXPECT_LT(s.TcpError(rotation, q), noise > 0.0 ? 4e-4 : 5e-5);
      EXPECT_GT(s.TcpError(s.BelievedOrientation(q), q), 1e-3);
    }
  }
}

TEST(MarkerCalibrationTest, StaysBoundedWithOutliers) {
  Synthetic s;
  s.SetErrors();
  MarkerCalibrationParams params;
  params.observation_std = 1e-3;
  MarkerCalibration calibration(s.arm.chain, s.marker, params);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  int outliers = 0;
  for (int k = 0; k < 400; ++k) {
    const VectorXd q = s.RandomBelieved();
    Vector3d observed = s.Observe(q, 1e-3);
    if (k % 10 == 5) {  // a wrong blob: 3 to 6 cm off
      const Vector3d d = Vector3d(u(s.rng), u(s.rng), u(s.rng)).normalized();
      observed += (0.03 + 0.03 * std::abs(u(s.rng))) * d;
      ++outliers;
    }
    if (k == 7) observed.x() = std::nan("");
    calibration.Add(q, s.root, observed);
  }
  EXPECT_GE(calibration.rejected(), outliers);
  EXPECT_LE(calibration.rejected(), outliers + 10);
  for (int i = 1; i < 7; ++i)
    EXPECT_NEAR(calibration.joint_offsets()[i], s.offsets[i], 0.15 * kDeg) << "joint " << i;
  const VectorXd q = s.RandomBelieved();
  Matrix3d rotation = Matrix3d::Zero();
  ASSERT_TRUE(calibration.TcpOrientation(q, s.root, rotation));
  EXPECT_LT(s.TcpError(rotation, q), 3e-4);

  // A useless tracker (3 cm noise on every frame, eight times what the estimator assumes): the
  // estimate stays inside its bounds and is never used.
  calibration.Reset();
  for (int k = 0; k < 400; ++k) {
    const VectorXd q2 = s.RandomBelieved();
    calibration.Add(q2, s.root, s.Observe(q2, 0.03));
  }
  EXPECT_GT(calibration.accepted(), 0);
  EXPECT_TRUE(calibration.joint_offsets().allFinite());
  EXPECT_LE(calibration.joint_offsets().cwiseAbs().maxCoeff(),
            calibration.params().max_joint_offset);
  EXPECT_LE(calibration.frame_rotation().norm(), calibration.params().max_frame_rotation + 1e-12);
  EXPECT_LE(calibration.frame_translation().norm(),
            calibration.params().max_frame_translation + 1e-12);
  rotation.setZero();
  EXPECT_FALSE(calibration.TcpOrientation(q, s.root, rotation));
  EXPECT_TRUE(rotation.isZero()) << "not written when unusable";
}

TEST(MarkerCalibrationTest, NoEffectWithoutOffsets) {
  Synthetic s;  // no offsets, no vision error
  MarkerCalibrationParams params;
  params.observation_std = 2e-3;
  MarkerCalibration exact(s.arm.chain, s.marker, params), noisy(s.arm.chain, s.marker, params);
  for (int k = 0; k < 300; ++k) {
    const VectorXd q = s.RandomBelieved();
    exact.Add(q, s.root, s.Observe(q, 0.0));
    noisy.Add(q, s.root, s.Observe(q, 2e-3));
  }
  EXPECT_LT(exact.joint_offsets().norm(), 1e-12);
  EXPECT_LT(exact.frame_rotation().norm(), 1e-12);
  EXPECT_LT(exact.frame_translation().norm(), 1e-12);
  for (int k = 0; k < 10; ++k) {
    const VectorXd q = s.RandomBelieved();
    Matrix3d rotation;
    ASSERT_TRUE(exact.TcpOrientation(q, s.root, rotation));
    EXPECT_LT((rotation - s.BelievedOrientation(q)).norm(), 1e-12);
    ASSERT_TRUE(noisy.TcpOrientation(q, s.root, rotation));
    EXPECT_LT(s.TcpError(rotation, q), 3e-4);  // the noise moves the hybrid TCP by < 0.3 mm
  }
}

TEST(MarkerCalibrationTest, FallsBackWhenTheFramesDoNotConstrainTheOrientation) {
  Synthetic s;
  s.SetErrors();
  MarkerCalibration calibration(s.arm.chain, s.marker);
  // The hand standing still: one configuration, many frames, merged into one entry.
  const VectorXd q = testing::Armar3RightArm::Bent();
  for (int k = 0; k < 200; ++k) {
    const MarkerFrameResult r = calibration.Add(q, s.root, s.Observe(q, 1e-3));
    EXPECT_EQ(r, k == 0 ? MarkerFrameResult::kAdded : MarkerFrameResult::kMerged);
  }
  EXPECT_EQ(calibration.entries(), 1);
  Matrix3d rotation = Matrix3d::Zero();
  EXPECT_FALSE(calibration.TcpOrientation(q, s.root, rotation));
  EXPECT_GT(calibration.std_ratio(), calibration.params().max_std_ratio);
  // Too few frames: not used either, however informative.
  MarkerCalibration early(s.arm.chain, s.marker);
  for (int k = 0; k < 10; ++k) {
    const VectorXd q2 = s.RandomBelieved();
    early.Add(q2, s.root, s.Observe(q2, 1e-3));
  }
  EXPECT_FALSE(early.TcpOrientation(q, s.root, rotation));
  // Disabled: nothing is added.
  MarkerCalibrationParams off;
  off.enabled = false;
  MarkerCalibration disabled(s.arm.chain, s.marker, off);
  EXPECT_EQ(disabled.Add(q, s.root, s.Observe(q, 1e-3)), MarkerFrameResult::kDisabled);
  EXPECT_FALSE(disabled.TcpOrientation(q, s.root, rotation));
}

// PathExecutor feeds each new marker frame once, at the believed configuration of its capture
// time (the frame's age back in its history), however late the frame arrives: the executor's
// estimate equals one fed directly with the capture configurations (relative frames: each with
// the target of its own image, MarkerSample::target_in_frame).
TEST(MarkerCalibrationTest, PathExecutorAddsDelayedFramesAtTheirCaptureConfiguration) {
  Synthetic s;
  s.SetErrors();
  s.root = Isometry3d::Identity();  // the chain root is base_link
  PathExecutorParams params;
  params.follower.workspace_velocity_limit = 0.2;
  params.calibration.relative_to_target = true;  // each frame with the target of its image
  PathExecutor executor(s.arm.tree, s.arm.chain, s.arm.eefs.Get("right").marker, params);
  MarkerCalibration reference(s.arm.chain, s.marker, params.calibration);
  VectorXd a = testing::Armar3RightArm::Bent(), b = a, c = a;
  b[0] += 0.3;
  b[3] -= 0.2;
  c[1] += 0.3;
  c[5] -= 0.3;
  const Isometry3d target = s.arm.chain.TipPose(c);
  ASSERT_TRUE(executor.StartPath({a, b, c}, target));
  constexpr double kDt = 0.01;
  constexpr int kFrameEvery = 3, kLatency = 5;  // 33 Hz camera, 50 ms latency
  std::vector<VectorXd> captured_q;
  std::vector<Vector3d> captured, captured_target;
  ExecutorInputs inputs;
  inputs.target_in_base = target;
  VectorXd q = a, v(7);
  int delivered = -1;
  for (int k = 0; k < 3000; ++k) {
    if (k % kFrameEvery == 0) {
      captured_q.push_back(q);
      captured.push_back(s.Observe(q, 1e-3));
      captured_target.push_back(s.ObserveWorld(target.translation(), 1e-3));
    }
    // The newest frame whose latency has passed (frame f was captured at loop f * kFrameEvery).
    const int f = (k - kLatency) / kFrameEvery;
    if (k >= kLatency && f < static_cast<int>(captured.size())) {
      inputs.marker = MarkerSample{};
      inputs.marker->visible = true;
      inputs.marker->position_in_base = captured[static_cast<size_t>(f)];
      inputs.marker->age_s = (k - f * kFrameEvery) * kDt;
      inputs.marker->target_in_frame = captured_target[static_cast<size_t>(f)];
      if (f != delivered) {
        reference.Add(captured_q[static_cast<size_t>(f)], s.root, captured[static_cast<size_t>(f)],
                      std::nullopt, captured_target[static_cast<size_t>(f)]);
        delivered = f;
      }
    }
    if (executor.Update(kDt, q, inputs, v).state != ExecutionState::kRunning) break;
    q += v * kDt;
  }
  EXPECT_EQ(executor.status().state, ExecutionState::kSucceeded);
  ASSERT_NE(executor.calibration(), nullptr);
  EXPECT_GT(reference.accepted(), 50);
  EXPECT_EQ(executor.calibration()->accepted(), reference.accepted());
  EXPECT_EQ(executor.calibration()->entries(), reference.entries());
  EXPECT_LT((executor.calibration()->joint_offsets() - reference.joint_offsets()).norm(), 1e-9);
  EXPECT_LT((executor.calibration()->frame_rotation() - reference.frame_rotation()).norm(), 1e-9);
  EXPECT_GT(executor.calibration()->joint_offsets().norm(), 0.1 * kDeg);
}

// An active head: the vision frame's rigid error follows the head's configuration, which follows
// the hand. Here its translation moves by up to +-8 mm and its rotation by +-1.5 mrad with the
// arm's configuration (as neck encoder offsets do while the neck turns). Absolute frames cannot
// be explained by one (theta, t) and bias the arm offsets; frames taken relative to a static
// target seen in the same image cancel the translation, and the estimate recovers the offsets
// and the hybrid TCP as with a still head.
TEST(MarkerCalibrationTest, RelativeFramesCancelAMovingHeadsRigidError) {
  Synthetic s;
  s.SetErrors();
  const Isometry3d still = s.vision_error;
  const Vector3d target(0.55, -0.25, 1.0);  // base_link
  MarkerCalibrationParams params;
  params.observation_std = 1e-3;
  MarkerCalibration absolute(s.arm.chain, s.marker, params);
  MarkerCalibration relative(s.arm.chain, s.marker, params);
  const VectorXd bent = testing::Armar3RightArm::Bent();
  for (int k = 0; k < 400; ++k) {
    const VectorXd q = s.RandomBelieved();
    // The head error at this frame: the still one moved with the (hand-following) head.
    const double turn = (q[0] - bent[0]) / 0.4, tilt = (q[1] - bent[1]) / 0.4;
    s.vision_error = still;
    s.vision_error.translation() += Vector3d(0.008 * turn, -0.006 * tilt, 0.004 * turn);
    s.vision_error.linear() =
        Eigen::AngleAxisd(1.5e-3 * turn, Vector3d::UnitZ()).toRotationMatrix() * still.linear();
    const Vector3d marker = s.Observe(q, 1e-3);
    absolute.Add(q, s.root, marker);
    EXPECT_NE(relative.Add(q, s.root, marker, std::nullopt, s.ObserveWorld(target, 1e-3)),
              MarkerFrameResult::kIgnored);
  }
  s.vision_error = still;
  EXPECT_TRUE(relative.relative());
  EXPECT_FALSE(absolute.relative());
  EXPECT_GE(relative.accepted(), 390);
  EXPECT_FALSE(relative.clamped());
  double relative_worst = 0.0, absolute_worst = 0.0;
  for (int i = 1; i < 7; ++i) {
    EXPECT_NEAR(relative.joint_offsets()[i], s.offsets[i], 0.3 * kDeg) << "joint " << i;
    absolute_worst = std::max(absolute_worst, std::abs(absolute.joint_offsets()[i] - s.offsets[i]));
    relative_worst = std::max(relative_worst, std::abs(relative.joint_offsets()[i] - s.offsets[i]));
  }
  EXPECT_GT(absolute_worst, 2.0 * relative_worst) << "the moving head biases absolute frames";
  for (int k = 0; k < 20; ++k) {
    const VectorXd q = s.RandomBelieved();
    Matrix3d rotation = Matrix3d::Zero();
    ASSERT_TRUE(relative.TcpOrientation(q, s.root, rotation)) << relative.std_ratio();
    EXPECT_LT(s.TcpError(rotation, q), 5e-4);
  }
}

TEST(MarkerCalibrationTest, RelativeAndAbsoluteFramesAreNotMixed) {
  Synthetic s;
  s.SetErrors();
  const Vector3d target(0.55, -0.25, 1.0);
  MarkerCalibration calibration(s.arm.chain, s.marker);
  VectorXd q = s.RandomBelieved();
  EXPECT_EQ(
      calibration.Add(q, s.root, s.Observe(q, 1e-3), std::nullopt, s.ObserveWorld(target, 1e-3)),
      MarkerFrameResult::kAdded);
  q = s.RandomBelieved();
  EXPECT_EQ(calibration.Add(q, s.root, s.Observe(q, 1e-3)), MarkerFrameResult::kIgnored);
  // A reference that is not finite is rejected (and counted).
  EXPECT_EQ(calibration.Add(q, s.root, s.Observe(q, 1e-3), std::nullopt,
                            Vector3d(std::nan(""), 0.0, 0.0)),
            MarkerFrameResult::kRejected);
  EXPECT_EQ(calibration.accepted(), 1);
  EXPECT_EQ(calibration.rejected(), 1);
  // Reset forgets the mode.
  calibration.Reset();
  EXPECT_EQ(calibration.Add(q, s.root, s.Observe(q, 1e-3)), MarkerFrameResult::kAdded);
  EXPECT_FALSE(calibration.relative());
}

// max_tcp_std: an estimate that passes the std ratio is still not used when its own posterior
// std of the TCP correction is above the absolute bound (the same frames, the same estimate).
TEST(MarkerCalibrationTest, AnAbsoluteStdBoundKeepsAWeakEstimateOut) {
  Synthetic s;
  s.SetErrors();
  MarkerCalibrationParams params;
  params.observation_std = 2e-3;
  std::vector<VectorXd> qs;
  std::vector<Vector3d> frames;
  for (int k = 0; k < 100; ++k) {
    qs.push_back(s.RandomBelieved());
    frames.push_back(s.Observe(qs.back(), 2e-3));
  }
  const VectorXd q = s.RandomBelieved();
  auto run = [&](double max_tcp_std, Matrix3d& rotation, double& tcp_std) {
    MarkerCalibrationParams p = params;
    p.max_tcp_std = max_tcp_std;
    MarkerCalibration calibration(s.arm.chain, s.marker, p);
    for (size_t k = 0; k < qs.size(); ++k)
      calibration.Add(qs[k], s.root, frames[k]);
    const bool usable = calibration.TcpOrientation(q, s.root, rotation);
    tcp_std = calibration.tcp_std();
    return usable;
  };
  Matrix3d loose_rotation, rotation;
  double loose_std = 0.0, tcp_std = 0.0;
  ASSERT_TRUE(run(0.0, loose_rotation, loose_std));  // no bound: the ratio decides
  ASSERT_GT(loose_std, 0.0);
  ASSERT_TRUE(std::isfinite(loose_std));
  EXPECT_FALSE(run(0.5 * loose_std, rotation, tcp_std));
  EXPECT_DOUBLE_EQ(tcp_std, loose_std);
  EXPECT_TRUE(run(2.0 * loose_std, rotation, tcp_std));
  EXPECT_LT((rotation - loose_rotation).norm(), 1e-12);
}

TEST(MarkerCalibrationTest, RejectsBadParameters) {
  testing::Armar3RightArm arm;
  MarkerCalibrationParams p;
  p.observation_std = 0.0;
  EXPECT_THROW(MarkerCalibration(arm.chain, Vector3d::Zero(), p), InputError);
  p = {};
  p.max_std_ratio = 1.5;
  EXPECT_THROW(MarkerCalibration(arm.chain, Vector3d::Zero(), p), InputError);
  p = {};
  p.max_tcp_std = -1e-3;
  EXPECT_THROW(MarkerCalibration(arm.chain, Vector3d::Zero(), p), InputError);
  p.max_tcp_std = std::nan("");
  EXPECT_THROW(MarkerCalibration(arm.chain, Vector3d::Zero(), p), InputError);
  p = {};
  p.capacity = 1;
  EXPECT_THROW(MarkerCalibration(arm.chain, Vector3d::Zero(), p), InputError);
}

}  // namespace
}  // namespace ambidex::execution
