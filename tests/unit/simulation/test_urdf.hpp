#pragma once
#include "tests/support/temp_dir.hpp"
/// @file
#include "tests/support/temp_dir.hpp"
/// Small URDFs written by the simulation tests (until and besides the ARMAR-III model): a 3-joint
#include "tests/support/temp_dir.hpp"
/// arm with a wrist F/T joint and a hand, and a branching tree with two such arms.
#include <filesystem>
#include <fstream>
#include <string>
#include "tests/support/temp_dir.hpp"

#include <unistd.h>
#include "tests/support/temp_dir.hpp"

#include "tests/support/temp_dir.hpp"
namespace ambidex::simulation::testing {
#include "tests/support/temp_dir.hpp"

#include "tests/support/temp_dir.hpp"
/// A link with a box of mass m, size (x, y, z), centred at `xyz` in the link frame; the inertia
#include "tests/support/temp_dir.hpp"
/// is that of the box, so the URDF is consistent.
#include "tests/support/temp_dir.hpp"
inline std::string BoxLink(const std::string& name, double m, double x, double y, double z,
#include "tests/support/temp_dir.hpp"
                           const std::string& xyz = "0 0 0") {
#include "tests/support/temp_dir.hpp"
  const double ixx = m * (y * y + z * z) / 12.0, iyy = m * (x * x + z * z) / 12.0,
#include "tests/support/temp_dir.hpp"
               izz = m * (x * x + y * y) / 12.0;
#include "tests/support/temp_dir.hpp"
  return "<link name=\"" + name + "\"><inertial><origin xyz=\"" + xyz + "\"/><mass value=\"" +
#include "tests/support/temp_dir.hpp"
         std::to_string(m) + "\"/><inertia ixx=\"" + std::to_string(ixx) + "\" iyy=\"" +
#include "tests/support/temp_dir.hpp"
         std::to_string(iyy) + "\" izz=\"" + std::to_string(izz) +
#include "tests/support/temp_dir.hpp"
         "\" ixy=\"0\" ixz=\"0\" iyz=\"0\"/></inertial><collision><origin xyz=\"" + xyz +
#include "tests/support/temp_dir.hpp"
         "\"/><geometry><box size=\"" + std::to_string(x) + " " + std::to_string(y) + " " +
#include "tests/support/temp_dir.hpp"
         std::to_string(z) + "\"/></geometry></collision></link>\n";
#include "tests/support/temp_dir.hpp"
}
#include "tests/support/temp_dir.hpp"

#include "tests/support/temp_dir.hpp"
inline std::string Joint(const std::string& name, const std::string& type,
#include "tests/support/temp_dir.hpp"
                         const std::string& parent, const std::string& child,
#include "tests/support/temp_dir.hpp"
                         const std::string& xyz, const std::string& axis, double lower = -1.5,
#include "tests/support/temp_dir.hpp"
                         double upper = 1.5, const std::string& rpy = "0 0 0") {
#include "tests/support/temp_dir.hpp"
  std::string s = "<joint name=\"" + name + "\" type=\"" + type + "\"><parent link=\"" + parent +
#include "tests/support/temp_dir.hpp"
                  "\"/><child link=\"" + child + "\"/><origin xyz=\"" + xyz + "\" rpy=\"" + rpy +
#include "tests/support/temp_dir.hpp"
                  "\"/>";
#include "tests/support/temp_dir.hpp"
  if (type != "fixed") s += "<axis xyz=\"" + axis + "\"/>";
#include "tests/support/temp_dir.hpp"
  if (type == "revolute" || type == "prismatic") {
#include "tests/support/temp_dir.hpp"
    s += "<limit lower=\"" + std::to_string(lower) + "\" upper=\"" + std::to_string(upper) +
#include "tests/support/temp_dir.hpp"
         "\" effort=\"100\" velocity=\"1.0\"/>";
#include "tests/support/temp_dir.hpp"
  }
#include "tests/support/temp_dir.hpp"
  return s + "</joint>\n";
#include "tests/support/temp_dir.hpp"
}
#include "tests/support/temp_dir.hpp"

#include "tests/support/temp_dir.hpp"
/// One arm of `side`: shoulder (z), elbow (y), wrist_2 (x, the F/T joint), hand (0.8 kg box with
#include "tests/support/temp_dir.hpp"
/// a fixed 0.2 kg "finger" and a massless tcp).
#include "tests/support/temp_dir.hpp"
inline std::string Arm(const std::string& side, const std::string& parent, const std::string& xyz) {
#include "tests/support/temp_dir.hpp"
  const std::string s = "_" + side;
#include "tests/support/temp_dir.hpp"
  return Joint("shoulder" + s, "revolute", parent, "upperarm" + s, xyz, "0 0 1", -1.5, 1.5) +
#include "tests/support/temp_dir.hpp"
         BoxLink("upperarm" + s, 2.0, 0.3, 0.08, 0.08, "0.15 0 0") +
#include "tests/support/temp_dir.hpp"
         Joint("elbow" + s, "revolute", "upperarm" + s, "forearm" + s, "0.3 0 0", "0 1 0", -2.0,
#include "tests/support/temp_dir.hpp"
               0.5) +
#include "tests/support/temp_dir.hpp"
         BoxLink("forearm" + s, 1.2, 0.25, 0.06, 0.06, "0.125 0 0") +
#include "tests/support/temp_dir.hpp"
         Joint("wrist_2" + s, "revolute", "forearm" + s, "hand" + s, "0.25 0 0", "1 0 0", -0.8, 0.8,
#include "tests/support/temp_dir.hpp"
               "0 0 0.3") +
#include "tests/support/temp_dir.hpp"
         BoxLink("hand" + s, 0.8, 0.1, 0.08, 0.03, "0.05 0 0") +
#include "tests/support/temp_dir.hpp"
         Joint("finger_fixed" + s, "fixed", "hand" + s, "finger" + s, "0.1 0 0.02", "") +
#include "tests/support/temp_dir.hpp"
         BoxLink("finger" + s, 0.2, 0.05, 0.02, 0.02, "0.025 0 0") +
#include "tests/support/temp_dir.hpp"
         Joint("tcp_fixed" + s, "fixed", "hand" + s, "tcp" + s, "0.12 0 0", "") +
#include "tests/support/temp_dir.hpp"
         "<link name=\"tcp" + s + "\"/>\n";
#include "tests/support/temp_dir.hpp"
}
#include "tests/support/temp_dir.hpp"

#include "tests/support/temp_dir.hpp"
/// A 3-joint arm on a fixed base (joints shoulder_left, elbow_left, wrist_2_left).
#include "tests/support/temp_dir.hpp"
inline std::string ArmUrdf() {
#include "tests/support/temp_dir.hpp"
  return "<?xml version=\"1.0\"?>\n<robot name=\"arm\">\n<link name=\"base_link\"/>\n" +
#include "tests/support/temp_dir.hpp"
         Joint("pedestal_fixed", "fixed", "base_link", "pedestal", "0 0 0", "") +
#include "tests/support/temp_dir.hpp"
         BoxLink("pedestal", 5.0, 0.2, 0.2, 1.0, "0 0 0.5") + Arm("left", "pedestal", "0 0 1.0") +
#include "tests/support/temp_dir.hpp"
         "</robot>\n";
#include "tests/support/temp_dir.hpp"
}
#include "tests/support/temp_dir.hpp"

#include "tests/support/temp_dir.hpp"
/// The end-effector file of ArmUrdf(): one end effector "left" with TCP tcp_left.
#include "tests/support/temp_dir.hpp"
inline std::string ArmEef() {
#include "tests/support/temp_dir.hpp"
  return "end_effectors:\n  left:\n    chain: [shoulder_left, elbow_left, wrist_2_left]\n"
#include "tests/support/temp_dir.hpp"
         "    tcp: tcp_left\n    hand_links: [hand_left, finger_left, tcp_left]\n";
#include "tests/support/temp_dir.hpp"
}
#include "tests/support/temp_dir.hpp"

#include "tests/support/temp_dir.hpp"
/// A branching tree: a torso joint (z) carrying two arms (7 joints in all).
#include "tests/support/temp_dir.hpp"
inline std::string TreeUrdf() {
#include "tests/support/temp_dir.hpp"
  return "<?xml version=\"1.0\"?>\n<robot name=\"tree\">\n<link name=\"base_link\"/>\n" +
#include "tests/support/temp_dir.hpp"
         Joint("hip_yaw", "revolute", "base_link", "torso", "0 0 0.9", "0 0 1", -0.7, 0.7) +
#include "tests/support/temp_dir.hpp"
         BoxLink("torso", 15.0, 0.3, 0.4, 0.6, "0 0 0.3") + Arm("left", "torso", "0 0.25 0.5") +
#include "tests/support/temp_dir.hpp"
         Arm("right", "torso", "0 -0.25 0.5") + "</robot>\n";
#include "tests/support/temp_dir.hpp"
}
#include "tests/support/temp_dir.hpp"

#include "tests/support/temp_dir.hpp"
/// Writes text to a file in the test's temporary folder and returns the path.
#include "tests/support/temp_dir.hpp"
inline std::string WriteTemp(const std::string& name, const std::string& text) {
#include "tests/support/temp_dir.hpp"
  return test_support::WriteTempFile(name, text);
#include "tests/support/temp_dir.hpp"
}
#include "tests/support/temp_dir.hpp"

#include "tests/support/temp_dir.hpp"
}  // namespace ambidex::simulation::testing
#include "tests/support/temp_dir.hpp"
