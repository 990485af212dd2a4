// Determinism of a replay: a demo run is recorded, then its recorded inputs (the clock, the joint
// states, the wrenches, the hand states, the perceived scenes and hand markers) are played into
// scenes/grasp_replay.yaml (planning, execution, reactive layer and task, lock-step), and what
// those four components send is recorded again. Every output message equals the recorded one bit
// for bit, but for what the planner's wall clock measured (its result's stamps and timings, and
// the planning time the task's last status quotes). On a mismatch the test prints the first
// diverging message of the topic.
#include <gtest/gtest.h>

#include <algorithm>
#include <chrono>
#include <filesystem>
#include <map>
#include <optional>
#include <regex>
#include <string>
#include <thread>
#include <vector>

#include <nlohmann/json.hpp>

#include "framework/msgs/cdr.hpp"
#include "framework/msgs/codec.hpp"
#include "framework/recording/component/playback_component.hpp"
#include "framework/recording/mcap/reader.hpp"
#include "framework/recording/recorder.hpp"
#include "framework/runtime/executor/runtime.hpp"
#include "framework/runtime/graph/graph_builder.hpp"
#include "framework/runtime/plugin/component_registry.hpp"
#include "framework/runtime/plugin/plugin_search.hpp"
#include "framework/runtime/transport/participant.hpp"
#include "tests/support/last_json.hpp"
#include "tests/support/run_tool.hpp"
#include "tests/support/temp_dir.hpp"

namespace ambidex::recording {
namespace {

using namespace std::chrono_literals;

const std::string kSource = AMBIDEX_SOURCE_DIR;
const std::vector<std::string> kOutputs = {"planning/plan_request",
                                           "planning/plan_result",
                                           "execution/request",
                                           "execution/status",
                                           "robot/joint_velocity_command",
                                           "reactive/compliance",
                                           "robot/hand_command",
                                           "task/status"};

struct Topic {
  std::string type;
  std::vector<std::vector<std::uint8_t>> messages;
};

std::map<std::string, Topic> ReadTopics(const std::string& path) {
  std::map<std::uint16_t, std::string> schemas;
  std::map<std::uint16_t, std::string> topic_of;
  std::map<std::string, Topic> out;
  mcap::Reader::Visitor v;
  v.schema = [&](const mcap::Schema& s) { schemas[s.id] = s.name; };
  v.channel = [&](const mcap::Channel& c) {
    topic_of[c.id] = c.topic;
    out[c.topic].type = schemas[c.schema_id];
  };
  v.message = [&](const mcap::MessageView& m) {
    out[topic_of.at(m.channel_id)].messages.emplace_back(m.data.begin(), m.data.end());
  };
  mcap::Reader(path).Scan(v);
  return out;
}

/// The message as JSON, without what a wall clock measured: the planner runs on the wall clock
/// (no use_sim_time), so its result's stamps and timings are those of the run, and the task's
/// final status quotes the planning time.
nlohmann::json Comparable(const std::string& topic, const std::string& type,
                          const std::vector<std::uint8_t>& cdr) {
  const msgs::MessageCodec* codec = msgs::FindCodec(type);
  void* sample = msgs::AllocSample(*codec);
  msgs::DecodeCdr(*codec, cdr, sample);
  nlohmann::json j = nlohmann::json::parse(codec->ToJson(sample));
  msgs::FreeSample(*codec, sample);
  if (topic == "planning/plan_result") {
    j.erase("timings");
    j["header"].erase("stamp");
    j["path"]["header"].erase("stamp");
  } else if (topic == "task/status") {
    static const std::regex planning_ms("planning [0-9.]+ ms");
    j["message"] = std::regex_replace(j["message"].get<std::string>(), planning_ms, "planning ms");
  }
  return j;
}

/// Plays `recording` into the replay graph, lock-step, and records the outputs into `output`.
void Replay(const std::string& recording, const std::string& output) {
  plugin::ComponentRegistry registry;
  for (const auto& e : registry.LoadAll(plugin::PluginSearchPath()))
    ADD_FAILURE() << "plugin skipped: " << e.what();
  graph::ArgumentValues args{{"recording", recording}, {"scene", kSource + "/scenes/kitchen.yaml"}};
  const graph::CheckedGraph g =
      graph::LoadAndValidate(kSource + "/scenes/grasp_replay.yaml", args, registry);
  ASSERT_TRUE(g.errors.empty()) << g.errors.front().ToString();
  const auto lease = transport::DomainLease::Acquire();
  component::RuntimeOptions ro;
  ro.domain_id = lease.id();
  ro.process_name = "replay";
  ro.lock_step = true;
  component::Runtime runtime(ro);
  graph::AddComponents(g.model, "", registry, runtime);
  auto* playback = dynamic_cast<PlaybackComponent*>(runtime.Find("playback"));
  ASSERT_NE(playback, nullptr);

  transport::Participant participant(lease.id());
  RecorderOptions options;
  options.topics = kOutputs;
  Recorder recorder(participant, output, options);
  ASSERT_TRUE(runtime.ConfigureAll());
  ASSERT_TRUE(recorder.WaitForTopics(kOutputs, 30s));
  std::atomic<bool> stop{false};
  std::thread recording_thread([&] { recorder.Run([&] { return stop.load(); }); });
  ASSERT_TRUE(runtime.ActivateAll());
  EXPECT_TRUE(runtime.Spin(120s, [&] { return playback->finished(); }));
  std::this_thread::sleep_for(300ms);  // the last step's samples reach the recorder
  stop = true;
  recording_thread.join();
  recorder.Close();
  runtime.DeactivateAll();
  runtime.ShutdownAll();
}

TEST(ReplayDeterminism, TheRecordedInputsReproduceEveryOutputBitForBit) {
  const auto dir = test_support::TestTempDir();
  const std::string original = (dir / "original.mcap").string();
  const auto demo =
      test_support::RunAmbidex("demo " + kSource + "/scenes/kitchen.yaml --json --report " +
                                   (dir / "report").string() + " --record " + original,
                               test_support::Stderr::kMerge);
  ASSERT_EQ(demo.exit_code, 0) << demo.out;
  const std::string replayed = (dir / "replayed.mcap").string();
  Replay(original, replayed);

  const auto a = ReadTopics(original);
  const auto b = ReadTopics(replayed);
  for (const std::string& topic : kOutputs) {
    SCOPED_TRACE(topic);
    ASSERT_TRUE(a.count(topic) && b.count(topic));
    const Topic& ta = a.at(topic);
    const Topic& tb = b.at(topic);
    // Either recording may end a few steps later than the other (a recorder stops while its graph
    // still runs): compare what both hold, which the task's status below shows is the whole grasp.
    const std::size_t n = std::min(ta.messages.size(), tb.messages.size());
    EXPECT_GT(n, 0u);
    for (std::size_t i = 0; i < n; ++i) {
      if (ta.messages[i] == tb.messages[i]) continue;
      const auto ja = Comparable(topic, ta.type, ta.messages[i]);
      const auto jb = Comparable(topic, tb.type, tb.messages[i]);
      ASSERT_EQ(ja, jb) << "message " << i << " of " << n << " is the first to differ";
    }
    if (topic == "task/status") {  // the compared messages run up to the lift
      ASSERT_GT(n, 1u);
      EXPECT_EQ(Comparable(topic, ta.type, ta.messages[n - 1])["state"], "succeeded");
    }
  }
}

}  // namespace
}  // namespace ambidex::recording
