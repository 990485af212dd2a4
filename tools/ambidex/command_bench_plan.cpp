/// `ambidex bench plan SCENE [--runs N] [--peer ompl] [--hip] [--threads N] [--timeout-ms T]
/// [--seed S] [--json] [--no-progress]` (JSON: docs/json-outputs.md): N seeded queries (seeds
/// S..S+N-1) of the scene's grasping problem with no selection (all hands, all grasps), set up
/// exactly as `ambidex plan` does (planning::GraspPlanningProblem). Prints the paper's Table I (IK
/// solutions, planning, smoothing and total time: median, mean, p95, max), the success rate and the
/// raw and smoothed path lengths; a progress bar on stderr. Timings and lengths are over the
/// successful runs; total = planning + smoothing (the per-query setup is not timed). Exit 1 when no
/// run succeeded.
///
/// `--peer ompl` runs, for every seed right after our query, OMPL's RRTConnect on the same
/// problem (bench::RunOmplPlanPeer: same tasks and checkers, the same IK goal set from our
/// IkSolver as ompl::base::GoalStates, same edge resolution) and prints both side by side with
/// the ratios OMPL / Ambidex of the medians and p95s; the JSON gains `peer` (the same fields plus
/// `ik_ms` and `total_without_ik_ms`) and the `speedup_*` ratios.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <memory>
#include <random>
#include <string>
#include <vector>

#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include "components/motion_planning/grasp_planning_problem.hpp"
#include "components/motion_planning/ik_solver.hpp"
#include "framework/common/error.hpp"
#include "tools/ambidex/command.hpp"
#include "tools/ambidex/number_option.hpp"
#include "tools/ambidex/platform_option.hpp"
#include "tools/bench/progress.hpp"
#include "tools/bench/statistics.hpp"
#ifdef AMBIDEX_HAVE_OMPL
#include "tools/bench/plan_peer.hpp"
#endif

namespace ambidex::tools {
namespace {

struct BenchPlanOptions {
  std::string scene;
  int runs = 100;
  bool hip = false;
  PlatformOption platform;
  int threads = 0;
  double timeout_ms = 5000;
  double partial = planning::GraspQuery{}.partial_shortcuts;
  int shortcut_idle = planning::GraspQuery{}.shortcut_idle;
  std::uint64_t seed = 1;
  std::string peer;
  bool json = false;
  bool no_progress = false;
  int goal_bound = 0;  ///< IK samples per grasp for the nearest-goal bound; 0: off
  bool goal_choice = planning::GraspQuery{}.goal_choice;
  double approach = planning::GraspProblemParams{}.approach_distance;
  int ik_growth = planning::GraspQuery{}.ik_attempts_growth;
  bool no_clearance = false;
  bool try_every_grasp = false;
};

/// The figures of the successful runs of a series.
struct Series {
  std::vector<double> ik_solutions, planning_ms, smoothing_ms, total_ms, raw_length, length;
  std::vector<double> length_ratio;  ///< smoothed / raw length per run (text output only)
  /// straight start-to-goal distance / raw length per run: the smallest smoothed / raw ratio
  /// a smoother that keeps the planned goal configuration can reach (text output only)
  std::vector<double> straight_ratio;
  /// nearest sampled IK solution (any selected hand, any grasp) distance / raw length per run:
  /// a lower bound (up to sampling) of smoothed / raw for ANY planner or goal choice
  std::vector<double> nearest_ratio;
  std::vector<double> ik_ms;             ///< the peer's IK goal-set time (empty for Ambidex)
  std::vector<double> total_with_ik_ms;  ///< the peer: ik + planning + smoothing
  int successes = 0;

  /// Records one successful run; total = planning + smoothing.
  void Add(double ik_count, double planning, double smoothing, double raw, double smoothed,
           double straight) {  // straight < 0: unknown
    ++successes;
    ik_solutions.push_back(ik_count);
    planning_ms.push_back(planning);
    smoothing_ms.push_back(smoothing);
    total_ms.push_back(planning + smoothing);
    raw_length.push_back(raw);
    length.push_back(smoothed);
    if (raw > 0.0) length_ratio.push_back(smoothed / raw);
    if (raw > 0.0 && straight >= 0.0) straight_ratio.push_back(straight / raw);
  }
};

/// The summaries of a series.
struct Figures {
  Figures(const Series& s, int runs)
      : success_rate(static_cast<double>(s.successes) / runs),
        ik(bench::Summarize(s.ik_solutions)),
        planning_ms(bench::Summarize(s.planning_ms)),
        smoothing_ms(bench::Summarize(s.smoothing_ms)),
        total_ms(bench::Summarize(s.total_ms)),
        raw_length(bench::Summarize(s.raw_length)),
        length(bench::Summarize(s.length)),
        length_ratio(bench::Summarize(s.length_ratio)),
        straight_ratio(bench::Summarize(s.straight_ratio)),
        nearest_ratio(bench::Summarize(s.nearest_ratio)),
        ik_ms(bench::Summarize(s.ik_ms)),
        total_with_ik_ms(bench::Summarize(s.total_with_ik_ms)) {}

  /// The fields of docs/json-outputs.md (without scene and runs).
  nlohmann::json Json() const {
    return {{"success_rate", success_rate},
            {"ik_solutions_mean", ik.mean},
            {"planning_ms", bench::ToJson(planning_ms)},
            {"smoothing_ms", bench::ToJson(smoothing_ms)},
            {"total_ms", bench::ToJson(total_ms)},
            {"raw_path_length", bench::ToJson(raw_length)},
            {"path_length", bench::ToJson(length)}};
  }

  double success_rate;
  bench::Summary ik, planning_ms, smoothing_ms, total_ms, raw_length, length, length_ratio,
      straight_ratio, nearest_ratio;
  bench::Summary ik_ms, total_with_ik_ms;
};

/// The joint-space L2 distance from the first to the last waypoint (0 for an empty path).
double StraightLength(const planning::Path& path) {
  if (path.empty()) return 0.0;
  double sum = 0.0;
  for (std::size_t i = 0; i < path.dimension(); ++i) {
    const double d = path.back()[i] - path.front()[i];
    sum += d * d;
  }
  return std::sqrt(sum);
}

/// The C-space distance from each selected hand's start to its nearest valid IK solution of any
/// of its grasps, sampled: one descent from the start and `samples` from random configurations
/// per grasp (seeded by `seed`). Every path of any planner to any grasp is at least this long.
/// Not timed, not part of the planner: it says what bounds smoothed / raw.
double NearestGoalDistance(const planning::GraspPlanningProblem& problem, int samples,
                           std::uint64_t seed) {
  double nearest = std::numeric_limits<double>::infinity();
  std::mt19937_64 rng(seed);
  for (const std::string& eef : problem.selected()) {
    planning::EefSetup setup = problem.MakeSetup(eef);
    const planning::EefTask& t = setup.task;
    planning::IkParams ik_params;
    ik_params.max_attempts = 1;
    planning::IkSolver ik(*t.chain, ik_params, t.state_checker.get());
    std::vector<double> seed_q(t.start.size()), out(t.start.size());
    for (const Eigen::Isometry3d& goal : t.goals) {
      for (int k = 0; k <= samples; ++k) {
        if (k == 0) {
          seed_q = t.start;
        } else {
          for (std::size_t j = 0; j < seed_q.size(); ++j) {
            std::uniform_real_distribution<double> u(t.chain->lower_limits()[j],
                                                     t.chain->upper_limits()[j]);
            seed_q[j] = u(rng);
          }
        }
        if (ik.SolveInto(goal, seed_q, out).status == planning::PlannerStatus::kExactSolution)
          nearest = std::min(nearest, setup.space.Distance(t.start, out));
      }
    }
  }
  return nearest;
}

double Ratio(double a, double b) {
  return b > 0.0 ? a / b : 0.0;
}

void PrintRow(const char* what, const bench::Summary& s, const char* unit) {
  std::printf("%-18s %10.3f %10.3f %10.3f %10.3f%s%s\n", what, s.median, s.mean, s.p95, s.max,
              *unit != '\0' ? "  " : "", unit);
}

void PrintTable(const Figures& f) {
  std::printf("%-18s %10s %10s %10s %10s\n", "", "median", "mean", "p95", "max");
  PrintRow("IK solutions", f.ik, "");
  PrintRow("planning", f.planning_ms, "ms");
  PrintRow("smoothing", f.smoothing_ms, "ms");
  PrintRow("total", f.total_ms, "ms");
  PrintRow("raw path length", f.raw_length, "rad");
  PrintRow("path length", f.length, "rad");
  PrintRow("smoothed / raw", f.length_ratio, "");
  if (f.straight_ratio.count > 0) PrintRow("straight / raw", f.straight_ratio, "");
  if (f.nearest_ratio.count > 0) PrintRow("nearest goal / raw", f.nearest_ratio, "");
}

/// Ambidex and the peer side by side: medians, p95s and the ratios peer / Ambidex.
void PrintSideBySide(const Figures& a, const Figures& p) {
  std::printf("%-22s %10s %10s %10s %10s %8s %8s\n", "", "ambidex", "", "ompl", "", "ratio", "");
  std::printf("%-22s %10s %10s %10s %10s %8s %8s\n", "", "median", "p95", "median", "p95", "median",
              "p95");
  const auto row = [](const char* what, const bench::Summary& x, const bench::Summary& y) {
    std::printf("%-22s %10.3f %10.3f %10.3f %10.3f %7.2fx %7.2fx\n", what, x.median, x.p95,
                y.median, y.p95, Ratio(y.median, x.median), Ratio(y.p95, x.p95));
  };
  row("planning ms", a.planning_ms, p.planning_ms);
  row("smoothing ms", a.smoothing_ms, p.smoothing_ms);
  row("total ms (no peer IK)", a.total_ms, p.total_ms);
  std::printf("%-22s %10s %10s %10.3f %10.3f\n", "peer IK goal set ms", "-", "-", p.ik_ms.median,
              p.ik_ms.p95);
  row("total ms (peer + IK)", a.total_ms, p.total_with_ik_ms);
  row("path length rad", a.length, p.length);
  std::printf(
      "success: ambidex %.1f %%, ompl %.1f %%; IK solutions mean: ambidex %.2f (lazy), "
      "ompl %.2f (goal set)\n",
      100.0 * a.success_rate, 100.0 * p.success_rate, a.ik.mean, p.ik.mean);
}

int RunBenchPlan(const BenchPlanOptions& o) {
  if (!o.peer.empty() && o.peer != "ompl")
    throw InputError(fmt::format("--peer: unknown peer '{}' (known: ompl)", o.peer));
#ifndef AMBIDEX_HAVE_OMPL
  if (!o.peer.empty())
    throw InputError(
        "--peer ompl: this build has no OMPL peer (OMPL or Boost was not found at configure time)");
#endif
  const bool with_peer = !o.peer.empty();
  if (o.goal_choice && o.approach > 0.0)
    throw InputError(
        "--goal-choice moves the path's end, which would cut off the approach line: "
        "give --approach 0 with it");
  planning::GraspQuery query;
  query.timeout_ms = o.timeout_ms;
  query.threads = o.threads;
  query.partial_shortcuts = o.partial;
  query.shortcut_idle = o.shortcut_idle;
  query.goal_choice = o.goal_choice;
  query.ik_attempts_growth = o.ik_growth;
  query.Validate();
  planning::GraspProblemParams params;
  params.hip = o.hip;
  params.clearance_edges = !o.no_clearance;
  params.refuse_unreachable = !o.try_every_grasp;
  params.approach_distance = o.approach;
  params.platform = o.platform.Use(o.scene, params);
  const planning::GraspPlanningProblem problem(o.scene, params);

  Series s, peer;
  {
    bench::ProgressBar bar(static_cast<std::size_t>(o.runs), stderr, !o.no_progress);
    for (int k = 0; k < o.runs; ++k) {
      query.seed = o.seed + static_cast<std::uint64_t>(k);
      const planning::MultiEefResult r = problem.Solve(query).plan;
      if (r.status == planning::PlannerStatus::kExactSolution) {
        s.Add(r.ik_solutions, r.planning_ms, r.smoothing_ms, r.raw_path_length, r.path_length,
              StraightLength(r.path));
        if (o.goal_bound > 0 && r.raw_path_length > 0.0) {
          const double d = NearestGoalDistance(problem, o.goal_bound, query.seed);
          if (std::isfinite(d)) s.nearest_ratio.push_back(d / r.raw_path_length);
        }
      }
#ifdef AMBIDEX_HAVE_OMPL
      if (with_peer) {
        const bench::PlanPeerResult p = bench::RunOmplPlanPeer(problem, query);
        if (p.status == planning::PlannerStatus::kExactSolution) {
          peer.Add(p.ik_solutions, p.planning_ms, p.smoothing_ms, p.raw_path_length, p.path_length,
                   -1.0);
          peer.ik_ms.push_back(p.ik_ms);
          peer.total_with_ik_ms.push_back(p.ik_ms + p.planning_ms + p.smoothing_ms);
        }
      }
#endif
      bar.Update(static_cast<std::size_t>(k + 1), fmt::format("seed {}", query.seed));
    }
  }
  const Figures f(s, o.runs);
  const Figures pf(peer, o.runs);
  if (o.json) {
    nlohmann::json out = {
        {"scene", o.scene}, {"runs", o.runs}, {"chain", planning::ChainName(params)}};
    out.update(f.Json());
    if (with_peer) {
      nlohmann::json pj = {{"name", "ompl-rrtconnect"}};
      pj.update(pf.Json());
      // total_ms is IK + planning + smoothing (comparable with ours, whose planning includes
      // its IK); total_without_ik_ms leaves the goal set out (OMPL's favour).
      pj["total_ms"] = bench::ToJson(pf.total_with_ik_ms);
      pj["total_without_ik_ms"] = bench::ToJson(pf.total_ms);
      pj["ik_ms"] = bench::ToJson(pf.ik_ms);
      out["peer"] = pj;
      out["speedup_total_median"] = Ratio(pf.total_with_ik_ms.median, f.total_ms.median);
      out["speedup_total_p95"] = Ratio(pf.total_with_ik_ms.p95, f.total_ms.p95);
      out["speedup_without_ik_median"] = Ratio(pf.total_ms.median, f.total_ms.median);
      out["speedup_without_ik_p95"] = Ratio(pf.total_ms.p95, f.total_ms.p95);
      out["speedup_planning_median"] = Ratio(pf.planning_ms.median, f.planning_ms.median);
      out["speedup_planning_p95"] = Ratio(pf.planning_ms.p95, f.planning_ms.p95);
    }
    std::printf("%s\n", out.dump().c_str());
  } else {
    std::printf("%s: %d runs (seeds %llu..%llu), %s, success %.1f %% (%d/%d)\n", o.scene.c_str(),
                o.runs, static_cast<unsigned long long>(o.seed),
                static_cast<unsigned long long>(o.seed + static_cast<std::uint64_t>(o.runs - 1)),
                planning::ChainName(params).c_str(), 100.0 * f.success_rate, s.successes, o.runs);
    if (s.successes > 0) PrintTable(f);
    if (with_peer) {
      std::printf(
          "\nompl-rrtconnect (same tasks, checker, edge resolution; IK goal set from our "
          "IkSolver): success %.1f %% (%d/%d)\n",
          100.0 * pf.success_rate, peer.successes, o.runs);
      if (peer.successes > 0) {
        PrintTable(pf);
        std::printf("\n");
        PrintSideBySide(f, pf);
      }
    }
  }
  return s.successes > 0 && (!with_peer || peer.successes > 0) ? kExitOk : kExitFailed;
}

void Setup(CLI::App& root, int& exit_code) {
  CLI::App* bench = root.get_subcommand("bench");
  auto o = std::make_shared<BenchPlanOptions>();
  CLI::App* plan = bench->add_subcommand(
      "plan", "Planner statistics on a scene, Table I style (N seeded no-selection queries)");
  plan->add_option("scene", o->scene, "scene file (YAML)")->required();
  AddNumber(*plan, "--runs", o->runs, "number of queries (default 100)", InRange(1, 1'000'000));
  plan->add_option("--peer", o->peer, "also run a peer planner on the same queries: ompl");
  plan->add_flag("--hip", o->hip, "plan with the hip joints too");
  o->platform.AddTo(*plan);
  AddNumber(*plan, "--threads", o->threads, "TBB threads (0: default)", kThreads);
  AddNumber(*plan, "--timeout-ms", o->timeout_ms, "timeout per query in ms (default 5000)",
            kMilliseconds);
  AddNumber(*plan, "--seed", o->seed, "seed of the first query (default 1)", kSeeds);
  AddNumber(*plan, "--shortcut-idle", o->shortcut_idle,
            fmt::format("stop smoothing after this many cycles without a gain (default {}; "
                        "0: never)",
                        planning::GraspQuery{}.shortcut_idle),
            kCycles);
  AddNumber(*plan, "--partial", o->partial,
            "chance per smoothing cycle of a partial (joint-subset) shortcut (default 0)",
            InRange(0.0, 1.0));
  AddNumber(*plan, "--goal-bound", o->goal_bound,
            "also sample N IK solutions per grasp (untimed) and print nearest goal / raw, "
            "the bound of smoothed / raw for any goal choice (default 0: off)",
            InRange(0, 10'000));
  plan->add_flag("--goal-choice", o->goal_choice,
                 "after smoothing, end the path at a nearer IK solution of any grasp of the "
                 "winning hand when that is shorter (MultiEefParams::goal_choice)");
  AddNumber(*plan, "--approach", o->approach,
            "paths end with a straight approach along the grasp's axis from a pre-grasp this "
            "far back [m] (default 0.05; 0: none)",
            InRange(0.0, 0.3));
  plan->add_flag("--no-clearance", o->no_clearance,
                 "check every state of an edge (no clearance-based skipping; same answers)");
  AddNumber(*plan, "--ik-growth", o->ik_growth,
            "IK attempt rounds: each multiplies a grasp's attempts by N (default 4; 0: the "
            "rest of the budget in the second round)",
            InRange(0, 1000));
  plan->add_flag("--try-every-grasp", o->try_every_grasp,
                 "give IK every grasp, also those beyond reach or with the hand in another body "
                 "(GraspProblemParams::refuse_unreachable off)");
  plan->add_flag("--json", o->json, "print one JSON object");
  plan->add_flag("--no-progress", o->no_progress, "no progress bar on stderr");
  plan->callback([o, &exit_code] { exit_code = RunBenchPlan(*o); });
}

}  // namespace

AMBIDEX_COMMAND(bench_plan, Setup);

}  // namespace ambidex::tools
