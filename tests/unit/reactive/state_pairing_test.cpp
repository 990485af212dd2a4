// StatePairing: a wrench is paired with the joint state of its own stamp, waits while that state
// is late, and is paired stale with the newest state after max_wait_s or when the queue is full.
#include "components/reactive/state_pairing.hpp"

#include <gtest/gtest.h>

#include <vector>

namespace ambidex::reactive {
namespace {

const Eigen::VectorXd kNone;

/// What Drain handed out: the wrench's stamp, the state's stamp (its q[0] is its stamp too), stale.
struct Paired {
  double wrench = 0.0, state = 0.0, q0 = 0.0;
  bool stale = false, velocity = false;
};

class StatePairingTest : public ::testing::Test {
 protected:
  StatePairing pairing_{2, 8, 6, 0.2};
  std::vector<Paired> paired_;

  void State(double t, bool velocity = true) {
    const Eigen::Vector2d q(t, -t), qd(1.0, 2.0);
    pairing_.AddState(t, q, velocity ? Eigen::VectorXd(qd) : kNone, kNone);
    pairing_.Drain(
        [this](const WrenchSample& w, const JointSample& s, bool stale) { Record(w, s, stale); });
  }
  void Wrench(double t, int hand = 0) {
    WrenchSample w;
    w.hand = hand;
    w.stamp = t;
    w.force.x() = t;
    pairing_.AddWrench(w, [this](const WrenchSample& w, const JointSample& s, bool stale) {
      Record(w, s, stale);
    });
  }
  void Record(const WrenchSample& w, const JointSample& s, bool stale) {
    EXPECT_DOUBLE_EQ(w.force.x(), w.stamp);  // the wrench itself, not a copy of another
    paired_.push_back({w.stamp, s.stamp, s.q[0], stale, s.has_velocity});
  }
};

TEST_F(StatePairingTest, AWrenchGetsTheStateOfItsStampNotTheNewest) {
  for (int k = 0; k <= 5; ++k)
    State(0.01 * k);
  Wrench(0.02);
  Wrench(0.035);  // between two states: the one before it
  ASSERT_EQ(paired_.size(), 2u);
  EXPECT_DOUBLE_EQ(paired_[0].state, 0.02);
  EXPECT_DOUBLE_EQ(paired_[0].q0, 0.02);
  EXPECT_DOUBLE_EQ(paired_[1].state, 0.03);
  EXPECT_FALSE(paired_[0].stale);
  EXPECT_TRUE(paired_[0].velocity);
}

TEST_F(StatePairingTest, AWrenchAheadOfTheStatesWaitsForItsOwn) {
  State(0.00);
  Wrench(0.01);
  Wrench(0.02, 1);
  EXPECT_TRUE(paired_.empty());
  EXPECT_EQ(pairing_.waiting(), 2u);
  State(0.01);  // the late state of the first wrench
  ASSERT_EQ(paired_.size(), 1u);
  EXPECT_DOUBLE_EQ(paired_[0].state, 0.01);
  State(0.02);
  ASSERT_EQ(paired_.size(), 2u);
  EXPECT_DOUBLE_EQ(paired_[1].wrench, 0.02);
  EXPECT_DOUBLE_EQ(paired_[1].state, 0.02);
  EXPECT_EQ(pairing_.waiting(), 0u);
  EXPECT_EQ(pairing_.stale_pairings(), 0u);
}

TEST_F(StatePairingTest, AfterMaxWaitTheNewestStateServesStaleInOrder) {
  State(0.0);
  Wrench(0.05);
  Wrench(0.15);
  EXPECT_TRUE(paired_.empty());
  Wrench(0.25);  // 0.2 s after the oldest: it goes stale, the next still waits
  ASSERT_EQ(paired_.size(), 1u);
  EXPECT_DOUBLE_EQ(paired_[0].wrench, 0.05);
  EXPECT_DOUBLE_EQ(paired_[0].state, 0.0);
  EXPECT_TRUE(paired_[0].stale);
  State(0.2);  // covers 0.15 only
  ASSERT_EQ(paired_.size(), 2u);
  EXPECT_DOUBLE_EQ(paired_[1].wrench, 0.15);
  EXPECT_FALSE(paired_[1].stale);
  EXPECT_EQ(pairing_.waiting(), 1u);
  EXPECT_EQ(pairing_.stale_pairings(), 1u);
}

TEST_F(StatePairingTest, AFullQueuePairsItsOldestStaleAndLosesNone) {
  State(0.0);
  for (int k = 1; k <= 10; ++k)
    Wrench(0.001 * k);  // capacity 6, well within max_wait
  ASSERT_EQ(paired_.size(), 4u);
  for (std::size_t i = 0; i < paired_.size(); ++i) {
    EXPECT_DOUBLE_EQ(paired_[i].wrench, 0.001 * static_cast<double>(i + 1));
    EXPECT_TRUE(paired_[i].stale);
  }
  State(0.01);
  ASSERT_EQ(paired_.size(), 10u);
  for (std::size_t i = 4; i < paired_.size(); ++i)
    EXPECT_FALSE(paired_[i].stale);
}

TEST_F(StatePairingTest, NothingPairsBeforeTheFirstStateAndOldStatesAreRefused) {
  Wrench(0.01);
  EXPECT_TRUE(paired_.empty());
  EXPECT_FALSE(pairing_.has_state());
  EXPECT_TRUE(pairing_.AddState(0.02, Eigen::Vector2d(1, 1), kNone, kNone));
  EXPECT_FALSE(pairing_.AddState(0.02, Eigen::Vector2d(2, 2), kNone, kNone));
  EXPECT_FALSE(pairing_.AddState(0.01, Eigen::Vector2d(3, 3), kNone, kNone));
  pairing_.Drain(
      [this](const WrenchSample& w, const JointSample& s, bool stale) { Record(w, s, stale); });
  // A wrench older than every state kept gets the oldest one.
  ASSERT_EQ(paired_.size(), 1u);
  EXPECT_DOUBLE_EQ(paired_[0].q0, 1.0);
  EXPECT_FALSE(paired_[0].velocity);
  pairing_.Clear();
  EXPECT_FALSE(pairing_.has_state());
  EXPECT_EQ(pairing_.waiting(), 0u);
}

TEST_F(StatePairingTest, TheRingKeepsTheNewestStates) {
  for (int k = 0; k < 20; ++k)
    State(0.01 * k);  // capacity 8: 0.12 .. 0.19 kept
  Wrench(0.05);
  Wrench(0.15);
  ASSERT_EQ(paired_.size(), 2u);
  EXPECT_DOUBLE_EQ(paired_[0].state, 0.12);
  EXPECT_DOUBLE_EQ(paired_[1].state, 0.15);
}

}  // namespace
}  // namespace ambidex::reactive
