// Message helpers (Sample, Assign, Resize) and the type-erased codec behind `ambidex topic`.
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "framework/common/error.hpp"
#include "framework/msgs/codec.hpp"
#include "framework/msgs/messages.hpp"

namespace ambidex::test {
namespace {

TEST(MessageHelpers, AssignReusesBufferAndResizeFreesTail) {
  msgs::Sample<ambidex_msgs_JointState> s;
  msgs::Assign(s->position, std::vector<double>{1, 2, 3});
  const double* buffer = s->position._buffer;
  msgs::Assign(s->position, std::vector<double>{4, 5});
  EXPECT_EQ(s->position._buffer, buffer);  // no reallocation when it fits
  EXPECT_EQ(msgs::View(s->position).size(), 2u);
  EXPECT_EQ(msgs::View(s->position)[1], 5.0);

  msgs::Sample<ambidex_msgs_ObjectList> list;
  auto objects = msgs::Resize(list->objects, 3);
  msgs::SetString(objects[2].name, "jar");
  msgs::Assign(objects[2].shape.dimensions, std::vector<double>{0.04, 0.15});
  objects = msgs::Resize(list->objects, 1);  // frees the jar's strings and sequences
  EXPECT_EQ(msgs::View(list->objects).size(), 1u);
  objects = msgs::Resize(list->objects, 3);
  EXPECT_EQ(objects[2].name, nullptr);  // zeroed again
}

TEST(MessageHelpers, AStringSequenceCopiesAnotherAndKeepsTheStringsThatAreEqual) {
  msgs::Sample<ambidex_msgs_JointState> from, to;
  msgs::Assign(from->names, std::vector<std::string>{"hip", "elbow", "wrist"});
  msgs::Assign(to->names, from->names);
  EXPECT_EQ(msgs::ToStrings(to->names), (std::vector<std::string>{"hip", "elbow", "wrist"}));
  EXPECT_NE(to->names._buffer[0], from->names._buffer[0]) << "a copy, not the same strings";
  const char* kept = to->names._buffer[1];
  msgs::Assign(from->names, std::vector<std::string>{"neck", "elbow"});
  msgs::Assign(to->names, from->names);
  EXPECT_EQ(msgs::ToStrings(to->names), (std::vector<std::string>{"neck", "elbow"}));
  EXPECT_EQ(to->names._buffer[1], kept) << "an equal string is not allocated again";
}

TEST(MessageCodec, EveryTypeIsKnownByItsIdlName) {
  EXPECT_NE(msgs::FindCodec("ambidex::msgs::JointState"), nullptr);
  EXPECT_NE(msgs::FindCodec("ambidex::msgs::PlanRequest"), nullptr);
  EXPECT_EQ(msgs::FindCodec("ambidex::msgs::Nope"), nullptr);
  EXPECT_GE(msgs::AllCodecs().size(), 13u);
}

TEST(MessageCodec, YamlToSampleToJsonRoundTrip) {
  const auto* codec = msgs::FindCodec("ambidex::msgs::JointState");
  ASSERT_NE(codec, nullptr);
  void* sample = msgs::AllocSample(*codec);
  codec->FromYaml(
      "{header: {frame_id: base_link, stamp: {sec: 3, nanosec: 5}}, names: [a, b], "
      "position: [0.5, 1]}",
      sample);
  const auto j = nlohmann::json::parse(codec->ToJson(sample));
  msgs::FreeSample(*codec, sample);
  EXPECT_EQ(j["header"]["frame_id"], "base_link");
  EXPECT_EQ(j["header"]["stamp"]["sec"], 3);
  EXPECT_EQ(j["names"], (std::vector<std::string>{"a", "b"}));
  EXPECT_EQ(j["position"], (std::vector<double>{0.5, 1.0}));
  EXPECT_TRUE(j["velocity"].empty());
}

TEST(MessageCodec, HandCommandFromTextAndExecutionStatusEnumsByName) {
  const auto* hand = msgs::FindCodec("ambidex::msgs::HandCommand");
  ASSERT_NE(hand, nullptr);
  void* sample = msgs::AllocSample(*hand);
  hand->FromYaml("{id: 7, eef: left, action: HAND_CLOSE}", sample);
  const auto j = nlohmann::json::parse(hand->ToJson(sample));
  EXPECT_EQ(j["action"], "HAND_CLOSE");
  EXPECT_EQ(j["id"], 7);
  EXPECT_THROW(hand->FromYaml("{action: SQUEEZE}", sample), InputError);
  msgs::FreeSample(*hand, sample);

  msgs::Sample<ambidex_msgs_ExecutionStatus> status;
  status->state = ambidex_msgs_EXEC_PAUSED;
  status->visual_error[2] = 0.004;
  const auto* codec = msgs::FindCodec("ambidex::msgs::ExecutionStatus");
  ASSERT_NE(codec, nullptr);
  const auto s = nlohmann::json::parse(codec->ToJson(&status.get()));
  EXPECT_EQ(s["state"], "EXEC_PAUSED");
  EXPECT_EQ(s["visual_error"][2], 0.004);
}

TEST(MessageCodec, BadFieldsAreInputErrorsNamingTheField) {
  const auto* codec = msgs::FindCodec("ambidex::msgs::PlanRequest");
  ASSERT_NE(codec, nullptr);
  void* sample = msgs::AllocSample(*codec);
  try {
    codec->FromYaml("{mode: FLY}", sample);
    FAIL();
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("'mode'"), std::string::npos) << e.what();
  }
  try {
    codec->FromYaml("{header: {frame: x}}", sample);
    FAIL();
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("'header.frame'"), std::string::npos) << e.what();
  }
  EXPECT_THROW(codec->FromYaml("{timeout_s: soon}", sample), InputError);
  EXPECT_THROW(codec->FromYaml("{id: [1", sample), InputError);
  codec->FromYaml("{id: 9, mode: PLAN_JOINTS, goal_names: [elbow_left], goal_positions: [-0.5]}",
                  sample);
  const auto* request = static_cast<const ambidex_msgs_PlanRequest*>(sample);
  EXPECT_EQ(request->id, 9u);
  EXPECT_EQ(request->mode, ambidex_msgs_PLAN_JOINTS);
  msgs::FreeSample(*codec, sample);
}

// What `from_yaml` says about `text` for `type` ("" when it parses).
std::string ErrorOf(const char* type, const std::string& text) {
  const auto* codec = msgs::FindCodec(type);
  void* sample = msgs::AllocSample(*codec);
  std::string error;
  try {
    codec->FromYaml(text, sample);
  } catch (const InputError& e) {
    error = e.what();
  }
  msgs::FreeSample(*codec, sample);
  return error;
}

TEST(MessageCodec, NumbersOutsideTheirFieldAreRefusedNamingTheField) {
  // A negative or overflowing integer never wraps into an unsigned field.
  EXPECT_EQ(ErrorOf("ambidex::msgs::Counter", "{seq: -1}"),
            "field 'seq': expected an integer in [0, 18446744073709551615], got -1");
  EXPECT_EQ(ErrorOf("ambidex::msgs::Counter", "{seq: 99999999999999999999}"),
            "field 'seq': expected an integer in [0, 18446744073709551615], got 1e+20");
  EXPECT_EQ(ErrorOf("ambidex::msgs::Counter", "{seq: 18446744073709551615}"), "");
  EXPECT_EQ(ErrorOf("ambidex::msgs::Counter", "{stamp: {sec: 1, nanosec: -5}}"),
            "field 'stamp.nanosec': expected an integer in [0, 4294967295], got -5");
  EXPECT_EQ(ErrorOf("ambidex::msgs::Counter", "{stamp: {sec: 9223372036854775808}}"),
            "field 'stamp.sec': expected an integer in [-9223372036854775808, "
            "9223372036854775807], got 9223372036854775808");
  EXPECT_EQ(ErrorOf("ambidex::msgs::JointTrajectory", "{waypoint_count: 4294967296}"),
            "field 'waypoint_count': expected an integer in [0, 4294967295], got 4294967296");
  EXPECT_EQ(ErrorOf("ambidex::msgs::PlanCancel", "{id: 1.5}"),
            "field 'id': expected an integer in [0, 18446744073709551615], got 1.5");
  // Non-finite numbers are refused, by the element's index in a list.
  EXPECT_EQ(ErrorOf("ambidex::msgs::JointVelocityCommand", "{velocity: [0.1, .nan]}"),
            "field 'velocity[1]': expected a finite number, got nan");
  EXPECT_EQ(ErrorOf("ambidex::msgs::Wrench", "{force: [0, -.inf, 0]}"),
            "field 'force[1]': expected a finite number, got -inf");
  EXPECT_EQ(ErrorOf("ambidex::msgs::PlanRequest", "{timeout_s: .inf}"),
            "field 'timeout_s': expected a finite number, got inf");
  EXPECT_EQ(ErrorOf("ambidex::msgs::PlanRequest", "{timeout_s: 1e999}"),  // not a double: text
            "field 'timeout_s': expected a number");
}

// The text `type` gives back after a trip through its sample.
nlohmann::json RoundTrip(const char* type, const std::string& text) {
  const auto* codec = msgs::FindCodec(type);
  EXPECT_NE(codec, nullptr) << type;
  if (codec == nullptr) return {};
  void* sample = msgs::AllocSample(*codec);
  codec->FromYaml(text, sample);
  const auto j = nlohmann::json::parse(codec->ToJson(sample));
  msgs::FreeSample(*codec, sample);
  return j;
}

TEST(MessageCodec, TheGenericMessagesRoundTripAndRefuseWhatTheyCannotCarry) {
  auto j = RoundTrip("ambidex::msgs::Float64", "{header: {frame_id: tcp}, data: -2.5}");
  EXPECT_EQ(j["data"], -2.5);
  EXPECT_EQ(j["header"]["frame_id"], "tcp");
  j = RoundTrip("ambidex::msgs::Float64Array", "{data: [1, 2.5, -3]}");
  EXPECT_EQ(j["data"], (std::vector<double>{1, 2.5, -3}));
  j = RoundTrip("ambidex::msgs::Text", "{data: 'a grasp, lifted'}");
  EXPECT_EQ(j["data"], "a grasp, lifted");
  j = RoundTrip("ambidex::msgs::PoseStamped",
                "{header: {frame_id: base_link}, pose: {position: [0.5, 0, 1], orientation: [0, "
                "0, 0.7071067811865476, 0.7071067811865476]}}");
  EXPECT_EQ(j["pose"]["position"], (std::vector<double>{0.5, 0, 1}));
  EXPECT_NEAR(j["pose"]["orientation"][3].get<double>(), 0.7071067811865476, 1e-15);
  // A pose without an orientation is the identity rotation, not a zero quaternion.
  j = RoundTrip("ambidex::msgs::PoseStamped", "{pose: {position: [1, 2, 3]}}");
  EXPECT_EQ(j["pose"]["orientation"], (std::vector<double>{0, 0, 0, 1}));
  j = RoundTrip("ambidex::msgs::PoseStamped", "{}");
  EXPECT_EQ(j["pose"]["orientation"], (std::vector<double>{0, 0, 0, 1}));

  EXPECT_NE(ErrorOf("ambidex::msgs::Float64", "{data: .nan}")
                .find("field 'data': expected a "
                      "finite number"),
            std::string::npos);
  EXPECT_NE(ErrorOf("ambidex::msgs::Float64", "{data: high}").find("'data'"), std::string::npos);
  EXPECT_NE(ErrorOf("ambidex::msgs::Float64Array", "{data: [1, .inf]}").find("'data[1]'"),
            std::string::npos);
  EXPECT_NE(ErrorOf("ambidex::msgs::Text", "{text: hi}").find("unknown field 'text'"),
            std::string::npos);
  EXPECT_NE(ErrorOf("ambidex::msgs::PoseStamped", "{pose: {orientation: [0, 0, 0, 2]}}")
                .find("field 'pose.orientation': expected a unit quaternion"),
            std::string::npos);
}

}  // namespace
}  // namespace ambidex::test
