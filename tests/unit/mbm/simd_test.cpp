// The sphere backend's explicit SIMD kernels (sphere_lanes.hpp): the AVX2 instantiation and the
// x86-64 baseline one (SphereStateValidatorParams::simd = false) give the same answers on many
// random Panda states and edges in every MotionBenchMaker scene, in double (4 lanes) and in float
// (8 lanes), and the same kinematics bit for bit, including angles far outside the joint limits
// (the vector sin/cos and its scalar fallback for |q| >= 1e6 in double, >= 8192 in float). On a
// CPU without AVX2 both validators run the baseline (the test then still checks lane
// independence and the fallback). The lane helpers themselves are checked against scalars on
// both layouts (one 32-byte vector; two 16-byte halves) for both element types. The float model
// is conservative against the double one: its sphere centres stay well within kFloatMargin of
// the double centres, every state and edge the float check calls free is free in double (random
// states and edges in every scene, and states bisected to within 1e-9 rad of a double contact).
//
// The 32-byte lane vectors of the Wide layout pass through calls inside this file only, so GCC's
// note that their ABI differs without AVX does not apply (as -Wno-psabi for the library).
#pragma GCC diagnostic ignored "-Wpsabi"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <iostream>
#include <limits>
#include <random>

#include <gtest/gtest.h>

#include "framework/robotics/sphere_collision/sphere_kinematics.hpp"
#include "framework/robotics/sphere_collision/sphere_lanes.hpp"
#include "framework/robotics/sphere_collision/sphere_state_validator.hpp"
#include "tests/unit/mbm/panda_fixture.hpp"
#include "tools/bench/mbm_problems.hpp"
#include "tools/bench/mbm_runner.hpp"

namespace ambidex::sphere_collision {
namespace {

class SimdTest : public test_support::PandaProblemsTest {
 protected:
  std::unique_ptr<SphereStateValidator> Make(const bench::MbmProblem& p, bool simd,
                                             SpherePrecision precision = SpherePrecision::kFloat) {
    SphereStateValidatorParams params;
    params.simd = simd;
    params.precision = precision;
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
template <class Isa, class T>
void CheckLaneHelpers() {
  constexpr int K = lanes::kBatch<T>;
  using V = lanes::Vec<Isa, T, K>;
  using Mk = lanes::Msk<Isa, T, K>;
  using Iv = lanes::Int<Isa, T, K>;
  const T nan = std::numeric_limits<T>::quiet_NaN();
  const T inf = std::numeric_limits<T>::infinity();
  const T a[] = {-0.0, 0.0, 1.5, -2.25, nan, inf, -inf, 1.0, 0.5, T(-1e-30), 3.75, 1e6};
  const T b[] = {0.0, -0.0, -1.5, 2.0, 1.0, nan, 7.0, 1.0, 0.25, 4.0, -3.0, 2.5};
  auto same = [](T x, T y) { return std::memcmp(&x, &y, sizeof x) == 0; };
  for (int k = 0; k + K <= 12; ++k) {
    const V x = lanes::Load<V>(a + k), y = lanes::Load<V>(b + k);
    T out[K];
    auto expect = [&](V v, auto scalar, const char* what) {
      lanes::Store(out, v);
      for (int w = 0; w < K; ++w) {
        EXPECT_TRUE(same(out[w], scalar(a[k + w], b[k + w])))
            << what << " lane " << w << " of " << k << ": " << out[w];
      }
    };
    const T three = 3, one = 1, zero = 0, scale = T(1.27);
    expect(
        x + y, [](T p, T q) { return p + q; }, "add");
    expect(
        x - y * three, [&](T p, T q) { return p - q * three; }, "sub mul");
    expect(
        one - x, [&](T p, T) { return one - p; }, "scalar sub");
    expect(
        -x, [](T p, T) { return -p; }, "neg");
    expect(
        lanes::Abs(x), [](T p, T) { return std::abs(p); }, "abs");
    expect(
        lanes::Max0(x), [&](T p, T) { return std::max(zero, p); }, "max0");
    expect(
        lanes::Max(x, y), [](T p, T q) { return std::max(p, q); }, "max");
    expect(
        lanes::Clamp01(x), [&](T p, T) { return std::clamp(p, zero, one); }, "clamp");
    expect(
        lanes::Sqrt(lanes::Abs(x)), [](T p, T) { return std::sqrt(std::abs(p)); }, "sqrt");
    expect(
        lanes::Select(x < y, x, y), [](T p, T q) { return p < q ? p : q; }, "select");
    const Mk le = x <= y;
    bool any = false;
    for (int w = 0; w < K; ++w)
      any |= a[k + w] <= b[k + w];
    EXPECT_EQ(lanes::Any(le), any) << k;
    EXPECT_FALSE(lanes::Any(Mk{}));
    // Truncation to int32 and back, and an integer mask widened to a mask of T.
    const V small = lanes::Select(lanes::Abs(x) < lanes::Splat<V>(1e6), x, lanes::Splat<V>(0.0));
    const Iv j = lanes::Convert<Iv>(small * scale);
    auto trunc = [&](T p) {
      return static_cast<std::int32_t>((std::abs(p) < T(1e6) ? p : zero) * scale);
    };
    expect(
        lanes::Convert<V>(j), [&](T p, T) { return static_cast<T>(trunc(p)); }, "convert");
    const Mk odd = lanes::Convert<Mk>((j & 1) != 0);
    expect(
        lanes::Select(odd, lanes::Splat<V>(1.0), lanes::Splat<V>(-1.0)),
        [&](T p, T) { return (trunc(p) & 1) != 0 ? one : -one; }, "int mask");
  }
}

TEST(SimdLanesTest, HelpersMatchScalarsOnBothLayouts) {
  CheckLaneHelpers<lanes::Wide, double>();
  CheckLaneHelpers<lanes::Halves, double>();
  CheckLaneHelpers<lanes::Wide, float>();
  CheckLaneHelpers<lanes::Halves, float>();
}

class SimdPrecisionTest : public SimdTest, public ::testing::WithParamInterface<SpherePrecision> {};

TEST_P(SimdPrecisionTest, Avx2AndBaselineAnswerTheSameOnStatesAndEdges) {
  std::mt19937 rng(77);
  int states = 0, valid = 0, edges = 0, edges_valid = 0;
  for (std::size_t p = 0; p < problems_->size(); p += 10) {
    auto fast = Make((*problems_)[p], true, GetParam());
    auto base = Make((*problems_)[p], false, GetParam());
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

INSTANTIATE_TEST_SUITE_P(Precisions, SimdPrecisionTest,
                         ::testing::Values(SpherePrecision::kDouble, SpherePrecision::kFloat));

template <class T>
void CheckKinematicsBitwise(const bench::MbmRobot& robot, double huge_lo) {
  constexpr int K = kBatchLanes<T>;
  const model::KinematicTree& tree = *robot.tree;
  std::vector<int> links;
  for (const LinkSpheres& l : robot.spheres->links())
    links.push_back(l.link);
  const std::vector<int>& dofs = robot.chain->dofs();
  const Eigen::VectorXd base = tree.NeutralConfiguration();
  const SphereKinematics fast(tree, links, dofs, base, true);
  const SphereKinematics slow(tree, links, dofs, base, false);
  ASSERT_FALSE(slow.avx2());
  const std::size_t nv = fast.num_frames() * kFrameValues;
  std::vector<T> fk(nv * K), sk(nv * K), f1(nv), s1(nv);
  std::mt19937 rng(5);
  std::uniform_real_distribution<double> angle(-7.0, 7.0), huge(huge_lo, 1e9);
  std::bernoulli_distribution rare(0.05);
  int fallback = 0;
  for (int n = 0; n < 2000; ++n) {
    std::vector<T> lanes_q(dofs.size() * K);
    for (T& v : lanes_q) {
      v = static_cast<T>(angle(rng));
      if (rare(rng)) {
        // The scalar sin/cos path for the whole call.
        v = static_cast<T>(rng() % 2 ? huge(rng) : -huge(rng));
        ++fallback;
      }
    }
    fast.Compute<K>(lanes_q.data(), fk.data());
    slow.Compute<K>(lanes_q.data(), sk.data());
    ASSERT_EQ(std::memcmp(fk.data(), sk.data(), fk.size() * sizeof(T)), 0) << n;
    for (int w = 0; w < K; ++w) {
      std::vector<T> q(dofs.size());
      for (std::size_t i = 0; i < dofs.size(); ++i)
        q[i] = lanes_q[i * K + static_cast<std::size_t>(w)];
      fast.Compute<1>(q.data(), f1.data());
      slow.Compute<1>(q.data(), s1.data());
      ASSERT_EQ(std::memcmp(f1.data(), s1.data(), f1.size() * sizeof(T)), 0) << n;
      for (std::size_t v = 0; v < nv; ++v) {
        const T lane = fk[v * K + static_cast<std::size_t>(w)];
        ASSERT_EQ(std::memcmp(&f1[v], &lane, sizeof(T)), 0) << n << " " << v;
      }
    }
  }
  EXPECT_GT(fallback, 100);
}

TEST_F(SimdTest, KinematicsBitwiseEqualAcrossIsaAndLanesIncludingHugeAngles) {
  CheckKinematicsBitwise<double>(*robot_, 1e6);
  CheckKinematicsBitwise<float>(*robot_, 8192.0);
}

// The float sphere centres against the double ones on random states (the error the padding
// kFloatMargin must cover; the derivation in sphere_state_validator.cpp bounds it by about
// 1.5e-5 m, the measured maximum is far below): at most a quarter of the margin.
TEST_F(SimdTest, FloatCentresStayWithinTheMargin) {
  const auto world = std::make_shared<SphereWorld>();
  SphereStateValidatorParams pd, pf;
  pd.precision = SpherePrecision::kDouble;
  pf.precision = SpherePrecision::kFloat;
  SphereStateValidator vd(robot_->tree, robot_->spheres, world, robot_->chain->dofs(), {}, pd);
  SphereStateValidator vf(robot_->tree, robot_->spheres, world, robot_->chain->dofs(), {}, pf);
  std::mt19937 rng(29);
  double worst = 0.0;
  for (int n = 0; n < 20000; ++n) {
    const std::vector<double> q = RandomState(rng);
    vd.IsValid(q);
    vf.IsValid(q);
    const std::vector<Eigen::Vector3d> cd = vd.world_centers(), cf = vf.world_centers();
    for (std::size_t i = 0; i < cd.size(); ++i)
      worst = std::max(worst, (cd[i] - cf[i]).norm());
  }
  EXPECT_GT(worst, 0.0);  // the float model really is a different computation
  EXPECT_LT(worst, kFloatMargin / 4) << worst;
  std::cout << "largest float sphere centre error: " << worst << " m\n";
}

// Float "free" implies double "free": random states and edges in every scene, and pairs of states
// bisected (in double) to within 1e-9 rad of a contact of the double model, where the float check
// must reject both (the padding at work).
TEST_F(SimdTest, FloatFreeImpliesDoubleFree) {
  std::mt19937 rng(31);
  int states = 0, float_free = 0, edges = 0, edges_free = 0, boundaries = 0, stricter = 0;
  for (std::size_t p = 0; p < problems_->size(); p += 3) {
    auto vd = Make((*problems_)[p], true, SpherePrecision::kDouble);
    auto vf = Make((*problems_)[p], true, SpherePrecision::kFloat);
    for (int n = 0; n < 30; ++n) {
      const std::vector<double> q = RandomState(rng);
      const bool f = vf->IsValid(q), d = vd->IsValid(q);
      if (f) {
        ASSERT_TRUE(d) << "problem " << p << " state " << n;
      }
      stricter += d && !f;
      ++states;
      float_free += f;
    }
    for (int e = 0; e < 12; ++e) {
      const auto [a, b] = RandomEdge(*vd, rng, 0.0, 2.0);
      const std::size_t steps = std::uniform_int_distribution<std::size_t>(1, 64)(rng);
      std::size_t cf = 0, cd = 0;
      if (vf->SegmentValid(a, b, steps, cf)) {
        ASSERT_TRUE(vd->SegmentValid(a, b, steps, cd)) << "problem " << p << " edge " << e;
        ++edges_free;
      }
      ++edges;
      // A contact of the double model on the edge: bisect between a free and a colliding state.
      if (vd->IsValid(b)) continue;
      std::vector<double> lo = a, hi = b, mid(7);
      for (int it = 0; it < 60; ++it) {
        for (int i = 0; i < 7; ++i)
          mid[i] = 0.5 * (lo[i] + hi[i]);
        (vd->IsValid(mid) ? lo : hi) = mid;
      }
      double gap = 0.0;
      for (int i = 0; i < 7; ++i)
        gap = std::max(gap, std::abs(hi[i] - lo[i]));
      if (gap > 1e-9) continue;
      ASSERT_FALSE(vf->IsValid(hi)) << "problem " << p << " edge " << e;
      EXPECT_FALSE(vf->IsValid(lo)) << "problem " << p << " edge " << e;
      ++boundaries;
    }
  }
  EXPECT_GT(float_free, states / 10);
  EXPECT_GT(edges_free, edges / 10);
  EXPECT_GT(boundaries, 100);
  // Random states within the margin of a contact are rare.
  EXPECT_LT(stricter, states / 100 + 1);
}

}  // namespace
}  // namespace ambidex::sphere_collision
