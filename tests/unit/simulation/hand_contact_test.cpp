// The open-hand contact model of ARMAR-III (hand_contact.hpp) at the kitchen scene's planned
// grasps: the open hand leaves the grasp volume free where the URDF hand's straight finger box
// overlaps the target; with push_objects the target moves only when the palm or the fingers touch
// it; closing attaches it and brings back the URDF (closed) shapes; contact still loads the wrist
// F/T sensor; the joint limits hold at every step.
#include "components/simulation/hand_contact.hpp"

#include <gtest/gtest.h>

#include <cstdio>
#include <string>
#include <vector>

#include "components/simulation/scene_contact.hpp"
#include "components/simulation/simulator.hpp"
#include "framework/common/error.hpp"
#include "framework/robotics/model/kinematic_tree.hpp"
#include "framework/robotics/scene/scene_loader.hpp"
#include "tests/unit/simulation/within_limits.hpp"

namespace ambidex::simulation {
namespace {

using testing::WithinLimits;

const std::string kUrdf = AMBIDEX_SOURCE_DIR "/robots/armar3/armar3.urdf";
const std::string kKitchen = AMBIDEX_SOURCE_DIR "/scenes/kitchen.yaml";
constexpr double kStiffness = 2e4;  // SimulatorParams' default contact stiffness [N/m]
constexpr double kObjectMass = 0.5;

std::string Side(const std::string& eef) {
  return eef == "left" ? "left" : "right";
}

/// One kitchen grasp: the hand link's pose in the world with the TCP at the grasp pose.
struct GraspCase {
  std::string eef;
  std::string name;
  Eigen::Isometry3d hand = Eigen::Isometry3d::Identity();
};

class HandContactTest : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    scene_ = new scene::Scene(scene::LoadScene(kKitchen));
    tree_ = new model::KinematicTree(model::KinematicTree::FromUrdfFile(kUrdf));
  }
  static void TearDownTestSuite() {
    delete scene_;
    delete tree_;
  }

  /// TCP pose in the hand link frame, from the URDF.
  static Eigen::Isometry3d HandToTcp(const std::string& eef) {
    const Simulator sim(kUrdf);
    return sim.TrueLinkPose("hand_" + Side(eef)).inverse() * sim.TrueLinkPose("tcp_" + Side(eef));
  }

  static std::vector<GraspCase> Grasps() {
    std::vector<GraspCase> out;
    const scene::Object& target = scene_->target();
    for (const std::string eef : {"left", "right"}) {
      const Eigen::Isometry3d tcp_to_hand = HandToTcp(eef).inverse();
      const scene::GraspSet* set = target.GraspsFor(eef);
      if (set == nullptr) continue;
      for (const scene::Grasp& g : set->grasps)
        out.push_back({eef, g.name, target.shape.pose * g.tcp_in_object * tcp_to_hand});
    }
    return out;
  }

  /// The hand's shapes on body 0 against the target alone, or against the obstacles alone.
  static SceneContact Contact(const std::vector<geometry::PlacedShape>& hand, bool target,
                              bool push = false) {
    std::vector<RobotShape> shapes;
    for (const geometry::PlacedShape& s : hand) {
      RobotShape r;
      r.shape = s;
      shapes.push_back(r);
    }
    SceneContact contact;
    contact.Configure(shapes, kStiffness, ObjectPush{push, 0.5, {0, 0, -9.81}});
    const scene::Object& t = scene_->target();
    if (target) {
      contact.AddBody(SceneBody{t.name, t.shape.shape, t.shape.pose, true, kObjectMass});
    } else {
      for (const scene::Obstacle& o : scene_->obstacles)
        contact.AddBody(SceneBody{o.name, o.shape.shape, o.shape.pose, false, 0.0});
    }
    return contact;
  }

  static std::vector<geometry::PlacedShape> UrdfHand(const std::string& eef) {
    return tree_->link(tree_->LinkIndex("hand_" + Side(eef))).collision;
  }
  static std::vector<geometry::PlacedShape> OpenHand(const std::string& eef) {
    return Armar3HandContact(eef == "left" ? Armar3Side::kLeft : Armar3Side::kRight).open;
  }

  /// The total penalty force [N] on the hand at `hand`.
  static double Force(const SceneContact& contact, const Eigen::Isometry3d& hand) {
    std::vector<ContactForce> forces;
    contact.Compute({BodyPose{hand}}, forces);
    double total = 0.0;
    for (const ContactForce& f : forces)
      total += f.force_world.norm();
    return total;
  }

  /// The hand moved by `d` along its approach (the TCP's z, which is the hand's z).
  static Eigen::Isometry3d Advanced(const Eigen::Isometry3d& hand, double d) {
    return hand * Eigen::Translation3d(0.0, 0.0, d);
  }

  /// How far the hand advances from `hand` along its approach before it touches the target
  /// (0 when it touches already) [m], in 0.5 mm steps up to 0.2 m.
  static double Gap(const std::vector<geometry::PlacedShape>& shapes,
                    const Eigen::Isometry3d& hand) {
    const SceneContact contact = Contact(shapes, true);
    for (double d = 0.0; d < 0.2; d += 5e-4) {
      if (Force(contact, Advanced(hand, d)) > 0.0) return d;
    }
    return 0.2;
  }

  static scene::Scene* scene_;
  static model::KinematicTree* tree_;
};
scene::Scene* HandContactTest::scene_ = nullptr;
model::KinematicTree* HandContactTest::tree_ = nullptr;

TEST_F(HandContactTest, ClosedHandIsTheUrdfHandAndTheOpenHandDiffers) {
  for (const std::string eef : {"left", "right"}) {
    const HandContactSpec spec =
        Armar3HandContact(eef == "left" ? Armar3Side::kLeft : Armar3Side::kRight);
    EXPECT_EQ(spec.link, "hand_" + eef);
    const std::vector<geometry::PlacedShape> urdf = UrdfHand(eef);
    ASSERT_EQ(spec.closed.size(), urdf.size());
    for (std::size_t i = 0; i < urdf.size(); ++i) {
      EXPECT_EQ(spec.closed[i].shape.type, urdf[i].shape.type);
      EXPECT_LT((spec.closed[i].shape.size - urdf[i].shape.size).norm(), 1e-9) << eef << i;
      EXPECT_LT((spec.closed[i].pose.matrix() - urdf[i].pose.matrix()).norm(), 1e-9) << eef << i;
    }
    // The open hand keeps the hand's parts: palm (two segments), the fingers, the thumb.
    ASSERT_EQ(spec.open.size(), 4u);
    EXPECT_LT((spec.open[3].pose.matrix() - urdf[2].pose.matrix()).norm(), 1e-9) << "thumb";
  }
}

// At every planned grasp of the kitchen scene (TCP at the grasp pose in the target's frame) the
// URDF hand's finger box overlaps the target (the reason push_objects was off); the open hand
// touches neither the target nor any obstacle, and reaches the target only after advancing
// several centimetres past the grasp pose.
TEST_F(HandContactTest, OpenHandClearsTheTargetAtEveryKitchenGraspWhereTheUrdfHandOverlaps) {
  const std::vector<GraspCase> grasps = Grasps();
  ASSERT_EQ(grasps.size(), 20u);
  double min_gap = 1.0;
  for (const GraspCase& g : grasps) {
    SCOPED_TRACE(g.eef + " " + g.name);
    const double urdf_force = Force(Contact(UrdfHand(g.eef), true), g.hand);
    EXPECT_GT(urdf_force, 100.0) << "the straight finger box overlaps the target";
    EXPECT_EQ(Force(Contact(OpenHand(g.eef), true), g.hand), 0.0) << "open hand vs target";
    EXPECT_EQ(Force(Contact(OpenHand(g.eef), false), g.hand), 0.0) << "open hand vs obstacles";
    const double gap = Gap(OpenHand(g.eef), g.hand);
    std::printf("%-5s %-18s URDF hand overlap force %6.0f N; open hand touches after %4.1f mm\n",
                g.eef.c_str(), g.name.c_str(), urdf_force, 1e3 * gap);
    min_gap = std::min(min_gap, gap);
  }
  EXPECT_GT(min_gap, 0.03) << "margin for the execution's final TCP error (a few mm)";
}

// The hand comes in along the approach from 5 cm before the grasp pose to 12 cm past it, 1 mm per
// servo tick, with push_objects: the open hand reaches the grasp pose without moving the target,
// then pushes it only on the ticks where the palm touches it (and then by about the overlap); the
// URDF hand has shoved it before reaching the grasp pose.
TEST_F(HandContactTest, ApproachPushesTheTargetOnlyWhereThePalmTouchesIt) {
  const Eigen::Vector3d start = scene_->target().shape.pose.translation();
  for (const GraspCase& g : Grasps()) {
    SCOPED_TRACE(g.eef + " " + g.name);
    for (const bool open : {true, false}) {
      SceneContact contact = Contact(open ? OpenHand(g.eef) : UrdfHand(g.eef), true, true);
      double moved_before_grasp = 0.0, moved = 0.0;
      for (int mm = -50; mm <= 120; ++mm) {
        const std::vector<BodyPose> poses{BodyPose{Advanced(g.hand, 1e-3 * mm)}};
        const bool touching = Force(contact, poses[0].pose) > 0.0;
        const double step = contact.Advance(poses);
        if (open && step > 0.0) {
          ASSERT_TRUE(touching) << "moved without a touch at " << mm << " mm";
          ASSERT_LE(step, 1.5e-3) << "about the hand's advance";
        }
        moved += step;
        if (mm <= 0) moved_before_grasp += step;
      }
      const Eigen::Vector3d end = contact.Pose(0, {BodyPose{g.hand}}).translation();
      EXPECT_NEAR(end.z(), start.z(), 1e-12) << "it slides on its support";
      if (open) {
        EXPECT_EQ(moved_before_grasp, 0.0);
        EXPECT_GT(moved, 0.02) << "the palm pushes it once it touches";
      } else {
        EXPECT_GT(moved_before_grasp, 0.005) << "the URDF hand shoves it on the approach";
      }
    }
  }
}

/// The ARMAR-III simulator with the open-hand contact model, noise-free sensors, and the kitchen
/// target placed so that the left TCP is at grasp `grasp` of it now, shifted by `shift` along
/// the approach (negative: the object nearer the hand).
struct Armar3Scene {
  explicit Armar3Scene(bool open_hand, bool push = true) : sim(kUrdf, Params(open_hand, push)) {
    sim.Step(0.01);
  }
  static SimulatorParams Params(bool open_hand, bool push) {
    SimulatorParams p;
    p.push_objects = push;
    p.ft_force_noise_std = 0.0;
    p.ft_torque_noise_std = 0.0;
    if (open_hand) p.hand_contact = Armar3HandContact();
    return p;
  }
  Simulator sim;
};

const scene::Grasp& FindGrasp(const scene::Scene& scene, const std::string& name) {
  for (const scene::Grasp& g : scene.target().GraspsFor("left")->grasps) {
    if (g.name == name) return g;
  }
  throw InputError("no grasp " + name);
}

SceneBody Target(const scene::Scene& scene, const Eigen::Isometry3d& tcp, const std::string& grasp,
                 double shift, const std::string& name = "target") {
  const scene::Object& t = scene.target();
  const Eigen::Isometry3d pose =
      tcp * Eigen::Translation3d(0.0, 0.0, shift) * FindGrasp(scene, grasp).tcp_in_object.inverse();
  return SceneBody{name, t.shape.shape, pose, true, kObjectMass};
}

// The hanging left hand at grasp l_side_45 of a target: the open hand does not touch it and it
// stays put (push_objects on), where the URDF hand's finger box shoves it away. Closing grasps it
// and switches to the closed (URDF) shapes; it lifts with the hand and loads the wrist with its
// weight; opening releases it and brings back the open shapes. Joint limits hold at every step.
TEST_F(HandContactTest, Armar3OpenHandAtAGraspLeavesTheTargetAndClosingAttachesIt) {
  for (const bool open : {true, false}) {
    Armar3Scene s(open);
    const double rest = s.sim.TrueWrench(s.sim.FtSensorIndex("left")).force.norm();
    const Eigen::Isometry3d tcp = s.sim.TrueLinkPose("tcp_left");
    const SceneBody target = Target(*scene_, tcp, "l_side_45", 0.0);
    s.sim.AddSceneBody(target);
    double peak = 0.0;
    for (int i = 0; i < 30; ++i) {
      s.sim.Step(0.01);
      peak = std::max(peak, s.sim.contact_force());
      ASSERT_TRUE(WithinLimits(s.sim));
    }
    const double shift =
        (s.sim.SceneBodyPose("target").translation() - target.pose.translation()).norm();
    std::printf("%s hand at l_side_45: peak contact %.2f N, target moved %.1f mm\n",
                open ? "open" : "URDF", peak, 1e3 * shift);
    if (!open) {
      EXPECT_GT(shift, 0.01) << "the straight finger box shoves the target";
      continue;
    }
    EXPECT_EQ(peak, 0.0);
    EXPECT_EQ(shift, 0.0);
    EXPECT_FALSE(s.sim.HandClosed("tcp_left"));
    EXPECT_EQ(s.sim.Grasp("tcp_left", 0.05), "target");
    EXPECT_TRUE(s.sim.HandClosed("tcp_left"));
    EXPECT_TRUE(s.sim.HandClosed("hand_left")) << "one body, one hand";
    EXPECT_FALSE(s.sim.HandClosed("tcp_right"));
    const Eigen::Isometry3d held =
        s.sim.TrueLinkPose("hand_left").inverse() * s.sim.SceneBodyPose("target");
    Eigen::VectorXd v = Eigen::VectorXd::Zero(static_cast<Eigen::Index>(s.sim.num_joints()));
    v[static_cast<Eigen::Index>(s.sim.JointIndex("elbow_left"))] = 0.5;
    for (int i = 0; i < 40; ++i) {
      s.sim.CommandJointVelocities(v);
      s.sim.Step(0.01);
      ASSERT_TRUE(WithinLimits(s.sim));
      ASSERT_EQ(s.sim.contact_force(), 0.0) << "the closed hand holds the target clear";
    }
    const Eigen::Isometry3d now =
        s.sim.TrueLinkPose("hand_left").inverse() * s.sim.SceneBodyPose("target");
    EXPECT_LT((now.matrix() - held.matrix()).norm(), 1e-9) << "it moves with the hand";
    EXPECT_GT((s.sim.SceneBodyPose("target").translation() - target.pose.translation()).norm(),
              0.03);
    s.sim.Step(0.3);  // watchdog: still again
    EXPECT_NEAR(s.sim.TrueWrench(s.sim.FtSensorIndex("left")).force.norm(), rest + 0.5 * 9.81, 0.05)
        << "the held target's weight";
    EXPECT_EQ(s.sim.Release("tcp_left"), "target");
    EXPECT_FALSE(s.sim.HandClosed("tcp_left"));
  }
}

// A closed hand's finger column reaches where the open hand leaves room: an obstacle just ahead
// of the open palm is touched only after the hand closes (on nothing), and untouched again after
// it opens; the touch shows up in the wrist wrench.
TEST_F(HandContactTest, Armar3HandShapeSwitchesWithTheHandState) {
  Armar3Scene s(true);
  const std::size_t ft = s.sim.FtSensorIndex("left");
  const Eigen::Vector3d rest = s.sim.TrueWrench(ft).force;
  // A 4 cm cube centred 4.5 cm past the TCP: inside the straight finger box (z <= 0.192 in the
  // hand, 6.2 cm past the TCP), 3 cm clear of the open hand's front (z = 0.086).
  SceneBody cube{"cube", geometry::Shape::Box(0.04, 0.04, 0.04),
                 s.sim.TrueLinkPose("tcp_left") * Eigen::Translation3d(-0.009, -0.023, 0.045),
                 false, 0.0};
  s.sim.AddSceneBody(cube);
  s.sim.Step(0.05);
  EXPECT_EQ(s.sim.contact_force(), 0.0) << "open";
  EXPECT_LT((s.sim.TrueWrench(ft).force - rest).norm(), 1e-6);
  EXPECT_EQ(s.sim.Grasp("tcp_left", 0.05), "") << "an obstacle is not grasped";
  double peak = 0.0, wrench = 0.0;
  for (int i = 0; i < 10; ++i) {
    s.sim.Step(0.01);
    peak = std::max(peak, s.sim.contact_force());
    wrench = std::max(wrench, (s.sim.TrueWrench(ft).force - rest).norm());
    ASSERT_TRUE(WithinLimits(s.sim));
  }
  std::printf("closed hand in the cube: peak contact %.0f N, wrist force change %.0f N\n", peak,
              wrench);
  EXPECT_GT(peak, 50.0) << "closed: the finger column is in the cube";
  EXPECT_GT(wrench, 0.5 * peak) << "the contact reaches the wrist sensor";
  s.sim.Release("tcp_left");
  s.sim.Step(0.3);
  EXPECT_EQ(s.sim.contact_force(), 0.0) << "open again";
}

// The left hand (at q = 0 its approach points forward, horizontally) swings sideways about the
// upper arm into the place of a target at grasp l_side_45 of the TCP's final pose: the open hand
// ends at the grasp pose without a touch, the URDF hand's finger box sweeps the target along. A
// second target 7 cm nearer the hand along the approach is pushed by the open palm only once it
// touches it, with about its friction on the wrist sensor.
TEST_F(HandContactTest, Armar3HandSwingingIntoTheGraspPushesTheTargetOnlyOnTouch) {
  auto sweep = [](Simulator& sim, auto&& each) {
    Eigen::VectorXd v = Eigen::VectorXd::Zero(static_cast<Eigen::Index>(sim.num_joints()));
    v[static_cast<Eigen::Index>(sim.JointIndex("upperarm_left"))] = 0.5;
    for (int i = 0; i < 60; ++i) {
      sim.CommandJointVelocities(v);
      sim.Step(0.01);
      each(i);
    }
    sim.CommandJointVelocities(Eigen::VectorXd::Zero(v.size()));
    sim.Step(0.01);
  };
  // Dry run: the TCP's final pose, and the wrist wrench without any object, step by step.
  Armar3Scene dry(true);
  const std::size_t ft = dry.sim.FtSensorIndex("left");
  const Eigen::Isometry3d tcp0 = dry.sim.TrueLinkPose("tcp_left");
  std::vector<Eigen::Vector3d> free_wrench;
  sweep(dry.sim, [&](int) { free_wrench.push_back(dry.sim.TrueWrench(ft).force); });
  const Eigen::Isometry3d end = dry.sim.TrueLinkPose("tcp_left");
  const Eigen::Vector3d travel = end.translation() - tcp0.translation();
  std::printf("the TCP travels %.1f cm, %.1f cm of it along the approach\n", 1e2 * travel.norm(),
              1e2 * travel.dot(end.linear().col(2)));
  ASSERT_GT(travel.norm(), 0.1) << "the hand swings";
  ASSERT_LT(std::abs(travel.dot(end.linear().col(2))), 0.3 * travel.norm())
      << "sideways to the approach";

  for (const bool open : {true, false}) {
    Armar3Scene s(open);
    const SceneBody far = Target(*scene_, end, "l_side_45", 0.0, "far");
    s.sim.AddSceneBody(far);
    double far_moved = 0.0;
    sweep(s.sim, [&](int) {
      far_moved = (s.sim.SceneBodyPose("far").translation() - far.pose.translation()).norm();
    });
    std::printf("%s hand swinging to grasp l_side_45: the target moved %.1f mm\n",
                open ? "open" : "URDF", 1e3 * far_moved);
    if (open) {
      EXPECT_EQ(far_moved, 0.0) << "the open hand reaches the grasp pose without a touch";
    } else {
      EXPECT_GT(far_moved, 0.01) << "the finger box sweeps it along";
    }
  }

  Armar3Scene s(true);
  const SceneBody near = Target(*scene_, end, "l_side_45", -0.07, "near");
  s.sim.AddSceneBody(near);
  bool touched = false;
  double moved = 0.0, peak = 0.0, wrench = 0.0;
  sweep(s.sim, [&](int i) {
    ASSERT_TRUE(WithinLimits(s.sim));
    const double now = (s.sim.SceneBodyPose("near").translation() - near.pose.translation()).norm();
    if (s.sim.contact_force() > 0.0) touched = true;
    if (!touched) {
      ASSERT_EQ(now, 0.0) << "moved before a touch, step " << i;
      ASSERT_LT((s.sim.TrueWrench(ft).force - free_wrench[static_cast<std::size_t>(i)]).norm(),
                1e-6);
    }
    moved = now;
    peak = std::max(peak, s.sim.contact_force());
    wrench = std::max(
        wrench, (s.sim.TrueWrench(ft).force - free_wrench[static_cast<std::size_t>(i)]).norm());
  });
  const double friction = 0.5 * kObjectMass * 9.81;
  std::printf(
      "open palm pushing the near target: moved %.1f mm, peak contact %.2f N (friction "
      "%.2f N), wrist force change %.2f N\n",
      1e3 * moved, peak, friction, wrench);
  EXPECT_TRUE(touched);
  EXPECT_GT(moved, 0.005) << "the palm pushed it";
  EXPECT_LT(peak, 2.0 * friction) << "the push costs about its friction";
  EXPECT_GT(wrench, 0.3 * friction) << "and the wrist sensor feels it";
}

TEST_F(HandContactTest, BadHandContactSpecsThrowNamingTheField) {
  SimulatorParams p;
  p.hand_contact = Armar3HandContact();
  p.hand_contact[1].link = "no_such_link";
  try {
    Simulator sim(kUrdf, p);
    FAIL() << "accepted an unknown link";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("hand_contact"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("no_such_link"), std::string::npos) << e.what();
  }
  p.hand_contact = Armar3HandContact();
  p.hand_contact[0].open[0].shape.size.x() = -0.01;
  EXPECT_THROW(p.Validate(), InputError);
  p.hand_contact = {Armar3HandContact(Armar3Side::kLeft), Armar3HandContact(Armar3Side::kLeft)};
  EXPECT_THROW(p.Validate(), InputError);
}

}  // namespace
}  // namespace ambidex::simulation
