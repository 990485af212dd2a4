// The probabilistic IK solver on ARMAR-III: random reachable TCP poses (FK of random
// configurations within the limits), solved from the zero configuration.
#include <benchmark/benchmark.h>

#include <chrono>
#include <string>
#include <vector>

#include "components/motion_planning/ik_solver.hpp"
#include "framework/robotics/model/end_effector_set.hpp"
#include "framework/robotics/model/kinematic_tree.hpp"
#include "tests/bench/planning/bench_stats.hpp"

namespace ambidex::planning {
namespace {

// Arg 0: 0 = right arm, 1 = right arm with the hip (10 joints).
void BM_IkArmar3RandomReachable(benchmark::State& state) {
  const auto tree =
      model::KinematicTree::FromUrdfFile(AMBIDEX_SOURCE_DIR "/robots/armar3/armar3.urdf");
  const auto eefs =
      model::EndEffectorSet::Load(AMBIDEX_SOURCE_DIR "/robots/armar3/armar3.eef.yaml", tree);
  const model::Chain chain = eefs.MakeChain(tree, "right", state.range(0) == 1);
  IkSolver solver(chain);
  Rng rng(1);
  const std::vector<double> start(static_cast<std::size_t>(chain.size()), 0.0);
  std::vector<double> out(start.size());
  Eigen::VectorXd q(chain.size());
  std::vector<double> us;
  int solved = 0;
  int total = 0;
  for (auto _ : state) {
    state.PauseTiming();
    for (int i = 0; i < chain.size(); ++i) {
      q[i] = rng.Uniform(chain.lower_limits()[i], chain.upper_limits()[i]);
    }
    const Eigen::Isometry3d target = chain.TipPose(q);
    state.ResumeTiming();
    const auto t0 = std::chrono::steady_clock::now();
    const IkResult r = solver.SolveInto(target, start, out);
    us.push_back(
        std::chrono::duration<double, std::micro>(std::chrono::steady_clock::now() - t0).count());
    ++total;
    solved += r.status == PlannerStatus::kExactSolution ? 1 : 0;
  }
  bench::ReportQuantiles(state, "us", us);
  state.counters["success_rate"] = static_cast<double>(solved) / total;
}
BENCHMARK(BM_IkArmar3RandomReachable)
    ->Arg(0)
    ->Arg(1)
    ->Iterations(10000)
    ->Unit(benchmark::kMicrosecond);

}  // namespace
}  // namespace ambidex::planning
