// The velocity command gate: what it refuses, what it lets through, and that it counts each kind
// of refusal and marks only the first of each (the one the component logs).
#include "components/simulation/command_gate.hpp"

#include <gtest/gtest.h>

#include <limits>

#include "framework/common/error.hpp"

namespace ambidex::simulation {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
constexpr double kInf = std::numeric_limits<double>::infinity();

CommandGate TwoJoints() {
  return CommandGate(Eigen::Vector2d(1.0, 2.0), CommandGateParams{});
}

TEST(CommandGate, CommandsWithinTheLimitsAndFreshOrUnstampedPass) {
  CommandGate gate = TwoJoints();
  EXPECT_EQ(gate.Check(Eigen::Vector2d(1.0, -2.0), 10.0, 10.0), CommandFault::kNone);
  EXPECT_EQ(gate.Check(Eigen::Vector2d(0.5, 0.0), 9.6, 10.0), CommandFault::kNone);
  EXPECT_EQ(gate.Check(Eigen::Vector2d(0.5, 0.0), 10.4, 10.0), CommandFault::kNone);
  EXPECT_EQ(gate.Check(Eigen::Vector2d(0.5, 0.0), 0.0, 10.0), CommandFault::kNone) << "unstamped";
  for (int f = 1; f < kCommandFaultKinds; ++f)
    EXPECT_EQ(gate.refused(static_cast<CommandFault>(f)), 0u);
}

TEST(CommandGate, EachKindOfBadCommandIsRefusedWhole) {
  CommandGate gate = TwoJoints();
  EXPECT_EQ(gate.Check(Eigen::Vector2d(0.1, kNaN), 10.0, 10.0), CommandFault::kNotFinite);
  EXPECT_EQ(gate.Check(Eigen::Vector2d(-kInf, 0.0), 10.0, 10.0), CommandFault::kNotFinite);
  EXPECT_EQ(gate.Check(Eigen::Vector2d(0.1, 0.1), kNaN, 10.0), CommandFault::kNotFinite);
  EXPECT_EQ(gate.Check(Eigen::Vector2d(0.1, 2.01), 10.0, 10.0), CommandFault::kOverLimit);
  EXPECT_EQ(gate.Check(Eigen::Vector2d(-1.01, 0.0), 10.0, 10.0), CommandFault::kOverLimit);
  EXPECT_EQ(gate.Check(Eigen::Vector2d(0.1, 0.1), 9.4, 10.0), CommandFault::kStale);
  EXPECT_EQ(gate.Check(Eigen::Vector2d(0.1, 0.1), 1e-9, 10.0), CommandFault::kStale);
  EXPECT_EQ(gate.Check(Eigen::Vector2d(0.1, 0.1), 10.6, 10.0), CommandFault::kFromTheFuture);
  EXPECT_EQ(gate.Check(Eigen::Vector2d(0.1, 0.1), 1.7e9, 10.0), CommandFault::kFromTheFuture)
      << "a wall-clock stamp against the simulation clock";
  EXPECT_EQ(gate.refused(CommandFault::kNotFinite), 3u);
  EXPECT_EQ(gate.refused(CommandFault::kOverLimit), 2u);
  EXPECT_EQ(gate.refused(CommandFault::kStale), 2u);
  EXPECT_EQ(gate.refused(CommandFault::kFromTheFuture), 2u);
}

TEST(CommandGate, OnlyTheFirstRefusalOfEachKindIsMarkedForTheLog) {
  CommandGate gate = TwoJoints();
  gate.Check(Eigen::Vector2d(kNaN, 0.0), 0.0, 1.0);
  EXPECT_TRUE(gate.first_of_its_kind());
  gate.Check(Eigen::Vector2d(kNaN, 0.0), 0.0, 1.0);
  EXPECT_FALSE(gate.first_of_its_kind());
  gate.Check(Eigen::Vector2d(0.0, 0.0), 0.0, 1.0);
  EXPECT_FALSE(gate.first_of_its_kind()) << "a passed command is no refusal";
  gate.Check(Eigen::Vector2d(3.0, 0.0), 0.0, 1.0);
  EXPECT_TRUE(gate.first_of_its_kind()) << "another kind";
}

TEST(CommandGate, BadParametersAreInputErrors) {
  EXPECT_THROW(CommandGate(Eigen::Vector2d(1.0, 0.0), CommandGateParams{}), InputError);
  EXPECT_THROW(CommandGate(Eigen::Vector2d(1.0, 1.0), CommandGateParams{.max_age_s = 0.0}),
               InputError);
  EXPECT_THROW(CommandGate(Eigen::Vector2d(1.0, 1.0), CommandGateParams{.max_age_s = kNaN}),
               InputError);
}

}  // namespace
}  // namespace ambidex::simulation
