// TrajectoryFollower::Update and CSpaceDeltaSolver::Compute do not allocate (control-loop hot
// paths). Counts operator new in this test binary.
#include <gtest/gtest.h>

#include <atomic>
#include <cstdlib>
#include <new>

#include "components/execution/cspace_delta.hpp"
#include "components/execution/trajectory_follower.hpp"
#include "tests/unit/execution/armar3_fixture.hpp"

namespace {
std::atomic<bool> g_counting{false};
std::atomic<long> g_allocations{0};
}  // namespace

void* operator new(std::size_t size) {
  if (g_counting.load(std::memory_order_relaxed))
    g_allocations.fetch_add(1, std::memory_order_relaxed);
  if (void* p = std::malloc(size == 0 ? 1 : size)) return p;
  throw std::bad_alloc();
}
void* operator new[](std::size_t size) {
  return operator new(size);
}
// GCC 12 cannot see that these pair with the replaced operator new above.
#pragma GCC diagnostic ignored "-Wmismatched-new-delete"
void operator delete(void* p) noexcept {
  std::free(p);
}
void operator delete[](void* p) noexcept {
  std::free(p);
}
void operator delete(void* p, std::size_t) noexcept {
  std::free(p);
}
void operator delete[](void* p, std::size_t) noexcept {
  std::free(p);
}

namespace ambidex::execution {
namespace {

TEST(ExecutionAllocationTest, UpdateAndComputeDoNotAllocate) {
  testing::Armar3RightArm arm;
  TrajectoryFollowerParams params;
  params.workspace_velocity_limit = 0.2;
  TrajectoryFollower follower(arm.chain, params);
  Eigen::VectorXd a = testing::Armar3RightArm::Bent(), b = a, c = a;
  b[0] += 0.3;
  b[3] -= 0.2;
  c[1] += 0.4;
  follower.SetPath({a, b, c});
  CSpaceDeltaSolver solver(arm.chain);
  Eigen::VectorXd q = a, v(7), dq(7);
  g_allocations = 0;
  g_counting = true;
  int steps = 0, solved = 0;
  for (; steps < 5000; ++steps) {
    const double dt = steps % 2 ? 0.005 : 0.02;
    if (follower.Update(q, dt, v) != FollowerStatus::kFollowing) break;
    q += 0.9 * v * dt;
    solved += solver.Compute(q, Eigen::Vector3d(0.01, 0.0, -0.01), dq) ? 1 : 0;
  }
  g_counting = false;
  EXPECT_TRUE(follower.done());
  EXPECT_GT(solved, 0);
  EXPECT_EQ(g_allocations.load(), 0) << "over " << steps << " control steps";
}

}  // namespace
}  // namespace ambidex::execution
