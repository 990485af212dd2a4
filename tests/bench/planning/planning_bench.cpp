// Benchmarks of the planning core on synthetic problems: RRT-Connect (+ shortcut smoothing) in
// 7-D, the k-d tree against brute force, and the latency of a cancel from another thread.
// Each benchmark iteration is one seeded query; medians and p95 are reported as counters.
#include <benchmark/benchmark.h>

#include <atomic>
#include <chrono>
#include <limits>
#include <thread>
#include <vector>

#include "components/motion_planning/kd_tree.hpp"
#include "components/motion_planning/rrt_connect.hpp"
#include "components/motion_planning/shortcut_smoother.hpp"
#include "components/motion_planning/synthetic_problems.hpp"
#include "tests/bench/planning/bench_stats.hpp"

namespace ambidex::planning {
namespace {

using Clock = std::chrono::steady_clock;
constexpr double kResolution = 0.005;

double Ms(Clock::duration d) {
  return std::chrono::duration<double, std::milli>(d).count();
}

SyntheticProblem Make7D(int which) {
  return which == 0 ? MakeRandomBoxes(7, 60, 0.15, 4) : MakeNarrowPassage(7, 0.08);
}

// Arg 0: 0 = random boxes, 1 = narrow passage. Arg 1: smoothing cycles (0 = none).
void BM_RRTConnect7D(benchmark::State& state) {
  SyntheticProblem p = Make7D(static_cast<int>(state.range(0)));
  const int cycles = static_cast<int>(state.range(1));
  p.world.SetMargin(kResolution / 2);
  DiscreteMotionChecker motion(p.world, kResolution);
  RRTConnectParams params;
  params.range = 0.2;
  RRTConnect planner(p.world.space(), p.world, motion, params);
  ShortcutParams sp;
  sp.cycles = cycles;
  ShortcutSmoother smoother(p.world.space(), motion, sp);
  std::vector<double> plan_ms, smooth_ms, total_ms, raw_len, len;
  std::uint64_t seed = 0;
  int failures = 0;
  for (auto _ : state) {
    planner.Seed(++seed);
    smoother.Seed(seed);
    const auto t0 = Clock::now();
    PlanResult r =
        planner.Solve(p.start, p.goal, TerminationCondition::After(std::chrono::seconds(5)));
    const auto t1 = Clock::now();
    if (r.status != PlannerStatus::kExactSolution) {
      ++failures;
      continue;
    }
    SmoothResult s;
    if (cycles > 0) s = smoother.Smooth(r.path);
    const auto t2 = Clock::now();
    benchmark::DoNotOptimize(r.path.data().data());
    plan_ms.push_back(Ms(t1 - t0));
    smooth_ms.push_back(Ms(t2 - t1));
    total_ms.push_back(Ms(t2 - t0));
    raw_len.push_back(cycles > 0 ? s.raw_length : PathLength(p.world.space(), r.path));
    len.push_back(cycles > 0 ? s.length : raw_len.back());
  }
  bench::ReportQuantiles(state, "plan_ms", plan_ms);
  if (cycles > 0) {
    bench::ReportQuantiles(state, "smooth_ms", smooth_ms);
    bench::ReportQuantiles(state, "raw_len", raw_len);
    bench::ReportQuantiles(state, "len", len);
  }
  bench::ReportQuantiles(state, "total_ms", total_ms);
  state.counters["failures"] = failures;
}
BENCHMARK(BM_RRTConnect7D)
    ->ArgsProduct({{0, 1}, {0, 300}})
    ->ArgNames({"narrow", "cycles"})
    ->Iterations(200)
    ->Unit(benchmark::kMillisecond);

std::vector<double> RandomPoints(std::size_t n, std::size_t dim, std::uint64_t seed) {
  Rng rng(seed);
  std::vector<double> pts(n * dim);
  for (double& v : pts)
    v = rng.Uniform(-1.0, 1.0);
  return pts;
}

// Arg 0: number of stored 7-D points.
void BM_KdTreeNearest7D(benchmark::State& state) {
  const auto n = static_cast<std::size_t>(state.range(0));
  constexpr std::size_t kDim = 7;
  const std::vector<double> pts = RandomPoints(n, kDim, 1);
  KdTree tree(kDim, n);
  for (std::size_t i = 0; i < n; ++i)
    tree.Insert({pts.data() + i * kDim, kDim});
  const std::vector<double> queries = RandomPoints(1024, kDim, 2);
  std::size_t q = 0;
  for (auto _ : state) {
    benchmark::DoNotOptimize(tree.Nearest({queries.data() + (q++ % 1024) * kDim, kDim}));
  }
  state.counters["depth"] = tree.Depth();
}
BENCHMARK(BM_KdTreeNearest7D)->Arg(1000)->Arg(10000)->Arg(100000);

void BM_BruteForceNearest7D(benchmark::State& state) {
  const auto n = static_cast<std::size_t>(state.range(0));
  constexpr std::size_t kDim = 7;
  const std::vector<double> pts = RandomPoints(n, kDim, 1);
  const std::vector<double> queries = RandomPoints(1024, kDim, 2);
  std::size_t q = 0;
  for (auto _ : state) {
    const double* query = queries.data() + (q++ % 1024) * kDim;
    double best = std::numeric_limits<double>::infinity();
    std::size_t best_i = 0;
    for (std::size_t i = 0; i < n; ++i) {
      double d2 = 0.0;
      for (std::size_t k = 0; k < kDim; ++k) {
        const double d = pts[i * kDim + k] - query[k];
        d2 += d * d;
      }
      if (d2 < best) {
        best = d2;
        best_i = i;
      }
    }
    benchmark::DoNotOptimize(best_i);
  }
}
BENCHMARK(BM_BruteForceNearest7D)->Arg(1000)->Arg(10000)->Arg(100000);

// Incremental insertion cost (the planner inserts one node per extension).
void BM_KdTreeInsert7D(benchmark::State& state) {
  constexpr std::size_t kDim = 7;
  constexpr std::size_t kN = 10000;
  const std::vector<double> pts = RandomPoints(kN, kDim, 3);
  KdTree tree(kDim, kN);
  std::size_t i = 0;
  for (auto _ : state) {
    if (i == kN) {
      state.PauseTiming();
      tree.Clear();
      i = 0;
      state.ResumeTiming();
    }
    benchmark::DoNotOptimize(tree.Insert({pts.data() + i++ * kDim, kDim}));
  }
}
BENCHMARK(BM_KdTreeInsert7D);

// Time from CancelToken::Cancel() on this thread to Solve() returning on a planner thread that
// works on an unsolvable 7-D problem.
void BM_CancelLatency(benchmark::State& state) {
  SyntheticProblem p = MakeEnclosedGoal(7);
  p.world.SetMargin(kResolution / 2);
  DiscreteMotionChecker motion(p.world, kResolution);
  RRTConnectParams params;
  params.max_nodes = 1 << 18;
  RRTConnect planner(p.world.space(), p.world, motion, params);
  std::vector<double> latency_ms;
  for (auto _ : state) {
    CancelToken token;
    std::atomic<bool> started{false};
    std::atomic<Clock::rep> returned{0};
    PlannerStatus status = PlannerStatus::kExactSolution;
    std::thread worker([&] {
      started = true;
      status = planner.Solve(p.start, p.goal, TerminationCondition::Cancelled(token)).status;
      returned = Clock::now().time_since_epoch().count();
    });
    while (!started) {
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
    const auto cancelled = Clock::now();
    token.Cancel();
    worker.join();
    if (status != PlannerStatus::kCancelled) state.SkipWithError("planner did not report cancel");
    latency_ms.push_back(Ms(Clock::duration(returned.load()) - cancelled.time_since_epoch()));
  }
  bench::ReportQuantiles(state, "latency_ms", latency_ms);
}
BENCHMARK(BM_CancelLatency)->Iterations(50)->Unit(benchmark::kMillisecond);

}  // namespace
}  // namespace ambidex::planning
