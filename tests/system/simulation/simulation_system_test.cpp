// The simulation in its own OS process (`ambidex run scenes/simulation.yaml`), commanded over DDS
// from this test process: velocity tracking of one joint, the others held, the command watchdog,
// the encoder offsets between the robot's joint state and the truth, and a clean exit.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "framework/msgs/messages.hpp"
#include "framework/runtime/graph/graph_loader.hpp"
#include "framework/runtime/graph/graph_model.hpp"
#include "framework/runtime/testing/system_test.hpp"
#include "framework/runtime/transport/publisher.hpp"

namespace ambidex::testing {
namespace {

using namespace std::chrono_literals;
using component::Qos;

constexpr const char* kGraph = "scenes/simulation.yaml";
constexpr const char* kJoint = "elbow_right";
constexpr double kVelocity = 0.2;  // rad/s

/// One received joint state, copied out of the DDS sample.
struct State {
  double t = 0.0;  ///< simulation time [s]
  std::vector<std::string> names;
  std::vector<double> position;
};

State Copy(const ambidex_msgs_JointState& msg) {
  State s;
  s.t = std::chrono::duration<double>(msgs::FromTime(msg.header.stamp)).count();
  for (std::uint32_t i = 0; i < msg.names._length; ++i)
    s.names.emplace_back(msgs::View(msg.names._buffer[i]));
  for (double p : msgs::View(msg.position))
    s.position.push_back(p);
  return s;
}

std::size_t IndexOf(const State& s, const std::string& name) {
  const auto it = std::find(s.names.begin(), s.names.end(), name);
  return static_cast<std::size_t>(it - s.names.begin());
}

/// Collects every sample of `probe` for `duration` (the predicate never finishes early).
std::vector<State> Collect(TopicProbe<ambidex_msgs_JointState>& probe,
                           std::chrono::nanoseconds duration) {
  std::vector<State> out;
  probe.WaitFor(duration, [&](const ambidex_msgs_JointState& m) {
    out.push_back(Copy(m));
    return false;
  });
  return out;
}

/// Collects the samples of `probe` until they span `sim_s` of simulation time (windows in
/// simulation time, not wall time: on a loaded machine the simulation may run below real time).
/// Gives up after a generous wall-clock bound; the caller checks what it got.
std::vector<State> CollectSimTime(TopicProbe<ambidex_msgs_JointState>& probe, double sim_s) {
  std::vector<State> out;
  probe.WaitFor(60s, [&](const ambidex_msgs_JointState& m) {
    out.push_back(Copy(m));
    return out.back().t - out.front().t >= sim_s;
  });
  return out;
}

/// Publishes `kVelocity` for `kJoint` every ~10 ms until the joint states span `sim_s` of
/// simulation time (or a generous wall-clock bound passes), collecting them.
std::vector<State> CommandFor(transport::Publisher<ambidex_msgs_JointVelocityCommand>& pub,
                              TopicProbe<ambidex_msgs_JointState>& probe, double sim_s) {
  msgs::Sample<ambidex_msgs_JointVelocityCommand> cmd;
  msgs::Assign(cmd->names, std::vector<std::string>{kJoint});
  msgs::Assign(cmd->velocity, std::vector<double>{kVelocity});
  std::vector<State> out;
  const auto end = std::chrono::steady_clock::now() + 60s;
  while (std::chrono::steady_clock::now() < end &&
         (out.empty() || out.back().t - out.front().t < sim_s)) {
    pub.Publish(*cmd);
    // ~10 ms between commands, spent reading joint states.
    std::vector<State> got = Collect(probe, 10ms);
    out.insert(out.end(), got.begin(), got.end());
  }
  return out;
}

TEST(SimulationSystem, CommandedFromAnotherProcessTracksStopsAndExitsCleanly) {
  SystemTest st;
  Process& sim =
      st.Run(kGraph, "sim", {"--arg", "urdf=" AMBIDEX_SOURCE_DIR "/robots/armar3/armar3.urdf"});
  auto joint_state = st.Subscribe<ambidex_msgs_JointState>("robot/joint_state", Qos::Reliable(100));
  auto truth = st.Subscribe<ambidex_msgs_JointState>("sim/true_joint_state", Qos::Reliable(100));
  transport::Publisher<ambidex_msgs_JointVelocityCommand> pub(
      st.participant(), "robot/joint_velocity_command", Qos::Reliable(10));

  // The simulation is up: it reads our commands and its joint state reaches us.
  ASSERT_TRUE(pub.WaitForReaders(1, 15s)) << sim.Output();
  std::optional<State> first;
  ASSERT_TRUE(joint_state.WaitFor(15s, [&](const ambidex_msgs_JointState& m) {
    first = Copy(m);
    return true;
  })) << sim.Output();
  const std::size_t n = first->names.size();
  ASSERT_GE(n, 20u) << "hip, arms and head";
  ASSERT_EQ(first->position.size(), n);
  const std::size_t j = IndexOf(*first, kJoint);
  ASSERT_LT(j, n) << kJoint << " not in the joint state";

  // At rest: the reported and the true state of the same instant differ by the encoder offsets.
  std::vector<State> rest = CollectSimTime(joint_state, 0.3);
  std::vector<State> rest_truth = Collect(truth, 50ms);
  ASSERT_GE(rest.size(), 10u) << sim.Output();
  ASSERT_FALSE(rest_truth.empty());
  std::map<double, const State*> truth_at;
  for (const State& s : rest_truth)
    truth_at[s.t] = &s;
  std::vector<std::vector<double>> offsets;  // reported - true, per matched instant
  for (const State& s : rest) {
    const auto it = truth_at.find(s.t);
    if (it == truth_at.end()) continue;
    ASSERT_EQ(it->second->names, s.names);
    std::vector<double> d(n);
    for (std::size_t k = 0; k < n; ++k)
      d[k] = s.position[k] - it->second->position[k];
    offsets.push_back(d);
  }
  ASSERT_GE(offsets.size(), 2u) << "no reported/true pair with the same stamp";
  double mean_abs = 0.0;
  for (std::size_t k = 0; k < n; ++k) {
    mean_abs += std::abs(offsets.front()[k]) / static_cast<double>(n);
    // A calibration offset, not noise: the same at every instant (noise 1e-4, quantum ~1e-4).
    EXPECT_NEAR(offsets.front()[k], offsets.back()[k], 1e-3) << first->names[k];
  }
  EXPECT_GT(mean_abs, 1e-3) << "encoder offsets (std 0.005 rad) missing from the joint state";

  // Command one joint at 100 Hz for 2 s of simulation time.
  const State before = rest.back();
  const std::vector<State> moving = CommandFor(pub, joint_state, 2.0);
  ASSERT_GE(moving.size(), 50u) << sim.Output();
  const State& last = moving.back();
  // Steady-state rate over the window (after a 0.3 s ramp-in), in simulation time.
  const auto a = std::find_if(moving.begin(), moving.end(),
                              [&](const State& s) { return s.t >= moving.front().t + 0.3; });
  ASSERT_NE(a, moving.end());
  ASSERT_GT(last.t - a->t, 0.8) << "the joint states stopped before 2 s of simulation time";
  const double rate = (last.position[j] - a->position[j]) / (last.t - a->t);
  EXPECT_NEAR(rate, kVelocity, 0.2 * kVelocity);
  // Total displacement ~ v * t since the last sample at rest.
  const double moved = last.position[j] - before.position[j];
  EXPECT_NEAR(moved, kVelocity * (last.t - before.t), 0.2 * kVelocity * (last.t - before.t));
  for (std::size_t k = 0; k < n; ++k) {
    if (k == j) continue;
    EXPECT_NEAR(last.position[k], before.position[k], 2e-3) << first->names[k] << " moved";
  }

  // No more commands: the watchdog (0.1 s) stops the joint. Half a second of simulation time
  // to stop, then half a second at rest.
  CollectSimTime(joint_state, 0.5);
  const std::vector<State> stopped = CollectSimTime(joint_state, 0.5);
  ASSERT_GE(stopped.size(), 10u) << sim.Output();
  EXPECT_NEAR(stopped.back().position[j], stopped.front().position[j], 1e-3)
      << "still moving after the commands stopped";
  EXPECT_GT(stopped.back().position[j], before.position[j] + 0.5 * moved);

  EXPECT_EQ(sim.Terminate(), 0) << sim.Output();
}

/// The `ambidex` tool the SystemTest runs too: $AMBIDEX_EXE, else the build tree's.
std::string AmbidexExe() {
  const char* env = std::getenv("AMBIDEX_EXE");
  return env != nullptr && *env != '\0' ? std::string(env) : AMBIDEX_BINARY_DIR "/bin/ambidex";
}

TEST(SimulationSystem, GraphValidates) {
  SystemTest st;
  Process& validate = st.Start("validate", {AmbidexExe(), "graph", "validate",
                                            AMBIDEX_SOURCE_DIR "/scenes/simulation.yaml"});
  EXPECT_EQ(validate.Wait(20s), std::optional<int>(0)) << validate.Output();
}

TEST(SimulationSystem, YamlAndXmlTwinsGiveTheSameModel) {
  std::vector<graph::Diagnostic> yaml_errors, xml_errors;
  const graph::GraphModel yaml =
      graph::LoadGraph(AMBIDEX_SOURCE_DIR "/scenes/simulation.yaml", {}, yaml_errors);
  const graph::GraphModel xml =
      graph::LoadGraph(AMBIDEX_SOURCE_DIR "/scenes/simulation.xml", {}, xml_errors);
  for (const auto& e : yaml_errors)
    ADD_FAILURE() << e.ToString();
  for (const auto& e : xml_errors)
    ADD_FAILURE() << e.ToString();
  ASSERT_TRUE(yaml_errors.empty() && xml_errors.empty());
  EXPECT_EQ(graph::Describe(yaml), graph::Describe(xml));
  ASSERT_EQ(yaml.processes.size(), 1u);
  const graph::ProcessDecl* sim = yaml.FindProcess("sim");
  ASSERT_NE(sim, nullptr);
  ASSERT_EQ(sim->components.size(), 1u);
  EXPECT_EQ(sim->components[0].type, "simulation::Simulation");
  EXPECT_EQ(std::get<double>(sim->components[0].parameters.at("realtime_factor").value), 1.0);
}

}  // namespace
}  // namespace ambidex::testing
