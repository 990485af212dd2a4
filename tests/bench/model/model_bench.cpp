/// Forward kinematics and Jacobians of ARMAR-III's 10-joint hip + right-arm chain (base_link ->
/// tcp_right), against orocos-kdl's ChainFkSolverPos_recursive / ChainJntToJacSolver on the
/// same chain when KDL is available. Configurations cycle through a pool of random ones so
/// nothing is constant-folded.
/// Run: model_bench --benchmark_repetitions=10 --benchmark_report_aggregates_only=true
#include <random>
#include <string>
#include <vector>

#include <benchmark/benchmark.h>

#include "framework/robotics/model/chain.hpp"
#include "framework/robotics/model/kinematic_tree.hpp"

#ifdef AMBIDEX_HAVE_KDL
#include <kdl/chain.hpp>
#include <kdl/chainfksolverpos_recursive.hpp>
#include <kdl/chainjnttojacsolver.hpp>

#include "tests/bench/peers/kdl_chain.hpp"
#endif

namespace {

using ambidex::model::Chain;
using ambidex::model::KinematicTree;

struct Fixture {
  KinematicTree tree = KinematicTree::FromUrdfFile(AMBIDEX_SOURCE_DIR "/robots/armar3/armar3.urdf");
  Chain chain = Chain::FromLinks(tree, "base_link", "tcp_right");
  std::vector<Eigen::VectorXd> full;   // full configurations
  std::vector<Eigen::VectorXd> local;  // the chain's entries of the same configurations

  Fixture() {
    std::mt19937 rng(1);
    for (int i = 0; i < 256; ++i) {
      Eigen::VectorXd q(tree.num_dofs());
      for (int d = 0; d < tree.num_dofs(); ++d) {
        q[d] = std::uniform_real_distribution<double>(tree.lower_limits()[d],
                                                      tree.upper_limits()[d])(rng);
      }
      Eigen::VectorXd qc(chain.size());
      chain.Gather(q, qc);
      full.push_back(q);
      local.push_back(qc);
    }
  }
};

const Fixture& F() {
  static const Fixture f;
  return f;
}

void BM_ChainTipPose(benchmark::State& state) {
  const Fixture& f = F();
  size_t i = 0;
  for (auto _ : state) {
    Eigen::Isometry3d t = f.chain.TipPose(f.local[i++ & 255]);
    benchmark::DoNotOptimize(t);
  }
}
BENCHMARK(BM_ChainTipPose);

void BM_ChainJacobian(benchmark::State& state) {
  const Fixture& f = F();
  Eigen::Matrix<double, 6, Eigen::Dynamic> j(6, f.chain.size());
  Eigen::Isometry3d tip;
  size_t i = 0;
  for (auto _ : state) {
    f.chain.Jacobian(f.local[i++ & 255], j, &tip);
    benchmark::DoNotOptimize(j.data());
    benchmark::ClobberMemory();
  }
}
BENCHMARK(BM_ChainJacobian);

void BM_TreeFkAllLinks(benchmark::State& state) {
  const Fixture& f = F();
  std::vector<Eigen::Isometry3d> poses(f.tree.num_links());
  size_t i = 0;
  for (auto _ : state) {
    f.tree.ForwardKinematics(f.full[i++ & 255], poses);
    benchmark::DoNotOptimize(poses.data());
    benchmark::ClobberMemory();
  }
  state.counters["links"] = f.tree.num_links();
}
BENCHMARK(BM_TreeFkAllLinks);

void BM_TreeFkSubChain(benchmark::State& state) {
  const Fixture& f = F();
  std::vector<Eigen::Isometry3d> poses(f.tree.num_links());
  f.tree.ForwardKinematics(f.full[0], poses);
  size_t i = 0;
  for (auto _ : state) {
    f.tree.ForwardKinematics(f.chain, f.full[i++ & 255], poses);
    benchmark::DoNotOptimize(poses.data());
    benchmark::ClobberMemory();
  }
  state.counters["links"] = static_cast<double>(f.chain.path_links().size());
}
BENCHMARK(BM_TreeFkSubChain);

void BM_TreeJacobianFromPoses(benchmark::State& state) {
  const Fixture& f = F();
  std::vector<Eigen::Isometry3d> poses(f.tree.num_links());
  Eigen::Matrix<double, 6, Eigen::Dynamic> j(6, f.chain.size());
  f.tree.ForwardKinematics(f.full[0], poses);
  for (auto _ : state) {
    f.tree.Jacobian(f.chain, f.chain.tip_link(), poses, j);
    benchmark::DoNotOptimize(j.data());
    benchmark::ClobberMemory();
  }
}
BENCHMARK(BM_TreeJacobianFromPoses);

#ifdef AMBIDEX_HAVE_KDL
/// The same chain as a KDL::Chain (kdl_parser's construction, shared with the IK peer).
using ambidex::bench_peers::ToKdl;

struct KdlFixture {
  KDL::Chain chain = ToKdl(F().tree, F().chain);
  std::vector<KDL::JntArray> q;
  KdlFixture() {
    for (const auto& l : F().local) {
      KDL::JntArray a(l.size());
      for (int k = 0; k < l.size(); ++k)
        a(k) = l[k];
      q.push_back(a);
    }
  }
};

const KdlFixture& K() {
  static const KdlFixture k;
  return k;
}

void BM_KdlFkPosRecursive(benchmark::State& state) {
  const KdlFixture& k = K();
  KDL::ChainFkSolverPos_recursive solver(k.chain);
  KDL::Frame out;
  // Sanity: the peer computes the same pose.
  solver.JntToCart(k.q[0], out);
  const Eigen::Isometry3d ours = F().chain.TipPose(F().local[0]);
  if ((Eigen::Vector3d(out.p.x(), out.p.y(), out.p.z()) - ours.translation()).norm() > 1e-9) {
    state.SkipWithError("KDL and Ambidex disagree");
    return;
  }
  size_t i = 0;
  for (auto _ : state) {
    solver.JntToCart(k.q[i++ & 255], out);
    benchmark::DoNotOptimize(out);
  }
}
BENCHMARK(BM_KdlFkPosRecursive);

void BM_KdlJntToJac(benchmark::State& state) {
  const KdlFixture& k = K();
  KDL::ChainJntToJacSolver solver(k.chain);
  KDL::Jacobian jac(k.chain.getNrOfJoints());
  size_t i = 0;
  for (auto _ : state) {
    solver.JntToJac(k.q[i++ & 255], jac);
    benchmark::DoNotOptimize(jac.data.data());
    benchmark::ClobberMemory();
  }
}
BENCHMARK(BM_KdlJntToJac);
#endif

}  // namespace
