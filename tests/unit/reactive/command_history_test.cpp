// Pairing a joint-state interval with the velocity command that drove the servo, by stamp.
#include "components/reactive/command_history.hpp"

#include <gtest/gtest.h>

namespace ambidex::reactive {
namespace {

Eigen::VectorXd Command(double v) {
  return Eigen::VectorXd::Constant(2, v);
}

TEST(CommandHistoryTest, TheCommandInEffectIsTheNewestStampedAtOrBeforeTheIntervalStart) {
  CommandHistory history(2, 4);
  EXPECT_TRUE(history.empty());
  EXPECT_EQ(history.InEffectAt(1.0, 0.005), nullptr);
  history.Add(0.99, Command(1.0));
  history.Add(1.00, Command(2.0));
  // The command computed from the joint state at 1.01 arrives before that joint state: it is
  // not used for the interval (1.00, 1.01] that ends there.
  history.Add(1.01, Command(3.0));
  EXPECT_FALSE(history.empty());
  ASSERT_NE(history.InEffectAt(1.00, 0.005), nullptr);
  EXPECT_EQ(*history.InEffectAt(1.00, 0.005), Command(2.0));
  EXPECT_EQ(*history.InEffectAt(1.01, 0.005), Command(3.0));
  EXPECT_EQ(*history.InEffectAt(1.005, 0.005), Command(2.0)) << "within max_age of 1.00";
}

TEST(CommandHistoryTest, ACommandNotYetArrivedForTheIntervalIsUnknownNotTheOldOne) {
  CommandHistory history(2, 4);
  history.Add(0.99, Command(1.0));
  // The joint state at 1.01 arrives before the command stamped 1.00 (split graph): the servo
  // model must not replay 0.99's command over (1.00, 1.01].
  EXPECT_EQ(history.InEffectAt(1.00, 0.005), nullptr);
  history.Add(1.00, Command(2.0));
  EXPECT_EQ(*history.InEffectAt(1.00, 0.005), Command(2.0));
}

TEST(CommandHistoryTest, KeepsTheLastCapacityStampsAndReplacesARepeatedStamp) {
  CommandHistory history(2, 3);
  for (int i = 0; i < 5; ++i)
    history.Add(0.01 * i, Command(i));
  EXPECT_EQ(history.InEffectAt(0.01, 1.0), nullptr) << "0.00 and 0.01 were overwritten";
  EXPECT_EQ(*history.InEffectAt(0.02, 1.0), Command(2.0));
  EXPECT_EQ(*history.InEffectAt(0.5, 1.0), Command(4.0));
  history.Add(0.04, Command(9.0));  // a re-sent status with the same stamp
  EXPECT_EQ(*history.InEffectAt(0.04, 0.0), Command(9.0));
  EXPECT_EQ(*history.InEffectAt(0.03, 0.0), Command(3.0)) << "not pushed out by the repeat";
  history.Clear();
  EXPECT_TRUE(history.empty());
}

}  // namespace
}  // namespace ambidex::reactive
