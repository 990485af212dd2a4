// Realtime factor of the simulated ARMAR-III (hip + head + both arms + hands): 1 kHz servo,
// 100 Hz joint velocity command stream, 100 Hz joint state and wrist wrenches. One iteration
// simulates one second; the counter `realtime_factor` is simulated seconds per CPU second.
//   flock /tmp/ambidex-build.lock build-simulation/tests/bench/simulation/simulation_bench
//     --benchmark_repetitions=5 --benchmark_report_aggregates_only=true
#include <benchmark/benchmark.h>

#include <cmath>
#include <filesystem>

#include "components/simulation/hand_contact.hpp"
#include "components/simulation/simulator.hpp"

namespace ambidex::simulation {
namespace {

const std::string kUrdf = AMBIDEX_SOURCE_DIR "/robots/armar3/armar3.urdf";

/// One simulated second with a sinusoidal command stream on every joint.
void SimulateOneSecond(Simulator& sim, Eigen::VectorXd& command) {
  for (int tick = 0; tick < 100; ++tick) {
    const double t = sim.time();
    for (Eigen::Index j = 0; j < command.size(); ++j)
      command[j] = 0.3 * std::sin(2.0 * t + 0.5 * static_cast<double>(j));
    sim.CommandJointVelocities(command);
    sim.Step(0.01);
  }
}

void Run(benchmark::State& state, Simulator& sim) {
  Eigen::VectorXd command = Eigen::VectorXd::Zero(static_cast<Eigen::Index>(sim.num_joints()));
  for (auto _ : state) {
    SimulateOneSecond(sim, command);
    benchmark::DoNotOptimize(sim.joint_state().position.data());
  }
  state.counters["realtime_factor"] =
      benchmark::Counter(static_cast<double>(state.iterations()), benchmark::Counter::kIsRate);
  state.counters["joints"] = static_cast<double>(sim.num_joints());
}

void BM_Armar3Realtime(benchmark::State& state) {
  if (!std::filesystem::exists(kUrdf)) {
    state.SkipWithError("robots/armar3/armar3.urdf missing");
    return;
  }
  Simulator sim(kUrdf);
  Run(state, sim);
}
BENCHMARK(BM_Armar3Realtime)->Unit(benchmark::kMillisecond);

/// Both hands inside an object (a box around each TCP): contact forces are computed at every
/// wrench sample and load both wrist sensors.
void BM_Armar3BothHandsInContact(benchmark::State& state) {
  if (!std::filesystem::exists(kUrdf)) {
    state.SkipWithError("robots/armar3/armar3.urdf missing");
    return;
  }
  SimulatorParams params;
  params.watchdog_s = 0.0;
  Simulator sim(kUrdf, params);
  for (const char* side : {"left", "right"}) {
    SceneBody box;
    box.name = std::string("box_") + side;
    box.shape = geometry::Shape::Box(0.3, 0.3, 0.3);
    box.pose.translation() = sim.TrueLinkPose(std::string("tcp_") + side).translation();
    sim.AddSceneBody(box);
  }
  // Hold still inside the boxes (zero command), so the contact persists.
  for (auto _ : state) {
    for (int tick = 0; tick < 100; ++tick) {
      sim.CommandJointVelocities(
          Eigen::VectorXd::Zero(static_cast<Eigen::Index>(sim.num_joints())));
      sim.Step(0.01);
    }
    benchmark::DoNotOptimize(sim.wrench(0).force.data());
  }
  if (sim.contact_force() <= 0.0) state.SkipWithError("the hands are not in contact");
  state.counters["realtime_factor"] =
      benchmark::Counter(static_cast<double>(state.iterations()), benchmark::Counter::kIsRate);
  state.counters["contact_N"] = sim.contact_force();
}
BENCHMARK(BM_Armar3BothHandsInContact)->Unit(benchmark::kMillisecond);

/// As BM_Armar3BothHandsInContact with the open-hand contact model (hand_contact.hpp: 4 open +
/// 3 closed shapes per hand instead of the URDF's 3) and push_objects on, plus a free object 1 cm
/// ahead of each TCP that the open hand does not touch (pushing checks it every servo tick).
void BM_Armar3OpenHandsInContactPushing(benchmark::State& state) {
  if (!std::filesystem::exists(kUrdf)) {
    state.SkipWithError("robots/armar3/armar3.urdf missing");
    return;
  }
  SimulatorParams params;
  params.watchdog_s = 0.0;
  params.push_objects = true;
  params.hand_contact = Armar3HandContact();
  Simulator sim(kUrdf, params);
  for (const char* side : {"left", "right"}) {
    const Eigen::Isometry3d tcp = sim.TrueLinkPose(std::string("tcp_") + side);
    SceneBody box;
    box.name = std::string("box_") + side;
    box.shape = geometry::Shape::Box(0.3, 0.3, 0.3);
    box.pose.translation() = tcp.translation();  // as in BM_Armar3BothHandsInContact
    sim.AddSceneBody(box);
    SceneBody object;
    object.name = std::string("object_") + side;
    object.shape = geometry::Shape::Box(0.11, 0.18, 0.06);
    object.pose = tcp * Eigen::Translation3d(0.0, 0.0, 0.04);  // its face 1 cm past the TCP
    object.graspable = true;
    object.mass = 0.5;
    sim.AddSceneBody(object);
  }
  for (auto _ : state) {
    for (int tick = 0; tick < 100; ++tick) {
      sim.CommandJointVelocities(
          Eigen::VectorXd::Zero(static_cast<Eigen::Index>(sim.num_joints())));
      sim.Step(0.01);
    }
    benchmark::DoNotOptimize(sim.wrench(0).force.data());
  }
  if (sim.contact_force() <= 0.0) state.SkipWithError("the hands are not in contact");
  state.counters["realtime_factor"] =
      benchmark::Counter(static_cast<double>(state.iterations()), benchmark::Counter::kIsRate);
  state.counters["contact_N"] = sim.contact_force();
}
BENCHMARK(BM_Armar3OpenHandsInContactPushing)->Unit(benchmark::kMillisecond);

}  // namespace
}  // namespace ambidex::simulation
