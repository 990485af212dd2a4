// ComplianceController::Update does not allocate (a control-loop hot path): Idle, Yield through
// both joint mappings, inertia compensation, bad samples and the latched Stop.
#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "components/reactive/compliance_controller.hpp"
#include "components/reactive/state_pairing.hpp"
#include "tests/support/allocation_counter.hpp"
#include "tests/unit/reactive/reactive_fixture.hpp"

namespace ambidex::reactive {
namespace {

TEST(ReactiveAllocationTest, UpdateDoesNotAllocate) {
  testing::Armar3 robot;
  for (JointMapping mapping : {JointMapping::kDampedPseudoinverse, JointMapping::kTranspose}) {
    ComplianceParams params;
    params.mapping = mapping;
    params.reference =
        mapping == JointMapping::kTranspose ? WrenchReference::kTcp : WrenchReference::kSensor;
    ComplianceController c(robot.tree, robot.left, "hand_left", params);
    Eigen::VectorXd q = Eigen::VectorXd::Zero(robot.tree.num_dofs());
    Eigen::VectorXd qd = Eigen::VectorXd::Zero(robot.tree.num_dofs());
    Eigen::VectorXd arm = testing::Armar3::Bent();
    std::vector<Eigen::Isometry3d> poses(static_cast<std::size_t>(robot.tree.num_links()));
    int yields = 0, stops = 0, errors = 0;
    const long before = test_support::AllocationCount();
    for (int k = 0; k < 400; ++k) {
      const double t = 0.01 * k;
      arm[0] = 0.2 + 0.1 * std::sin(t);
      robot.left.Scatter(arm, q);
      qd[robot.left.dofs()[0]] = 0.1 * std::cos(t);
      // Rest (the hand's weight), then a push, a NaN sample, then a collision.
      robot.tree.ForwardKinematics(q, poses);
      const Wrench6 rest = c.load().SensorLoad(poses, params.gravity_base, Eigen::Vector3d::Zero());
      Eigen::Vector3d force = rest.force;
      if (k > 100) force.x() += 25.0 * std::min(1.0, (k - 100) * 0.05);
      if (k == 200) force.x() = std::nan("");
      if (k > 300) force.x() += 150.0;
      const ComplianceOutput& out = c.Update(t, force, rest.torque, q, qd);
      yields += out.mode == ComplianceMode::kYield;
      stops += out.mode == ComplianceMode::kStop;
      errors += out.error != ComplianceError::kNone;
    }
    const long allocations = test_support::AllocationCount() - before;
    EXPECT_EQ(allocations, 0) << ToString(mapping);
    EXPECT_GT(yields, 0);
    EXPECT_GT(stops, 0);
    EXPECT_EQ(errors, 1);
  }
}

TEST(ReactiveAllocationTest, PairingWrenchesWithLateStatesDoesNotAllocate) {
  const Eigen::Index n = 40;
  StatePairing pairing(static_cast<std::size_t>(n), 32, 16, 0.2);
  const Eigen::VectorXd q = Eigen::VectorXd::Ones(n), qd = Eigen::VectorXd::Zero(n);
  long paired = 0, stale = 0;
  auto count = [&](const WrenchSample&, const JointSample& s, bool is_stale) {
    paired += s.q.size() == n;
    stale += is_stale;
  };
  const long before = test_support::AllocationCount();
  for (int k = 1; k <= 2000; ++k) {
    const double t = 0.001 * k;
    WrenchSample w;
    w.stamp = t;
    pairing.AddWrench(w, count);
    // The states come in bursts held back 30 ms, with outages of 0.3 s now and then.
    if (k % 30 == 0 && (k / 300) % 3 != 2) {
      for (int j = 29; j >= 0; --j)
        pairing.AddState(t - 0.001 * j, q, qd, qd);
      pairing.Drain(count);
    }
  }
  EXPECT_EQ(test_support::AllocationCount() - before, 0);
  EXPECT_GT(paired, 1900);
  EXPECT_GT(stale, 0);
}

}  // namespace
}  // namespace ambidex::reactive
