#pragma once
/// @file
/// The Panda and the MotionBenchMaker problems, loaded once per test suite, with the random states
/// and edges the sphere-backend tests draw: one fixture for the sphere, clearance and segment
/// tests.
#include <cmath>
#include <random>
#include <string>
#include <utility>
#include <vector>

#include <gtest/gtest.h>

#include "framework/robotics/collision/validator.hpp"
#include "tools/bench/mbm_problems.hpp"
#include "tools/bench/mbm_runner.hpp"

namespace ambidex::test_support {

inline const std::string kPandaUrdf = AMBIDEX_SOURCE_DIR "/robots/panda/panda_spherized.urdf";
inline const std::string kPandaEef = AMBIDEX_SOURCE_DIR "/robots/panda/panda.eef.yaml";
inline const std::string kMbmProblems = AMBIDEX_SOURCE_DIR "/scenes/mbm/panda_problems.json";

class PandaProblemsTest : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    robot_ = new bench::MbmRobot(bench::MbmRobot::Load(kPandaUrdf, kPandaEef));
    problems_ = new std::vector<bench::MbmProblem>(bench::LoadMbmProblems(kMbmProblems));
  }
  static void TearDownTestSuite() {
    delete robot_;
    delete problems_;
    robot_ = nullptr;
    problems_ = nullptr;
  }
  /// A configuration drawn uniformly within the chain's joint limits.
  static std::vector<double> RandomState(std::mt19937& rng) {
    std::vector<double> q(7);
    for (int i = 0; i < 7; ++i) {
      q[i] = std::uniform_real_distribution<double>(robot_->chain->lower_limits()[i],
                                                    robot_->chain->upper_limits()[i])(rng);
    }
    return q;
  }
  /// A valid state and a state towards a random state, cut to a random length drawn in
  /// [min_len, max_len] rad (L2) when it is longer.
  static std::pair<std::vector<double>, std::vector<double>> RandomEdge(
      collision::StateValidator& v, std::mt19937& rng, double min_len, double max_len) {
    std::vector<double> a = RandomState(rng);
    while (!v.IsValid(a))
      a = RandomState(rng);
    std::vector<double> b = RandomState(rng);
    double len = 0.0;
    for (int i = 0; i < 7; ++i)
      len += (b[i] - a[i]) * (b[i] - a[i]);
    len = std::sqrt(len);
    const double cut = std::uniform_real_distribution<double>(min_len, max_len)(rng);
    if (len > cut) {
      for (int i = 0; i < 7; ++i)
        b[i] = a[i] + (b[i] - a[i]) * cut / len;
    }
    return {a, b};
  }
  static inline bench::MbmRobot* robot_ = nullptr;
  static inline std::vector<bench::MbmProblem>* problems_ = nullptr;
};

}  // namespace ambidex::test_support
