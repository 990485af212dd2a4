// `ambidex record | replay | log` as a user meets them: a graph recorded by name and replayed to a
// reader, and every bad input (a missing, foreign, corrupt or cut file, an unknown topic, an
// option out of range) refused with exit 2 and a message naming it.
#include <gtest/gtest.h>

#include <chrono>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <string>
#include <thread>
#include <vector>

#include <fmt/format.h>

#include "framework/msgs/cdr.hpp"
#include "framework/msgs/codec.hpp"
#include "framework/msgs/messages.hpp"
#include "framework/recording/mcap/writer.hpp"
#include "framework/runtime/testing/system_test.hpp"
#include "tests/support/run_tool.hpp"
#include "tests/support/temp_dir.hpp"

namespace ambidex::test {
namespace {

using namespace std::chrono_literals;
using test_support::RunAmbidex;
using test_support::Stderr;
using test_support::TestTempDir;

const std::string kTool = AMBIDEX_BINARY_DIR "/bin/ambidex";

/// A closed recording of `n` counters on "counter" (seq = i, but 1000 at `changed`), in 1 KiB
/// chunks.
std::string CounterFile(const std::string& name, int n, int changed = -1) {
  const std::string path = (TestTempDir() / name).string();
  recording::mcap::WriterOptions options;
  options.chunk_size = 1024;
  recording::mcap::Writer w(path, options);
  const auto* codec = msgs::FindCodec("ambidex::msgs::Counter");
  const std::string idl =
      "module ambidex { module msgs { struct Counter { unsigned long long seq; }; }; };";
  const auto schema = w.AddSchema(codec->type_name, "omgidl",
                                  {reinterpret_cast<const std::uint8_t*>(idl.data()), idl.size()});
  const auto channel = w.AddChannel(schema, "counter", "cdr");
  for (int i = 0; i < n; ++i) {
    ambidex_msgs_Counter c{};
    c.seq = static_cast<std::uint64_t>(i == changed ? 1000 : i);
    const auto cdr = msgs::EncodeCdr(*codec, &c);
    w.Write({channel, static_cast<std::uint32_t>(i), 1000u + static_cast<std::uint64_t>(i),
             1000u + static_cast<std::uint64_t>(i), cdr});
  }
  w.Close();
  return path;
}

std::string Quote(const std::string& s) {
  return "'" + s + "'";
}

void ExpectBadInput(const std::string& args, const std::string& says) {
  const auto r = RunAmbidex(args, Stderr::kMerge);
  EXPECT_EQ(r.exit_code, 2) << args << "\n" << r.out;
  EXPECT_NE(r.out.find(says), std::string::npos) << args << "\n" << r.out;
}

TEST(RecordingCli, LogInfoAndEchoReadAClosedAndACutFile) {
  const std::string path = CounterFile("counters.mcap", 200);
  auto r = RunAmbidex("log info " + Quote(path) + " --json");
  ASSERT_EQ(r.exit_code, 0) << r.out;
  EXPECT_NE(r.out.find("\"messages\": 200"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("\"closed\": true"), std::string::npos) << r.out;
  r = RunAmbidex("log echo " + Quote(path) + " counter --count 2");
  ASSERT_EQ(r.exit_code, 0) << r.out;
  EXPECT_NE(r.out.find("\"seq\":0"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("\"seq\":1"), std::string::npos) << r.out;
  EXPECT_EQ(r.out.find("\"seq\":2"), std::string::npos) << r.out;

  // The first half of the file: a recording whose recorder died.
  std::ifstream in(path, std::ios::binary);
  const std::string bytes{std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
  const std::string cut = (TestTempDir() / "cut.mcap").string();
  std::ofstream(cut, std::ios::binary) << bytes.substr(0, bytes.size() / 2);
  r = RunAmbidex("log info " + Quote(cut));
  ASSERT_EQ(r.exit_code, 0) << r.out;
  EXPECT_NE(r.out.find("summary:   none (the recording was not closed)"), std::string::npos)
      << r.out;
}

TEST(RecordingCli, LogCompareNamesTheFirstDivergence) {
  const std::string a = CounterFile("compare_a.mcap", 40);
  const std::string same = CounterFile("compare_same.mcap", 40);
  const std::string b = CounterFile("compare_b.mcap", 40, 17);
  auto r = RunAmbidex("log compare " + Quote(a) + " " + Quote(same));
  EXPECT_EQ(r.exit_code, 0) << r.out;
  EXPECT_NE(r.out.find("counter"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("same (40 messages"), std::string::npos) << r.out;
  r = RunAmbidex("log compare " + Quote(a) + " " + Quote(b));
  EXPECT_EQ(r.exit_code, 1) << r.out;
  EXPECT_NE(r.out.find("differs at message 17 of 40"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("\"seq\":1000"), std::string::npos) << r.out;
  ExpectBadInput("log compare " + Quote(a) + " " + Quote(b) + " --topics nosuch",
                 "topic 'nosuch' is not in");
}

TEST(RecordingCli, BadInputIsRefusedNamingIt) {
  const std::string good = CounterFile("good.mcap", 50);
  const std::string missing = (TestTempDir() / "missing.mcap").string();
  ExpectBadInput("log info " + Quote(missing), missing + ": cannot open");
  const std::string text = test_support::WriteTempFile("text.mcap", "just some text\n");
  ExpectBadInput("log info " + Quote(text), "not an MCAP file");
  ExpectBadInput("replay " + Quote(text), "not an MCAP file");
  ExpectBadInput("log echo " + Quote(good) + " nosuch", "no topic 'nosuch'");
  ExpectBadInput("replay " + Quote(good) + " --topics nosuch",
                 "topic 'nosuch' is not in the recording");
  ExpectBadInput("replay " + Quote(good) + " --rate -1", "--rate");
  ExpectBadInput("replay " + Quote(good) + " --rate nan", "--rate");
  ExpectBadInput("record -o " + Quote((TestTempDir() / "x.mcap").string()), "--topics");
  ExpectBadInput(
      "record --all --compression brotli -o " + Quote((TestTempDir() / "y.mcap").string()),
      "--compression: 'brotli'");
  ExpectBadInput("record --all --chunk-size 10 -o " + Quote((TestTempDir() / "z.mcap").string()),
                 "--chunk-size");

  // A flipped byte in a chunk: the CRC catches it, before anything is published.
  std::ifstream in(good, std::ios::binary);
  std::string bytes{std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
  bytes[bytes.size() / 3] ^= 0x20;
  const std::string corrupt = (TestTempDir() / "corrupt.mcap").string();
  std::ofstream(corrupt, std::ios::binary) << bytes;
  ExpectBadInput("replay " + Quote(corrupt), corrupt);
  ExpectBadInput("log echo " + Quote(corrupt) + " counter", corrupt);
}

TEST(RecordingCli, AGraphRecordedByNameReplaysToAReader) {
  testing::SystemTest st;
  testing::Process& graph = st.Run("scenes/example.yaml", "", {"--arg", "rate=50"});
  ASSERT_TRUE(st.WaitForEndpoints("counter", 1, 1, 30s)) << graph.Output();
  const std::string path = (std::filesystem::path(st.log_dir()) / "example.mcap").string();
  testing::Process& rec =
      st.Start("record", {kTool, "record", "--graph", AMBIDEX_SOURCE_DIR "/scenes/example.yaml",
                          "--domain", std::to_string(st.domain_id()), "-o", path});
  // Until the recording holds some chunks' worth, then Ctrl-C.
  ASSERT_TRUE(st.WaitForEndpoints("counter", 1, 2, 30s)) << rec.Output();
  std::this_thread::sleep_for(1500ms);
  EXPECT_EQ(rec.Terminate(30s), 0) << rec.Output();
  EXPECT_EQ(graph.Terminate(30s), 0) << graph.Output();
  auto r = RunAmbidex("log info " + Quote(path) + " --json");
  ASSERT_EQ(r.exit_code, 0) << r.out;
  EXPECT_NE(r.out.find("\"topic\": \"counter\""), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("\"type\": \"ambidex::msgs::Counter\""), std::string::npos) << r.out;

  auto probe = st.Subscribe<ambidex_msgs_Counter>("counter", component::Qos::Reliable(1000));
  testing::Process& replay =
      st.Start("replay", {kTool, "replay", path, "--rate", "0", "--wait-readers", "1", "--domain",
                          std::to_string(st.domain_id())});
  int received = 0;
  std::uint64_t last = 0;
  EXPECT_TRUE(probe.WaitFor(30s, [&](const ambidex_msgs_Counter& c) {
    if (received > 0) {
      EXPECT_EQ(c.seq, last + 1);  // the Talker's consecutive counts
    }
    last = c.seq;
    return ++received >= 20;
  })) << replay.Output();
  EXPECT_EQ(replay.Wait(30s), std::optional<int>(0)) << replay.Output();
}

}  // namespace
}  // namespace ambidex::test
