/// The ARMAR-III URDF against the Simox data: the README's check numbers at q = 0 and an
/// independent composition of the Simox XML (parsed here with tinyxml2, following the README's
/// rules) in random configurations.
#include <cmath>
#include <cstdlib>
#include <fstream>
#include <iterator>
#include <map>
#include <numbers>
#include <random>
#include <string>
#include <vector>

#include <gtest/gtest.h>
#include <tinyxml2.h>

#include <Eigen/Eigenvalues>

#include "framework/robotics/model/chain.hpp"
#include "framework/robotics/model/kinematic_tree.hpp"
#include "tests/support/temp_dir.hpp"

namespace ambidex::model {
namespace {

const std::string kRobotDir = AMBIDEX_SOURCE_DIR "/robots/armar3";
constexpr double kPi = std::numbers::pi;

class Armar3Test : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    tree_ = new KinematicTree(KinematicTree::FromUrdfFile(kRobotDir + "/armar3.urdf"));
  }
  static void TearDownTestSuite() {
    delete tree_;
    tree_ = nullptr;
  }
  std::vector<Eigen::Isometry3d> Fk(const Eigen::VectorXd& q) const {
    std::vector<Eigen::Isometry3d> poses(tree_->num_links());
    tree_->ForwardKinematics(q, poses);
    return poses;
  }
  static KinematicTree* tree_;
};
KinematicTree* Armar3Test::tree_ = nullptr;

// Simox platform frame (x right, y forward, z up), mm -> base_link (REP-103), m.
Eigen::Vector3d FromPlatform(double x, double y, double z) {
  return Eigen::Vector3d(y, -x, z) / 1000.0;
}

TEST_F(Armar3Test, NamesOfTheContract) {
  EXPECT_EQ(tree_->link(0).name, "base_link");
  for (const char* j : {"hip_pitch", "hip_roll", "hip_yaw", "neck_1_pitch", "neck_2_roll",
                        "neck_3_yaw", "head_tilt", "cameras", "eye_left", "eye_right"}) {
    EXPECT_GE(tree_->DofIndex(j), 0) << j;
  }
  for (const std::string s : {"left", "right"}) {
    for (const std::string j : {"shoulder_1_", "shoulder_2_", "upperarm_", "elbow_", "underarm_",
                                "wrist_1_", "wrist_2_"}) {
      EXPECT_GE(tree_->DofIndex(j + s), 0) << j + s;
    }
    EXPECT_GE(tree_->FindLink("tcp_" + s), 0);
    EXPECT_GE(tree_->FindLink("eye_" + s + "_camera"), 0);
  }
  EXPECT_EQ(tree_->num_dofs(), 24);
}

TEST_F(Armar3Test, TcpPositionsAtZero) {
  const auto poses = Fk(Eigen::VectorXd::Zero(tree_->num_dofs()));
  const auto& left = poses[tree_->LinkIndex("tcp_left")];
  const auto& right = poses[tree_->LinkIndex("tcp_right")];
  EXPECT_LT((left.translation() - Eigen::Vector3d(0.513, 0.31948, 1.0775)).norm(), 1e-3);
  EXPECT_LT((right.translation() - Eigen::Vector3d(0.513, -0.31948, 1.0775)).norm(), 1e-3);
  // z of the TCP is the approach direction: +x of base_link at q = 0.
  EXPECT_LT((left.linear().col(2) - Eigen::Vector3d::UnitX()).norm(), 1e-6);
  EXPECT_LT((right.linear().col(2) - Eigen::Vector3d::UnitX()).norm(), 1e-6);
}

struct TableRow {
  const char* joint;
  double x, y, z;     // position in the platform frame, mm
  double ax, ay, az;  // axis in the platform frame
};

// README table "pos in platform (mm)" and "axis in platform".
const TableRow kTable[] = {
    {"hip_pitch", 0, 158, 890, 1, 0, 0},
    {"hip_roll", 0, 158, 890, 0, 1, 0},
    {"hip_yaw", 0, 158, 890, 0, 0, 1},
    {"neck_1_pitch", 0, 123, 1493, 1, 0, 0},
    {"neck_2_roll", 0, 123, 1493, 0, 1, 0},
    {"neck_3_yaw", 0, 123, 1493, 0, 0, 1},
    {"head_tilt", 0, 123, 1613, 1, 0, 0},
    {"cameras", 0, 223, 1667.5, -1, 0, 0},
    {"eye_left", -46.5, 223, 1667.5, 0, 0, -1},
    {"eye_right", 46.5, 223, 1667.5, 0, 0, -1},
    {"shoulder_1_left", -232, 123, 1375, -1, 0, 0},
    {"shoulder_2_left", -232, 123, 1375, 0, -1, 0},
    {"upperarm_left", -232, 123, 1375, 0.259, 0, 0.966},
    {"elbow_left", -312.23, 143, 1075.56, 0.966, 0, -0.259},
    {"underarm_left", -319.48, 143, 1077.5, 0, -1, 0},
    {"wrist_1_left", -319.48, 383, 1077.5, -0.259, 0, -0.966},
    {"wrist_2_left", -319.48, 383, 1077.5, -0.966, 0, 0.259},
    {"shoulder_1_right", 232, 123, 1375, -1, 0, 0},
    {"shoulder_2_right", 232, 123, 1375, 0, -1, 0},
    {"upperarm_right", 232, 123, 1375, -0.259, 0, 0.966},
    {"elbow_right", 312.23, 143, 1075.56, 0.966, 0, 0.259},
    {"underarm_right", 319.48, 143, 1077.5, 0, -1, 0},
    {"wrist_1_right", 319.48, 383, 1077.5, 0.259, 0, -0.966},
    {"wrist_2_right", 319.48, 383, 1077.5, -0.966, 0, -0.259},
};

TEST_F(Armar3Test, JointPositionsAndAxesOfTheTable) {
  const auto poses = Fk(Eigen::VectorXd::Zero(tree_->num_dofs()));
  for (const TableRow& row : kTable) {
    const Joint& j = tree_->joint(tree_->JointIndex(row.joint));
    const Eigen::Isometry3d& frame = poses[j.child_link];
    const Eigen::Vector3d axis = frame.linear() * j.axis;
    EXPECT_LT((frame.translation() - FromPlatform(row.x, row.y, row.z)).norm(), 1e-3) << row.joint;
    // The table's axes are rounded to 3 decimals.
    EXPECT_LT((axis - FromPlatform(row.ax, row.ay, row.az) * 1000.0).norm(), 1e-3) << row.joint;
  }
}

TEST_F(Armar3Test, LimitsFromTheData) {
  auto expect = [&](const char* joint, double lo, double hi) {
    const Joint& j = tree_->joint(tree_->JointIndex(joint));
    EXPECT_NEAR(j.limits.lower, lo, 1e-4) << joint;
    EXPECT_NEAR(j.limits.upper, hi, 1e-4) << joint;
    EXPECT_DOUBLE_EQ(j.limits.velocity, 1.0) << joint;
    EXPECT_GT(j.limits.effort, 0.0) << joint;
  };
  expect("hip_pitch", -0.7854, 0.7854);
  expect("cameras", -0.5236, 0.7854);
  expect("eye_left", -0.5236, 0.5236);
  expect("shoulder_1_left", -1.8659, 1.3963);
  expect("shoulder_2_left", -1.6514, 0.2417);
  expect("elbow_left", -2.1461, 0.9599);
  expect("wrist_2_left", -0.6702, 0.7735);
  expect("shoulder_1_right", -1.8665, 1.3963);
  expect("upperarm_right", -1.8869, 1.2905);
  expect("wrist_2_right", -0.5393, 0.8878);
}

TEST_F(Armar3Test, MassesAndInertias) {
  auto mass = [&](const char* link) { return tree_->link(tree_->LinkIndex(link)).inertial.mass; };
  EXPECT_DOUBLE_EQ(mass("base_link"), 100.0);
  EXPECT_DOUBLE_EQ(mass("hip_yaw_link"), 15.415);
  EXPECT_NEAR(mass("head_tilt_link"), 6.8, 0.01);
  EXPECT_DOUBLE_EQ(mass("shoulder_1_left_link"), 3.65);
  EXPECT_NEAR(mass("underarm_right_link"), 2.266, 0.001);
  for (const Link& l : tree_->links()) {
    if (l.inertial.mass == 0.0) continue;
    // Positive definite and satisfying the triangle inequality of principal moments.
    Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> es(l.inertial.inertia);
    const Eigen::Vector3d m = es.eigenvalues();
    EXPECT_GT(m.minCoeff(), 0.0) << l.name;
    EXPECT_LE(m[2], m[0] + m[1] + 1e-12) << l.name;
  }
}

// Sum of the <Physics><Mass> of the Simox node `name` and every node below it (<Child>), in kg,
// read from one Simox file (the hand's subtree lives in its own file).
double SimoxSubtreeMass(const std::string& file, const std::string& name) {
  tinyxml2::XMLDocument doc;
  if (doc.LoadFile(file.c_str()) != tinyxml2::XML_SUCCESS) {
    ADD_FAILURE() << "cannot read " << file;
    return 0.0;
  }
  std::map<std::string, const tinyxml2::XMLElement*> nodes;
  for (const auto* n = doc.RootElement()->FirstChildElement("RobotNode"); n != nullptr;
       n = n->NextSiblingElement("RobotNode")) {
    nodes[n->Attribute("name")] = n;
  }
  double total = 0.0;
  std::vector<std::string> open{name};
  while (!open.empty()) {
    const std::string current = open.back();
    open.pop_back();
    const auto it = nodes.find(current);
    if (it == nodes.end()) {
      ADD_FAILURE() << "no node " << current << " in " << file;
      continue;
    }
    if (const auto* ph = it->second->FirstChildElement("Physics")) {
      if (const auto* m = ph->FirstChildElement("Mass")) {
        const char* unit = m->Attribute("unit") ? m->Attribute("unit") : m->Attribute("units");
        total += m->DoubleAttribute("value") *
                 (unit != nullptr && std::string(unit) == "g" ? 1e-3 : 1.0);
      }
    }
    for (const auto* c = it->second->FirstChildElement("Child"); c != nullptr;
         c = c->NextSiblingElement("Child")) {
      open.emplace_back(c->Attribute("name"));
    }
  }
  return total;
}

// Each hand is one rigid link carrying the whole Simox hand: both palm segments and ten finger
// links (6.6 kg), not the README's rounded "0.8 plus 0.5 per finger link" (5.8 kg).
TEST_F(Armar3Test, HandMassIsTheSimoxHandSubtree) {
  const double left = SimoxSubtreeMass(kRobotDir + "/simox/ArmarIII-LeftHand.xml", "Hand Palm 1 L");
  const double right =
      SimoxSubtreeMass(kRobotDir + "/simox/ArmarIII-RightHand.xml", "Hand Palm 1 R");
  EXPECT_NEAR(left, 6.6, 1e-9);
  EXPECT_NEAR(right, 6.6, 1e-9);
  EXPECT_NEAR(tree_->link(tree_->LinkIndex("hand_left")).inertial.mass, left, 1e-9);
  EXPECT_NEAR(tree_->link(tree_->LinkIndex("hand_right")).inertial.mass, right, 1e-9);
}

TEST_F(Armar3Test, CollisionGeometryEnclosesTheLinks) {
  auto shapes = [&](const char* link) { return tree_->link(tree_->LinkIndex(link)).collision; };
  // Upper arm 310.6 mm, forearm 240.1 mm, one cylinder each.
  for (const char* s : {"left", "right"}) {
    const auto upper = shapes((std::string("upperarm_") + s + "_link").c_str());
    ASSERT_EQ(upper.size(), 1u);
    EXPECT_EQ(upper[0].shape.type, geometry::ShapeType::kCylinder);
    EXPECT_NEAR(upper[0].shape.size.y(), 0.3106, 1e-3);
    const auto fore = shapes((std::string("underarm_") + s + "_link").c_str());
    ASSERT_EQ(fore.size(), 1u);
    EXPECT_NEAR(fore[0].shape.size.y(), 0.240, 1e-3);
    EXPECT_GE(shapes((std::string("hand_") + s).c_str()).size(), 2u);
  }
  EXPECT_FALSE(shapes("hip_yaw_link").empty());
  EXPECT_FALSE(shapes("head_tilt_link").empty());
  EXPECT_FALSE(shapes("base_link").empty());
}

// The hand's three boxes carry the names the end-effector file's contact_shapes use: the palm
// (z 0..0.104 in the hand frame), the finger column (z 0.104..0.192) with the TCP (z 0.13) in it,
// and the thumb.
TEST_F(Armar3Test, HandShapesAreNamedPalmFingersThumb) {
  for (const char* s : {"left", "right"}) {
    const Link& hand = tree_->link(tree_->LinkIndex(std::string("hand_") + s));
    ASSERT_EQ(hand.collision_names, (std::vector<std::string>{"palm", "fingers", "thumb"})) << s;
    const auto z_range = [&](std::size_t i) {
      const double c = hand.collision[i].pose.translation().z();
      const double h = 0.5 * hand.collision[i].shape.size.z();
      return std::pair{c - h, c + h};
    };
    EXPECT_NEAR(z_range(0).first, 0.0, 1e-9);
    EXPECT_NEAR(z_range(0).second, 0.104, 1e-9);
    EXPECT_NEAR(z_range(1).first, 0.104, 1e-9);
    EXPECT_NEAR(z_range(1).second, 0.192, 1e-9);
    const int tcp = tree_->LinkIndex(std::string("tcp_") + s);
    const double tcp_z = tree_->joint(tree_->link(tcp).parent_joint).origin.translation().z();
    EXPECT_GT(tcp_z, z_range(1).first);
    EXPECT_LT(tcp_z, z_range(1).second);
  }
  // Shapes outside the hand are not named.
  for (const std::string& n : tree_->link(tree_->LinkIndex("hip_yaw_link")).collision_names)
    EXPECT_EQ(n, "");
}

// ---------------------------------------------------------------- independent Simox composition

Eigen::Matrix4d Rot(const Eigen::Vector3d& axis, double q) {
  Eigen::Matrix4d m = Eigen::Matrix4d::Identity();
  m.topLeftCorner<3, 3>() = Eigen::AngleAxisd(q, axis.normalized()).toRotationMatrix();
  return m;
}
Eigen::Matrix4d Trans(double x, double y, double z) {
  Eigen::Matrix4d m = Eigen::Matrix4d::Identity();
  m.topRightCorner<3, 1>() = Eigen::Vector3d(x, y, z);
  return m;
}

/// The Simox nodes of all files, with their local transform (mm) and joint axis.
class SimoxModel {
 public:
  explicit SimoxModel(const std::string& dir) { Load(dir, "ArmarIII.xml"); }

  /// Pose (mm) of `node` in the Platform frame for joint values by Simox node name (rad).
  Eigen::Matrix4d Pose(const std::string& node, const std::map<std::string, double>& q) const {
    std::vector<std::string> path;
    for (std::string n = node; n != "Platform"; n = parent_.at(n))
      path.push_back(n);
    Eigen::Matrix4d m = Eigen::Matrix4d::Identity();
    for (auto it = path.rbegin(); it != path.rend(); ++it) {
      const Node& nd = nodes_.at(*it);
      m = m * nd.local;
      if (nd.revolute) {
        const auto v = q.find(*it);
        m = m * Rot(nd.axis, v == q.end() ? 0.0 : v->second);
      }
    }
    return m;
  }

 private:
  struct Node {
    Eigen::Matrix4d local = Eigen::Matrix4d::Identity();
    Eigen::Vector3d axis = Eigen::Vector3d::UnitZ();
    bool revolute = false;
  };

  static double Attr(const tinyxml2::XMLElement* e, const char* lower) {
    // Attribute names appear in either case in the Simox files ("x" and "X").
    for (auto* a = e->FirstAttribute(); a; a = a->Next()) {
      std::string n = a->Name();
      for (auto& c : n)
        c = static_cast<char>(std::tolower(c));
      if (n == lower) return a->DoubleValue();
    }
    return 0.0;
  }
  static bool Degrees(const tinyxml2::XMLElement* e) {
    for (const char* k : {"unitsangle", "units", "unit"}) {
      const char* v = e->Attribute(k);
      if (v && std::string(v).rfind("deg", 0) == 0) return true;
    }
    return false;
  }
  static std::string Lower(const char* s) {
    std::string out = s;
    for (auto& c : out)
      c = static_cast<char>(std::tolower(c));
    return out;
  }

  std::string Load(const std::string& dir, const std::string& file) {
    auto doc = std::make_unique<tinyxml2::XMLDocument>();
    EXPECT_EQ(doc->LoadFile((dir + "/" + file).c_str()), tinyxml2::XML_SUCCESS) << file;
    const auto* robot = doc->FirstChildElement("Robot");
    for (auto* rn = robot->FirstChildElement("RobotNode"); rn;
         rn = rn->NextSiblingElement("RobotNode")) {
      const std::string name = rn->Attribute("name");
      Node& node = nodes_[name];
      for (auto* tr = rn->FirstChildElement("Transform"); tr;
           tr = tr->NextSiblingElement("Transform")) {
        for (auto* el = tr->FirstChildElement(); el; el = el->NextSiblingElement()) {
          const std::string tag = Lower(el->Name());
          const double deg = Degrees(el) ? kPi / 180.0 : 1.0;
          if (tag == "dh") {
            node.local = node.local * Rot(Eigen::Vector3d::UnitZ(), Attr(el, "theta") * deg) *
                         Trans(0, 0, Attr(el, "d")) * Trans(Attr(el, "a"), 0, 0) *
                         Rot(Eigen::Vector3d::UnitX(), Attr(el, "alpha") * deg);
          } else if (tag == "translation") {
            node.local = node.local * Trans(Attr(el, "x"), Attr(el, "y"), Attr(el, "z"));
          } else if (tag == "rollpitchyaw") {
            node.local = node.local * Rot(Eigen::Vector3d::UnitZ(), Attr(el, "yaw") * deg) *
                         Rot(Eigen::Vector3d::UnitY(), Attr(el, "pitch") * deg) *
                         Rot(Eigen::Vector3d::UnitX(), Attr(el, "roll") * deg);
          } else {
            ADD_FAILURE() << "unknown transform " << tag;
          }
        }
      }
      if (const auto* j = rn->FirstChildElement("Joint")) {
        node.revolute = std::string(j->Attribute("type")) == "revolute";
        for (auto* el = j->FirstChildElement(); el; el = el->NextSiblingElement()) {
          if (Lower(el->Name()) == "axis") {
            node.axis = Eigen::Vector3d(Attr(el, "x"), Attr(el, "y"), Attr(el, "z"));
          }
        }
      }
      for (auto* c = rn->FirstChildElement("Child"); c; c = c->NextSiblingElement("Child")) {
        parent_[c->Attribute("name")] = name;
      }
      for (auto* c = rn->FirstChildElement("ChildFromRobot"); c;
           c = c->NextSiblingElement("ChildFromRobot")) {
        parent_[Load(dir, c->FirstChildElement("File")->GetText())] = name;
      }
    }
    return robot->Attribute("RootNode");
  }

  std::map<std::string, Node> nodes_;
  std::map<std::string, std::string> parent_;
};

/// URDF link -> Simox node.
std::map<std::string, std::string> LinkToSimox() {
  std::map<std::string, std::string> m = {
      {"hip_pitch_link", "Hip Pitch"},       {"hip_roll_link", "Hip Roll"},
      {"hip_yaw_link", "Hip Yaw"},           {"head_base", "Head Base"},
      {"neck_1_pitch_link", "Neck_1_Pitch"}, {"neck_2_roll_link", "Neck_2_Roll"},
      {"neck_3_yaw_link", "Neck_3_Yaw"},     {"head_tilt_link", "Head_Tilt"},
      {"cameras_link", "Cameras"},           {"eye_left_link", "Eye_Left"},
      {"eye_right_link", "Eye_Right"},       {"eye_left_camera", "EyeLeftCamera"},
      {"eye_right_camera", "EyeRightCamera"}};
  for (const auto& [s, k] : {std::pair<std::string, std::string>{"left", "L"}, {"right", "R"}}) {
    m["shoulder_1_" + s + "_link"] = "Shoulder 1 " + k;
    m["shoulder_2_" + s + "_link"] = "Shoulder 2 " + k;
    m["upperarm_" + s + "_link"] = "Upperarm " + k;
    m["elbow_" + s + "_link"] = "Elbow " + k;
    m["underarm_" + s + "_link"] = "Underarm " + k;
    m["wrist_1_" + s + "_link"] = "Wrist 1 " + k;
    m["wrist_2_" + s + "_link"] = "Wrist 2 " + k;
    m["hand_" + s] = "Hand " + k + " Base";
    m["tcp_" + s] = "TCP " + k;
  }
  return m;
}

TEST_F(Armar3Test, MatchesAnIndependentSimoxCompositionInRandomConfigurations) {
  const SimoxModel simox(kRobotDir + "/simox");
  const auto links = LinkToSimox();
  // base_link = Platform x Rz(90 deg).
  Eigen::Matrix4d base_in_platform = Rot(Eigen::Vector3d::UnitZ(), kPi / 2);
  const Eigen::Matrix4d platform_to_base = base_in_platform.inverse();
  std::mt19937 rng(7);
  for (int trial = 0; trial < 20; ++trial) {
    Eigen::VectorXd q(tree_->num_dofs());
    std::map<std::string, double> simox_q;
    for (int d = 0; d < tree_->num_dofs(); ++d) {
      std::uniform_real_distribution<double> u(tree_->lower_limits()[d], tree_->upper_limits()[d]);
      q[d] = trial == 0 ? 0.0 : u(rng);
      simox_q[links.at(tree_->link(tree_->dof_joint(d).child_link).name)] = q[d];
    }
    const auto poses = Fk(q);
    for (const auto& [link, node] : links) {
      Eigen::Matrix4d expected = platform_to_base * simox.Pose(node, simox_q);
      expected.topRightCorner<3, 1>() /= 1000.0;
      const Eigen::Isometry3d& got = poses[tree_->LinkIndex(link)];
      EXPECT_LT((got.translation() - expected.topRightCorner<3, 1>()).norm(), 1e-6)
          << link << " trial " << trial;
      EXPECT_LT((got.linear() - expected.topLeftCorner<3, 3>()).norm(), 1e-6)
          << link << " trial " << trial;
    }
  }
}

// The committed URDF is what the generator makes from the committed Simox data.
TEST(Armar3GeneratorTest, UrdfIsUpToDate) {
  if (std::system("python3 --version > /dev/null 2>&1") != 0) GTEST_SKIP() << "no python3";
  const std::string out = (test_support::TestTempDir() / "armar3_regenerated.urdf").string();
  const std::string eef = (test_support::TestTempDir() / "armar3_regenerated.eef.yaml").string();
  const std::string cmd = "python3 " + std::string(AMBIDEX_SOURCE_DIR) +
                          "/tools/armar3/generate_urdf.py --samples 1 --out " + out +
                          " --eef-out " + eef + " 2>/dev/null";
  ASSERT_EQ(std::system(cmd.c_str()), 0) << cmd;
  auto read = [](const std::string& path) {
    std::ifstream in(path);
    return std::string(std::istreambuf_iterator<char>(in), {});
  };
  const std::string committed = read(kRobotDir + "/armar3.urdf");
  ASSERT_FALSE(committed.empty());
  EXPECT_TRUE(read(out) == committed) << "rerun tools/armar3/generate_urdf.py";
}

TEST_F(Armar3Test, ChecksOfTheReadme) {
  const auto poses = Fk(Eigen::VectorXd::Zero(tree_->num_dofs()));
  auto pos = [&](const char* link) { return poses[tree_->LinkIndex(link)].translation(); };
  EXPECT_NEAR((pos("elbow_left_link") - pos("upperarm_left_link")).norm(), 0.3106, 1e-3);
  EXPECT_NEAR((pos("wrist_1_left_link") - pos("underarm_left_link")).norm(), 0.2401, 1e-3);
  EXPECT_NEAR((pos("shoulder_1_left_link") - pos("shoulder_1_right_link")).norm(), 0.464, 1e-6);
  EXPECT_NEAR(pos("shoulder_1_left_link").z() - pos("hip_yaw_link").z(), 0.485, 1e-6);
  // The forearm points forward at q = 0.
  const Eigen::Vector3d fore = pos("wrist_1_left_link") - pos("underarm_left_link");
  EXPECT_GT(fore.normalized().x(), 0.999);
}

}  // namespace
}  // namespace ambidex::model
