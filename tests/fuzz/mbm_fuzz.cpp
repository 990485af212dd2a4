// Fuzz target: the MotionBenchMaker problem loader (bench::ParseMbmProblems, behind `ambidex
// bench mbm`). The first byte chooses the expected number of joints (0: the first start's).
// Contract: problems whose start and goal are finite and of one size and whose obstacles have
// finite, non-negative sizes; or an InputError that names the file.
#include <cmath>
#include <vector>

#include "tests/fuzz/fuzz_contract.hpp"
#include "tools/bench/mbm_problems.hpp"

namespace {

constexpr std::string_view kFile = "fuzz_input.json";

bool AllFinite(const std::vector<double>& values) {
  for (double v : values)
    if (!std::isfinite(v)) return false;
  return true;
}

/// Loaded problems are ones a planner can take: a finite start and goal of one size, and obstacles
/// with finite poses and non-negative sizes.
void CheckProblems(const std::vector<ambidex::bench::MbmProblem>& problems) {
  using ambidex::fuzz::Require;
  for (const auto& problem : problems) {
    Require(AllFinite(problem.start) && AllFinite(problem.goal) &&
                problem.goal.size() == problem.start.size(),
            "a start or goal that is not finite, or a goal of another size", problem.scene);
    for (const auto& obstacle : problem.obstacles) {
      const auto& placed = obstacle.shape;
      Require(placed.pose.matrix().allFinite() && placed.shape.size.allFinite() &&
                  (placed.shape.size.array() >= 0).all(),
              "an obstacle with a non-finite pose or a bad size", obstacle.name);
    }
  }
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace ambidex;
  if (size == 0) return 0;
  const std::size_t joints = data[0] % 9;
  const std::string text(fuzz::AsText(data + 1, size - 1));
  fuzz::Expect([&] { CheckProblems(bench::ParseMbmProblems(text, std::string(kFile), joints)); },
               [](std::string_view message) {
                 fuzz::Require(message.find(kFile) != std::string_view::npos,
                               "a problem-file error that does not name the file", message);
               });
  return 0;
}
