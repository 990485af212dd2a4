/// IK on ARMAR-III's right arm (7 joints) and hip + right arm (10 joints): Ambidex's IkSolver
/// (damped least squares, random restarts) against orocos-kdl's ChainIkSolverPos_NR_JL
/// (Newton-Raphson with joint limits, ChainIkSolverVel_pinv) on the SAME 10,000 random reachable
/// poses (the tip pose of uniformly random configurations within the limits, seeded), both from
/// the zero configuration. The KDL chain is tests/bench/peers/kdl_chain.hpp's (kdl_parser's
/// construction; checked against our FK before timing).
///
/// Success is judged by one criterion for both: the returned configuration is within the joint
/// limits and its tip pose is within our tolerances (1 mm, 0.02 rad) of the target. KDL's solver
/// has no restarts, so a KDL variant adds random restarts within the limits with the same attempt
/// budget as ours (100), for a like-for-like success rate; KDL runs with its default eps (1e-6
/// per twist component) and with eps 1e-3 (our 1 mm position tolerance), since a tighter eps
/// costs iterations.
///
/// Per-query times (steady clock) give the `us_median` / `us_p95` counters; a table with both
/// solvers and the ratios is printed at the end.
/// Run (under the build lock): ik_peer_bench
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <map>
#include <string>
#include <vector>

#include <benchmark/benchmark.h>
#include <kdl/chainfksolverpos_recursive.hpp>
#include <kdl/chainiksolverpos_nr_jl.hpp>
#include <kdl/chainiksolvervel_pinv.hpp>

#include "components/motion_planning/ik_solver.hpp"
#include "components/motion_planning/random.hpp"
#include "framework/robotics/model/end_effector_set.hpp"
#include "framework/robotics/model/kinematic_tree.hpp"
#include "tests/bench/peers/kdl_chain.hpp"

namespace ambidex::bench_peers {
namespace {

constexpr int kPoses = 10000;
constexpr int kKdlAttempts = 100;  // = IkParams::max_attempts

/// One chain, its KDL twin and the pose set.
struct Problem {
  model::KinematicTree tree;
  model::EndEffectorSet eefs;
  model::Chain chain;
  KDL::Chain kdl;
  std::vector<Eigen::Isometry3d> poses;

  explicit Problem(bool hip)
      : tree(model::KinematicTree::FromUrdfFile(AMBIDEX_SOURCE_DIR "/robots/armar3/armar3.urdf")),
        eefs(
            model::EndEffectorSet::Load(AMBIDEX_SOURCE_DIR "/robots/armar3/armar3.eef.yaml", tree)),
        chain(eefs.MakeChain(tree, "right", hip)),
        kdl(ToKdl(tree, chain)) {
    planning::Rng rng(1);
    Eigen::VectorXd q(chain.size());
    for (int k = 0; k < kPoses; ++k) {
      for (int i = 0; i < chain.size(); ++i)
        q[i] = rng.Uniform(chain.lower_limits()[i], chain.upper_limits()[i]);
      poses.push_back(chain.TipPose(q));
    }
  }

  /// True when KDL's FK agrees with ours at a random configuration (same chain, same order).
  bool KdlAgrees() const {
    if (static_cast<int>(kdl.getNrOfJoints()) != chain.size()) return false;
    planning::Rng rng(7);
    Eigen::VectorXd q(chain.size());
    KDL::JntArray a(kdl.getNrOfJoints());
    for (int i = 0; i < chain.size(); ++i) {
      q[i] = rng.Uniform(chain.lower_limits()[i], chain.upper_limits()[i]);
      a(i) = q[i];
    }
    KDL::ChainFkSolverPos_recursive fk(kdl);
    KDL::Frame f;
    fk.JntToCart(a, f);
    const Eigen::Isometry3d theirs = ToEigen(f);
    const Eigen::Isometry3d ours = chain.TipPose(q);
    return (theirs.matrix() - ours.matrix()).cwiseAbs().maxCoeff() < 1e-9;
  }
};

const Problem& P(bool hip) {
  static const Problem arm(false);
  static const Problem with_hip(true);
  return hip ? with_hip : arm;
}

/// Success rate and per-query quantiles of one solver on one chain.
struct Figures {
  double success_rate = 0.0;
  double us_median = 0.0;
  double us_p95 = 0.0;
};
std::map<std::string, Figures>& Results() {
  static std::map<std::string, Figures> r;
  return r;
}

void Report(benchmark::State& state, const std::string& key, std::vector<double> us, int solved,
            int total) {
  if (us.empty()) return;
  std::sort(us.begin(), us.end());
  const auto at = [&](double q) {
    return us[std::min(us.size() - 1,
                       static_cast<std::size_t>(q * static_cast<double>(us.size())))];
  };
  Figures f{static_cast<double>(solved) / total, at(0.5), at(0.95)};
  state.counters["success_rate"] = f.success_rate;
  state.counters["us_median"] = f.us_median;
  state.counters["us_p95"] = f.us_p95;
  Results()[key] = f;
}

/// The common success criterion: within limits and within our tolerances.
bool Reaches(const Problem& p, const planning::IkSolver& judge, const Eigen::Isometry3d& target,
             std::span<const double> q) {
  for (int i = 0; i < p.chain.size(); ++i) {
    if (q[i] < p.chain.lower_limits()[i] - 1e-9 || q[i] > p.chain.upper_limits()[i] + 1e-9)
      return false;
  }
  const auto [pos, rot] = judge.PoseError(target, q);
  return pos <= judge.params().position_tolerance && rot <= judge.params().orientation_tolerance;
}

std::string KeyOf(const char* solver, bool hip) {
  return std::string(solver) + (hip ? " hip+arm (10)" : " arm (7)");
}

// Arg 0: 0 = right arm, 1 = hip + right arm.
void BM_IkAmbidex(benchmark::State& state) {
  const bool hip = state.range(0) == 1;
  const Problem& p = P(hip);
  planning::IkSolver solver(p.chain);
  const std::vector<double> start(static_cast<std::size_t>(p.chain.size()), 0.0);
  std::vector<double> out(start.size());
  std::vector<double> us;
  us.reserve(kPoses);
  int solved = 0, total = 0;
  for (auto _ : state) {
    const Eigen::Isometry3d& target = p.poses[static_cast<std::size_t>(total % kPoses)];
    const auto t0 = std::chrono::steady_clock::now();
    const planning::IkResult r = solver.SolveInto(target, start, out);
    us.push_back(
        std::chrono::duration<double, std::micro>(std::chrono::steady_clock::now() - t0).count());
    ++total;
    solved += r.status == planning::PlannerStatus::kExactSolution && Reaches(p, solver, target, out)
                  ? 1
                  : 0;
  }
  Report(state, KeyOf("ambidex IkSolver", hip), us, solved, total);
}
BENCHMARK(BM_IkAmbidex)->Arg(0)->Arg(1)->Iterations(kPoses)->Unit(benchmark::kMicrosecond);

// Arg 0: chain (0 arm, 1 hip + arm); arg 1: 0 = KDL as is, 1 = with random restarts; arg 2:
// 0 = KDL's default eps (1e-6 per twist component), 3 = eps 1e-3 (our position tolerance; still
// 1 mrad per rotation component, stricter than our 0.02 rad).
void BM_IkKdlNrJl(benchmark::State& state) {
  const bool hip = state.range(0) == 1;
  const bool restarts = state.range(1) == 1;
  const double eps = state.range(2) == 3 ? 1e-3 : 1e-6;
  const Problem& p = P(hip);
  if (!p.KdlAgrees()) {
    state.SkipWithError("the KDL chain and ours disagree on FK");
    return;
  }
  const unsigned n = p.kdl.getNrOfJoints();
  KDL::JntArray lo(n), hi(n), init(n), q(n);
  for (unsigned i = 0; i < n; ++i) {
    lo(i) = p.chain.lower_limits()[static_cast<int>(i)];
    hi(i) = p.chain.upper_limits()[static_cast<int>(i)];
  }
  KDL::ChainFkSolverPos_recursive fk(p.kdl);
  KDL::ChainIkSolverVel_pinv vel(p.kdl);
  KDL::ChainIkSolverPos_NR_JL ik(p.kdl, lo, hi, fk, vel, 100, eps);  // maxiter 100 (default)
  const planning::IkSolver judge(p.chain);  // tolerances and PoseError only
  planning::Rng rng(1);
  std::vector<double> us;
  us.reserve(kPoses);
  int solved = 0, total = 0;
  for (auto _ : state) {
    const Eigen::Isometry3d& target = p.poses[static_cast<std::size_t>(total % kPoses)];
    const KDL::Frame goal = ToKdl(target);
    const auto t0 = std::chrono::steady_clock::now();
    bool ok = false;
    for (int attempt = 0; attempt < (restarts ? kKdlAttempts : 1) && !ok; ++attempt) {
      for (unsigned i = 0; i < n; ++i)
        init(i) = attempt == 0 ? 0.0 : rng.Uniform(lo(i), hi(i));
      const int rc = ik.CartToJnt(init, goal, q);
      ok = rc >= 0 && Reaches(p, judge, target, {q.data.data(), n});
    }
    us.push_back(
        std::chrono::duration<double, std::micro>(std::chrono::steady_clock::now() - t0).count());
    ++total;
    solved += ok ? 1 : 0;
  }
  const std::string name = std::string(restarts ? "kdl NR_JL + restarts" : "kdl NR_JL") +
                           (eps > 1e-4 ? " eps 1e-3" : " eps 1e-6");
  Report(state, KeyOf(name.c_str(), hip), us, solved, total);
}
BENCHMARK(BM_IkKdlNrJl)
    ->Args({0, 0, 0})
    ->Args({0, 0, 3})
    ->Args({0, 1, 3})
    ->Args({1, 0, 0})
    ->Args({1, 0, 3})
    ->Args({1, 1, 3})
    ->Iterations(kPoses)
    ->Unit(benchmark::kMicrosecond);

void PrintTable() {
  const auto& r = Results();
  if (r.empty()) return;
  std::printf("\nIK on %d random reachable ARMAR-III poses (same poses for every solver)\n",
              kPoses);
  std::printf("%-36s %9s %11s %11s %14s\n", "solver / chain", "success", "median us", "p95 us",
              "median ratio");
  for (const bool hip : {false, true}) {
    const auto ours = r.find(KeyOf("ambidex IkSolver", hip));
    for (const char* s : {"ambidex IkSolver", "kdl NR_JL eps 1e-6", "kdl NR_JL eps 1e-3",
                          "kdl NR_JL + restarts eps 1e-3"}) {
      const auto it = r.find(KeyOf(s, hip));
      if (it == r.end()) continue;
      const Figures& f = it->second;
      if (ours != r.end() && ours->second.us_median > 0.0) {
        std::printf("%-36s %8.2f%% %11.2f %11.2f %13.2fx\n", it->first.c_str(),
                    100.0 * f.success_rate, f.us_median, f.us_p95,
                    f.us_median / ours->second.us_median);
      } else {
        std::printf("%-36s %8.2f%% %11.2f %11.2f %14s\n", it->first.c_str(), 100.0 * f.success_rate,
                    f.us_median, f.us_p95, "-");
      }
    }
  }
}

}  // namespace
}  // namespace ambidex::bench_peers

int main(int argc, char** argv) {
  benchmark::Initialize(&argc, argv);
  if (benchmark::ReportUnrecognizedArguments(argc, argv)) return 1;
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  ambidex::bench_peers::PrintTable();
  return 0;
}
