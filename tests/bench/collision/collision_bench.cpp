// Collision checking of ARMAR-III in the kitchen scene (issue 4 targets: one configuration
// <= 1 us median, a free 0.5 rad edge <= 10 us).
//   flock /tmp/ambidex-build.lock build-<you>/tests/bench/collision/collision_bench
//       --benchmark_repetitions=10 --benchmark_report_aggregates_only=true  (one line)
#include <algorithm>
#include <random>
#include <string>
#include <vector>

#include <benchmark/benchmark.h>

#include "framework/robotics/collision/collision_checker.hpp"
#include "framework/robotics/collision/discrete_motion_validator.hpp"
#include "framework/robotics/collision/kinematic_tree_adapter.hpp"
#include "framework/robotics/collision/motion_bound.hpp"
#include "framework/robotics/collision/robot_state_validator.hpp"
#include "framework/robotics/scene/scene_loader.hpp"

namespace ambidex::collision {
namespace {

const std::string kRoot = AMBIDEX_SOURCE_DIR;

/// MakeValidator: keep RobotStateValidatorParams' clearance_coarse (what the planner runs).
constexpr std::size_t kDefaultCoarse = ~std::size_t{0};

struct Setup {
  model::KinematicTree tree =
      model::KinematicTree::FromUrdfFile(kRoot + "/robots/armar3/armar3.urdf");
  model::EndEffectorSet eefs =
      model::EndEffectorSet::Load(kRoot + "/robots/armar3/armar3.eef.yaml", tree);
  scene::Scene scene = scene::LoadScene(kRoot + "/scenes/kitchen.yaml");
  model::Chain chain = eefs.MakeChain(tree, "left", false);
  Eigen::VectorXd q0 = Eigen::VectorXd::Zero(tree.num_dofs());

  CollisionChecker MakeChecker() const {
    CollisionChecker c(MakeRobotCollisionModel(tree, &eefs), CollisionWorld::FromScene(scene));
    c.AllowTouch(HandLinkIndices(tree, eefs, "left"), *c.world().Find(scene.target().name));
    return c;
  }
  /// Chain validator; `restricted` checks only the pairs the arm can change.
  /// `clearance`: with the chain's motion bounds (clearance-based edges, as the planner runs).
  RobotStateValidator MakeValidator(bool restricted, std::size_t coarse = 4, std::size_t block = 12,
                                    bool clearance = false,
                                    std::size_t clearance_coarse = kDefaultCoarse) const {
    CollisionChecker c = MakeChecker();
    if (restricted) c.SetMovingLinks(MovingLinks(tree, chain));
    RobotStateValidatorParams limits;
    limits.lower.assign(chain.lower_limits().begin(), chain.lower_limits().end());
    limits.upper.assign(chain.upper_limits().begin(), chain.upper_limits().end());
    limits.segment_coarse = coarse;
    limits.segment_block = block;
    if (clearance) limits.motion_bound = ChainMotionBounds(tree, chain);
    if (clearance_coarse != kDefaultCoarse) limits.clearance_coarse = clearance_coarse;
    return RobotStateValidator(chain.size(), MakeChainForwardKinematics(tree, chain, q0),
                               std::move(c), limits);
  }
  /// Random arm configurations within the limits (about half of them collide).
  std::vector<std::vector<double>> RandomArmConfigurations(int count, unsigned seed) const {
    std::mt19937 rng(seed);
    std::uniform_real_distribution<double> u(0.0, 1.0);
    std::vector<std::vector<double>> out;
    for (int i = 0; i < count; ++i) {
      std::vector<double> q(chain.size());
      for (int j = 0; j < chain.size(); ++j) {
        q[j] =
            chain.lower_limits()[j] + u(rng) * (chain.upper_limits()[j] - chain.lower_limits()[j]);
      }
      out.push_back(q);
    }
    return out;
  }
};

const Setup& GetSetup() {
  static const Setup s;
  return s;
}

/// Link poses of random arm configurations (FK done beforehand).
std::vector<std::vector<Eigen::Isometry3d>> PosesOf(const std::vector<std::vector<double>>& qs) {
  const Setup& s = GetSetup();
  std::vector<std::vector<Eigen::Isometry3d>> all;
  for (const auto& q : qs) {
    Eigen::VectorXd full = s.q0;
    s.chain.Scatter(Eigen::Map<const Eigen::VectorXd>(q.data(), s.chain.size()), full);
    std::vector<Eigen::Isometry3d> poses(s.tree.num_links());
    s.tree.ForwardKinematics(full, poses);
    all.push_back(std::move(poses));
  }
  return all;
}

// The checker alone, every link pair (world + self), on precomputed link poses.
void BM_CheckConfiguration_AllPairs(benchmark::State& state) {
  const auto poses = PosesOf(GetSetup().RandomArmConfigurations(256, 1));
  CollisionChecker checker = GetSetup().MakeChecker();
  std::size_t i = 0, hits = 0;
  for (auto _ : state) {
    hits += checker.InCollision(poses[i++ & 255]);
  }
  state.counters["colliding"] = static_cast<double>(hits) / static_cast<double>(state.iterations());
  state.counters["exact_per_check"] =
      static_cast<double>(checker.exact_tests()) / static_cast<double>(checker.checks());
}
BENCHMARK(BM_CheckConfiguration_AllPairs);

// The checker restricted to the pairs the left arm changes (what the planner runs).
void BM_CheckConfiguration_MovingArm(benchmark::State& state) {
  const auto poses = PosesOf(GetSetup().RandomArmConfigurations(256, 1));
  CollisionChecker checker = GetSetup().MakeChecker();
  checker.SetMovingLinks(MovingLinks(GetSetup().tree, GetSetup().chain));
  std::size_t i = 0, hits = 0;
  for (auto _ : state) {
    hits += checker.InCollision(poses[i++ & 255]);
  }
  state.counters["colliding"] = static_cast<double>(hits) / static_cast<double>(state.iterations());
}
BENCHMARK(BM_CheckConfiguration_MovingArm);

// A collision-free configuration only (no early exit: the worst case for a valid state).
void BM_CheckFreeConfiguration_MovingArm(benchmark::State& state) {
  const Setup& s = GetSetup();
  CollisionChecker checker = s.MakeChecker();
  checker.SetMovingLinks(MovingLinks(s.tree, s.chain));
  std::vector<std::vector<Eigen::Isometry3d>> free;
  for (auto& p : PosesOf(s.RandomArmConfigurations(2000, 2))) {
    if (!checker.InCollision(p) && free.size() < 256) free.push_back(std::move(p));
  }
  std::size_t i = 0;
  for (auto _ : state) {
    benchmark::DoNotOptimize(checker.InCollision(free[i++ % free.size()]));
  }
}
BENCHMARK(BM_CheckFreeConfiguration_MovingArm);

// StateValidator::IsValid: limits + chain FK + restricted check (what the planner calls).
void BM_StateValidator_IsValid(benchmark::State& state) {
  const auto qs = GetSetup().RandomArmConfigurations(256, 1);
  RobotStateValidator v = GetSetup().MakeValidator(true);
  std::size_t i = 0;
  for (auto _ : state) {
    benchmark::DoNotOptimize(v.IsValid(qs[i++ & 255]));
  }
}
BENCHMARK(BM_StateValidator_IsValid);

// A free edge of 0.5 rad (max joint step; 50 states at 0.01 rad) from the start configuration.
/// 64 random 0.5 rad (max joint step) edge ends from q = 0, kept when the edge is free at
/// 0.001 rad: the free edges of BM_FreeEdge_0_5rad and its variants.
std::vector<std::vector<double>> FreeHalfRadianEnds(const Setup& s) {
  RobotStateValidator fine_states = s.MakeValidator(false);
  DiscreteMotionValidator fine(fine_states, {0.001});
  std::mt19937 rng(4);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  const std::vector<double> a(s.chain.size(), 0.0);
  std::vector<std::vector<double>> ends;
  while (ends.size() < 64) {
    std::vector<double> b(s.chain.size());
    double m = 0.0;
    for (double& d : b) {
      d = u(rng);
      m = std::max(m, std::abs(d));
    }
    for (double& d : b)
      d = 0.5 * d / m;
    if (fine.IsValid(a, b)) ends.push_back(b);
  }
  return ends;
}

void BM_FreeEdge_0_5rad(benchmark::State& state) {
  const Setup& s = GetSetup();
  RobotStateValidator v = s.MakeValidator(state.range(0) != 0, 4, 12, state.range(2) != 0);
  DiscreteMotionValidatorParams edge_params;
  edge_params.use_segments = state.range(1) != 0;  // batched SegmentValid, or state by state
  DiscreteMotionValidator motion(v, edge_params);
  const std::vector<double> a(s.chain.size(), 0.0);
  const std::vector<std::vector<double>> ends = FreeHalfRadianEnds(s);
  std::size_t i = 0, valid = 0;
  v.ResetCounters();
  for (auto _ : state) {
    valid += motion.IsValid(a, ends[i++ & 63]);
  }
  if (static_cast<benchmark::IterationCount>(valid) != state.iterations())
    state.SkipWithError("a free edge was reported blocked");
  state.counters["states_per_edge"] =
      static_cast<double>(v.state_checks()) / static_cast<double>(state.iterations());
}
BENCHMARK(BM_FreeEdge_0_5rad)
    ->ArgsProduct({{1, 0}, {1, 0}, {0}})
    ->Args({1, 1, 1})
    ->Args({0, 1, 1})
    ->ArgNames({"moving_links_only", "batched", "clearance"});

// The configuration-dependent motion bounds of the left arm at random configurations (per state
// of a clearance-based edge check: LinkMotionBounds::SetConfiguration, the depths the checker's
// self pairs need, as RobotStateValidator sets it up).
void BM_MotionBounds_SetConfiguration(benchmark::State& state) {
  const Setup& s = GetSetup();
  const auto poses = PosesOf(s.RandomArmConfigurations(256, 3));
  const CollisionChecker checker = s.MakeChecker();
  LinkMotionBounds bounds(ChainMotionBounds(s.tree, s.chain), checker.model(), s.chain.size(),
                          checker.self_pairs());
  const std::vector<double> delta(s.chain.size(), 0.5);
  bounds.SetDirection(delta);
  std::size_t i = 0;
  for (auto _ : state) {
    bounds.SetConfiguration(poses[i++ & 255]);
    benchmark::DoNotOptimize(bounds.Displacement(11, 0, 0.1));
  }
}
BENCHMARK(BM_MotionBounds_SetConfiguration);

// The clearance-based free edge (as BM_FreeEdge_0_5rad clearance:1) for other numbers of states
// checked first (segment_coarse), on free and on random (about half blocked) edges.
void BM_ClearanceEdge_Coarse(benchmark::State& state) {
  const Setup& s = GetSetup();
  RobotStateValidator v =
      s.MakeValidator(true, 4, 12, true, static_cast<std::size_t>(state.range(0)));
  DiscreteMotionValidator motion(v);
  std::vector<std::vector<double>> as, bs;
  if (state.range(1) == 0) {  // the free 0.5 rad edges of BM_FreeEdge_0_5rad
    bs = FreeHalfRadianEnds(s);
    as.assign(bs.size(), std::vector<double>(s.chain.size(), 0.0));
  } else {  // the random edges of BM_RandomEdge
    const auto targets = s.RandomArmConfigurations(512, 7);
    for (const auto& q : s.RandomArmConfigurations(4000, 8)) {
      if (as.size() < 64 && v.IsValid(q)) as.push_back(q);
    }
    for (std::size_t i = 0; i < as.size(); ++i) {
      std::vector<double> b = as[i];
      for (std::size_t j = 0; j < b.size(); ++j)
        b[j] += std::clamp(targets[i][j] - b[j], -0.5, 0.5);
      bs.push_back(b);
    }
  }
  std::size_t i = 0;
  v.ResetCounters();
  for (auto _ : state) {
    benchmark::DoNotOptimize(motion.IsValid(as[i & 63], bs[i & 63]));
    ++i;
  }
  state.counters["states_per_edge"] =
      static_cast<double>(v.state_checks()) / static_cast<double>(state.iterations());
}
BENCHMARK(BM_ClearanceEdge_Coarse)
    ->ArgsProduct({{1, 2, 3, 4}, {0, 1}})
    ->ArgNames({"coarse", "random"});

// Random edges as a planner asks them (random valid start, up to 0.5 rad per joint toward a
// random state; about half blocked), restricted to the arm's links.
void BM_RandomEdge(benchmark::State& state) {
  const Setup& s = GetSetup();
  RobotStateValidator v = s.MakeValidator(true, 4, 12, state.range(1) != 0);
  DiscreteMotionValidatorParams edge_params;
  edge_params.use_segments = state.range(0) != 0;
  DiscreteMotionValidator motion(v, edge_params);
  const auto targets = s.RandomArmConfigurations(512, 7);
  std::vector<std::vector<double>> starts;
  for (const auto& q : s.RandomArmConfigurations(4000, 8)) {
    if (starts.size() < 256 && v.IsValid(q)) starts.push_back(q);
  }
  std::vector<std::vector<double>> ends;
  for (std::size_t i = 0; i < starts.size(); ++i) {
    std::vector<double> b = starts[i];
    for (std::size_t j = 0; j < b.size(); ++j)
      b[j] += std::clamp(targets[i][j] - b[j], -0.5, 0.5);
    ends.push_back(b);
  }
  std::size_t i = 0, valid = 0;
  v.ResetCounters();
  for (auto _ : state) {
    valid += motion.IsValid(starts[i & 255], ends[i & 255]);
    ++i;
  }
  state.counters["free"] = static_cast<double>(valid) / static_cast<double>(state.iterations());
  state.counters["states_per_edge"] =
      static_cast<double>(v.state_checks()) / static_cast<double>(state.iterations());
}
BENCHMARK(BM_RandomEdge)
    ->Args({1, 1})
    ->Args({1, 0})
    ->Args({0, 0})
    ->ArgNames({"batched", "clearance"});

// The batched free edge for other SegmentValid settings (states checked one by one first, run
// length).
void BM_FreeEdge_0_5rad_Settings(benchmark::State& state) {
  const Setup& s = GetSetup();
  RobotStateValidator v = s.MakeValidator(true, static_cast<std::size_t>(state.range(0)),
                                          static_cast<std::size_t>(state.range(1)));
  DiscreteMotionValidator motion(v);
  const std::vector<double> a(s.chain.size(), 0.0);
  const std::vector<std::vector<double>> ends = FreeHalfRadianEnds(s);
  std::size_t i = 0;
  for (auto _ : state)
    benchmark::DoNotOptimize(motion.IsValid(a, ends[i++ & 63]));
}
BENCHMARK(BM_FreeEdge_0_5rad_Settings)
    ->ArgsProduct({{1, 2, 4}, {4, 8, 12, 16, 25}})
    ->ArgNames({"coarse", "block"});

}  // namespace
}  // namespace ambidex::collision
