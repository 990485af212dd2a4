#include "components/motion_planning/kd_tree.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <vector>

#include "components/motion_planning/random.hpp"
#include "framework/common/error.hpp"

namespace ambidex::planning {
namespace {

// Brute force over the stored points, the reference for every query.
Neighbor BruteForce(const KdTree& tree, const std::vector<double>& q,
                    const std::vector<double>& w) {
  Neighbor best{-1, std::numeric_limits<double>::infinity()};
  for (std::size_t i = 0; i < tree.size(); ++i) {
    const auto p = tree.point(static_cast<std::int32_t>(i));
    double d2 = 0.0;
    for (std::size_t k = 0; k < q.size(); ++k)
      d2 += w[k] * (q[k] - p[k]) * (q[k] - p[k]);
    if (d2 < best.distance_squared) best = {static_cast<std::int32_t>(i), d2};
  }
  return best;
}

enum class Layout { kUniform, kGrowing, kSorted, kDuplicates };

struct Case {
  std::size_t dim;
  Layout layout;
  bool weighted;
};

class KdTreeVsBruteForce : public ::testing::TestWithParam<Case> {};

TEST_P(KdTreeVsBruteForce, NearestMatchesBruteForce) {
  const Case c = GetParam();
  constexpr std::size_t kPoints = 3000;
  std::vector<double> w(c.dim, 1.0);
  if (c.weighted) {
    for (std::size_t k = 0; k < c.dim; ++k)
      w[k] = 0.5 + static_cast<double>(k);
  }
  KdTree tree(c.dim, kPoints, w);
  Rng rng(11 + c.dim);
  std::vector<double> p(c.dim);
  std::vector<double> q(c.dim);
  for (std::size_t i = 0; i < kPoints; ++i) {
    for (std::size_t k = 0; k < c.dim; ++k) {
      switch (c.layout) {
        case Layout::kUniform:
          p[k] = rng.Uniform(-1.0, 1.0);
          break;
        case Layout::kGrowing:  // like an RRT: each point near an earlier one
          p[k] = (i == 0 ? 0.0 : tree.point(static_cast<std::int32_t>(rng.UniformIndex(i)))[k]) +
                 rng.Uniform(-0.05, 0.05);
          break;
        case Layout::kSorted:
          p[k] = static_cast<double>(i) * 1e-3 * (k == 0 ? 1.0 : 0.0);
          break;
        case Layout::kDuplicates:
          p[k] = static_cast<double>(rng.UniformIndex(3));
          break;
      }
    }
    ASSERT_EQ(tree.Insert(p), static_cast<std::int32_t>(i));
    if (i % 97 == 0 || i + 1 == kPoints) {
      for (int t = 0; t < 20; ++t) {
        for (std::size_t k = 0; k < c.dim; ++k)
          q[k] = rng.Uniform(-1.5, 1.5);
        const Neighbor got = tree.Nearest(q);
        const Neighbor want = BruteForce(tree, q, w);
        ASSERT_GE(got.index, 0);
        // Ties may pick another point at the same distance; the distance must match.
        ASSERT_DOUBLE_EQ(got.distance_squared, want.distance_squared) << "after " << i + 1;
      }
    }
  }
  EXPECT_EQ(tree.size(), kPoints);
  if (c.layout == Layout::kUniform) {
    // Median splits keep a uniform tree shallow: about log2(3000 / 6) = 9 levels.
    EXPECT_LE(tree.Depth(), 20);
  }
}

INSTANTIATE_TEST_SUITE_P(
    Layouts, KdTreeVsBruteForce,
    ::testing::Values(Case{2, Layout::kUniform, false}, Case{7, Layout::kUniform, false},
                      Case{7, Layout::kUniform, true}, Case{14, Layout::kUniform, false},
                      Case{7, Layout::kGrowing, false}, Case{3, Layout::kSorted, false},
                      Case{4, Layout::kDuplicates, true}));

TEST(KdTreeTest, FullTreeRefusesAndClearEmpties) {
  KdTree tree(2, 3);
  const std::vector<double> p{0.0, 0.0};
  EXPECT_EQ(tree.Nearest(p).index, -1);
  for (int i = 0; i < 3; ++i)
    EXPECT_EQ(tree.Insert(p), i);
  EXPECT_EQ(tree.Insert(p), -1);
  EXPECT_EQ(tree.size(), 3u);
  tree.Clear();
  EXPECT_EQ(tree.size(), 0u);
  EXPECT_EQ(tree.Nearest(p).index, -1);
  EXPECT_EQ(tree.Insert(p), 0);
}

TEST(KdTreeTest, RejectsBadSizes) {
  EXPECT_THROW(KdTree(0, 10), InputError);
  EXPECT_THROW(KdTree(2, 0), InputError);
  const std::vector<double> w{1.0};
  EXPECT_THROW(KdTree(2, 10, w), InputError);
}

}  // namespace
}  // namespace ambidex::planning
