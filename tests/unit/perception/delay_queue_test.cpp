// DelayQueue (frames released `delay` after their stamp, preallocated slots) and JointMap
// (name-matched joint states into a tree's configuration vector).
#include "components/perception/delay_queue.hpp"

#include <cmath>
#include <limits>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "framework/common/error.hpp"
#include "framework/robotics/model/joint_map.hpp"
#include "tests/support/allocation_counter.hpp"

namespace ambidex::perception {
namespace {

using namespace std::chrono_literals;
using Ns = std::chrono::nanoseconds;

struct TestFrame {
  int id = 0;
  std::vector<double> data;
};

TEST(DelayQueueTest, ReleasesEachFrameExactlyDelayAfterItsStampInOrder) {
  DelayQueue<TestFrame> q(8, 50ms);
  for (int i = 0; i < 5; ++i)
    q.Push(Ns(i * 33ms)).id = i;  // 0, 33, 66, 99, 132 ms
  EXPECT_EQ(q.size(), 5u);
  EXPECT_FALSE(q.Ready(Ns(49ms)));
  ASSERT_TRUE(q.Ready(Ns(50ms)));
  EXPECT_EQ(q.front().id, 0);
  EXPECT_EQ(q.front_stamp(), Ns(0ms));
  q.Pop();
  EXPECT_FALSE(q.Ready(Ns(82ms)));  // frame 1 is due at 83 ms
  EXPECT_TRUE(q.Ready(Ns(83ms)));
  // Everything due at 200 ms leaves oldest first.
  std::vector<int> order;
  while (q.Ready(Ns(200ms))) {
    order.push_back(q.front().id);
    q.Pop();
  }
  EXPECT_EQ(order, (std::vector<int>{1, 2, 3, 4}));
  EXPECT_TRUE(q.empty());
  EXPECT_EQ(q.dropped(), 0u);
}

TEST(DelayQueueTest, ZeroDelayReleasesAtTheStamp) {
  DelayQueue<TestFrame> q(2, 0ms);
  q.Push(Ns(10ms)).id = 7;
  EXPECT_FALSE(q.Ready(Ns(9ms)));
  ASSERT_TRUE(q.Ready(Ns(10ms)));
  EXPECT_EQ(q.front().id, 7);
}

TEST(DelayQueueTest, AFullQueueDropsTheOldestAndCountsIt) {
  DelayQueue<TestFrame> q(3, 1s);
  for (int i = 0; i < 5; ++i)
    q.Push(Ns(i * 1ms)).id = i;
  EXPECT_EQ(q.size(), 3u);
  EXPECT_EQ(q.dropped(), 2u);
  EXPECT_EQ(q.front().id, 2);
  EXPECT_EQ(q.front_stamp(), Ns(2ms));
}

TEST(DelayQueueTest, AClockThatJumpsBackClearsTheQueue) {
  DelayQueue<TestFrame> q(4, 10ms);
  q.Push(Ns(100ms)).id = 1;
  q.Push(Ns(110ms)).id = 2;
  q.Push(Ns(5ms)).id = 3;  // the simulation restarted
  EXPECT_EQ(q.size(), 1u);
  EXPECT_EQ(q.front().id, 3);
  EXPECT_TRUE(q.Ready(Ns(15ms)));
}

TEST(DelayQueueTest, CapacityCoversTheFramesInFlight) {
  EXPECT_EQ(DelayQueueCapacity(Ns(0), Ns(33ms)), 2u);
  EXPECT_EQ(DelayQueueCapacity(Ns(50ms), Ns(33ms)), 4u);  // ceil(50/33) = 2, + 2
  EXPECT_EQ(DelayQueueCapacity(Ns(66ms), Ns(33ms)), 4u);
  // At that capacity a steady capture/release loop never drops a frame.
  const Ns period = 33ms, delay = 100ms;
  DelayQueue<TestFrame> q(DelayQueueCapacity(delay, period), delay);
  for (int i = 0; i < 1000; ++i) {
    const Ns now = i * period;
    q.Push(now).id = i;
    while (q.Ready(now))
      q.Pop();
  }
  EXPECT_EQ(q.dropped(), 0u);
}

TEST(DelayQueueTest, BadArgumentsAreRejected) {
  EXPECT_THROW(DelayQueue<TestFrame>(0, 1ms), InputError);
  EXPECT_THROW(DelayQueue<TestFrame>(2, Ns(-1)), InputError);
}

TEST(DelayQueueTest, SlotsReuseTheirBuffersWithoutAllocating) {
  TestFrame prototype;
  prototype.data.reserve(64);
  DelayQueue<TestFrame> q(4, 20ms, prototype);
  const auto fill = [&](int i) {
    TestFrame& f = q.Push(Ns(i * 10ms));
    f.data.assign(64, static_cast<double>(i));
    while (q.Ready(Ns(i * 10ms)))
      q.Pop();
  };
  for (int i = 0; i < 8; ++i)
    fill(i);  // warm-up
  const long before = test_support::AllocationCount();
  for (int i = 8; i < 200; ++i)
    fill(i);
  EXPECT_EQ(test_support::AllocationCount() - before, 0);
}

class JointMapTest : public ::testing::Test {
 protected:
  JointMapTest()
      : tree_(model::KinematicTree::FromUrdfFile(AMBIDEX_SOURCE_DIR "/robots/armar3/armar3.urdf")) {
  }
  model::KinematicTree tree_;
};

TEST_F(JointMapTest, FillsByNameInAnyOrderAndIgnoresUnknownNames) {
  model::JointMap map(tree_);
  Eigen::VectorXd q = Eigen::VectorXd::Constant(tree_.num_dofs(), 9.0);
  const char* names[] = {"head_tilt", "not_a_joint", "neck_1_pitch"};
  const double positions[] = {-0.6, 3.0, -0.5};
  ASSERT_EQ(map.Fill(names, positions, q), model::JointFillStatus::kOk);
  EXPECT_EQ(q[tree_.DofIndex("head_tilt")], -0.6);
  EXPECT_EQ(q[tree_.DofIndex("neck_1_pitch")], -0.5);
  EXPECT_EQ(q[tree_.DofIndex("neck_2_roll")], 9.0);  // not named: unchanged
  EXPECT_EQ(map.unknown(), 1);
  EXPECT_EQ(map.missing(), tree_.num_dofs() - 2);
}

TEST_F(JointMapTest, NanOfAKnownJointIsRejectedAndNothingIsWritten) {
  model::JointMap map(tree_);
  Eigen::VectorXd q = Eigen::VectorXd::Zero(tree_.num_dofs());
  const char* names[] = {"head_tilt", "neck_1_pitch", "bogus"};
  const double nan = std::numeric_limits<double>::quiet_NaN();
  double positions[] = {0.3, nan, nan};
  std::size_t bad = 99;
  EXPECT_EQ(map.Fill(names, positions, q, &bad), model::JointFillStatus::kNotFinite);
  EXPECT_EQ(bad, 1u);
  EXPECT_EQ(q[tree_.DofIndex("head_tilt")], 0.0);
  // A NaN on a joint the robot does not have is harmless.
  positions[1] = 0.2;
  EXPECT_EQ(map.Fill(names, positions, q), model::JointFillStatus::kOk);
  EXPECT_EQ(q[tree_.DofIndex("head_tilt")], 0.3);
  const double two[] = {1.0, 2.0};
  EXPECT_EQ(map.Fill(names, two, q), model::JointFillStatus::kSizeMismatch);
}

TEST_F(JointMapTest, ASameNameListIsMatchedOnceAndThenFillsWithoutAllocating) {
  model::JointMap map(tree_);
  std::vector<std::string> storage;
  for (int d = 0; d < tree_.num_dofs(); ++d)
    storage.push_back(tree_.dof_joint(tree_.num_dofs() - 1 - d).name);  // reversed order
  std::vector<const char*> names;
  for (const std::string& s : storage)
    names.push_back(s.c_str());
  std::vector<double> positions(names.size());
  Eigen::VectorXd q = Eigen::VectorXd::Zero(tree_.num_dofs());
  ASSERT_EQ(map.Fill(names, positions, q), model::JointFillStatus::kOk);
  EXPECT_EQ(map.missing(), 0);
  const long before = test_support::AllocationCount();
  for (int k = 0; k < 100; ++k) {
    for (std::size_t i = 0; i < positions.size(); ++i)
      positions[i] = 0.001 * static_cast<double>(k + static_cast<int>(i));
    ASSERT_EQ(map.Fill(names, positions, q), model::JointFillStatus::kOk);
  }
  EXPECT_EQ(test_support::AllocationCount() - before, 0);
  for (std::size_t i = 0; i < names.size(); ++i)
    EXPECT_DOUBLE_EQ(q[tree_.DofIndex(names[i])], positions[i]) << names[i];
}

}  // namespace
}  // namespace ambidex::perception
