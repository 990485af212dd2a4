// SceneLocalizer and HandMarkerTracker on ARMAR-III: truth vs belief of the head.
#include "components/perception/scene_localizer.hpp"

#include <cmath>
#include <string>
#include <vector>

#include <algorithm>

#include <gtest/gtest.h>

#include "components/perception/hand_marker_tracker.hpp"
#include "framework/common/error.hpp"

namespace ambidex::perception {
namespace {

constexpr double kDeg = M_PI / 180.0;

class Armar3PerceptionTest : public ::testing::Test {
 protected:
  Armar3PerceptionTest()
      : tree_(model::KinematicTree::FromUrdfFile(AMBIDEX_SOURCE_DIR "/robots/armar3/armar3.urdf")) {
    q_ = tree_.NeutralConfiguration();
    // Head turned down and to the left so the left hand (arms forward at q = 0) is in view.
    q_[tree_.DofIndex("neck_1_pitch")] = -0.4;
    q_[tree_.DofIndex("neck_3_yaw")] = 0.45;
    q_[tree_.DofIndex("head_tilt")] = -0.6;
    std::vector<Eigen::Isometry3d> poses(tree_.num_links());
    tree_.ForwardKinematics(q_, poses);
    const Eigen::Isometry3d hand = poses[tree_.LinkIndex("hand_left")];
    tcp_in_base_ = poses[tree_.LinkIndex("tcp_left")].translation();
    // The marker sits at the TCP; the target 5 cm in front of it, an obstacle further on.
    markers_.markers = {{"hand_left", hand.inverse() * tcp_in_base_}};
    // A robot placed off the world origin: the localizer must go through robot_pose.
    scene_.robot_pose =
        Eigen::Translation3d(1.0, -2.0, 0.1) * Eigen::AngleAxisd(0.3, Eigen::Vector3d::UnitZ());
    AddObject("cup", tcp_in_base_ + Eigen::Vector3d(0.05, 0.0, 0.0), 0.2);
    AddObstacle("box", tcp_in_base_ + Eigen::Vector3d(0.15, -0.05, -0.05));
    AddObstacle("behind", Eigen::Vector3d(-1.0, 0.0, 1.0));  // behind the robot: never seen
  }

  void AddObject(const std::string& name, const Eigen::Vector3d& in_base, double yaw) {
    scene::Object o;
    o.name = name;
    o.shape.shape = geometry::Shape::Cylinder(0.03, 0.1);
    o.shape.pose = scene_.robot_pose * Eigen::Translation3d(in_base) *
                   Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ());
    scene_.objects.push_back(o);
  }
  void AddObstacle(const std::string& name, const Eigen::Vector3d& in_base) {
    scene::Obstacle o;
    o.name = name;
    o.shape.shape = geometry::Shape::Box(0.1, 0.1, 0.1);
    o.shape.pose = scene_.robot_pose * Eigen::Translation3d(in_base);
    scene_.obstacles.push_back(o);
  }

  StereoHeadParams NoNoise() const {
    StereoHeadParams p;
    p.pixel_noise_std = 0.0;
    return p;
  }

  // Cup and marker seen once; returns false when either is missing.
  bool See(StereoHead& head, const SceneLocalizer& localizer, const HandMarkerTracker& tracker,
           PerceivedBody& cup, MarkerObservation& marker) {
    std::vector<PerceivedBody> bodies;
    std::vector<MarkerObservation> markers;
    localizer.Localize(head, bodies);
    tracker.Track(head, markers);
    if (bodies.empty() || bodies[0].name != "cup" || !markers[0].visible) return false;
    cup = bodies[0];
    marker = markers[0];
    return true;
  }

  model::KinematicTree tree_;
  Eigen::VectorXd q_;
  Eigen::Vector3d tcp_in_base_;
  HandMarkerTrackerParams markers_;
  scene::Scene scene_;
};

TEST_F(Armar3PerceptionTest, ExactEncodersWithoutNoisePerceiveTheTruth) {
  StereoHead head(tree_, NoNoise());
  SceneLocalizer localizer(scene_, {.orientation_noise_std = 0.0});
  HandMarkerTracker tracker(tree_, markers_);
  head.Update(q_, q_);
  std::vector<PerceivedBody> bodies;
  localizer.Localize(head, bodies);
  ASSERT_EQ(bodies.size(), 2u);  // cup and box; "behind" is not reported
  EXPECT_EQ(bodies[0].name, "cup");
  EXPECT_EQ(bodies[0].kind, BodyKind::kObject);
  EXPECT_EQ(bodies[1].name, "box");
  EXPECT_EQ(bodies[1].kind, BodyKind::kObstacle);
  for (const PerceivedBody& b : bodies) {
    const Eigen::Isometry3d& truth = localizer.true_pose_in_base(b.kind, b.index);
    EXPECT_LT((b.pose_in_base.translation() - truth.translation()).norm(), 1e-9) << b.name;
    EXPECT_LT((b.pose_in_base.linear() - truth.linear()).norm(), 1e-9) << b.name;
  }
  EXPECT_LT((localizer.true_pose_in_base(BodyKind::kObject, 0).translation() -
             (tcp_in_base_ + Eigen::Vector3d(0.05, 0.0, 0.0)))
                .norm(),
            1e-12);
  std::vector<MarkerObservation> markers;
  tracker.Track(head, markers);
  ASSERT_EQ(markers.size(), 1u);
  ASSERT_TRUE(markers[0].visible);
  EXPECT_EQ(markers[0].link, "hand_left");
  EXPECT_LT((markers[0].position_in_base - tcp_in_base_).norm(), 1e-9);
}

TEST_F(Armar3PerceptionTest, ExactEncodersWithNoiseStayWithinTheNoiseBound) {
  StereoHead head(tree_, {});  // 0.5 px
  SceneLocalizer localizer(scene_);
  HandMarkerTracker tracker(tree_, markers_);
  head.Update(q_, q_);
  const Eigen::Isometry3d& truth = localizer.true_pose_in_base(BodyKind::kObject, 0);
  double max_position = 0.0, max_angle = 0.0;
  for (int i = 0; i < 200; ++i) {
    PerceivedBody cup;
    MarkerObservation marker;
    ASSERT_TRUE(See(head, localizer, tracker, cup, marker));
    max_position =
        std::max(max_position, (cup.pose_in_base.translation() - truth.translation()).norm());
    max_angle =
        std::max(max_angle,
                 Eigen::AngleAxisd(truth.linear().transpose() * cup.pose_in_base.linear()).angle());
  }
  // Depth ~0.6 m: sigma_z = z^2/(f b) sqrt(2) 0.5 px ~ 5 mm; 200 draws stay below ~4 sigma.
  EXPECT_GT(max_position, 1e-4);  // the noise is there
  EXPECT_LT(max_position, 0.02);
  EXPECT_GT(max_angle, 1e-4);
  EXPECT_LT(max_angle, 4 * 0.005 + 1e-9);
}

// The property of paper section V-E: target and hand are seen through the same (wrong) head
// pose, so the marker-to-target vector is far more accurate than either absolute position.
TEST_F(Armar3PerceptionTest, NeckOffsetShiftsThePosesButTheMarkerToTargetVectorStaysAccurate) {
  Eigen::VectorXd believed = q_;
  believed[tree_.DofIndex("neck_1_pitch")] += 1.0 * kDeg;
  StereoHead head(tree_, NoNoise());
  SceneLocalizer localizer(scene_, {.orientation_noise_std = 0.0});
  HandMarkerTracker tracker(tree_, markers_);
  head.Update(q_, believed);
  PerceivedBody cup;
  MarkerObservation marker;
  ASSERT_TRUE(See(head, localizer, tracker, cup, marker));

  const Eigen::Isometry3d& truth = localizer.true_pose_in_base(BodyKind::kObject, 0);
  const Eigen::Vector3d true_marker = tracker.TruePosition(head, 0);
  const double absolute_error = (cup.pose_in_base.translation() - truth.translation()).norm();
  const double marker_error = (marker.position_in_base - true_marker).norm();
  const Eigen::Vector3d true_relative = truth.translation() - true_marker;
  const double relative_error =
      ((cup.pose_in_base.translation() - marker.position_in_base) - true_relative).norm();

  // The perceived world is displaced by the believed-vs-true camera transform...
  const Eigen::Isometry3d error = head.believed_left_camera() * head.true_left_camera().inverse();
  EXPECT_LT((cup.pose_in_base.translation() - error * truth.translation()).norm(), 1e-9);
  EXPECT_LT((cup.pose_in_base.linear() - error.linear() * truth.linear()).norm(), 1e-9);
  // ... by about a centimetre for 1 degree at ~0.7 m from the neck ...
  EXPECT_GT(absolute_error, 0.005);
  EXPECT_GT(marker_error, 0.005);
  // ... while the relative vector only turns by the error angle: |e| <= angle * |d|.
  EXPECT_LE(relative_error, 1.0 * kDeg * true_relative.norm() + 1e-9);
  EXPECT_LT(relative_error, 0.15 * absolute_error);
  RecordProperty("absolute_error_um", static_cast<int>(1e6 * absolute_error));
  RecordProperty("marker_error_um", static_cast<int>(1e6 * marker_error));
  RecordProperty("relative_error_um", static_cast<int>(1e6 * relative_error));
}

TEST_F(Armar3PerceptionTest, RelativeVectorStaysAccurateWithNoiseAndSeveralHeadOffsets) {
  Eigen::VectorXd believed = q_;
  believed[tree_.DofIndex("neck_1_pitch")] += 1.0 * kDeg;
  believed[tree_.DofIndex("neck_3_yaw")] -= 1.0 * kDeg;
  believed[tree_.DofIndex("hip_yaw")] += 0.5 * kDeg;
  StereoHeadParams params;
  params.pixel_noise_std = 0.3;
  StereoHead head(tree_, params);
  SceneLocalizer localizer(scene_);
  HandMarkerTracker tracker(tree_, markers_);
  head.Update(q_, believed);
  const Eigen::Vector3d true_cup = localizer.true_pose_in_base(BodyKind::kObject, 0).translation();
  const Eigen::Vector3d true_marker = tracker.TruePosition(head, 0);
  double absolute_sq = 0.0, relative_sq = 0.0;
  const int n = 300;
  for (int i = 0; i < n; ++i) {
    PerceivedBody cup;
    MarkerObservation marker;
    ASSERT_TRUE(See(head, localizer, tracker, cup, marker));
    absolute_sq += (cup.pose_in_base.translation() - true_cup).squaredNorm();
    relative_sq +=
        ((cup.pose_in_base.translation() - marker.position_in_base) - (true_cup - true_marker))
            .squaredNorm();
  }
  const double absolute_rms = std::sqrt(absolute_sq / n), relative_rms = std::sqrt(relative_sq / n);
  EXPECT_GT(absolute_rms, 0.01);
  // The remaining relative error is the pixel noise of two points (a few mm), not the head.
  EXPECT_LT(relative_rms, 0.5 * absolute_rms);
  RecordProperty("absolute_rms_um", static_cast<int>(1e6 * absolute_rms));
  RecordProperty("relative_rms_um", static_cast<int>(1e6 * relative_rms));
}

// An eye encoder offset (0.6 deg on eye_left, as the demo's 5 mrad offsets give) with calibrated
// stereo extrinsics is a rigid error of the left camera: the perceived world moves by the
// believed-vs-true camera transform and the marker-to-target vector stays accurate. Taking the
// right camera from the eye encoders as well turns the same offset into a vergence error that
// scales the depth of every point (the demo's seed 11: the perceived sideboard 13 cm high).
TEST_F(Armar3PerceptionTest, AnEyeOffsetIsARigidErrorWithCalibratedStereo) {
  Eigen::VectorXd believed = q_;
  believed[tree_.DofIndex("eye_left")] += 0.01;
  const SceneLocalizer localizer(scene_, {.orientation_noise_std = 0.0});
  const HandMarkerTracker tracker(tree_, markers_);
  double relative_error[2] = {0.0, 0.0}, depth_scale_error[2] = {0.0, 0.0};
  for (bool from_encoders : {false, true}) {
    StereoHeadParams params = NoNoise();
    params.stereo_from_encoders = from_encoders;
    StereoHead head(tree_, params);
    head.Update(q_, believed);
    PerceivedBody cup;
    MarkerObservation marker;
    ASSERT_TRUE(See(head, localizer, tracker, cup, marker));
    const Eigen::Isometry3d& truth = localizer.true_pose_in_base(BodyKind::kObject, 0);
    const Eigen::Vector3d true_relative = truth.translation() - tracker.TruePosition(head, 0);
    relative_error[from_encoders] =
        ((cup.pose_in_base.translation() - marker.position_in_base) - true_relative).norm();
    const Eigen::Isometry3d error = head.believed_left_camera() * head.true_left_camera().inverse();
    depth_scale_error[from_encoders] =
        (cup.pose_in_base.translation() - error * truth.translation()).norm();
  }
  EXPECT_LT(depth_scale_error[0], 1e-9);     // calibrated: exactly the rigid camera error
  EXPECT_LE(relative_error[0], 0.01 * 0.1);  // |e| <= angle * |d| (d ~ 5 cm)
  EXPECT_GT(depth_scale_error[1], 0.01);     // from the encoders: centimetres at ~0.6 m
  EXPECT_GT(relative_error[1], 5.0 * relative_error[0]);
}

TEST_F(Armar3PerceptionTest, WhatTheCamerasCannotSeeIsNotReported) {
  Eigen::VectorXd q = q_;
  q[tree_.DofIndex("neck_1_pitch")] = 0.4;  // head up and away: neither hand nor table in view
  q[tree_.DofIndex("head_tilt")] = 0.6;
  StereoHead head(tree_, {});
  SceneLocalizer localizer(scene_);
  HandMarkerTracker tracker(tree_, markers_);
  head.Update(q, q);
  std::vector<PerceivedBody> bodies;
  std::vector<MarkerObservation> markers;
  localizer.Localize(head, bodies);
  tracker.Track(head, markers);
  EXPECT_TRUE(bodies.empty());
  ASSERT_EQ(markers.size(), 1u);
  EXPECT_FALSE(markers[0].visible);
}

/// A body whose origin is out of view is localized from a visible corner: the sideboard's centre
/// lies inside it, below the top, out of the view of a head looking at the target.
TEST_F(Armar3PerceptionTest, ABodyWhoseOriginIsOutOfViewIsLocalizedFromAVisibleCorner) {
  // A 2 m tall panel whose lower end stands beside the cup: its centre is far above the view.
  scene::Scene s = scene_;
  const Eigen::Vector3d centre_in_base = tcp_in_base_ + Eigen::Vector3d(0.12, 0.0, 0.95);
  scene::Obstacle panel;
  panel.name = "panel";
  panel.shape.shape = geometry::Shape::Box(0.1, 0.1, 2.0);
  panel.shape.pose = s.robot_pose * Eigen::Translation3d(centre_in_base);
  s.obstacles.push_back(panel);
  StereoHead head(tree_, NoNoise());
  head.Update(q_, q_);
  ASSERT_FALSE(head.ObservePoint(centre_in_base).has_value())
      << "the test needs the panel's centre out of view";
  SceneLocalizerParams lp;
  lp.orientation_noise_std = 0.0;
  SceneLocalizer localizer(s, lp);
  std::vector<PerceivedBody> bodies;
  localizer.Localize(head, bodies);
  const auto it = std::find_if(bodies.begin(), bodies.end(),
                               [](const PerceivedBody& b) { return b.name == "panel"; });
  ASSERT_NE(it, bodies.end()) << "the panel's lower corners are in view";
  // Exact encoders, no noise: the perceived pose is the truth, origin included.
  EXPECT_NEAR((it->pose_in_base.translation() - centre_in_base).norm(), 0.0, 1e-6);
  EXPECT_EQ(SurfacePoints(panel.shape.shape).size(), 14u);
  // The body behind the robot is still not seen.
  EXPECT_EQ(std::count_if(bodies.begin(), bodies.end(),
                          [](const PerceivedBody& b) { return b.name == "behind"; }),
            0);
}

TEST_F(Armar3PerceptionTest, SameSeedSameResult) {
  auto run = [&](std::uint64_t seed) {
    StereoHeadParams params;
    params.seed = seed;
    StereoHead head(tree_, params);
    SceneLocalizer localizer(scene_);
    HandMarkerTracker tracker(tree_, markers_);
    head.Update(q_, q_);
    PerceivedBody cup;
    MarkerObservation marker;
    EXPECT_TRUE(See(head, localizer, tracker, cup, marker));
    return std::pair(cup.pose_in_base, marker.position_in_base);
  };
  const auto a = run(3), b = run(3), c = run(4);
  EXPECT_EQ(a.first.matrix(), b.first.matrix());
  EXPECT_EQ(a.second, b.second);
  EXPECT_NE(a.second, c.second);
}

TEST_F(Armar3PerceptionTest, BadInputThrows) {
  StereoHeadParams params;
  params.left_camera_link = "no_such_camera";
  EXPECT_THROW(StereoHead(tree_, params), InputError);
  params = {};
  params.pixel_noise_std = -1.0;
  EXPECT_THROW(StereoHead(tree_, params), InputError);
  EXPECT_THROW(SceneLocalizer(scene_, {.orientation_noise_std = -0.1}), InputError);
  EXPECT_THROW(HandMarkerTracker(tree_, {{{"no_such_hand", Eigen::Vector3d::Zero()}}}), InputError);
  StereoHead head(tree_, {});
  EXPECT_THROW(head.ObservePoint(Eigen::Vector3d::Zero()), InputError);  // before Update()
  EXPECT_THROW(head.Update(Eigen::VectorXd::Zero(3), q_), InputError);
}

}  // namespace
}  // namespace ambidex::perception
