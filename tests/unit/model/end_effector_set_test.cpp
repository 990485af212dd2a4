/// EndEffectorSet: ARMAR-III's file loads and matches the tree; bad files give file:line:col.
#include <string>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "framework/common/error.hpp"
#include "framework/robotics/model/end_effector_set.hpp"

namespace ambidex::model {
namespace {

using ::testing::HasSubstr;

const std::string kDir = AMBIDEX_SOURCE_DIR "/robots/armar3";

class EndEffectorSetTest : public ::testing::Test {
 protected:
  KinematicTree tree_ = KinematicTree::FromUrdfFile(kDir + "/armar3.urdf");

  void ExpectError(const std::string& yaml, const std::string& location,
                   const std::string& message) {
    try {
      (void)EndEffectorSet::Parse(yaml, "test.eef.yaml", tree_);
      ADD_FAILURE() << "no error for:\n" << yaml;
    } catch (const InputError& e) {
      EXPECT_THAT(e.what(), HasSubstr("test.eef.yaml:" + location)) << e.what();
      EXPECT_THAT(e.what(), HasSubstr(message)) << e.what();
    }
  }
};

TEST_F(EndEffectorSetTest, Armar3FileLoads) {
  const auto set = EndEffectorSet::Load(kDir + "/armar3.eef.yaml", tree_);
  ASSERT_EQ(set.end_effectors().size(), 2u);
  for (const std::string side : {"left", "right"}) {
    const EndEffector& e = set.Get(side);
    EXPECT_EQ(e.tcp_link, "tcp_" + side);
    EXPECT_EQ(e.chain.size(), 7u);
    EXPECT_EQ(e.chain.front(), "shoulder_1_" + side);
    EXPECT_EQ(e.chain.back(), "wrist_2_" + side);
    EXPECT_EQ(e.prefix_joints, (std::vector<std::string>{"hip_pitch", "hip_roll", "hip_yaw"}));
    // The hand links are exactly the links below the wrist_2 link.
    const int wrist = tree_.LinkIndex("wrist_2_" + side + "_link");
    for (const auto& h : e.hand_links) {
      const int l = tree_.LinkIndex(h);
      EXPECT_TRUE(tree_.IsAncestor(wrist, l) && l != wrist) << h;
    }
    EXPECT_EQ(set.MakeChain(tree_, side, false).size(), 7);
    const Chain with_hip = set.MakeChain(tree_, side, true);
    EXPECT_EQ(with_hip.size(), 10);
    EXPECT_EQ(with_hip.root_link(), 0);
  }
  EXPECT_EQ(set.Find("nose"), nullptr);
  EXPECT_THROW(set.Get("nose"), InputError);
  // Adjacent links are disabled, symmetrically; the two hands are always checked.
  const int torso = tree_.LinkIndex("hip_yaw_link");
  const int shoulder = tree_.LinkIndex("shoulder_1_left_link");
  EXPECT_TRUE(set.IsDisabled(torso, shoulder));
  EXPECT_TRUE(set.IsDisabled(shoulder, torso));
  EXPECT_FALSE(set.IsDisabled(tree_.LinkIndex("hand_left"), tree_.LinkIndex("hand_right")));
  EXPECT_FALSE(set.IsDisabled(tree_.LinkIndex("hand_left"), torso));
  EXPECT_GT(set.disabled_pairs().size(), 10u);
  for (const auto& p : set.disabled_pairs())
    EXPECT_FALSE(p.reason.empty());
}

const char* kGood = R"(robot: armar3
end_effectors:
  left:
    chain: [shoulder_1_left, shoulder_2_left, upperarm_left, elbow_left, underarm_left, wrist_1_left, wrist_2_left]
    tcp: tcp_left
    hand_links: [hand_left]
)";

TEST_F(EndEffectorSetTest, MinimalFileWithoutOptionalKeys) {
  const auto set = EndEffectorSet::Parse(kGood, "test.eef.yaml", tree_);
  EXPECT_TRUE(set.Get("left").prefix_joints.empty());
  EXPECT_TRUE(set.disabled_pairs().empty());
  EXPECT_FALSE(set.IsDisabled(1, 2));
}

TEST_F(EndEffectorSetTest, SyntaxErrorHasLineAndColumn) {
  ExpectError("end_effectors:\n  left: [a, b\n", "3:", "YAML syntax error");
}

TEST_F(EndEffectorSetTest, UnknownJointHasLineAndColumn) {
  std::string y = kGood;
  y.replace(y.find("elbow_left"), 10, "elbow_lefty");
  ExpectError(y, "4:62", "unknown joint 'elbow_lefty'");
}

TEST_F(EndEffectorSetTest, UnknownLinkHasLineAndColumn) {
  std::string y = kGood;
  y.replace(y.find("tcp: tcp_left"), 13, "tcp: tcp_lef");
  ExpectError(y, "5:10", "unknown link 'tcp_lef'");
}

TEST_F(EndEffectorSetTest, UnknownAndMissingKeys) {
  ExpectError(std::string(kGood) + "    gripper: yes\n", "7:5", "unknown key 'gripper'");
  ExpectError("end_effectors:\n  left:\n    chain: [elbow_left]\n    hand_links: []\n", "3:5",
              "missing the key 'tcp'");
  ExpectError("robot: panda\nend_effectors: {}\n", "1:8", "does not match");
}

TEST_F(EndEffectorSetTest, ChainThatIsNotAPath) {
  ExpectError(R"(end_effectors:
  left:
    chain: [shoulder_1_left, elbow_left]
    tcp: tcp_left
    hand_links: [hand_left]
)",
              "3:12", "not the movable joints");
  ExpectError(R"(end_effectors:
  right:
    chain: [shoulder_1_left, shoulder_2_left, upperarm_left, elbow_left, underarm_left, wrist_1_left, wrist_2_left]
    tcp: tcp_right
    hand_links: [hand_right]
)",
              "3:12", "does not move link 'tcp_right'");
}

TEST_F(EndEffectorSetTest, HandLinkOutsideTheHand) {
  std::string y = kGood;
  y.replace(y.find("hand_links: [hand_left]"), 23, "hand_links: [hand_left, hand_right]");
  ExpectError(y, "6:29", "hand link 'hand_right' is not moved by");
}

TEST_F(EndEffectorSetTest, HandMarkerIsReadAndChecked) {
  const auto armar = EndEffectorSet::Load(kDir + "/armar3.eef.yaml", tree_);
  ASSERT_TRUE(armar.Get("left").marker.has_value());
  EXPECT_EQ(armar.Get("left").marker->link, "hand_left");
  EXPECT_DOUBLE_EQ(armar.Get("left").marker->offset.y(), -armar.Get("right").marker->offset.y());
  EXPECT_FALSE(EndEffectorSet::Parse(kGood, "test.eef.yaml", tree_).Get("left").marker);

  ExpectError(std::string(kGood) + "    marker: {link: hand_right}\n", "7:20",
              "marker link 'hand_right' is not moved by");
  ExpectError(std::string(kGood) + "    marker: {link: hand_left, offset: [0, 1]}\n", "7:39",
              "3 numbers");
  ExpectError(std::string(kGood) + "    marker: {link: hand_left, offset: [0, x, 1]}\n", "7:43",
              "3 numbers");
  ExpectError(std::string(kGood) + "    marker: {link: hand_left, size: 1}\n", "7:31",
              "unknown key 'size'");
}

TEST_F(EndEffectorSetTest, ContactShapesAreNamedShapesOfHandLinks) {
  const auto armar = EndEffectorSet::Load(kDir + "/armar3.eef.yaml", tree_);
  for (const std::string side : {"left", "right"}) {
    const std::vector<ShapeRef>& c = armar.Get(side).contact_shapes;
    ASSERT_EQ(c.size(), 2u) << side;
    const Link& hand = tree_.link(tree_.LinkIndex("hand_" + side));
    for (const ShapeRef& s : c) {
      EXPECT_EQ(s.link, "hand_" + side);
      ASSERT_GE(s.index, 0);
      ASSERT_LT(s.index, static_cast<int>(hand.collision.size()));
      EXPECT_EQ(hand.collision_names[static_cast<std::size_t>(s.index)], s.name);
    }
    EXPECT_EQ(c[0].name, "fingers");
    EXPECT_EQ(c[1].name, "thumb");
  }
  EXPECT_TRUE(
      EndEffectorSet::Parse(kGood, "test.eef.yaml", tree_).Get("left").contact_shapes.empty());
  const auto one = EndEffectorSet::Parse(
      std::string(kGood) + "    contact_shapes: {hand_left: [thumb]}\n", "test.eef.yaml", tree_);
  ASSERT_EQ(one.Get("left").contact_shapes.size(), 1u);
  EXPECT_EQ(one.Get("left").contact_shapes[0].index, 2);

  ExpectError(std::string(kGood) + "    contact_shapes: {hand_left: [nails]}\n", "7:34",
              "link 'hand_left' has no <collision name=\"nails\">");
  ExpectError(std::string(kGood) + "    contact_shapes: {hand_right: [fingers]}\n", "7:22",
              "'hand_right' is not one of the hand_links of 'left'");
  ExpectError(std::string(kGood) + "    contact_shapes: [fingers]\n", "7:21", "must be a map");
  ExpectError(std::string(kGood) + "    contact_shapes: {hand_left: fingers}\n", "7:33",
              "must be a list");
}

TEST_F(EndEffectorSetTest, BadDisabledPairs) {
  ExpectError(std::string(kGood) + "disabled_collisions:\n  - {link1: hand_left, link2: ghost}\n",
              "8:31", "unknown link 'ghost'");
  ExpectError(std::string(kGood) + "disabled_collisions:\n  - {link1: hand_left}\n", "8:5",
              "missing the key 'link2'");
  ExpectError(std::string(kGood) + "disabled_collisions: 3\n", "7:22", "must be a list");
}

TEST_F(EndEffectorSetTest, MissingFile) {
  try {
    (void)EndEffectorSet::Load("/nonexistent/x.eef.yaml", tree_);
    FAIL();
  } catch (const InputError& e) {
    EXPECT_THAT(e.what(), HasSubstr("/nonexistent/x.eef.yaml"));
  }
}

}  // namespace
}  // namespace ambidex::model
