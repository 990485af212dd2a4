// Recording and replay of DDS topics: what is recorded is the bytes the writer sent, a replay
// delivers the same samples and re-recording it gives the same bytes, a recorder killed with
// SIGKILL leaves every complete chunk readable, and an independent reader (@mcap/core with
// Foxglove's OMG IDL decoder, under Node.js) reads our files from their stored schemas alone.
#include <gtest/gtest.h>
#include <signal.h>

#include <algorithm>
#include <array>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <memory>
#include <string>
#include <thread>
#include <vector>

#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include "framework/msgs/cdr.hpp"
#include "framework/msgs/codec.hpp"
#include "framework/msgs/messages.hpp"
#include "framework/recording/mcap/reader.hpp"
#include "framework/recording/player.hpp"
#include "framework/recording/recorder.hpp"
#include "framework/runtime/testing/system_test.hpp"
#include "framework/runtime/transport/publisher.hpp"

namespace ambidex::recording {
namespace {

using namespace std::chrono_literals;
using component::Qos;
using testing::SystemTest;

constexpr const char* kTopic = "joint_states";

/// The i-th joint state the tests publish: three joints whose values and names depend on i.
void FillJointState(int i, ambidex_msgs_JointState& js) {
  js.header.stamp = msgs::ToTime(std::chrono::milliseconds(i));
  msgs::SetString(js.header.frame_id, i % 2 ? "odd" : "even");
  msgs::Assign(js.names, std::vector<std::string>{"hip", "shoulder", "elbow_" + std::to_string(i)});
  msgs::Assign(js.position, std::vector<double>{0.001 * i, -0.5 + 1e-6 * i, 1.0 / (i + 1)});
  msgs::Assign(js.velocity, std::vector<double>{0.0, 0.25, -0.125 * i});
}

const msgs::MessageCodec& JointStateCodec() {
  return *msgs::FindCodec("ambidex::msgs::JointState");
}

/// Records `topics` from a second participant of the test's domain, in the calling thread.
class InProcessRecorder {
 public:
  InProcessRecorder(SystemTest& st, const std::string& path, std::vector<std::string> topics,
                    mcap::Compression compression = mcap::Compression::kZstd)
      : participant_(st.domain_id()), recorder_(participant_, path, Options(topics, compression)) {}

  /// Discovers until every topic has a reader.
  bool WaitForTopics(std::size_t n, std::chrono::nanoseconds timeout) {
    const auto deadline = std::chrono::steady_clock::now() + timeout;
    while (recorder_.topics().size() < n) {
      if (std::chrono::steady_clock::now() > deadline) return false;
      recorder_.Discover();
      std::this_thread::sleep_for(5ms);
    }
    return true;
  }
  /// Polls until `n` messages are in the file.
  bool WaitForMessages(std::uint64_t n, std::chrono::nanoseconds timeout) {
    const auto deadline = std::chrono::steady_clock::now() + timeout;
    while (recorder_.statistics().message_count < n) {
      if (std::chrono::steady_clock::now() > deadline) return false;
      recorder_.Poll();
      std::this_thread::sleep_for(1ms);
    }
    return true;
  }
  Recorder& recorder() { return recorder_; }

 private:
  static RecorderOptions Options(std::vector<std::string> topics, mcap::Compression c) {
    RecorderOptions o;
    o.topics = std::move(topics);
    o.writer.compression = c;
    o.writer.chunk_size = 4096;
    return o;
  }
  transport::Participant participant_;
  Recorder recorder_;
};

struct Recorded {
  std::vector<std::vector<std::uint8_t>> data;
  std::vector<mcap::Channel> channels;
  std::vector<mcap::Schema> schemas;
};

Recorded ReadBack(const std::string& path) {
  Recorded r;
  mcap::Reader::Visitor v;
  v.schema = [&](const mcap::Schema& s) { r.schemas.push_back(s); };
  v.channel = [&](const mcap::Channel& c) { r.channels.push_back(c); };
  v.message = [&](const mcap::MessageView& m) {
    r.data.emplace_back(m.data.begin(), m.data.end());
  };
  mcap::Reader(path).Scan(v);
  return r;
}

std::string TempPath(const SystemTest& st, const std::string& name) {
  return (std::filesystem::path(st.log_dir()) / name).string();
}

constexpr int kCount = 300;

TEST(Recording, StoresTheWireBytesAndAReplayDeliversTheSameSamples) {
  SystemTest st;
  const std::string first = TempPath(st, "first.mcap");
  const auto& codec = JointStateCodec();
  std::vector<std::string> sent_json;
  std::vector<std::vector<std::uint8_t>> sent_cdr;
  {
    InProcessRecorder rec(st, first, {kTopic});
    transport::Publisher<ambidex_msgs_JointState> pub(st.participant(), kTopic,
                                                      Qos::Reliable(1000));
    ASSERT_TRUE(rec.WaitForTopics(1, 30s));
    ASSERT_TRUE(pub.WaitForReaders(1, 30s));
    msgs::Sample<ambidex_msgs_JointState> js;
    for (int i = 0; i < kCount; ++i) {
      FillJointState(i, js.get());
      pub.Publish(js.get());
      sent_json.push_back(codec.ToJson(&js.get()));
      sent_cdr.push_back(msgs::EncodeCdr(codec, &js.get()));
      if (i % 50 == 0) rec.recorder().Poll();
    }
    ASSERT_TRUE(rec.WaitForMessages(kCount, 30s));
    rec.recorder().Close();
  }
  const Recorded r = ReadBack(first);
  ASSERT_EQ(r.schemas.size(), 1u);
  EXPECT_EQ(r.schemas[0].name, "ambidex::msgs::JointState");
  EXPECT_EQ(r.schemas[0].encoding, "omgidl");
  ASSERT_EQ(r.channels.size(), 1u);
  EXPECT_EQ(r.channels[0].topic, kTopic);
  EXPECT_EQ(r.channels[0].message_encoding, "cdr");
  EXPECT_EQ(r.channels[0].metadata.at("reliability"), "reliable");
  EXPECT_EQ(r.channels[0].metadata.at("history_depth"), "1000");
  ASSERT_EQ(r.data.size(), static_cast<std::size_t>(kCount));
  for (int i = 0; i < kCount; ++i) {
    // The bytes Cyclone's writer put on the wire: what EncodeCdr makes of the same sample.
    EXPECT_EQ(r.data[i], sent_cdr[i]) << i;
    msgs::Sample<ambidex_msgs_JointState> back;
    msgs::DecodeCdr(codec, r.data[i], &back.get());
    EXPECT_EQ(codec.ToJson(&back.get()), sent_json[i]) << i;
  }

  // Replay it to a probe while a second recorder records the replay.
  const std::string second = TempPath(st, "second.mcap");
  InProcessRecorder rec(st, second, {kTopic});
  transport::Participant player_participant(st.domain_id());
  Player player(player_participant, first, {0.0, {}, false});
  EXPECT_EQ(player.message_count(), static_cast<std::size_t>(kCount));
  auto probe = st.Subscribe<ambidex_msgs_JointState>(kTopic, Qos::Reliable(1000));
  ASSERT_TRUE(rec.WaitForTopics(1, 30s));
  ASSERT_TRUE(player.WaitForReaders(2, 30s));
  EXPECT_EQ(player.Play([] { return false; }), static_cast<std::uint64_t>(kCount));
  int received = 0;
  EXPECT_TRUE(probe.WaitFor(30s, [&](const ambidex_msgs_JointState& js) {
    EXPECT_EQ(codec.ToJson(&js), sent_json[static_cast<std::size_t>(received)]) << received;
    return ++received == kCount;
  })) << received;
  ASSERT_TRUE(rec.WaitForMessages(kCount, 30s));
  rec.recorder().Close();
  const Recorded again = ReadBack(second);
  ASSERT_EQ(again.data.size(), r.data.size());
  for (std::size_t i = 0; i < r.data.size(); ++i)
    EXPECT_EQ(again.data[i], r.data[i]) << "replayed message " << i << " differs";
  EXPECT_EQ(again.channels[0].metadata, r.channels[0].metadata);
}

std::string AmbidexExe() {
  const char* env = std::getenv("AMBIDEX_EXE");
  return env ? env : AMBIDEX_BINARY_DIR "/bin/ambidex";
}

/// Starts `ambidex record` on the test's domain and publishes kCount joint states to it.
testing::Process& RecordWithTheTool(SystemTest& st, const std::string& path,
                                    transport::Publisher<ambidex_msgs_JointState>& pub) {
  testing::Process& rec =
      st.Start("record", {AmbidexExe(), "record", "--topics", kTopic, "--domain",
                          std::to_string(st.domain_id()), "--chunk-size", "1024", "--compression",
                          "lz4", "-o", path});
  EXPECT_TRUE(pub.WaitForReaders(1, 60s)) << rec.Output();
  msgs::Sample<ambidex_msgs_JointState> js;
  for (int i = 0; i < kCount; ++i) {
    FillJointState(i, js.get());
    pub.Publish(js.get());
  }
  // Every sample is in the recorder's reader once acknowledged (reliable, a deep history).
  EXPECT_TRUE(pub.WaitForAcks(60s)) << rec.Output();
  return rec;
}

/// Waits until the file at `path` holds at least `bytes` bytes (chunks reach it as they close).
bool WaitForFileSize(const std::string& path, std::uintmax_t bytes, std::chrono::nanoseconds t) {
  const auto deadline = std::chrono::steady_clock::now() + t;
  std::error_code ec;
  while (std::filesystem::file_size(path, ec) < bytes || ec) {
    if (std::chrono::steady_clock::now() > deadline) return false;
    std::this_thread::sleep_for(10ms);
  }
  return true;
}

TEST(Recording, ARecorderKilledMidRecordingLeavesEveryCompleteChunk) {
  SystemTest st;
  const std::string path = TempPath(st, "killed.mcap");
  transport::Publisher<ambidex_msgs_JointState> pub(st.participant(), kTopic, Qos::Reliable(1000));
  testing::Process& rec = RecordWithTheTool(st, path, pub);
  // About 140 bytes a message: kCount messages fill some 40 one-kilobyte chunks; wait for a few
  // of them to reach the file.
  ASSERT_TRUE(WaitForFileSize(path, 4 * 1024, 60s)) << rec.Output();
  rec.Signal(SIGKILL);
  ASSERT_TRUE(rec.Wait(30s).has_value());

  const mcap::Reader reader(path);
  EXPECT_FALSE(reader.ReadSummary().has_value());
  const auto& codec = JointStateCodec();
  std::uint32_t next = 0;
  mcap::Reader::Visitor v;
  v.message = [&](const mcap::MessageView& m) {
    EXPECT_EQ(m.sequence, next);  // no gap: complete chunks hold consecutive messages
    msgs::Sample<ambidex_msgs_JointState> js;
    msgs::DecodeCdr(codec, m.data, &js.get());
    msgs::Sample<ambidex_msgs_JointState> expected;
    FillJointState(static_cast<int>(next), expected.get());
    EXPECT_EQ(codec.ToJson(&js.get()), codec.ToJson(&expected.get())) << next;
    ++next;
  };
  const mcap::ScanResult scan = reader.Scan(v);
  EXPECT_TRUE(scan.truncated);
  EXPECT_GE(scan.chunks, 5u);
  EXPECT_GE(next, 50u);
  EXPECT_LE(scan.valid_bytes, reader.file_size());
}

TEST(Recording, SigtermClosesTheFileWithEveryMessage) {
  SystemTest st;
  const std::string path = TempPath(st, "terminated.mcap");
  transport::Publisher<ambidex_msgs_JointState> pub(st.participant(), kTopic, Qos::Reliable(1000));
  testing::Process& rec = RecordWithTheTool(st, path, pub);
  // Every sample is in the recorder's reader or file; its last poll on SIGTERM takes the rest.
  EXPECT_EQ(rec.Terminate(30s), 0) << rec.Output();
  const mcap::Reader reader(path);
  const auto summary = reader.ReadSummary();
  ASSERT_TRUE(summary.has_value());
  EXPECT_EQ(summary->statistics.message_count, static_cast<std::uint64_t>(kCount)) << rec.Output();
  const mcap::ScanResult scan = reader.Scan({});
  EXPECT_FALSE(scan.truncated);
  EXPECT_EQ(scan.messages, static_cast<std::uint64_t>(kCount));
}

void SetObject(ambidex_msgs_ObjectPose& o, const char* name, std::array<double, 3> position,
               ambidex_msgs_ShapeKind kind, std::vector<double> dimensions) {
  msgs::SetString(o.name, name);
  std::copy(position.begin(), position.end(), o.pose.position);
  o.pose.orientation[3] = 1.0;
  o.shape.kind = kind;
  msgs::Assign(o.shape.dimensions, dimensions);
}

/// A scene: sequences of appendable structs, an enum, fixed arrays, nested strings.
void FillScene(ambidex_msgs_Scene& scene) {
  msgs::SetString(scene.header.frame_id, "world");
  auto obstacles = msgs::Resize(scene.obstacles, 2);
  SetObject(obstacles[0], "table", {1, 2, 3}, ambidex_msgs_SHAPE_BOX, {1.2, 0.8, 0.05});
  SetObject(obstacles[1], "shelf", {0, 1, 0}, ambidex_msgs_SHAPE_CYLINDER, {0.05, 0.4});
  SetObject(scene.target, "cup", {0.5, 0, 1}, ambidex_msgs_SHAPE_CYLINDER, {0.04, 0.1});
  auto eefs = msgs::Resize(scene.grasps, 1);
  msgs::SetString(eefs[0].eef, "right");
  auto grasps = msgs::Resize(eefs[0].grasps, 2);
  msgs::SetString(grasps[0].name, "top");
  grasps[0].pose.orientation[0] = 1.0;
  msgs::SetString(grasps[1].name, "side");
  grasps[1].pose.position[0] = 0.1;
  grasps[1].pose.orientation[3] = 1.0;
}

std::string RunCapture(const std::string& command, int& status) {
  std::string out;
  FILE* pipe = ::popen(command.c_str(), "r");
  if (pipe == nullptr) return out;
  char buffer[4096];
  while (std::size_t n = std::fread(buffer, 1, sizeof buffer, pipe))
    out.append(buffer, n);
  status = ::pclose(pipe);
  return out;
}

TEST(Recording, AnIndependentReaderDecodesTheFileFromItsSchemas) {
  const std::string dir = AMBIDEX_SOURCE_DIR "/tests/interop/mcap";
  ASSERT_TRUE(std::filesystem::exists(dir + "/node_modules/@mcap/core"))
      << "the npm packages are missing: tools/scripts/test.sh installs them "
         "(tools/scripts/install-js.sh)";
  SystemTest st;
  const std::string path = TempPath(st, "interop.mcap");
  {
    InProcessRecorder rec(st, path, {kTopic, "counter", "scene"}, mcap::Compression::kZstd);
    transport::Publisher<ambidex_msgs_JointState> pub(st.participant(), kTopic,
                                                      Qos::Reliable(1000));
    transport::Publisher<ambidex_msgs_Counter> counter(st.participant(), "counter",
                                                       Qos::Latched(5));
    transport::Publisher<ambidex_msgs_Scene> scene(st.participant(), "scene", Qos::Latched(1));
    msgs::Sample<ambidex_msgs_Scene> scene_sample;
    FillScene(scene_sample.get());
    ASSERT_TRUE(rec.WaitForTopics(3, 30s));
    ASSERT_TRUE(pub.WaitForReaders(1, 30s));
    ASSERT_TRUE(counter.WaitForReaders(1, 30s));
    ASSERT_TRUE(scene.WaitForReaders(1, 30s));
    scene.Publish(scene_sample.get());
    msgs::Sample<ambidex_msgs_JointState> js;
    for (int i = 0; i < kCount; ++i) {
      FillJointState(i, js.get());
      pub.Publish(js.get());
      if (i % 10 == 0) {
        ambidex_msgs_Counter c{};
        c.seq = static_cast<std::uint64_t>(i);
        counter.Publish(c);
      }
    }
    ASSERT_TRUE(rec.WaitForMessages(kCount + kCount / 10 + 1, 30s));
    rec.recorder().Close();
  }
  int status = -1;
  const std::string out =
      RunCapture(fmt::format("node {}/read_recording.mjs '{}' 2>&1", dir, path), status);
  ASSERT_EQ(status, 0) << out;
  const auto json = nlohmann::json::parse(out);
  constexpr int kMessages = kCount + kCount / 10 + 1;
  EXPECT_EQ(json["messages"], kMessages);
  EXPECT_EQ(json["statistics_messages"], kMessages);
  EXPECT_EQ(json["records"]["Message"], kMessages);
  EXPECT_EQ(json["records"]["Schema"], 2 * 3);  // in the data section and in the summary
  EXPECT_TRUE(json["ordered"].get<bool>());
  EXPECT_GE(json["chunks"].get<int>(), 5);  // 4 KiB chunks
  EXPECT_EQ(json["records"]["ChunkIndex"], json["chunks"]);
  const auto& js = json["channels"][kTopic];
  EXPECT_EQ(js["schema"], "ambidex::msgs::JointState");
  EXPECT_EQ(js["schema_encoding"], "omgidl");
  EXPECT_EQ(js["message_encoding"], "cdr");
  EXPECT_EQ(js["messages"], kCount);
  EXPECT_EQ(json["channels"]["counter"]["metadata"]["durability"], "transient_local");
  // The first joint state, decoded by Foxglove's libraries from the IDL in the file.
  const auto& first = json["first"][kTopic];
  EXPECT_EQ(first["header"]["frame_id"], "even");
  EXPECT_EQ(first["names"], nlohmann::json::array({"hip", "shoulder", "elbow_0"}));
  EXPECT_EQ(first["position"], nlohmann::json::array({0.0, -0.5, 1.0}));
  EXPECT_EQ(first["velocity"], nlohmann::json::array({0.0, 0.25, -0.0}));
  EXPECT_EQ(json["first"]["counter"]["seq"], 0);
  const auto& scene = json["first"]["scene"];
  EXPECT_EQ(scene["header"]["frame_id"], "world");
  ASSERT_EQ(scene["obstacles"].size(), 2u);
  EXPECT_EQ(scene["obstacles"][1]["name"], "shelf");
  EXPECT_EQ(scene["obstacles"][1]["shape"]["kind"], 1);  // SHAPE_CYLINDER
  EXPECT_EQ(scene["obstacles"][1]["shape"]["dimensions"], nlohmann::json::array({0.05, 0.4}));
  EXPECT_EQ(scene["obstacles"][0]["pose"]["position"], nlohmann::json::array({1.0, 2.0, 3.0}));
  EXPECT_EQ(scene["target"]["name"], "cup");
  EXPECT_EQ(scene["grasps"][0]["eef"], "right");
  EXPECT_EQ(scene["grasps"][0]["grasps"][1]["name"], "side");
  EXPECT_EQ(scene["grasps"][0]["grasps"][1]["pose"]["orientation"],
            nlohmann::json::array({0.0, 0.0, 0.0, 1.0}));
  // Foxglove's own decoder agrees where it can decode: the counter has no sequence.
  EXPECT_EQ(json["foxglove"]["counter"], json["first"]["counter"]);
}

}  // namespace
}  // namespace ambidex::recording
