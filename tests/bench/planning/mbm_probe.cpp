// Where the state checks of `bench mbm` go (planning, smoothing, fine re-check), per problem,
// as medians and means over the set; optionally the OMPL peer's total. Not a timed test: a
// diagnostic for planner work. Usage: mbm_probe [PROBLEMS.json] [--peer] [--limit N]
#include <algorithm>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <string>
#include <vector>

#include "framework/robotics/collision/discrete_motion_validator.hpp"
#include "tests/support/allocation_counter.hpp"
#include "tools/bench/mbm_problems.hpp"
#include "tools/bench/mbm_runner.hpp"
#ifdef AMBIDEX_HAVE_OMPL
#include "tools/bench/ompl_peer.hpp"
#endif

namespace {
double Median(std::vector<double> v) {
  if (v.empty()) return 0.0;
  std::sort(v.begin(), v.end());
  return v[v.size() / 2];
}
double P95(std::vector<double> v) {
  if (v.empty()) return 0.0;
  std::sort(v.begin(), v.end());
  return v[std::min(v.size() - 1, static_cast<std::size_t>(0.95 * static_cast<double>(v.size())))];
}
double Mean(const std::vector<double>& v) {
  double s = 0.0;
  for (double x : v)
    s += x;
  return v.empty() ? 0.0 : s / static_cast<double>(v.size());
}
}  // namespace

int main(int argc, char** argv) {
  using namespace ambidex;
  std::string file = AMBIDEX_SOURCE_DIR "/scenes/mbm/panda_problems.json";
  bool peer = false;
  std::size_t limit = 0;
  double range = 1.0;
  int idle = 5;
  for (int i = 1; i < argc; ++i) {
    if (std::strcmp(argv[i], "--peer") == 0) {
      peer = true;
    } else if (std::strcmp(argv[i], "--limit") == 0 && i + 1 < argc) {
      limit = std::stoul(argv[++i]);
    } else if (std::strcmp(argv[i], "--range") == 0 && i + 1 < argc) {
      range = std::stod(argv[++i]);
    } else if (std::strcmp(argv[i], "--idle") == 0 && i + 1 < argc) {
      idle = std::stoi(argv[++i]);
    } else {
      file = argv[i];
    }
  }
  std::vector<bench::MbmProblem> problems = bench::LoadMbmProblems(file);
  if (limit > 0 && problems.size() > limit) problems.resize(limit);
  bench::MbmRobot robot =
      bench::MbmRobot::Load(AMBIDEX_SOURCE_DIR "/robots/panda/panda_spherized.urdf",
                            AMBIDEX_SOURCE_DIR "/robots/panda/panda.eef.yaml");
  bench::MbmRunParams params;
  params.range = range;
  params.shortcut_idle_cycles = idle;
  bench::MbmRunParams ours = params;
  if (const char* e = std::getenv("PROBE_RANGE")) ours.range = std::stod(e);
  bench::MbmRunner runner(robot, ours);
  std::vector<double> plan, smooth, recheck, total, ms, pms, sms, raw, len, pedges, sedges, known;
  // Heap allocations per Run (the world, the record, the paths): a constant, whatever the work.
  std::vector<double> allocs;
  std::uint64_t most_checks = 0;
  long most_checks_allocs = 0;
  std::size_t solved = 0, valid = 0, bad = 0;
  // An independent re-check of every returned path: each state at half the edge spacing, one by
  // one (no segment batching), on its own validator.
  auto recheck_states = robot.MakeValidator(std::make_shared<sphere_collision::SphereWorld>());
  collision::DiscreteMotionValidatorParams plain{0.5 * params.edge_spacing,
                                                 collision::StepMetric::kL2};
  plain.use_segments = false;
  collision::DiscreteMotionValidator recheck_edges(*recheck_states, plain);
  for (std::size_t k = 0; k < problems.size(); ++k) {
    const long a0 = test_support::AllocationCount();
    const bench::MbmRecord r = runner.Run(problems[k], k);
    const long allocations = test_support::AllocationCount() - a0;
    if (!r.valid) continue;
    allocs.push_back(static_cast<double>(allocations));
    if (r.planning_checks > most_checks) {
      most_checks = r.planning_checks;
      most_checks_allocs = allocations;
    }
    ++valid;
    if (!r.solved) continue;
    ++solved;
    recheck_states->SetWorld(bench::WorldOf(problems[k]));
    bool ok = recheck_states->IsValid(r.path.front());
    for (std::size_t w = 1; ok && w < r.path.size(); ++w)
      ok = recheck_edges.IsValid(r.path[w - 1], r.path[w]);
    if (!ok) {
      ++bad;
      std::printf("INVALID path: %s #%d\n", r.scene.c_str(), r.index);
    }
    plan.push_back(static_cast<double>(r.planning_checks));
    pedges.push_back(static_cast<double>(r.planning_edges));
    sedges.push_back(static_cast<double>(r.smoothing_edges));
    known.push_back(static_cast<double>(r.smoothing_known_end_edges));
    smooth.push_back(static_cast<double>(r.smoothing_checks));
    recheck.push_back(static_cast<double>(r.recheck_checks));
    total.push_back(static_cast<double>(r.state_checks));
    ms.push_back(r.total_ms);
    pms.push_back(r.planning_ms);
    sms.push_back(r.simplify_ms);
    raw.push_back(r.raw_length);
    len.push_back(r.length);
  }
  std::printf("ambidex %zu/%zu solved, %zu paths failed the independent re-check\n", solved, valid,
              bad);
  std::printf("  checks  planning median %8.0f mean %8.0f p95 %8.0f\n", Median(plan), Mean(plan),
              P95(plan));
  std::printf("  checks  smoothing median %7.0f mean %8.0f p95 %8.0f\n", Median(smooth),
              Mean(smooth), P95(smooth));
  std::printf("  checks  recheck  median %8.0f mean %8.0f p95 %8.0f\n", Median(recheck),
              Mean(recheck), P95(recheck));
  std::printf("  checks  total    median %8.0f mean %8.0f p95 %8.0f\n", Median(total), Mean(total),
              P95(total));
  std::printf("  edges   planning median %8.0f mean %8.0f p95 %8.0f\n", Median(pedges),
              Mean(pedges), P95(pedges));
  std::printf("  edges   smoothing median %7.0f mean %8.0f p95 %8.0f\n", Median(sedges),
              Mean(sedges), P95(sedges));
  std::printf("  edges   smoothing to a known-valid waypoint median %.0f mean %.0f p95 %.0f\n",
              Median(known), Mean(known), P95(known));
  std::printf(
      "  ms plan median %.4f p95 %.4f | simp median %.4f p95 %.4f | total median %.4f p95 "
      "%.4f\n",
      Median(pms), P95(pms), Median(sms), P95(sms), Median(ms), P95(ms));
  std::printf("  length raw median %.3f  simplified median %.3f\n", Median(raw), Median(len));
  std::printf(
      "  allocations per problem median %.0f max %.0f; the problem with the most planning checks "
      "(%llu) made %ld\n",
      Median(allocs), allocs.empty() ? 0.0 : *std::max_element(allocs.begin(), allocs.end()),
      static_cast<unsigned long long>(most_checks), most_checks_allocs);
#ifdef AMBIDEX_HAVE_OMPL
  if (peer) {
    bench::OmplPeer ompl(robot, params);
    std::vector<double> ototal, oms;
    std::size_t osolved = 0;
    for (std::size_t k = 0; k < problems.size(); ++k) {
      const bench::MbmRecord r = ompl.Run(problems[k], k);
      if (!r.solved) continue;
      ++osolved;
      ototal.push_back(static_cast<double>(r.state_checks));
      oms.push_back(r.total_ms);
    }
    std::printf(
        "ompl %zu solved: checks total median %.0f mean %.0f p95 %.0f; ms median %.4f p95 "
        "%.4f\n",
        osolved, Median(ototal), Mean(ototal), P95(ototal), Median(oms), P95(oms));
    std::printf("ratio total ms median %.2fx p95 %.2fx\n", Median(oms) / Median(ms),
                P95(oms) / P95(ms));
  }
#else
  (void)peer;
#endif
  return 0;
}
