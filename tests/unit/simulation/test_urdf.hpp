#pragma once
/// @file
/// Small URDFs written by the simulation tests (until and besides the ARMAR-III model): a 3-joint
/// arm with a wrist F/T joint and a hand, and a branching tree with two such arms.
#include <filesystem>
#include <fstream>
#include <string>

#include "tests/support/temp_dir.hpp"

#include <unistd.h>

namespace ambidex::simulation::testing {

/// A link with a box of mass m, size (x, y, z), centred at `xyz` in the link frame; the inertia
/// is that of the box, so the URDF is consistent.
inline std::string BoxLink(const std::string& name, double m, double x, double y, double z,
                           const std::string& xyz = "0 0 0") {
  const double ixx = m * (y * y + z * z) / 12.0, iyy = m * (x * x + z * z) / 12.0,
               izz = m * (x * x + y * y) / 12.0;
  return "<link name=\"" + name + "\"><inertial><origin xyz=\"" + xyz + "\"/><mass value=\"" +
         std::to_string(m) + "\"/><inertia ixx=\"" + std::to_string(ixx) + "\" iyy=\"" +
         std::to_string(iyy) + "\" izz=\"" + std::to_string(izz) +
         "\" ixy=\"0\" ixz=\"0\" iyz=\"0\"/></inertial><collision><origin xyz=\"" + xyz +
         "\"/><geometry><box size=\"" + std::to_string(x) + " " + std::to_string(y) + " " +
         std::to_string(z) + "\"/></geometry></collision></link>\n";
}

inline std::string Joint(const std::string& name, const std::string& type,
                         const std::string& parent, const std::string& child,
                         const std::string& xyz, const std::string& axis, double lower = -1.5,
                         double upper = 1.5, const std::string& rpy = "0 0 0") {
  std::string s = "<joint name=\"" + name + "\" type=\"" + type + "\"><parent link=\"" + parent +
                  "\"/><child link=\"" + child + "\"/><origin xyz=\"" + xyz + "\" rpy=\"" + rpy +
                  "\"/>";
  if (type != "fixed") s += "<axis xyz=\"" + axis + "\"/>";
  if (type == "revolute" || type == "prismatic") {
    s += "<limit lower=\"" + std::to_string(lower) + "\" upper=\"" + std::to_string(upper) +
         "\" effort=\"100\" velocity=\"1.0\"/>";
  }
  return s + "</joint>\n";
}

/// One arm of `side`: shoulder (z), elbow (y), wrist_2 (x, the F/T joint), hand (0.8 kg box with
/// a fixed 0.2 kg "finger" and a massless tcp).
inline std::string Arm(const std::string& side, const std::string& parent, const std::string& xyz) {
  const std::string s = "_" + side;
  return Joint("shoulder" + s, "revolute", parent, "upperarm" + s, xyz, "0 0 1", -1.5, 1.5) +
         BoxLink("upperarm" + s, 2.0, 0.3, 0.08, 0.08, "0.15 0 0") +
         Joint("elbow" + s, "revolute", "upperarm" + s, "forearm" + s, "0.3 0 0", "0 1 0", -2.0,
               0.5) +
         BoxLink("forearm" + s, 1.2, 0.25, 0.06, 0.06, "0.125 0 0") +
         Joint("wrist_2" + s, "revolute", "forearm" + s, "hand" + s, "0.25 0 0", "1 0 0", -0.8, 0.8,
               "0 0 0.3") +
         BoxLink("hand" + s, 0.8, 0.1, 0.08, 0.03, "0.05 0 0") +
         Joint("finger_fixed" + s, "fixed", "hand" + s, "finger" + s, "0.1 0 0.02", "") +
         BoxLink("finger" + s, 0.2, 0.05, 0.02, 0.02, "0.025 0 0") +
         Joint("tcp_fixed" + s, "fixed", "hand" + s, "tcp" + s, "0.12 0 0", "") +
         "<link name=\"tcp" + s + "\"/>\n";
}

/// A 3-joint arm on a fixed base (joints shoulder_left, elbow_left, wrist_2_left).
inline std::string ArmUrdf() {
  return "<?xml version=\"1.0\"?>\n<robot name=\"arm\">\n<link name=\"base_link\"/>\n" +
         Joint("pedestal_fixed", "fixed", "base_link", "pedestal", "0 0 0", "") +
         BoxLink("pedestal", 5.0, 0.2, 0.2, 1.0, "0 0 0.5") + Arm("left", "pedestal", "0 0 1.0") +
         "</robot>\n";
}

/// The end-effector file of ArmUrdf(): one end effector "left" with TCP tcp_left.
inline std::string ArmEef() {
  return "end_effectors:\n  left:\n    chain: [shoulder_left, elbow_left, wrist_2_left]\n"
         "    tcp: tcp_left\n    hand_links: [hand_left, finger_left, tcp_left]\n";
}

/// A branching tree: a torso joint (z) carrying two arms (7 joints in all).
inline std::string TreeUrdf() {
  return "<?xml version=\"1.0\"?>\n<robot name=\"tree\">\n<link name=\"base_link\"/>\n" +
         Joint("hip_yaw", "revolute", "base_link", "torso", "0 0 0.9", "0 0 1", -0.7, 0.7) +
         BoxLink("torso", 15.0, 0.3, 0.4, 0.6, "0 0 0.3") + Arm("left", "torso", "0 0.25 0.5") +
         Arm("right", "torso", "0 -0.25 0.5") + "</robot>\n";
}

/// Writes text to a file in the test's temporary folder and returns the path.
inline std::string WriteTemp(const std::string& name, const std::string& text) {
  return test_support::WriteTempFile(name, text);
}

}  // namespace ambidex::simulation::testing
