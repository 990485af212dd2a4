// `ambidex topic` against a live graph: a --type the topic contradicts is refused naming both
// types (exit 2), a number outside its field names the field, and a message that reached no one
// or messages that never came are said on stderr (exit 1), never a silent success.
#include <gtest/gtest.h>

#include <chrono>
#include <optional>
#include <string>
#include <vector>

#include "framework/runtime/testing/system_test.hpp"

namespace ambidex::test {
namespace {

using namespace std::chrono_literals;

const std::string kTool = AMBIDEX_BINARY_DIR "/bin/ambidex";
const std::string kMismatch =
    "topic 'counter' carries ambidex::msgs::Counter, not ambidex::msgs::Clock (--type)";

class TopicCli : public ::testing::Test {
 protected:
  void SetUp() override {
    // The example graph: a Talker and a Listener on "counter" (ambidex::msgs::Counter).
    graph_ = &st_.Run("scenes/example.yaml", "", {"--arg", "rate=20"});
    ASSERT_TRUE(st_.WaitForEndpoints("counter", 1, 1, 30s)) << graph_->Output();
  }
  // `ambidex topic ARGS` on the test's domain; returns its exit code (nullopt: it hung).
  std::optional<int> Topic(std::vector<std::string> args, std::string& output) {
    args.insert(args.begin(), {kTool, "topic"});
    testing::Process& p = st_.Start("topic", std::move(args));
    const std::optional<int> code = p.Wait(60s);
    output = p.Output();
    return code;
  }
  testing::SystemTest st_;
  testing::Process* graph_ = nullptr;
};

TEST_F(TopicCli, EchoWithAnotherTypeThanTheTopicsIsRefusedNamingBoth) {
  std::string out;
  EXPECT_EQ(Topic({"echo", "counter", "--type", "ambidex::msgs::Clock", "--count", "1", "--timeout",
                   "30"},
                  out),
            std::optional<int>(2))
      << out;
  EXPECT_NE(out.find(kMismatch), std::string::npos) << out;
  // The right type (discovered) is echoed.
  EXPECT_EQ(Topic({"echo", "counter", "--count", "2", "--json"}, out), std::optional<int>(0))
      << out;
  EXPECT_NE(out.find("\"seq\":"), std::string::npos) << out;
}

TEST_F(TopicCli, PubWithAnotherTypeThanTheTopicsIsRefusedAndPublishesNothing) {
  std::string out;
  EXPECT_EQ(Topic({"pub", "counter", "{sim_time: {sec: 1}}", "--type", "ambidex::msgs::Clock",
                   "--timeout", "30"},
                  out),
            std::optional<int>(2))
      << out;
  EXPECT_NE(out.find(kMismatch), std::string::npos) << out;
  EXPECT_EQ(out.find("published"), std::string::npos) << out;
  // The topic's own type is published to its reader.
  EXPECT_EQ(Topic({"pub", "counter", "{seq: 7}"}, out), std::optional<int>(0)) << out;
  EXPECT_NE(out.find("published {\"seq\":7"), std::string::npos) << out;
}

TEST_F(TopicCli, PubRefusesANumberOutsideItsFieldNamingTheField) {
  std::string out;
  EXPECT_EQ(Topic({"pub", "counter", "{seq: -1}"}, out), std::optional<int>(2)) << out;
  EXPECT_NE(out.find("field 'seq': expected an integer in [0, 18446744073709551615], got -1"),
            std::string::npos)
      << out;
  EXPECT_EQ(Topic({"pub", "counter", "{stamp: {sec: 1, nanosec: 1e400}}"}, out),
            std::optional<int>(2))
      << out;
  EXPECT_NE(out.find("field 'stamp.nanosec'"), std::string::npos) << out;
}

TEST_F(TopicCli, NoReaderAndNoMessagesAreSaidNotSilentlyExit1) {
  std::string out;
  EXPECT_EQ(
      Topic({"pub", "nobody", "{seq: 1}", "--type", "ambidex::msgs::Counter", "--timeout", "1"},
            out),
      std::optional<int>(1))
      << out;
  EXPECT_NE(out.find("topic 'nobody': no reader of ambidex::msgs::Counter matched within 1 s; "
                     "nothing published"),
            std::string::npos)
      << out;
  EXPECT_EQ(Topic({"echo", "nobody", "--type", "ambidex::msgs::Counter", "--count", "1",
                   "--timeout", "1"},
                  out),
            std::optional<int>(1))
      << out;
  EXPECT_NE(out.find("topic 'nobody': received 0 of 1 messages (none for 1 s)"), std::string::npos)
      << out;
}

TEST_F(TopicCli, AGenericMessageGoesFromPubToEcho) {
  // ambidex::msgs::PoseStamped (generic.idl) over DDS, written from YAML and printed as JSON.
  testing::Process& echo =
      st_.Start("echo", {kTool, "topic", "echo", "goal", "--type", "ambidex::msgs::PoseStamped",
                         "--count", "1", "--json", "--timeout", "30"});
  ASSERT_TRUE(st_.WaitForEndpoints("goal", 0, 1, 30s)) << echo.Output();
  std::string out;
  EXPECT_EQ(Topic({"pub", "goal", "{header: {frame_id: base_link}, pose: {position: [0.5, 0, 1]}}",
                   "--type", "ambidex::msgs::PoseStamped", "--timeout", "30"},
                  out),
            std::optional<int>(0))
      << out;
  EXPECT_EQ(echo.Wait(60s), std::optional<int>(0)) << echo.Output();
  EXPECT_NE(echo.Output().find("\"frame_id\":\"base_link\""), std::string::npos) << echo.Output();
  EXPECT_NE(echo.Output().find("\"position\":[0.5,0.0,1.0],\"orientation\":[0.0,0.0,0.0,1.0]"),
            std::string::npos)
      << echo.Output();
}

}  // namespace
}  // namespace ambidex::test
