/// `ambidex bench plan SCENE [--runs N] [--hip] [--threads N] [--timeout-ms T] [--seed S]
/// [--json] [--no-progress]` (DESIGN.md "ambidex bench plan"): N seeded queries (seeds S..S+N-1)
/// of the scene's grasping problem with no selection (all hands, all grasps), set up exactly as
/// `ambidex plan` does (planning::GraspPlanningProblem). Prints the paper's Table I (IK solutions,
/// planning, smoothing and total time: median, mean, p95, max), the success rate and the raw and
/// smoothed path lengths; a progress bar on stderr. Timings and lengths are over the successful
/// runs; total = planning + smoothing (the per-query setup is not timed). Exit 1 when no run
/// succeeded. (No `--peer` option: the OMPL comparison exists for `bench mbm` only, so far.)
#include <cstdio>
#include <memory>
#include <string>
#include <vector>

#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include "components/motion_planning/grasp_planning_problem.hpp"
#include "framework/common/error.hpp"
#include "tools/ambidex/command.hpp"
#include "tools/bench/progress.hpp"
#include "tools/bench/statistics.hpp"

namespace ambidex::tools {
namespace {

struct BenchPlanOptions {
  std::string scene;
  int runs = 100;
  bool hip = false;
  int threads = 0;
  double timeout_ms = 5000;
  std::uint64_t seed = 1;
  bool json = false;
  bool no_progress = false;
};

/// The figures of the successful runs of a series.
struct Series {
  std::vector<double> ik_solutions, planning_ms, smoothing_ms, total_ms, raw_length, length;
  std::vector<double> length_ratio;  ///< smoothed / raw length per run (text output only)
};

void PrintRow(const char* what, const bench::Summary& s, const char* unit) {
  std::printf("%-18s %10.3f %10.3f %10.3f %10.3f%s%s\n", what, s.median, s.mean, s.p95, s.max,
              *unit != '\0' ? "  " : "", unit);
}

int RunBenchPlan(const BenchPlanOptions& o) {
  if (o.runs < 1) throw InputError(fmt::format("--runs must be >= 1, got {}", o.runs));
  planning::GraspQuery query;
  query.timeout_ms = o.timeout_ms;
  query.threads = o.threads;
  query.Validate();
  planning::GraspProblemParams params;
  params.hip = o.hip;
  const planning::GraspPlanningProblem problem(o.scene, params);

  Series s;
  int successes = 0;
  {
    bench::ProgressBar bar(static_cast<std::size_t>(o.runs), stderr, !o.no_progress);
    for (int k = 0; k < o.runs; ++k) {
      query.seed = o.seed + static_cast<std::uint64_t>(k);
      const planning::MultiEefResult r = problem.Solve(query).plan;
      if (r.status == planning::PlannerStatus::kExactSolution) {
        ++successes;
        s.ik_solutions.push_back(r.ik_solutions);
        s.planning_ms.push_back(r.planning_ms);
        s.smoothing_ms.push_back(r.smoothing_ms);
        s.total_ms.push_back(r.planning_ms + r.smoothing_ms);
        s.raw_length.push_back(r.raw_path_length);
        s.length.push_back(r.path_length);
        if (r.raw_path_length > 0.0) s.length_ratio.push_back(r.path_length / r.raw_path_length);
      }
      bar.Update(static_cast<std::size_t>(k + 1), fmt::format("seed {}", query.seed));
    }
  }
  const double success_rate = static_cast<double>(successes) / o.runs;
  const bench::Summary ik = bench::Summarize(s.ik_solutions);
  const bench::Summary planning_ms = bench::Summarize(s.planning_ms);
  const bench::Summary smoothing_ms = bench::Summarize(s.smoothing_ms);
  const bench::Summary total_ms = bench::Summarize(s.total_ms);
  const bench::Summary raw_length = bench::Summarize(s.raw_length);
  const bench::Summary length = bench::Summarize(s.length);
  if (o.json) {
    const nlohmann::json out = {{"scene", o.scene},
                                {"runs", o.runs},
                                {"success_rate", success_rate},
                                {"ik_solutions_mean", ik.mean},
                                {"planning_ms", bench::ToJson(planning_ms)},
                                {"smoothing_ms", bench::ToJson(smoothing_ms)},
                                {"total_ms", bench::ToJson(total_ms)},
                                {"raw_path_length", bench::ToJson(raw_length)},
                                {"path_length", bench::ToJson(length)}};
    std::printf("%s\n", out.dump().c_str());
  } else {
    std::printf("%s: %d runs (seeds %llu..%llu), %s, success %.1f %% (%d/%d)\n", o.scene.c_str(),
                o.runs, static_cast<unsigned long long>(o.seed),
                static_cast<unsigned long long>(o.seed + static_cast<std::uint64_t>(o.runs - 1)),
                o.hip ? "hip + arm" : "arms only", 100.0 * success_rate, successes, o.runs);
    if (successes > 0) {
      std::printf("%-18s %10s %10s %10s %10s\n", "", "median", "mean", "p95", "max");
      PrintRow("IK solutions", ik, "");
      PrintRow("planning", planning_ms, "ms");
      PrintRow("smoothing", smoothing_ms, "ms");
      PrintRow("total", total_ms, "ms");
      PrintRow("raw path length", raw_length, "rad");
      PrintRow("path length", length, "rad");
      PrintRow("smoothed / raw", bench::Summarize(s.length_ratio), "");
    }
  }
  return successes > 0 ? kExitOk : kExitFailed;
}

void Setup(CLI::App& root, int& exit_code) {
  CLI::App* bench = root.get_subcommand("bench");
  auto o = std::make_shared<BenchPlanOptions>();
  CLI::App* plan = bench->add_subcommand(
      "plan", "Planner statistics on a scene, Table I style (N seeded no-selection queries)");
  plan->add_option("scene", o->scene, "scene file (YAML)")->required();
  plan->add_option("--runs", o->runs, "number of queries (default 100)");
  plan->add_flag("--hip", o->hip, "plan with the hip joints too");
  plan->add_option("--threads", o->threads, "TBB threads (0: default)");
  plan->add_option("--timeout-ms", o->timeout_ms, "timeout per query in ms (default 5000)");
  plan->add_option("--seed", o->seed, "seed of the first query (default 1)");
  plan->add_flag("--json", o->json, "print one JSON object");
  plan->add_flag("--no-progress", o->no_progress, "no progress bar on stderr");
  plan->callback([o, &exit_code] { exit_code = RunBenchPlan(*o); });
}

}  // namespace

AMBIDEX_COMMAND(bench_plan, Setup);

}  // namespace ambidex::tools
