// SelfOcclusion (ray vs link covering spheres) on a one-sphere robot and on ARMAR-III: the left
// hand held in front of the cameras hides what is behind it (the target), but not its own marker
// or the obstacles beside it.
#include "components/perception/self_occlusion.hpp"

#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "components/perception/hand_marker_tracker.hpp"
#include "framework/common/error.hpp"
#include "framework/robotics/model/end_effector_set.hpp"
#include "framework/robotics/scene/scene_loader.hpp"

namespace ambidex::perception {
namespace {

// A base link and a ball of radius 0.1 at (1, 0, 0) on a fixed joint.
constexpr const char* kBallRobot = R"(<robot name="ball">
  <link name="base_link"/>
  <link name="ball"><collision><geometry><sphere radius="0.1"/></geometry></collision></link>
  <joint name="fix" type="fixed"><parent link="base_link"/><child link="ball"/>
    <origin xyz="1 0 0" rpy="0 0 0"/></joint>
</robot>)";

TEST(SelfOcclusionTest, SegmentsThroughASphereAreBlockedOthersAndEndpointsInsideAreNot) {
  const auto tree = model::KinematicTree::FromUrdfString(kBallRobot, "ball.urdf");
  std::vector<Eigen::Isometry3d> poses(static_cast<std::size_t>(tree.num_links()));
  tree.ForwardKinematics(Eigen::VectorXd::Zero(tree.num_dofs()), poses);
  const SelfOcclusion occ(tree);
  ASSERT_EQ(occ.num_spheres(), 1u);
  const Eigen::Vector3d o(0, 0, 0);
  EXPECT_TRUE(occ.Blocked(o, {2, 0, 0}, poses));      // straight through the centre
  EXPECT_TRUE(occ.Blocked(o, {2, 0.19, 0}, poses));   // grazing: passes 0.095 from the centre
  EXPECT_FALSE(occ.Blocked(o, {2, 0.22, 0}, poses));  // passes 0.11 from the centre
  EXPECT_FALSE(occ.Blocked(o, {0.8, 0, 0}, poses));   // ends before the sphere
  EXPECT_FALSE(occ.Blocked(o, {-2, 0, 0}, poses));    // the other way
  EXPECT_FALSE(occ.Blocked(o, {1.05, 0, 0}, poses));  // the point is inside: exempt
  EXPECT_FALSE(occ.Blocked({1, 0.05, 0}, {3, 0, 0}, poses));  // the camera is inside: exempt
  EXPECT_EQ(occ.BlockingLink(o, {2, 0, 0}, poses), tree.LinkIndex("ball"));
  EXPECT_FALSE(occ.Blocked(o, {2, 0, 0}, poses, tree.LinkIndex("ball")));  // the mount link
  // Padding grows the sphere.
  const SelfOcclusion padded(tree, 0.05);
  EXPECT_TRUE(padded.Blocked(o, {2, 0.22, 0}, poses));
  EXPECT_THROW(SelfOcclusion(tree, -0.1), InputError);
}

TEST(SelfOcclusionTest, Armar3HandInFrontOfTheCamerasHidesThePointBehindItButNotItsMarker) {
  // Head down at the sideboard, left hand raised into view (the perception test scene).
  const scene::Scene scene =
      scene::LoadScene(AMBIDEX_SOURCE_DIR "/tests/system/perception/kitchen_head_down.yaml");
  const auto tree = model::KinematicTree::FromUrdfFile(scene.robot.string());
  const auto eefs = model::EndEffectorSet::Load(scene.end_effectors.string(), tree);
  Eigen::VectorXd q = tree.NeutralConfiguration();
  for (const scene::JointValue& v : scene.start)
    q[tree.DofIndex(v.joint)] = v.value;
  StereoHeadParams hp;
  hp.pixel_noise_std = 0.0;
  StereoHead head(tree, hp);
  head.Update(q, q);
  const SelfOcclusion occ(tree);

  // A point 1.5x as far as the marker along the left camera's ray through it: behind the hand.
  const model::HandMarker& m = *eefs.Get("left").marker;
  const Eigen::Vector3d marker =
      head.true_poses()[static_cast<std::size_t>(tree.LinkIndex(m.link))] * m.offset;
  const Eigen::Vector3d cam = head.true_left_camera().translation();
  const int hand = tree.LinkIndex("hand_left");
  const Eigen::Vector3d behind = cam + 1.5 * (marker - cam);
  ASSERT_TRUE(head.ObservePoint(behind).has_value()) << "the test point must be in view";
  const int blocker = occ.BlockingLink(cam, behind, head.true_poses());
  ASSERT_GE(blocker, 0);
  EXPECT_TRUE(tree.IsAncestor(tree.LinkIndex("shoulder_1_left_link"), blocker) ||
              blocker == tree.LinkIndex("shoulder_1_left_link"))
      << "blocked by " << tree.link(blocker).name << ", not by the left arm";
  head.set_occlusion(&occ);
  EXPECT_FALSE(head.ObservePoint(behind).has_value()) << "seen through the hand";

  // The hand's own marker stays visible (its mount link never occludes it), the target behind
  // the hand is hidden, the cup beside it is not.
  HandMarkerTracker tracker(tree, {.markers = {{m.link, m.offset}}});
  std::vector<MarkerObservation> seen;
  tracker.Track(head, seen);
  EXPECT_TRUE(seen[0].visible) << "the marker is hidden by its own hand";
  const Eigen::Vector3d target = scene.target().shape.pose.translation();  // robot at the origin
  EXPECT_FALSE(head.ObservePoint(target).has_value()) << "the target is behind the hand";
  EXPECT_EQ(occ.BlockingLink(cam, target, head.true_poses()), hand);
  const Eigen::Vector3d cup = scene.obstacles[3].shape.pose.translation();
  ASSERT_EQ(scene.obstacles[3].name, "cup");
  EXPECT_TRUE(head.ObservePoint(cup).has_value()) << "the cup is not behind the hand";
  head.set_occlusion(nullptr);
  EXPECT_TRUE(head.ObservePoint(behind).has_value());
  EXPECT_TRUE(head.ObservePoint(target).has_value());
}

}  // namespace
}  // namespace ambidex::perception
