// The sphere backend's explicit SIMD kernels (sphere_lanes.hpp): the AVX2 instantiation and the
// x86-64 baseline one (SphereStateValidatorParams::simd = false) give the same answers on many
// random Panda states and edges in every MotionBenchMaker scene, and the same kinematics bit for
// bit, including angles far outside the joint limits (the vector sin/cos and its scalar
// fallback for |q| >= 1e6). On a CPU without AVX2 both validators run the baseline (the test
// then still checks lane independence and the fallback). The lane helpers themselves are checked
// against scalars on both four-lane layouts (one 32-byte vector; two 16-byte halves).
//
// The 32-byte lane vectors of the Wide layout pass through calls inside this file only, so GCC's
// note that their ABI differs without AVX does not apply (as -Wno-psabi for the library).
#pragma GCC diagnostic ignored "-Wpsabi"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <limits>
#include <random>

#include <gtest/gtest.h>

#include "framework/sphere_collision/sphere_kinematics.hpp"
#include "framework/sphere_collision/sphere_lanes.hpp"
#include "framework/sphere_collision/sphere_state_validator.hpp"
#include "tests/unit/mbm/panda_fixture.hpp"
#include "tools/bench/mbm_problems.hpp"
#include "tools/bench/mbm_runner.hpp"

namespace ambidex::sphere_collision {
namespace {

class SimdTest : public test_support::PandaProblemsTest {
 protected:
  std::unique_ptr<SphereStateValidator> Make(const bench::MbmProblem& p, bool simd) {
    SphereStateValidatorParams params;
    params.simd = simd;
    return std::make_unique<SphereStateValidator>(robot_->tree, robot_->spheres, bench::WorldOf(p),
                                                  robot_->chain->dofs(), Eigen::VectorXd{}, params);
  }
};

bool SameBits(const std::vector<Eigen::Vector3d>& a, const std::vector<Eigen::Vector3d>& b) {
  return a.size() == b.size() &&
         std::memcmp(a.data(), b.data(), a.size() * sizeof(Eigen::Vector3d)) == 0;
}

// Every lane helper on both four-lane layouts (one 32-byte vector, two 16-byte halves) gives bit
// for bit the scalar answer in each lane, including -0.0, NaN, infinities and the values at the
// clamp bounds; memory order of the lanes is the same for both layouts.
template <class Isa>
void CheckLaneHelpers() {
  using V = lanes::D<Isa, 4>;
  using Mk = lanes::M<Isa, 4>;
  using Iv = lanes::I<Isa, 4>;
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const double inf = std::numeric_limits<double>::infinity();
  const double a[] = {-0.0, 0.0, 1.5, -2.25, nan, inf, -inf, 1.0, 0.5, -1e-300, 3.75, 1e6};
  const double b[] = {0.0, -0.0, -1.5, 2.0, 1.0, nan, 7.0, 1.0, 0.25, 4.0, -3.0, 2.5};
  auto same = [](double x, double y) { return std::memcmp(&x, &y, sizeof x) == 0; };
  for (int k = 0; k + 4 <= 12; ++k) {
    const V x = lanes::Load<V>(a + k), y = lanes::Load<V>(b + k);
    double out[4];
    auto expect = [&](V v, auto scalar, const char* what) {
      lanes::Store(out, v);
      for (int w = 0; w < 4; ++w) {
        EXPECT_TRUE(same(out[w], scalar(a[k + w], b[k + w])))
            << what << " lane " << w << " of " << k << ": " << out[w];
      }
    };
    expect(
        x + y, [](double p, double q) { return p + q; }, "add");
    expect(
        x - y * 3.0, [](double p, double q) { return p - q * 3.0; }, "sub mul");
    expect(
        1.0 - x, [](double p, double) { return 1.0 - p; }, "scalar sub");
    expect(
        -x, [](double p, double) { return -p; }, "neg");
    expect(
        lanes::Abs(x), [](double p, double) { return std::abs(p); }, "abs");
    expect(
        lanes::Max0(x), [](double p, double) { return std::max(0.0, p); }, "max0");
    expect(
        lanes::Max(x, y), [](double p, double q) { return std::max(p, q); }, "max");
    expect(
        lanes::Clamp01(x), [](double p, double) { return std::clamp(p, 0.0, 1.0); }, "clamp");
    expect(
        lanes::Sqrt(lanes::Abs(x)), [](double p, double) { return std::sqrt(std::abs(p)); },
        "sqrt");
    expect(
        lanes::Select(x < y, x, y), [](double p, double q) { return p < q ? p : q; }, "select");
    const Mk le = x <= y;
    bool any = false;
    for (int w = 0; w < 4; ++w)
      any |= a[k + w] <= b[k + w];
    EXPECT_EQ(lanes::Any(le), any) << k;
    EXPECT_FALSE(lanes::Any(Mk{}));
    // Truncation to int32 and back, and an integer mask widened to a double-sized mask.
    const V small = lanes::Select(lanes::Abs(x) < lanes::Splat<V>(1e6), x, lanes::Splat<V>(0.0));
    const Iv j = lanes::Convert<Iv>(small * 1.27);
    expect(
        lanes::Convert<V>(j),
        [](double p, double) {
          return static_cast<double>(
              static_cast<std::int32_t>((std::abs(p) < 1e6 ? p : 0.0) * 1.27));
        },
        "convert");
    const Mk odd = lanes::Convert<Mk>((j & 1) != 0);
    expect(
        lanes::Select(odd, lanes::Splat<V>(1.0), lanes::Splat<V>(-1.0)),
        [](double p, double) {
          const std::int32_t i = static_cast<std::int32_t>((std::abs(p) < 1e6 ? p : 0.0) * 1.27);
          return (i & 1) != 0 ? 1.0 : -1.0;
        },
        "int mask");
  }
}

TEST(SimdLanesTest, HelpersMatchScalarsOnBothLayouts) {
  CheckLaneHelpers<lanes::Wide>();
  CheckLaneHelpers<lanes::Halves>();
}

TEST_F(SimdTest, Avx2AndBaselineAnswerTheSameOnStatesAndEdges) {
  std::mt19937 rng(77);
  int states = 0, valid = 0, edges = 0, edges_valid = 0;
  for (std::size_t p = 0; p < problems_->size(); p += 10) {
    auto fast = Make((*problems_)[p], true);
    auto base = Make((*problems_)[p], false);
    ASSERT_FALSE(base->avx2());
    ASSERT_EQ(fast->avx2(), lanes::CpuHasAvx2());
    for (int n = 0; n < 100; ++n) {
      const std::vector<double> q = RandomState(rng);
      const bool ok = fast->IsValid(q);
      ASSERT_EQ(base->IsValid(q), ok) << "problem " << p << " state " << n;
      ASSERT_TRUE(SameBits(fast->world_centers(), base->world_centers()));
      ++states;
      valid += ok;
    }
    for (int e = 0; e < 60; ++e) {
      const auto [a, b] = RandomEdge(*base, rng, 0.0, 3.0);
      const std::size_t n = std::uniform_int_distribution<std::size_t>(1, 70)(rng);
      std::size_t cf = 0, cb = 0;
      const bool ok = fast->SegmentValid(a, b, n, cf);
      ASSERT_EQ(base->SegmentValid(a, b, n, cb), ok) << "problem " << p << " edge " << e;
      EXPECT_EQ(cf, cb);
      ASSERT_TRUE(SameBits(fast->world_centers(), base->world_centers()));
      ++edges;
      edges_valid += ok;
    }
  }
  EXPECT_GT(valid, states / 10);
  EXPECT_LT(valid, states * 9 / 10);
  EXPECT_GT(edges_valid, edges / 10);
  EXPECT_GT(edges - edges_valid, edges / 20);  // blocked edges occur too
}

TEST_F(SimdTest, KinematicsBitwiseEqualAcrossIsaAndLanesIncludingHugeAngles) {
  const model::KinematicTree& tree = *robot_->tree;
  std::vector<int> links;
  for (const LinkSpheres& l : robot_->spheres->links())
    links.push_back(l.link);
  const std::vector<int>& dofs = robot_->chain->dofs();
  const Eigen::VectorXd base = tree.NeutralConfiguration();
  const SphereKinematics fast(tree, links, dofs, base, true);
  const SphereKinematics slow(tree, links, dofs, base, false);
  ASSERT_FALSE(slow.avx2());
  const std::size_t nv = fast.num_frames() * kFrameValues;
  std::vector<double> f4(nv * kMaxLanes), s4(nv * kMaxLanes), f1(nv), s1(nv);
  std::mt19937 rng(5);
  std::uniform_real_distribution<double> angle(-7.0, 7.0), huge(1e6, 1e9);
  std::bernoulli_distribution rare(0.05);
  int fallback = 0;
  for (int n = 0; n < 2000; ++n) {
    std::vector<double> lanes_q(dofs.size() * kMaxLanes);
    for (double& v : lanes_q) {
      v = angle(rng);
      if (rare(rng)) {
        v = rng() % 2 ? huge(rng) : -huge(rng);  // the scalar sin/cos path for the whole call
        ++fallback;
      }
    }
    fast.Compute<kMaxLanes>(lanes_q.data(), f4.data());
    slow.Compute<kMaxLanes>(lanes_q.data(), s4.data());
    ASSERT_EQ(std::memcmp(f4.data(), s4.data(), f4.size() * sizeof(double)), 0) << n;
    for (int w = 0; w < kMaxLanes; ++w) {
      std::vector<double> q(dofs.size());
      for (std::size_t i = 0; i < dofs.size(); ++i)
        q[i] = lanes_q[i * kMaxLanes + static_cast<std::size_t>(w)];
      fast.Compute<1>(q.data(), f1.data());
      slow.Compute<1>(q.data(), s1.data());
      ASSERT_EQ(std::memcmp(f1.data(), s1.data(), f1.size() * sizeof(double)), 0) << n;
      for (std::size_t v = 0; v < nv; ++v)
        ASSERT_EQ(f1[v], f4[v * kMaxLanes + static_cast<std::size_t>(w)]) << n << " " << v;
    }
  }
  EXPECT_GT(fallback, 100);
}

}  // namespace
}  // namespace ambidex::sphere_collision
