// Sphere backend: closed-form tests against brute force and analytic cases, the Panda sphere
// model on the MotionBenchMaker problems, self-collision, and no allocation in IsValid.
#include <random>

#include <gtest/gtest.h>

#include "tests/support/allocation_counter.hpp"
#include "tests/unit/mbm/panda_fixture.hpp"

#include "framework/common/error.hpp"
#include "framework/robotics/sphere_collision/sphere_state_validator.hpp"
#include "framework/robotics/sphere_collision/sphere_tests.hpp"
#include "tools/bench/mbm_problems.hpp"
#include "tools/bench/mbm_runner.hpp"

namespace ambidex::sphere_collision {
namespace {

Eigen::Matrix3d RandomRotation(std::mt19937& rng) {
  std::normal_distribution<double> n;
  return Eigen::Quaterniond(n(rng), n(rng), n(rng), n(rng)).normalized().toRotationMatrix();
}

/// Brute-force distance from c to a solid given as a point membership over a grid of points.
template <typename Points>
double BruteDistance(const Eigen::Vector3d& c, Points&& points) {
  double best = 1e9;
  points([&](const Eigen::Vector3d& p) { best = std::min(best, (p - c).norm()); });
  return best;
}

TEST(SphereTests, AnalyticCases) {
  const Eigen::Matrix3d I = Eigen::Matrix3d::Identity();
  const Eigen::Vector3d half(1, 2, 3);
  // Face, edge and corner distances of a box.
  EXPECT_TRUE(SphereBox({2.0, 0, 0}, 1.0, Eigen::Vector3d::Zero(), I, half));
  EXPECT_FALSE(SphereBox({2.01, 0, 0}, 1.0, Eigen::Vector3d::Zero(), I, half));
  EXPECT_TRUE(SphereBox({2, 3, 0}, std::sqrt(2.0) + 1e-9, Eigen::Vector3d::Zero(), I, half));
  EXPECT_FALSE(SphereBox({2, 3, 0}, std::sqrt(2.0) - 1e-6, Eigen::Vector3d::Zero(), I, half));
  EXPECT_FALSE(SphereBox({2, 3, 4}, std::sqrt(3.0) - 1e-6, Eigen::Vector3d::Zero(), I, half));
  EXPECT_TRUE(SphereBox({0, 0, 0}, 0.0, Eigen::Vector3d::Zero(), I, half));  // inside
  // Rotated box: 90 degrees about z swaps the x and y extents.
  const Eigen::Matrix3d Rz = Eigen::AngleAxisd(M_PI / 2, Eigen::Vector3d::UnitZ()).matrix();
  EXPECT_TRUE(SphereBox({2.5, 0, 0}, 0.6, Eigen::Vector3d::Zero(), Rz, half));
  EXPECT_FALSE(SphereBox({0, 2.5, 0}, 0.6, Eigen::Vector3d::Zero(), Rz, half));
  // Capsule: end caps and side.
  const Eigen::Vector3d a(0, 0, -1), b(0, 0, 1);
  EXPECT_TRUE(SphereCapsule({0, 0, 1.9}, 0.5, a, b, 0.5));
  EXPECT_FALSE(SphereCapsule({0, 0, 2.1}, 0.5, a, b, 0.5 - 0.11));
  EXPECT_TRUE(SphereCapsule({1.0, 0, 0.3}, 0.5, a, b, 0.5));
  EXPECT_FALSE(SphereCapsule({1.01, 0, 0.3}, 0.5, a, b, 0.5));
  // Cylinder: side, flat cap, and the rim (where a capsule would differ).
  const Eigen::Vector3d z = Eigen::Vector3d::UnitZ();
  EXPECT_TRUE(SphereCylinder({1.5, 0, 0}, 0.5, Eigen::Vector3d::Zero(), z, 1.0, 1.0));
  EXPECT_FALSE(SphereCylinder({1.51, 0, 0}, 0.5, Eigen::Vector3d::Zero(), z, 1.0, 1.0));
  EXPECT_TRUE(SphereCylinder({0.9, 0, 1.5}, 0.5, Eigen::Vector3d::Zero(), z, 1.0, 1.0));
  EXPECT_FALSE(SphereCylinder({1.3, 0, 1.3}, 0.42, Eigen::Vector3d::Zero(), z, 1.0, 1.0));
  EXPECT_TRUE(SphereCylinder({1.3, 0, 1.3}, 0.43, Eigen::Vector3d::Zero(), z, 1.0, 1.0));
  // Sphere-sphere touching counts.
  EXPECT_TRUE(SphereSphere({0, 0, 0}, 1.0, {2, 0, 0}, 1.0));
  EXPECT_FALSE(SphereSphere({0, 0, 0}, 1.0, {2.001, 0, 0}, 1.0));
}

TEST(SphereTests, MatchBruteForceOnRandomShapes) {
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> u(-1.0, 1.0), s(0.2, 0.8);
  constexpr int kGrid = 24;
  int checked = 0;
  for (int trial = 0; trial < 60; ++trial) {
    const Eigen::Vector3d center(u(rng), u(rng), u(rng));
    const Eigen::Matrix3d R = RandomRotation(rng);
    const Eigen::Vector3d half(s(rng), s(rng), s(rng));
    const double radius = s(rng), hl = s(rng);
    const Eigen::Vector3d axis = R.col(2);
    const Eigen::Vector3d c = center + 2.0 * Eigen::Vector3d(u(rng), u(rng), u(rng));
    // Grid over each solid: spacing h, so the true distance is within h of the brute one.
    const double hb = 2.0 * half.maxCoeff() / kGrid;
    const double db = BruteDistance(c, [&](auto f) {
      for (int i = 0; i <= kGrid; ++i)
        for (int j = 0; j <= kGrid; ++j)
          for (int k = 0; k <= kGrid; ++k) {
            const Eigen::Vector3d l(-half.x() + 2 * half.x() * i / kGrid,
                                    -half.y() + 2 * half.y() * j / kGrid,
                                    -half.z() + 2 * half.z() * k / kGrid);
            f(center + R * l);
          }
    });
    EXPECT_TRUE(SphereBox(c, db + 1e-9, center, R, half)) << trial;
    if (db > hb) {
      EXPECT_FALSE(SphereBox(c, db - hb, center, R, half)) << trial;
      ++checked;
    }
    // Cylinder grid in (radial, angle, axial); the capsule is the cylinder plus end balls.
    const double hc = std::max(radius, hl) * 2.0 / kGrid * 1.6;
    const auto cylinder_points = [&](auto f, bool caps) {
      for (int i = 0; i <= kGrid; ++i)
        for (int j = 0; j < 2 * kGrid; ++j)
          for (int k = 0; k <= kGrid; ++k) {
            const double rr = radius * i / kGrid, th = M_PI * j / kGrid;
            const double zz = -hl + 2 * hl * k / kGrid;
            f(center + R * Eigen::Vector3d(rr * std::cos(th), rr * std::sin(th), zz));
            if (caps) {
              // ball of the capsule end: the segment end + points at distance rr in all directions
              const double ph = M_PI * k / kGrid;
              const Eigen::Vector3d d(std::sin(ph) * std::cos(th), std::sin(ph) * std::sin(th),
                                      std::cos(ph));
              f(center + axis * hl + R * (rr * d));
              f(center - axis * hl + R * (rr * d));
            }
          }
    };
    const double dc = BruteDistance(c, [&](auto f) { cylinder_points(f, false); });
    EXPECT_TRUE(SphereCylinder(c, dc + 1e-9, center, axis, radius, hl)) << trial;
    if (dc > hc) {
      EXPECT_FALSE(SphereCylinder(c, dc - hc, center, axis, radius, hl)) << trial;
    }
    const double dk = BruteDistance(c, [&](auto f) { cylinder_points(f, true); });
    const Eigen::Vector3d a = center - axis * hl, b = center + axis * hl;
    EXPECT_TRUE(SphereCapsule(c, dk + 1e-9, a, b, radius)) << trial;
    if (dk > hc) {
      EXPECT_FALSE(SphereCapsule(c, dk - hc, a, b, radius)) << trial;
    }
  }
  EXPECT_GT(checked, 30);  // most random spheres are outside their box
}

TEST(SphereWorld, RejectsBadSizes) {
  SphereWorld w;
  EXPECT_THROW(w.AddSphere(Eigen::Vector3d::Zero(), -1.0), InputError);
  EXPECT_THROW(w.AddBox(Eigen::Isometry3d::Identity(), Eigen::Vector3d(1, NAN, 1)), InputError);
  w.AddCapsule(Eigen::Isometry3d::Identity(), 0.1, 1.0);
  EXPECT_TRUE(w.Collides({0, 0, 0.55}, 0.0));
  EXPECT_FALSE(w.Collides({0, 0, 0.65}, 0.0));
}

class PandaTest : public test_support::PandaProblemsTest {
 protected:
  static void CheckNoAllocation(SpherePrecision precision);
};

TEST_F(PandaTest, EefFileHasTheSrdfPairsAndTheChain) {
  EXPECT_EQ(robot_->eefs->disabled_pairs().size(), 34u);
  const model::KinematicTree& t = *robot_->tree;
  EXPECT_TRUE(robot_->eefs->IsDisabled(t.LinkIndex("panda_link3"), t.LinkIndex("panda_link7")));
  EXPECT_FALSE(robot_->eefs->IsDisabled(t.LinkIndex("panda_link1"), t.LinkIndex("panda_hand")));
  EXPECT_EQ(robot_->chain->size(), 7);
  EXPECT_EQ(robot_->chain->joint_names().front(), "panda_joint1");
  EXPECT_EQ(robot_->chain->joint_names().back(), "panda_joint7");
  EXPECT_EQ(robot_->spheres->num_spheres(), 59u);
  // Self pairs: link1 vs hand is checked, link3 vs link7 (SRDF) and link6 vs link7 are not.
  bool hand_vs_link1 = false;
  for (const auto& [a, b] : robot_->spheres->self_pairs()) {
    const int la = robot_->spheres->links()[a].link, lb = robot_->spheres->links()[b].link;
    EXPECT_FALSE(robot_->eefs->IsDisabled(la, lb));
    hand_vs_link1 |= (t.link(la).name == "panda_link1" && t.link(lb).name == "panda_hand");
  }
  EXPECT_TRUE(hand_vs_link1);
}

TEST_F(PandaTest, StartsAndGoalsValidExceptTablePick41) {
  ASSERT_EQ(problems_->size(), 700u);
  int valid = 0;
  for (const bench::MbmProblem& p : *problems_) {
    auto v = robot_->MakeValidator(bench::WorldOf(p));
    EXPECT_TRUE(v->IsValid(p.start)) << p.scene << " #" << p.index;
    EXPECT_EQ(v->IsValid(p.goal), p.valid) << p.scene << " #" << p.index;
    valid += p.valid;
  }
  EXPECT_EQ(valid, 699);
}

TEST_F(PandaTest, RejectsKnownInvalidConfigurations) {
  const bench::MbmProblem& p = problems_->front();
  auto v = robot_->MakeValidator(bench::WorldOf(p));
  std::vector<double> q = p.start;
  ASSERT_TRUE(v->IsValid(q));
  q[3] = 0.5;  // panda_joint4's upper limit is -0.0698
  EXPECT_FALSE(v->IsValid(q));
  // An obstacle on the hand: every sphere centre of the start pose, one at a time.
  auto empty = robot_->MakeValidator(std::make_shared<SphereWorld>());
  ASSERT_TRUE(empty->IsValid(p.start));
  const std::vector<Eigen::Vector3d> centers = empty->world_centers();
  for (std::size_t i = 0; i < centers.size(); i += 7) {
    auto w = std::make_shared<SphereWorld>();
    w->AddSphere(centers[i], 0.001);
    auto vi = robot_->MakeValidator(w);
    EXPECT_FALSE(vi->IsValid(p.start)) << "sphere " << i;
  }
}

TEST_F(PandaTest, SelfCollisionFoundAndConfirmedByBruteForce) {
  auto world = std::make_shared<SphereWorld>();
  SphereStateValidatorParams no_self;
  no_self.self_collision = false;
  SphereStateValidator with(robot_->tree, robot_->spheres, world, robot_->chain->dofs());
  SphereStateValidator without(robot_->tree, robot_->spheres, world, robot_->chain->dofs(), {},
                               no_self);
  std::mt19937 rng(3);
  const auto& lo = robot_->chain->lower_limits();
  const auto& hi = robot_->chain->upper_limits();
  int self = 0;
  for (int n = 0; n < 3000; ++n) {
    std::vector<double> q(7);
    for (int i = 0; i < 7; ++i)
      q[i] = std::uniform_real_distribution<double>(lo[i], hi[i])(rng);
    ASSERT_TRUE(without.IsValid(q));
    const bool ok = with.IsValid(q);
    // Brute force over all sphere pairs of links that are not disabled and not adjacent.
    const auto& c = with.world_centers();
    const auto& r = robot_->spheres->radii();
    bool hit = false;
    for (const auto& [ga, gb] : robot_->spheres->self_pairs()) {
      const auto& a = robot_->spheres->links()[ga];
      const auto& b = robot_->spheres->links()[gb];
      for (std::size_t i = a.begin; i < a.end; ++i)
        for (std::size_t j = b.begin; j < b.end; ++j)
          hit |= (c[i] - c[j]).norm() <= r[i] + r[j];
    }
    if (!ok) {
      EXPECT_TRUE(hit);
      ++self;
    } else {
      EXPECT_FALSE(hit);
    }
  }
  EXPECT_GT(self, 10);
}

TEST_F(PandaTest, IsValidDoesNotAllocate) {
  for (SpherePrecision precision : {SpherePrecision::kDouble, SpherePrecision::kFloat})
    CheckNoAllocation(precision);
}

void PandaTest::CheckNoAllocation(SpherePrecision precision) {
  const bench::MbmProblem& p = (*problems_)[150];
  SphereStateValidatorParams params;
  params.precision = precision;
  auto v = std::make_unique<SphereStateValidator>(robot_->tree, robot_->spheres, bench::WorldOf(p),
                                                  robot_->chain->dofs(), Eigen::VectorXd{}, params);
  std::vector<std::vector<double>> qs;
  std::mt19937 rng(5);
  for (int n = 0; n < 500; ++n) {
    std::vector<double> q(7);
    for (int i = 0; i < 7; ++i) {
      q[i] = std::uniform_real_distribution<double>(robot_->chain->lower_limits()[i],
                                                    robot_->chain->upper_limits()[i])(rng);
    }
    qs.push_back(q);
  }
  auto edges = MakeEdgeValidator(*v);
  const long before = test_support::AllocationCount();
  int valid = 0;
  for (const auto& q : qs)
    valid += v->IsValid(q);
  for (std::size_t i = 1; i < qs.size(); ++i)
    edges->IsValid(qs[i - 1], qs[i]);
  EXPECT_EQ((test_support::AllocationCount() - before), 0);
  EXPECT_GT(valid, 0);
  EXPECT_LT(valid, 500);
}

}  // namespace
}  // namespace ambidex::sphere_collision
