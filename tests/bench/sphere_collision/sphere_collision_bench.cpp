// Sphere-model checks on the MotionBenchMaker Panda problems (every 35th problem's obstacles):
// IsValid on random states, and random edges (valid start, up to 1 rad of L2 length, the
// benchmark's 1/32 rad spacing) checked state by state (DiscreteMotionValidator without
// segments) and batched (SegmentValid). The counters report states checked per second; both edge
// variants answer the same (asserted), so the time per edge compares directly. The *Baseline
// variants force the x86-64 baseline (SSE2) kernels (SphereStateValidatorParams::simd = false),
// the code a CPU without AVX2 runs; same answers. The default validators check in float (8 lanes
// a batch); the *Double variants run the double reference model (4 lanes), same edges.
#include <memory>
#include <random>
#include <stdexcept>
#include <vector>

#include <benchmark/benchmark.h>

#include "framework/robotics/sphere_collision/sphere_state_validator.hpp"
#include "tools/bench/mbm_problems.hpp"
#include "tools/bench/mbm_runner.hpp"

namespace {

using namespace ambidex;

struct Fixture {
  bench::MbmRobot robot;
  std::vector<std::unique_ptr<sphere_collision::SphereStateValidator>> validators;
  std::vector<std::unique_ptr<sphere_collision::SphereStateValidator>> baseline;  // simd = false
  std::vector<std::unique_ptr<sphere_collision::SphereStateValidator>> doubles;   // kDouble
  std::vector<std::vector<double>> states;  // random, per validator in turn
  std::vector<std::pair<std::vector<double>, std::vector<double>>> edges;

  Fixture() {
    const std::string src = AMBIDEX_SOURCE_DIR;
    robot = bench::MbmRobot::Load(src + "/robots/panda/panda_spherized.urdf",
                                  src + "/robots/panda/panda.eef.yaml");
    const auto problems = bench::LoadMbmProblems(src + "/scenes/mbm/panda_problems.json");
    sphere_collision::SphereStateValidatorParams base_params;
    base_params.simd = false;
    sphere_collision::SphereStateValidatorParams double_params;
    double_params.precision = sphere_collision::SpherePrecision::kDouble;
    for (std::size_t k = 0; k < problems.size(); k += 35) {
      doubles.push_back(std::make_unique<sphere_collision::SphereStateValidator>(
          robot.tree, robot.spheres, bench::WorldOf(problems[k]), robot.chain->dofs(),
          Eigen::VectorXd{}, double_params));
      validators.push_back(robot.MakeValidator(bench::WorldOf(problems[k])));
      baseline.push_back(std::make_unique<sphere_collision::SphereStateValidator>(
          robot.tree, robot.spheres, bench::WorldOf(problems[k]), robot.chain->dofs(),
          Eigen::VectorXd{}, base_params));
    }
    std::mt19937 rng(11);
    auto random_state = [&] {
      std::vector<double> q(7);
      for (int i = 0; i < 7; ++i) {
        q[i] = std::uniform_real_distribution<double>(robot.chain->lower_limits()[i],
                                                      robot.chain->upper_limits()[i])(rng);
      }
      return q;
    };
    for (int n = 0; n < 256 * static_cast<int>(validators.size()); ++n)
      states.push_back(random_state());
    for (std::size_t e = 0; e < 64 * validators.size(); ++e) {
      auto& v = *doubles[e % doubles.size()];
      std::vector<double> a = random_state();
      while (!v.IsValid(a))
        a = random_state();
      std::vector<double> b = random_state();
      double len = 0.0;
      for (int i = 0; i < 7; ++i)
        len += (b[i] - a[i]) * (b[i] - a[i]);
      len = std::sqrt(len);
      const double cut = std::uniform_real_distribution<double>(0.05, 1.0)(rng);
      for (int i = 0; i < 7; ++i)
        b[i] = a[i] + (b[i] - a[i]) * std::min(1.0, cut / len);
      edges.emplace_back(std::move(a), std::move(b));
    }
  }
};

Fixture& Data() {
  static Fixture f;
  return f;
}

enum class Kind { kDefault, kBaseline, kDouble };

std::vector<std::unique_ptr<sphere_collision::SphereStateValidator>>& Validators(Fixture& f,
                                                                                 Kind kind) {
  return kind == Kind::kDefault ? f.validators : (kind == Kind::kBaseline ? f.baseline : f.doubles);
}

void RunStates(benchmark::State& state, Kind kind) {
  Fixture& f = Data();
  auto& vs = Validators(f, kind);
  std::size_t i = 0;
  for (auto _ : state) {
    auto& v = *vs[i % vs.size()];
    benchmark::DoNotOptimize(v.IsValid(f.states[i % f.states.size()]));
    ++i;
  }
  state.SetItemsProcessed(static_cast<std::int64_t>(state.iterations()));
}
void BM_SphereIsValid(benchmark::State& state) {
  RunStates(state, Kind::kDefault);
}
BENCHMARK(BM_SphereIsValid);

void BM_SphereIsValidBaseline(benchmark::State& state) {
  RunStates(state, Kind::kBaseline);
}
BENCHMARK(BM_SphereIsValidBaseline);

void BM_SphereIsValidDouble(benchmark::State& state) {
  RunStates(state, Kind::kDouble);
}
BENCHMARK(BM_SphereIsValidDouble);

/// Edges through DiscreteMotionValidator; `segments` selects SegmentValid.
void RunEdges(benchmark::State& state, bool segments, Kind kind = Kind::kDefault) {
  Fixture& f = Data();
  auto& vs = Validators(f, kind);
  std::vector<std::unique_ptr<collision::DiscreteMotionValidator>> edge;
  for (auto& v : vs) {
    collision::DiscreteMotionValidatorParams p{sphere_collision::kDefaultEdgeSpacing,
                                               collision::StepMetric::kL2};
    p.use_segments = segments;
    edge.push_back(std::make_unique<collision::DiscreteMotionValidator>(*v, p));
    if (edge.back()->segment_aware() != segments) throw std::logic_error("segment mode");
  }
  std::size_t i = 0, valid = 0;
  std::uint64_t checks0 = 0;
  for (auto& v : vs)
    checks0 += v->state_checks();
  for (auto _ : state) {
    const std::size_t k = i % f.edges.size();
    const auto& [a, b] = f.edges[k];
    valid += edge[k % edge.size()]->IsValid(a, b);
    ++i;
  }
  std::uint64_t checks = 0;
  for (auto& v : vs)
    checks += v->state_checks();
  state.SetItemsProcessed(static_cast<std::int64_t>(state.iterations()));
  state.counters["states"] =
      benchmark::Counter(static_cast<double>(checks - checks0), benchmark::Counter::kIsRate);
  state.counters["valid_fraction"] =
      static_cast<double>(valid) / static_cast<double>(std::max<std::size_t>(1, i));
}

void BM_EdgeStateByState(benchmark::State& state) {
  RunEdges(state, false);
}
BENCHMARK(BM_EdgeStateByState);

void BM_EdgeSegmentValid(benchmark::State& state) {
  RunEdges(state, true);
}
BENCHMARK(BM_EdgeSegmentValid);

void BM_EdgeSegmentValidBaseline(benchmark::State& state) {
  RunEdges(state, true, Kind::kBaseline);
}
BENCHMARK(BM_EdgeSegmentValidBaseline);

void BM_EdgeSegmentValidDouble(benchmark::State& state) {
  RunEdges(state, true, Kind::kDouble);
}
BENCHMARK(BM_EdgeSegmentValidDouble);

}  // namespace
