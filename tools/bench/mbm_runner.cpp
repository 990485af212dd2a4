#include "tools/bench/mbm_runner.hpp"

#include <chrono>

#include <fmt/format.h>

#include "framework/common/error.hpp"

namespace ambidex::bench {
namespace {

double MsSince(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
}

}  // namespace

MbmRobot MbmRobot::Load(const std::string& urdf, const std::string& eef_file,
                        const std::string& eef) {
  MbmRobot r;
  auto tree =
      std::make_shared<const model::KinematicTree>(model::KinematicTree::FromUrdfFile(urdf));
  auto eefs =
      std::make_shared<const model::EndEffectorSet>(model::EndEffectorSet::Load(eef_file, *tree));
  if (eefs->end_effectors().empty()) throw InputError(fmt::format("{}: no end effector", eef_file));
  const std::string name = eef.empty() ? eefs->end_effectors().front().name : eef;
  r.chain = std::make_shared<const model::Chain>(eefs->MakeChain(*tree, name, false));
  r.spheres = std::make_shared<const sphere_collision::SphereRobotModel>(
      sphere_collision::SphereRobotModel::FromTree(*tree, eefs.get()));
  if (r.spheres->num_spheres() == 0) {
    throw InputError(fmt::format("{}: the robot has no collision spheres", urdf));
  }
  r.tree = std::move(tree);
  r.eefs = std::move(eefs);
  return r;
}

planning::StateSpace MbmRobot::Space() const {
  const auto& lo = chain->lower_limits();
  const auto& hi = chain->upper_limits();
  return planning::StateSpace({lo.data(), lo.data() + lo.size()},
                              {hi.data(), hi.data() + hi.size()}, {}, chain->joint_names());
}

std::unique_ptr<sphere_collision::SphereStateValidator> MbmRobot::MakeValidator(
    std::shared_ptr<const sphere_collision::SphereWorld> world) const {
  return std::make_unique<sphere_collision::SphereStateValidator>(tree, spheres, std::move(world),
                                                                  chain->dofs());
}

MbmRunner::MbmRunner(MbmRobot robot, MbmRunParams params)
    : robot_(std::move(robot)), params_(params), space_(robot_.Space()) {
  if (!(params_.timeout_ms > 0.0)) throw InputError("bench mbm: --timeout-ms must be > 0");
  if (!(params_.edge_spacing > 0.0)) throw InputError("bench mbm: edge spacing must be > 0");
  if (params_.shortcut_cycles < 0 || params_.shortcut_idle_cycles < 0)
    throw InputError("bench mbm: --shortcuts and --shortcut-idle must be >= 0");
  states_ = robot_.MakeValidator(std::make_shared<sphere_collision::SphereWorld>());
  edges_ = sphere_collision::MakeEdgeValidator(*states_, params_.edge_spacing);
  fine_edges_ = sphere_collision::MakeEdgeValidator(*states_, 0.5 * params_.edge_spacing);
  planning::RRTConnectParams rp;
  rp.range = params_.range;
  rp.seed = params_.seed;
  planner_ = std::make_unique<planning::RRTConnect>(space_, *states_, *edges_, rp);
  planning::ShortcutParams sp;
  sp.cycles = params_.shortcut_cycles;
  sp.max_idle_cycles = params_.shortcut_idle_cycles;
  sp.seed = params_.seed;
  smoother_ = std::make_unique<planning::ShortcutSmoother>(space_, *edges_, sp);
  repair_planner_ = std::make_unique<planning::RRTConnect>(space_, *states_, *fine_edges_, rp);
  planning::ShortcutParams fp;
  fp.cycles = 0;  // vertex reduction only (greedy pass and redundant waypoints)
  fp.seed = params_.seed;
  fine_smoother_ = std::make_unique<planning::ShortcutSmoother>(space_, *fine_edges_, fp);
  repaired_ = planning::Path(space_.dimension());
  odd_a_.resize(space_.dimension());
  odd_b_.resize(space_.dimension());
}

bool MbmRunner::FineValid(planning::ConstState q_a, planning::ConstState q_b) {
  const std::size_t n = edges_->Steps(q_a, q_b);
  const double h = 0.5 / static_cast<double>(n);
  for (std::size_t i = 0; i < q_a.size(); ++i) {
    const double d = q_b[i] - q_a[i];
    odd_a_[i] = q_a[i] - h * d;
    odd_b_[i] = q_b[i] - h * d;
  }
  // States odd_a + (k / n) d, k = 1..n: q_a + ((2k - 1) / 2n) d, the odd states of the lattice.
  std::size_t checked = 0;
  return states_->SegmentValid(odd_a_, odd_b_, n, checked);
}

bool MbmRunner::RepairFine(planning::Path& path, const planning::TerminationCondition& ptc,
                           MbmRecord& rec) {
  repaired_.Clear();
  repaired_.Reserve(path.size());
  repaired_.Append(path[0]);
  int repaired = 0;
  for (std::size_t w = 1; w < path.size(); ++w) {
    if (FineValid(path[w - 1], path[w])) {
      repaired_.Append(path[w]);
      continue;
    }
    // Both ends are valid states (waypoints of a checked path): re-plan only between them.
    const planning::PlanResult sub = repair_planner_->Solve(path[w - 1], path[w], ptc);
    if (sub.status != planning::PlannerStatus::kExactSolution) return false;
    for (std::size_t i = 1; i < sub.path.size(); ++i)
      repaired_.Append(sub.path[i]);
    ++repaired;
  }
  if (repaired == 0) return true;
  rec.repaired_segments += repaired;
  std::swap(path.mutable_data(), repaired_.mutable_data());
  // Pull the detours tight again; every segment this adds is checked at the fine spacing.
  fine_smoother_->Smooth(path, ptc);
  return true;
}

MbmRecord MbmRunner::Run(const MbmProblem& problem, std::size_t k) {
  MbmRecord rec;
  rec.scene = problem.scene;
  rec.index = problem.index;
  rec.valid = problem.valid;
  if (!problem.valid) return rec;
  if (problem.start.size() != space_.dimension() || problem.goal.size() != space_.dimension()) {
    throw InputError(fmt::format("{} #{}: {} joints in the problem, {} in the chain", problem.scene,
                                 problem.index, problem.start.size(), space_.dimension()));
  }
  states_->SetWorld(WorldOf(problem));
  states_->ResetCounters();
  planner_->Seed(params_.seed + k);
  smoother_->Seed(params_.seed + k);
  repair_planner_->Seed(params_.seed + k);

  const auto t0 = std::chrono::steady_clock::now();
  const auto ptc = planning::TerminationCondition::Until(
      t0 + std::chrono::duration_cast<std::chrono::steady_clock::duration>(
               std::chrono::duration<double, std::milli>(params_.timeout_ms)));
  while (true) {
    const auto tp = std::chrono::steady_clock::now();
    std::uint64_t c0 = states_->state_checks();
    const std::uint64_t e0 = edges_->motions_checked();
    planning::PlanResult result = planner_->Solve(problem.start, problem.goal, ptc);
    rec.planning_ms += MsSince(tp);
    rec.planning_checks += states_->state_checks() - c0;
    rec.planning_edges += edges_->motions_checked() - e0;
    rec.status = result.status;
    if (result.status != planning::PlannerStatus::kExactSolution) break;
    rec.raw_length = planning::PathLength(space_, result.path);
    const auto ts = std::chrono::steady_clock::now();
    c0 = states_->state_checks();
    const planning::SmoothResult smoothed = smoother_->Smooth(result.path);
    rec.smoothing_checks += states_->state_checks() - c0;
    rec.smoothing_edges += smoothed.edge_checks;
    rec.smoothing_known_end_edges += smoothed.known_end_checks;
    c0 = states_->state_checks();
    const bool fine = RepairFine(result.path, ptc, rec);
    rec.recheck_checks += states_->state_checks() - c0;
    rec.simplify_ms += MsSince(ts);
    if (fine) {
      rec.length = planning::PathLength(space_, result.path);
      rec.solved = true;
      rec.path = std::move(result.path);
      break;
    }
    ++rec.rejected_paths;
    if (ptc()) {
      rec.status = planning::PlannerStatus::kTimeout;
      break;
    }
  }
  rec.total_ms = rec.planning_ms + rec.simplify_ms;
  rec.state_checks = states_->state_checks();
  return rec;
}

MbmGroup SummarizeGroup(std::span<const MbmRecord> records, const std::string& scene) {
  MbmGroup g;
  std::vector<double> plan, simp, total, raw, len;
  for (const MbmRecord& r : records) {
    if (!scene.empty() && r.scene != scene) continue;
    ++g.problems;
    if (r.valid) ++g.valid;
    g.rejected_paths += static_cast<std::size_t>(r.rejected_paths);
    g.repaired_segments += static_cast<std::size_t>(r.repaired_segments);
    if (!r.solved) continue;
    ++g.solved;
    plan.push_back(r.planning_ms);
    simp.push_back(r.simplify_ms);
    total.push_back(r.total_ms);
    raw.push_back(r.raw_length);
    len.push_back(r.length);
  }
  g.planning_ms = Summarize(std::move(plan));
  g.simplify_ms = Summarize(std::move(simp));
  g.total_ms = Summarize(std::move(total));
  g.raw_path_length = Summarize(std::move(raw));
  g.path_length = Summarize(std::move(len));
  return g;
}

nlohmann::json ToJson(const MbmGroup& g) {
  return {{"solved", g.solved},
          {"planning_ms", ToJson(g.planning_ms)},
          {"simplify_ms", ToJson(g.simplify_ms)},
          {"total_ms", ToJson(g.total_ms)},
          {"raw_path_length", ToJson(g.raw_path_length)},
          {"path_length", ToJson(g.path_length)}};
}

}  // namespace ambidex::bench
