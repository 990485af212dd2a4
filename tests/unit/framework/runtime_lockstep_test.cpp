// Lock-step execution (RuntimeOptions::lock_step): a small simulated graph on one runtime gives
// the same message sequence on every run. The graph has what makes the free-running demo vary:
// a clock driver stepping on a wall-clock timer ("sim": publishes the clock and a state sample
// per step, integrates the commands it receives), a relay hop between components, a controller
// on simulation time that commands from the latest samples it has seen, and a "planner" whose
// job runs in the TBB arena for a random wall-clock time before its result reaches the
// controller. Free-running, what each control tick sees depends on thread timing (allowed to
// differ); in lock-step the whole record is bit-identical across runs.
#include <gtest/gtest.h>

#include <chrono>
#include <cstdint>
#include <memory>
#include <random>
#include <thread>
#include <vector>

#include "framework/msgs/messages.hpp"
#include "framework/runtime/executor/async_job.hpp"
#include "framework/runtime/executor/runtime.hpp"
#include "tests/unit/framework/probe_component.hpp"

namespace ambidex::test {
namespace {

using namespace std::chrono_literals;
using component::OutputPort;
using component::Qos;
using component::Runtime;

constexpr std::uint64_t kSteps = 120;
constexpr auto kStep = 10ms;  // simulated time per step

std::chrono::nanoseconds SimTime(std::uint64_t step) {
  return std::chrono::nanoseconds(kStep) * static_cast<std::int64_t>(step);
}

ambidex_msgs_Counter Count(std::uint64_t seq, std::chrono::nanoseconds stamp) {
  ambidex_msgs_Counter c{};
  c.seq = seq;
  c.stamp = msgs::ToTime(stamp);
  return c;
}

/// What the run produced, in the order it happened.
struct Record {
  std::vector<std::uint64_t> sim;         ///< (step, command) pairs as the sim received them
  std::vector<std::uint64_t> controller;  ///< per tick: sim time, state, relayed state, plan
  std::uint64_t steps = 0;                ///< executor_stats().steps
  int plans = 0;
};

Record RunGraph(bool lock_step) {
  auto lease = transport::DomainLease::Acquire();
  Runtime runtime({.domain_id = lease.id(),
                   .status_topic = "",
                   .clock_topic = "ls_clock",
                   .executor_thread = false,
                   .lock_step = lock_step});
  Record rec;

  // The clock driver: a 1 ms wall timer, 10 ms of simulated time per step.
  auto& sim = static_cast<Probe&>(runtime.AddComponent(std::make_unique<Probe>(Options("sim"))));
  const auto clock_out =
      sim.DeclareOutputPort<ambidex_msgs_Clock>("clock", "ls_clock", Qos::BestEffort(1));
  const auto state_out =
      sim.DeclareOutputPort<ambidex_msgs_Counter>("state", "ls_state", Qos::Reliable(10));
  std::uint64_t step = 0, calls = 0, integral = 1;
  sim.DeclareInputPort<ambidex_msgs_Counter>("command", "ls_command", Qos::Reliable(10),
                                             [&](const ambidex_msgs_Counter& m) {
                                               rec.sim.push_back(step);
                                               rec.sim.push_back(m.seq);
                                               integral = integral * 31 + m.seq;
                                             });
  sim.DeclarePeriodic(1ms, [&] {
    ++calls;
    if (step == kSteps) return;
    ++step;
    ambidex_msgs_Clock clock{};
    clock.sim_time = msgs::ToTime(SimTime(step));
    clock_out.Publish(clock);
    state_out.Publish(Count(integral % 1000003, SimTime(step)));
  });

  // A relay hop on the executor (no clock).
  auto& relay =
      static_cast<Probe&>(runtime.AddComponent(std::make_unique<Probe>(Options("relay"))));
  const auto relay_out =
      relay.DeclareOutputPort<ambidex_msgs_Counter>("out", "ls_relay", Qos::Reliable(10));
  relay.DeclareInputPort<ambidex_msgs_Counter>(
      "in", "ls_state", Qos::Reliable(10),
      [&](const ambidex_msgs_Counter& m) { relay_out.Publish(Count(m.seq * 7 + 3, {})); });

  // The planner: the state sample of every 100 ms starts a job of 0.2-3 ms of wall time (different
  // on every run) whose result is published when it is posted back.
  auto& planner =
      static_cast<Probe&>(runtime.AddComponent(std::make_unique<Probe>(Options("planner"))));
  const auto plan_out =
      planner.DeclareOutputPort<ambidex_msgs_Counter>("plan", "ls_plan", Qos::Reliable(10));
  std::shared_ptr<component::AsyncJob> job;
  std::random_device entropy;
  planner.DeclareInputPort<ambidex_msgs_Counter>(
      "state", "ls_state", Qos::Reliable(10), [&](const ambidex_msgs_Counter& m) {
        if (job && !job->done()) return;
        if (msgs::FromTime(m.stamp) % (10 * kStep) != std::chrono::nanoseconds(0)) return;
        const std::uint64_t input = m.seq;
        const auto sleep = std::chrono::microseconds(200 + entropy() % 2800);
        auto result = std::make_shared<std::uint64_t>(0);
        job = planner.RunAsync(
            [input, sleep, result](const component::CancelToken&) {
              std::this_thread::sleep_for(sleep);
              *result = input * 1315423911u % 1000003;
            },
            [&, result](std::exception_ptr) {
              ++rec.plans;
              plan_out.Publish(Count(*result, {}));
            });
      });

  // The controller on simulation time: a 20 ms tick commanding from what it has seen.
  component::ComponentOptions co = Options("controller");
  co.parameters["use_sim_time"] = true;
  auto& controller = static_cast<Probe&>(runtime.AddComponent(std::make_unique<Probe>(co)));
  const auto command_out = controller.DeclareOutputPort<ambidex_msgs_Counter>(
      "command", "ls_command", Qos::Reliable(10));
  std::uint64_t state = 0, relayed = 0, plan = 0;
  controller.DeclareInputPort<ambidex_msgs_Counter>(
      "state", "ls_state", Qos::Reliable(10),
      [&](const ambidex_msgs_Counter& m) { state = m.seq; });
  controller.DeclareInputPort<ambidex_msgs_Counter>(
      "relay", "ls_relay", Qos::Reliable(10),
      [&](const ambidex_msgs_Counter& m) { relayed = m.seq; });
  controller.DeclareInputPort<ambidex_msgs_Counter>(
      "plan", "ls_plan", Qos::Reliable(10), [&](const ambidex_msgs_Counter& m) { plan = m.seq; });
  controller.DeclarePeriodic(20ms, [&] {
    const auto now = static_cast<std::uint64_t>(controller.Now().count());
    for (std::uint64_t v : {now, state, relayed, plan})
      rec.controller.push_back(v);
    command_out.Publish(Count((state + relayed + plan) % 1000, {}));
  });

  EXPECT_TRUE(runtime.ConfigureAll());
  EXPECT_TRUE(runtime.ActivateAll());
  // Until the driver was called once more after its last step (in lock-step: the graph was
  // quiescent after step kSteps, so everything of that step has been handled). The bound is
  // generous for a loaded machine; nothing is asserted on time.
  const auto deadline = std::chrono::steady_clock::now() + 60s;
  while (calls <= kSteps && std::chrono::steady_clock::now() < deadline)
    runtime.SpinOnce(10ms);
  if (job) job->Wait();
  rec.steps = runtime.executor_stats().steps;
  runtime.DeactivateAll();
  runtime.ShutdownAll();
  return rec;
}

TEST(LockStep, TheSameGraphGivesTheSameMessageSequenceOnEveryRun) {
  const Record first = RunGraph(/*lock_step=*/true);
  ASSERT_EQ(first.steps, kSteps + 1) << "the driver steps only through the lock-step hook";
  // Every 20 ms tick of the 1.2 s run, each with a command the sim received before its next step.
  EXPECT_EQ(first.controller.size(), 4 * kSteps / 2);
  EXPECT_EQ(first.sim.size(), 2 * kSteps / 2);
  EXPECT_GE(first.plans, 10) << "planner results reached the controller";
  // The controller saw the state of the very step whose clock woke it, and its relay hop.
  for (std::size_t i = 0; i + 3 < first.controller.size(); i += 4) {
    EXPECT_EQ(first.controller[i], (i / 4 + 1) * 20'000'000u) << "tick " << i / 4;
    EXPECT_EQ(first.controller[i + 2], first.controller[i + 1] * 7 + 3) << "tick " << i / 4;
  }
  // The sim received each command before it stepped again: at the tick's own step.
  for (std::size_t i = 0; i + 1 < first.sim.size(); i += 2)
    EXPECT_EQ(first.sim[i], (i / 2 + 1) * 2) << "command " << i / 2;
  const Record second = RunGraph(/*lock_step=*/true);
  EXPECT_EQ(second.plans, first.plans);
  EXPECT_EQ(first.sim, second.sim) << "lock-step runs differ in what the sim received";
  EXPECT_EQ(first.controller, second.controller)
      << "lock-step runs differ in what the controller saw";
}

TEST(LockStep, FreeRunningTheSameGraphStillRuns) {
  // Free-running, the driver is an ordinary periodic callback and what each tick sees depends
  // on timing, so the record may differ from run to run; it only has to run.
  const Record r = RunGraph(/*lock_step=*/false);
  EXPECT_EQ(r.steps, 0u);
  EXPECT_FALSE(r.controller.empty());
  EXPECT_FALSE(r.sim.empty());
}

}  // namespace
}  // namespace ambidex::test
