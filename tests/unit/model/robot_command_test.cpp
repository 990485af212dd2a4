/// `ambidex robot fk` / `ambidex robot info` as a user runs them: JSON output and exit codes.
#include <sys/wait.h>

#include <array>
#include <cstdio>
#include <fstream>
#include <string>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <nlohmann/json.hpp>
#include "tests/support/run_tool.hpp"

namespace {

using ::testing::HasSubstr;

const std::string kUrdf = AMBIDEX_SOURCE_DIR "/robots/armar3/armar3.urdf";

using Result = ::ambidex::test_support::ToolResult;

Result RunAmbidex(const std::string& args, bool with_stderr = false) {
  return ::ambidex::test_support::RunAmbidex(args, with_stderr
                                                       ? ::ambidex::test_support::Stderr::kMerge
                                                       : ::ambidex::test_support::Stderr::kDrop);
}

TEST(RobotCommandTest, FkJsonAtZero) {
  const Result r = RunAmbidex("robot fk " + kUrdf + " --link tcp_left --json");
  ASSERT_EQ(r.exit_code, 0) << r.out;
  const auto j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j["link"], "tcp_left");
  EXPECT_NEAR(j["xyz"][0].get<double>(), 0.513, 1e-3);
  EXPECT_NEAR(j["xyz"][1].get<double>(), 0.31948, 1e-3);
  EXPECT_NEAR(j["xyz"][2].get<double>(), 1.0775, 1e-3);
  ASSERT_EQ(j["matrix"].size(), 4u);
  // Row-major: the last column is the translation, the third column the approach direction.
  EXPECT_NEAR(j["matrix"][0][3].get<double>(), 0.513, 1e-3);
  EXPECT_NEAR(j["matrix"][0][2].get<double>(), 1.0, 1e-9);
  EXPECT_EQ(j["matrix"][3], nlohmann::json({0.0, 0.0, 0.0, 1.0}));
  EXPECT_EQ(j["rpy"].size(), 3u);
}

TEST(RobotCommandTest, FkWithJointValuesMovesTheLink) {
  const Result zero = RunAmbidex("robot fk " + kUrdf + " --link tcp_right --json");
  const Result bent = RunAmbidex("robot fk " + kUrdf +
                                 " --link tcp_right --joint elbow_right=-0.5 hip_yaw=0.2 --json");
  ASSERT_EQ(bent.exit_code, 0) << bent.out;
  const auto a = nlohmann::json::parse(zero.out), b = nlohmann::json::parse(bent.out);
  EXPECT_GT(std::abs(a["xyz"][0].get<double>() - b["xyz"][0].get<double>()), 0.01);
  // Hip yaw turns the hand about the vertical axis through the hip: height unchanged by the
  // yaw alone, so compare against the elbow-only pose.
  const Result elbow =
      RunAmbidex("robot fk " + kUrdf + " --link tcp_right --joint elbow_right=-0.5 --json");
  const auto c = nlohmann::json::parse(elbow.out);
  EXPECT_NEAR(b["xyz"][2].get<double>(), c["xyz"][2].get<double>(), 1e-9);
  // ...but both --joint values were applied: the yaw moves the hand sideways.
  EXPECT_GT(std::abs(b["xyz"][1].get<double>() - c["xyz"][1].get<double>()), 0.01);
}

TEST(RobotCommandTest, BadInputIsExitTwo) {
  Result r = RunAmbidex("robot fk " + kUrdf + " --link no_such_link", true);
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_THAT(r.out, HasSubstr("unknown link 'no_such_link'"));
  r = RunAmbidex("robot fk " + kUrdf + " --link tcp_left --joint elbow_left=abc", true);
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_THAT(r.out, HasSubstr("not a number"));
  r = RunAmbidex("robot fk " + kUrdf + " --link tcp_left --joint nose=1", true);
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_THAT(r.out, HasSubstr("unknown joint 'nose'"));
  r = RunAmbidex("robot fk /nonexistent.urdf --link tcp_left", true);
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_THAT(r.out, HasSubstr("/nonexistent.urdf"));
  const std::string broken = AMBIDEX_BINARY_DIR "/robot_command_broken.urdf";
  std::ofstream(broken) << "<robot name=\"r\">\n  <link name=\"a\"/>\n  <joint name=\"j\" "
                           "type=\"revolute\">\n    <parent link=\"a\"/><child link=\"ghost\"/>"
                           "\n  </joint>\n</robot>\n";
  r = RunAmbidex("robot fk " + broken + " --link a", true);
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_THAT(r.out, HasSubstr(broken + ":4:"));
  EXPECT_THAT(r.out, HasSubstr("unknown child link 'ghost'"));
  r = RunAmbidex("robot info " + kUrdf + " --eef " + broken, true);
  EXPECT_EQ(r.exit_code, 2);
  r = RunAmbidex("robot fk " + kUrdf, true);  // --link is required
  EXPECT_EQ(r.exit_code, 2);
}

TEST(RobotCommandTest, InfoListsChainsJointsAndLimits) {
  const Result r = RunAmbidex("robot info " + kUrdf + " --json");
  ASSERT_EQ(r.exit_code, 0) << r.out;
  const auto j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j["robot"], "armar3");
  EXPECT_EQ(j["dofs"], 24);
  ASSERT_EQ(j["chains"].size(), 2u);
  EXPECT_EQ(j["chains"][0]["name"], "left");
  EXPECT_EQ(j["chains"][0]["joints"].size(), 7u);
  EXPECT_EQ(j["chains"][0]["prefix_joints"].size(), 3u);
  bool found = false;
  for (const auto& joint : j["joints"]) {
    if (joint["name"] == "elbow_left") {
      found = true;
      EXPECT_NEAR(joint["lower"].get<double>(), -2.1461, 1e-4);
      EXPECT_NEAR(joint["upper"].get<double>(), 0.9599, 1e-4);
      EXPECT_EQ(joint["velocity"], 1.0);
    }
  }
  EXPECT_TRUE(found);
  const Result text = RunAmbidex("robot info " + kUrdf);
  EXPECT_EQ(text.exit_code, 0);
  EXPECT_THAT(text.out, HasSubstr("wrist_2_right"));
}

}  // namespace

namespace {

TEST(RobotCommandTest, PlatformAddsTheHolonomicBaseOfTheEndEffectorFile) {
  const Result fixed = RunAmbidex("robot info " + kUrdf + " --json");
  ASSERT_EQ(fixed.exit_code, 0) << fixed.out;
  const auto f = nlohmann::json::parse(fixed.out);
  EXPECT_EQ(f["root"], "base_link");
  EXPECT_EQ(f["platform"]["in_tree"], false);
  const Result mobile = RunAmbidex("robot info " + kUrdf + " --platform --json");
  ASSERT_EQ(mobile.exit_code, 0) << mobile.out;
  const auto m = nlohmann::json::parse(mobile.out);
  EXPECT_EQ(m["root"], "odom");
  EXPECT_EQ(m["dofs"].get<int>(), f["dofs"].get<int>() + 3);
  EXPECT_EQ(m["platform"]["joints"],
            (std::vector<std::string>{"platform_x", "platform_y", "platform_yaw"}));
  EXPECT_EQ(m["joints"][0]["name"], "platform_x");
  EXPECT_EQ(m["joints"][0]["type"], "prismatic");
  EXPECT_EQ(m["joints"][0]["dof"], 0);
  // Driving 1 m forward and turning a quarter left carries the hand with the base.
  const Result fk = RunAmbidex("robot fk " + kUrdf +
                               " --platform --link tcp_left --json --joint platform_x=1 "
                               "platform_yaw=1.5707963267948966");
  ASSERT_EQ(fk.exit_code, 0) << fk.out;
  const auto p = nlohmann::json::parse(fk.out);
  EXPECT_NEAR(p["xyz"][0].get<double>(), 1.0 - 0.31948, 1e-3);
  EXPECT_NEAR(p["xyz"][1].get<double>(), 0.513, 1e-3);
  // A robot file without a platform block: bad input.
  const Result panda = RunAmbidex(
      "robot info " AMBIDEX_SOURCE_DIR "/robots/panda/panda_spherized.urdf --platform", true);
  EXPECT_EQ(panda.exit_code, 2) << panda.out;
  EXPECT_THAT(panda.out, HasSubstr("--platform: no end-effector file"));
}

}  // namespace
