// A plugin's own message types (ambidex_add_messages, AMBIDEX_MESSAGE_TYPE,
// AMBIDEX_REGISTER_MESSAGES): known by name while the plugin is loaded, every member kind read
// and written by the one generic codec, the same CDR as the generated C type, their IDL as a
// recording's schema, a framework type claimed by a plugin refused, and `ambidex topic pub |
// echo` carrying them.
#include <gtest/gtest.h>

#include <chrono>
#include <filesystem>
#include <optional>
#include <span>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "framework/common/error.hpp"
#include "framework/msgs/cdr.hpp"
#include "framework/msgs/codec.hpp"
#include "framework/msgs/idl_schema.hpp"
#include "framework/runtime/plugin/component_registry.hpp"
#include "framework/runtime/plugin/plugin_error.hpp"
#include "framework/runtime/testing/system_test.hpp"
#include "tests/unit/graph/message_plugins/acme_msgs.hpp"

namespace ambidex::test {
namespace {

using namespace std::chrono_literals;

const std::string kDir = AMBIDEX_MESSAGE_PLUGIN_DIR;
const std::string kPlugin = kDir + "/libacme_messages.so";
constexpr const char* kReport = "acme::msgs::Report";

const char* kReportText = R"({header: {frame_id: base_link, stamp: {sec: 4, nanosec: 9}},
  pose: {position: [0.5, -1, 2]},
  readings: [{tag: probe, level: -7, ratio: 0.25, flags: [1, 200], mode: MODE_ON},
             {tag: "", mode: MODE_AUTO}],
  modes: [MODE_AUTO, MODE_OFF], notes: [first, second], ok: true, small: -300, usmall: 65535,
  letter: 65, big: -9000000000})";

// What FromYaml says about `text` ("" when it reads).
std::string ErrorOf(const msgs::MessageCodec& codec, const std::string& text) {
  void* sample = msgs::AllocSample(codec);
  std::string error;
  try {
    codec.FromYaml(text, sample);
  } catch (const InputError& e) {
    error = e.what();
  }
  msgs::FreeSample(codec, sample);
  return error;
}

TEST(PluginMessages, APluginsTypeIsKnownByNameWhileThePluginIsLoaded) {
  EXPECT_EQ(msgs::FindCodec(kReport), nullptr);
  {
    plugin::ComponentRegistry registry;
    registry.LoadPlugin(kPlugin);
    const msgs::MessageCodec* codec = msgs::FindCodec(kReport);
    ASSERT_NE(codec, nullptr);
    EXPECT_EQ(codec->descriptor->m_size, sizeof(acme_msgs_Report));
    EXPECT_EQ(registry.MessageTypes().at("acme_messages"), std::vector<std::string>{kReport});
    bool listed = false;
    for (const auto& c : msgs::AllCodecs())
      listed = listed || std::string(c.type_name) == kReport;
    EXPECT_TRUE(listed);
  }
  EXPECT_EQ(msgs::FindCodec(kReport), nullptr) << "gone with the plugin";
}

TEST(PluginMessages, EveryMemberKindReadsFromYamlAndPrintsAsJsonInTheIdlsOrder) {
  plugin::ComponentRegistry registry;
  registry.LoadPlugin(kPlugin);
  const msgs::MessageCodec& codec = *msgs::FindCodec(kReport);
  void* sample = msgs::AllocSample(codec);
  codec.FromYaml(kReportText, sample);
  // The generated struct holds what the text said.
  const auto& m = *static_cast<const acme_msgs_Report*>(sample);
  EXPECT_EQ(msgs::View(m.header.frame_id), "base_link");
  EXPECT_EQ(m.header.stamp.nanosec, 9u);
  EXPECT_EQ(m.pose.orientation[3], 1.0) << "a pose without an orientation is the identity";
  ASSERT_EQ(m.readings._length, 2u);
  EXPECT_STREQ(m.readings._buffer[0].tag, "probe");
  EXPECT_EQ(m.readings._buffer[0].level, -7);
  EXPECT_EQ(m.readings._buffer[0].ratio, 0.25f);
  EXPECT_EQ(m.readings._buffer[0].flags[1], 200);
  EXPECT_EQ(m.readings._buffer[1].mode, acme_msgs_MODE_AUTO);
  ASSERT_EQ(m.modes._length, 2u);
  EXPECT_EQ(m.modes._buffer[0], acme_msgs_MODE_AUTO);
  EXPECT_EQ(msgs::ToStrings(m.notes), (std::vector<std::string>{"first", "second"}));
  EXPECT_TRUE(m.ok);
  EXPECT_EQ(m.small, -300);
  EXPECT_EQ(m.usmall, 65535);
  EXPECT_EQ(m.letter, 'A');
  EXPECT_EQ(m.big, -9000000000LL);

  const auto j = nlohmann::ordered_json::parse(codec.ToJson(sample));
  std::vector<std::string> keys;
  for (const auto& [key, value] : j.items())
    keys.push_back(key);
  EXPECT_EQ(keys, (std::vector<std::string>{"header", "pose", "readings", "modes", "notes", "ok",
                                            "small", "usmall", "letter", "big"}));
  EXPECT_EQ(j["readings"][0]["mode"], "MODE_ON");
  EXPECT_EQ(j["readings"][0]["flags"], (std::vector<int>{1, 200}));
  EXPECT_EQ(j["readings"][1]["tag"], "");
  EXPECT_EQ(j["modes"], (std::vector<std::string>{"MODE_AUTO", "MODE_OFF"}));
  EXPECT_EQ(j["pose"]["orientation"], (std::vector<double>{0, 0, 0, 1}));
  EXPECT_EQ(j["big"], -9000000000LL);
  // What it printed reads back to the same.
  void* again = msgs::AllocSample(codec);
  codec.FromYaml(j.dump(), again);
  EXPECT_EQ(codec.ToJson(again), codec.ToJson(sample));
  msgs::FreeSample(codec, again);
  msgs::FreeSample(codec, sample);
}

TEST(PluginMessages, ABadValueIsRefusedNamingItsField) {
  plugin::ComponentRegistry registry;
  registry.LoadPlugin(kPlugin);
  const msgs::MessageCodec& codec = *msgs::FindCodec(kReport);
  EXPECT_EQ(ErrorOf(codec, "{readings: [{tag: much_too_long}]}"),
            "field 'readings[0].tag': at most 7 characters, got 13");
  EXPECT_EQ(ErrorOf(codec, "{modes: [MODE_FAST]}"),
            "field 'modes[0]': expected MODE_OFF, MODE_ON or MODE_AUTO, got \"MODE_FAST\"");
  EXPECT_EQ(ErrorOf(codec, "{small: 40000}"),
            "field 'small': expected an integer in [-32768, 32767], got 40000");
  EXPECT_EQ(ErrorOf(codec, "{readings: [{flags: [1]}]}"),
            "field 'readings[0].flags': expected a list of 2 values");
  EXPECT_EQ(ErrorOf(codec, "{readings: [{flags: [1, 256]}]}"),
            "field 'readings[0].flags[1]': expected an integer in [0, 255], got 256");
  EXPECT_EQ(ErrorOf(codec, "{readings: [{ratio: 1e39}]}"),
            "field 'readings[0].ratio': 1e+39 is out of the range of a float");
  EXPECT_EQ(ErrorOf(codec, "{ok: 1}"), "field 'ok': expected true or false");
  EXPECT_EQ(ErrorOf(codec, "{readings: [{level: 1, speed: 2}]}"),
            "unknown field 'readings[0].speed'");
  EXPECT_NE(ErrorOf(codec, "{pose: {orientation: [0, 0, 0, 2]}}")
                .find("field 'pose.orientation': expected a unit quaternion"),
            std::string::npos);
}

TEST(PluginMessages, AReusedSampleIsFilledAfresh) {
  plugin::ComponentRegistry registry;
  registry.LoadPlugin(kPlugin);
  const msgs::MessageCodec& codec = *msgs::FindCodec(kReport);
  void* sample = msgs::AllocSample(codec);
  codec.FromYaml(kReportText, sample);
  codec.FromYaml("{small: 5}", sample);  // what the first text filled is released, not kept
  const auto& m = *static_cast<const acme_msgs_Report*>(sample);
  EXPECT_EQ(m.small, 5);
  EXPECT_EQ(m.readings._length, 0u);
  EXPECT_EQ(m.notes._length, 0u);
  EXPECT_EQ(m.header.frame_id, nullptr);
  EXPECT_EQ(m.pose.orientation[3], 1.0);
  msgs::FreeSample(codec, sample);
}

TEST(PluginMessages, ATableThatDoesNotMatchItsTypeIsRefused) {
  const ambidex_message_struct& table = *msgs::MessageFields<acme_msgs_Report>::Get();
  const auto refusal = [](const msgs::MessageCodec& codec) {
    try {
      msgs::RegisterCodecs(&codec, std::span<const msgs::MessageCodec>(&codec, 1));
    } catch (const InputError& e) {
      return std::string(e.what());
    }
    msgs::UnregisterCodecs(&codec);
    return std::string();
  };
  EXPECT_EQ(refusal({kReport, &acme_msgs_Report_desc, &table}), "");
  EXPECT_NE(refusal({"acme::msgs::Other", &acme_msgs_Report_desc, &table})
                .find("AMBIDEX_MESSAGE_TYPE names it differently"),
            std::string::npos);
  // Two members out of order: the second would lie inside the first.
  std::vector<ambidex_message_field> swapped(table.fields, table.fields + table.num_fields);
  std::swap(swapped[0], swapped[1]);
  const ambidex_message_struct bad{table.type_name, table.size,
                                   static_cast<std::uint32_t>(swapped.size()), swapped.data()};
  EXPECT_NE(refusal({kReport, &acme_msgs_Report_desc, &bad}).find("member 'header'"),
            std::string::npos)
      << refusal({kReport, &acme_msgs_Report_desc, &bad});
  EXPECT_EQ(msgs::FindCodec(kReport), nullptr) << "nothing of a refused table is registered";
}

TEST(PluginMessages, TheCodecReadsTheCdrOfTheGeneratedType) {
  plugin::ComponentRegistry registry;
  registry.LoadPlugin(kPlugin);
  const msgs::MessageCodec& plugin_codec = *msgs::FindCodec(kReport);
  // This test's own copy of the type (its own descriptor and field table) writes the bytes.
  const msgs::MessageCodec own{kReport, &acme_msgs_Report_desc,
                               msgs::MessageFields<acme_msgs_Report>::Get()};
  void* sample = msgs::AllocSample(own);
  own.FromYaml(kReportText, sample);
  const std::vector<std::uint8_t> cdr = msgs::EncodeCdr(own, sample);
  void* decoded = msgs::AllocSample(plugin_codec);
  msgs::DecodeCdr(plugin_codec, cdr, decoded);
  EXPECT_EQ(plugin_codec.ToJson(decoded), own.ToJson(sample));
  msgs::FreeSample(plugin_codec, decoded);
  msgs::FreeSample(own, sample);
}

TEST(PluginMessages, ARecordingsSchemaIsThePluginsIdlWithTheFrameworksItIncludes) {
  {
    plugin::ComponentRegistry registry;
    registry.LoadPlugin(kPlugin);
    const std::string idl = msgs::IdlSchema(kReport);
    EXPECT_NE(idl.find("struct Report"), std::string::npos) << idl;
    EXPECT_NE(idl.find("enum Mode"), std::string::npos) << idl;
    EXPECT_NE(idl.find("struct Header"), std::string::npos) << "the included common.idl";
    EXPECT_LT(idl.find("struct Header"), idl.find("struct Report")) << "dependencies first";
    EXPECT_EQ(idl.find("#include"), std::string::npos) << idl;
  }
  EXPECT_EQ(msgs::IdlSchema(kReport), "");
}

TEST(PluginMessages, APluginClaimingAFrameworkTypeIsRefusedAndChangesNothing) {
  plugin::ComponentRegistry registry;
  try {
    registry.LoadPlugin(kDir + "/libmessage_clash.so");
    FAIL() << "loaded";
  } catch (const plugin::PluginError& e) {
    EXPECT_EQ(e.kind(), plugin::PluginErrorKind::kDuplicateType);
    EXPECT_NE(std::string(e.what()).find("'ambidex::msgs::Counter' is the framework's own"),
              std::string::npos)
        << e.what();
  }
  EXPECT_TRUE(registry.plugins().empty());
  EXPECT_EQ(msgs::AllCodecs().size(), 23u) << "the framework's types only";
}

TEST(PluginMessages, TopicPubAndEchoCarryAPluginsType) {
  testing::SystemTest st;
  const std::map<std::string, std::string> env{{"AMBIDEX_PLUGIN_PATH", kDir}};
  const std::string tool = AMBIDEX_BINARY_DIR "/bin/ambidex";
  testing::Process& echo = st.Start("echo",
                                    {tool, "topic", "echo", "report", "--type", kReport, "--count",
                                     "1", "--json", "--timeout", "60"},
                                    env);
  testing::Process& pub = st.Start(
      "pub",
      {tool, "topic", "pub", "report", "{readings: [{tag: probe, mode: MODE_ON}], small: -3}",
       "--type", kReport, "--timeout", "60"},
      env);
  EXPECT_EQ(pub.Wait(90s), std::optional<int>(0)) << pub.Output();
  EXPECT_EQ(echo.Wait(90s), std::optional<int>(0)) << echo.Output();
  EXPECT_NE(echo.Output().find(R"("readings":[{"tag":"probe","level":0)"), std::string::npos)
      << echo.Output();
  EXPECT_NE(echo.Output().find(R"("small":-3)"), std::string::npos) << echo.Output();
}

}  // namespace
}  // namespace ambidex::test
