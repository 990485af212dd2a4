// `ambidex demo --record`: the whole lock-step run in one MCAP file. Every topic the graph writes
// is there, the simulator's truth is marked as ground truth and the robot's own topics are not,
// no joint state is missing, and recording does not change the run (the same trajectory
// checksum as without it).
#include <gtest/gtest.h>

#include <filesystem>
#include <map>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "framework/msgs/cdr.hpp"
#include "framework/msgs/codec.hpp"
#include "framework/recording/mcap/reader.hpp"
#include "tests/support/last_json.hpp"
#include "tests/support/run_tool.hpp"
#include "tests/support/temp_dir.hpp"

namespace ambidex::test {
namespace {

namespace mcap = recording::mcap;
using test_support::LastJson;
using test_support::RunAmbidex;
using test_support::Stderr;

const std::string kKitchen = AMBIDEX_SOURCE_DIR "/scenes/kitchen.yaml";

/// Every message of the file as JSON (decoded with the codec of its schema), per topic.
std::map<std::string, std::vector<nlohmann::json>> DecodeAll(
    const std::string& path, std::map<std::string, mcap::Channel>& channels) {
  std::map<std::uint16_t, std::string> schema_names;
  std::map<std::uint16_t, mcap::Channel> by_id;
  std::map<std::string, std::vector<nlohmann::json>> out;
  mcap::Reader::Visitor v;
  v.schema = [&](const mcap::Schema& s) { schema_names[s.id] = s.name; };
  v.channel = [&](const mcap::Channel& c) {
    by_id[c.id] = c;
    channels[c.topic] = c;
  };
  v.message = [&](const mcap::MessageView& m) {
    const mcap::Channel& c = by_id.at(m.channel_id);
    const msgs::MessageCodec* codec = msgs::FindCodec(schema_names.at(c.schema_id));
    ASSERT_NE(codec, nullptr) << c.topic;
    void* sample = msgs::AllocSample(*codec);
    msgs::DecodeCdr(*codec, m.data, sample);
    out[c.topic].push_back(nlohmann::json::parse(codec->ToJson(sample)));
    msgs::FreeSample(*codec, sample);
  };
  const mcap::ScanResult scan = mcap::Reader(path).Scan(v);
  EXPECT_FALSE(scan.truncated);
  return out;
}

double Seconds(const nlohmann::json& stamp) {
  return stamp["sec"].get<double>() + 1e-9 * stamp["nanosec"].get<double>();
}

TEST(DemoRecord, TheWholeRunIsRecordedWithTheTruthMarkedAndNothingChanged) {
  const auto dir = test_support::TestTempDir();
  const std::string path = (dir / "demo.mcap").string();
  const auto recorded = RunAmbidex(
      "demo " + kKitchen + " --json --report " + (dir / "with").string() + " --record " + path,
      Stderr::kMerge);
  const auto j = LastJson(recorded.out);
  ASSERT_TRUE(j.has_value()) << recorded.out;
  ASSERT_EQ(recorded.exit_code, 0) << recorded.out;

  std::map<std::string, mcap::Channel> channels;
  const auto messages = DecodeAll(path, channels);
  for (const char* topic :
       {"clock", "robot/joint_state", "robot/joint_velocity_command", "robot/wrench_left",
        "robot/hand_command", "robot/hand_state", "sim/true_joint_state", "sim/true_objects",
        "perception/scene", "perception/hand_markers", "planning/plan_request",
        "planning/plan_result", "execution/request", "execution/status", "reactive/compliance",
        "task/status"})
    EXPECT_TRUE(channels.count(topic)) << topic;
  for (const auto& [topic, c] : channels) {
    const bool truth = topic.rfind("sim/", 0) == 0;
    EXPECT_EQ(c.metadata.count("ground_truth") ? c.metadata.at("ground_truth") : "",
              truth ? "true" : "")
        << topic;
  }

  // No joint state missing: the encoder stamps advance by one period from the first to the last.
  const auto& js = messages.at("robot/joint_state");
  ASSERT_GT(js.size(), 100u);
  const double period = Seconds(js[1]["header"]["stamp"]) - Seconds(js[0]["header"]["stamp"]);
  ASSERT_GT(period, 0.0);
  for (std::size_t i = 1; i < js.size(); ++i)
    ASSERT_NEAR(Seconds(js[i]["header"]["stamp"]) - Seconds(js[i - 1]["header"]["stamp"]), period,
                1e-6)
        << "joint state " << i;
  EXPECT_EQ(messages.at("sim/true_joint_state").size(), js.size());
  EXPECT_EQ(messages.at("planning/plan_result").size(), 1u);
  EXPECT_EQ(messages.at("task/status").back()["state"], "succeeded")
      << messages.at("task/status").back().dump();

  // The same run without the recorder: lock-step, so the same world step by step.
  const auto plain = RunAmbidex(
      "demo " + kKitchen + " --json --report " + (dir / "without").string(), Stderr::kMerge);
  const auto k = LastJson(plain.out);
  ASSERT_TRUE(k.has_value()) << plain.out;
  EXPECT_EQ((*k)["trajectory_checksum"], (*j)["trajectory_checksum"]);
}

}  // namespace
}  // namespace ambidex::test
