// Parameters, port declarations, options checks and the schema; no DDS (runtime == nullptr).
#include <gtest/gtest.h>

#include "plugins/example/listener.hpp"
#include "plugins/example/talker.hpp"
#include "tests/unit/framework/probe_component.hpp"

namespace ambidex::test {
namespace {

using component::ComponentOptions;
using component::ParamSpec;
using component::ParamType;
using component::ParamValue;
using component::PortDirection;
using component::Qos;

ComponentOptions TalkerOptions(std::map<std::string, ParamValue> params) {
  ComponentOptions o = Options("talker");
  o.parameters = std::move(params);
  return o;
}

TEST(ComponentParams, DefaultsWhenNotSet) {
  example::Talker talker(Options("talker"));
  EXPECT_DOUBLE_EQ(talker.GetParam<double>("rate_hz"), 10.0);
  EXPECT_EQ(talker.GetParam<std::int64_t>("max_count"), 0);
  EXPECT_FALSE(talker.GetParam<bool>("use_sim_time"));
  EXPECT_EQ(talker.state(), component::State::kUnconfigured);
}

TEST(ComponentParams, OverrideFromOptions) {
  example::Talker talker(TalkerOptions({{"rate_hz", 250.0}, {"max_count", std::int64_t{7}}}));
  EXPECT_DOUBLE_EQ(talker.GetParam<double>("rate_hz"), 250.0);
  EXPECT_EQ(talker.GetParam<int>("max_count"), 7);
}

TEST(ComponentParams, IntAcceptedForDouble) {
  example::Talker talker(TalkerOptions({{"rate_hz", std::int64_t{100}}}));
  EXPECT_DOUBLE_EQ(talker.GetParam<double>("rate_hz"), 100.0);
  EXPECT_TRUE(std::holds_alternative<double>(talker.GetParamValue("rate_hz")));
}

TEST(ComponentParams, WrongTypeNamesComponentAndParameter) {
  try {
    example::Talker talker(TalkerOptions({{"rate_hz", std::string("fast")}}));
    FAIL() << "expected InputError";
  } catch (const InputError& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find("'talker'"), std::string::npos) << what;
    EXPECT_NE(what.find("'rate_hz'"), std::string::npos) << what;
    EXPECT_NE(what.find("expected double, got string"), std::string::npos) << what;
  }
}

TEST(ComponentParams, OutOfRangeIncludingExclusiveMin) {
  EXPECT_THROW(example::Talker(TalkerOptions({{"rate_hz", 0.0}})), InputError);
  EXPECT_THROW(example::Talker(TalkerOptions({{"rate_hz", 10000.5}})), InputError);
  EXPECT_THROW(example::Talker(TalkerOptions({{"max_count", std::int64_t{-1}}})), InputError);
  EXPECT_NO_THROW(example::Talker(TalkerOptions({{"rate_hz", 10000.0}})));
  try {
    example::Talker(TalkerOptions({{"rate_hz", -2.0}}));
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("-2 is outside (0, 10000]"), std::string::npos)
        << e.what();
  }
}

TEST(ComponentParams, ReadOnlyCannotBeSetButOthersCan) {
  example::Listener listener(Options("listener"));
  EXPECT_THROW(listener.SetParam("report_period_s", 2.0), InputError);
  EXPECT_THROW(listener.SetParam("use_sim_time", true), InputError);
  listener.SetParam("expected_rate_hz", 50.0);
  EXPECT_DOUBLE_EQ(listener.GetParam<double>("expected_rate_hz"), 50.0);
  EXPECT_THROW(listener.SetParam("expected_rate_hz", -1.0), InputError);
  EXPECT_THROW(listener.SetParam("expected_rate_hz", true), InputError);
  EXPECT_THROW(listener.SetParam("no_such", 1.0), InputError);
  EXPECT_DOUBLE_EQ(listener.GetParam<double>("expected_rate_hz"), 50.0);
}

TEST(ComponentParams, ReadingWithTheWrongTypeThrows) {
  example::Talker talker(Options("talker"));
  EXPECT_THROW(talker.GetParam<std::string>("rate_hz"), Error);
  EXPECT_THROW(talker.GetParam<bool>("max_count"), Error);
  EXPECT_THROW(talker.GetParam<double>("unknown"), InputError);
}

TEST(ComponentParams, UnknownParameterInOptionsIsReported) {
  example::Talker talker(TalkerOptions({{"rate", 5.0}}));
  try {
    talker.CheckOptions();
    FAIL();
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("unknown parameter 'rate'"), std::string::npos);
    EXPECT_NE(std::string(e.what()).find("rate_hz"), std::string::npos);  // lists the declared
  }
}

TEST(ComponentParams, DuplicateOrEmptyParameterThrows) {
  Probe probe(Options("p"));
  probe.DeclareParam<double>("gain", 1.0, "a gain");
  EXPECT_THROW(probe.DeclareParam<double>("gain", 2.0, "again"), Error);
  EXPECT_THROW(probe.DeclareParam<double>("", 2.0, "empty"), Error);
  ParamSpec bad;
  bad.name = "bad_default";
  bad.default_value = 5.0;
  bad.min = 0.0;
  bad.max = 1.0;
  EXPECT_THROW(probe.DeclareParam(bad), Error);
}

TEST(ComponentPorts, DuplicateAndEmptyPortNamesThrow) {
  Probe probe(Options("p"));
  probe.DeclareOutputPort<ambidex_msgs_Counter>("out", "counter");
  EXPECT_THROW(probe.DeclareOutputPort<ambidex_msgs_Counter>("out", "other"), Error);
  EXPECT_THROW(probe.DeclareInputPort<ambidex_msgs_Counter>("out", "counter", Qos{},
                                                            [](const ambidex_msgs_Counter&) {}),
               Error);
  EXPECT_THROW(probe.DeclareOutputPort<ambidex_msgs_Counter>("", "x"), Error);
  EXPECT_THROW(probe.DeclareOutputPort<ambidex_msgs_Counter>("y", ""), Error);
  EXPECT_THROW(probe.DeclareOutputPort<ambidex_msgs_Counter>("z", "t", Qos::Reliable(0)), Error);
  EXPECT_THROW(probe.DeclarePeriodic(std::chrono::nanoseconds(0), [] {}), Error);
}

TEST(ComponentPorts, RemapChangesTopicAndUnknownRemapIsAnError) {
  ComponentOptions o = Options("listener");
  o.remaps = {{"in", "/robot/counter"}};
  example::Listener listener(o);
  EXPECT_EQ(listener.TopicOf("in"), "/robot/counter");
  EXPECT_NO_THROW(listener.CheckOptions());

  o.remaps = {{"input", "x"}};
  example::Listener bad(o);
  try {
    bad.CheckOptions();
    FAIL();
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("unknown port 'input'"), std::string::npos);
  }
}

TEST(ComponentSchema, ListsParamsAndPortsWithTypes) {
  example::Talker talker(Options("talker"));
  talker.set_type_name(example::Talker::kType);
  const auto schema = talker.Schema();
  EXPECT_EQ(schema.type, "example::Talker");
  ASSERT_NE(schema.FindParam("rate_hz"), nullptr);
  EXPECT_TRUE(schema.FindParam("rate_hz")->min_exclusive);
  ASSERT_NE(schema.FindParam("use_sim_time"), nullptr);
  ASSERT_EQ(schema.ports.size(), 1u);
  const auto* out = schema.FindPort("out");
  ASSERT_NE(out, nullptr);
  EXPECT_EQ(out->direction, PortDirection::kOutput);
  EXPECT_EQ(out->type_name, "ambidex::msgs::Counter");
  EXPECT_EQ(out->topic, "counter");
  EXPECT_EQ(out->qos.reliability, component::Reliability::kReliable);

  example::Listener listener(Options("listener"));
  const auto listener_schema = listener.Schema();
  const auto* in = listener_schema.FindPort("in");
  ASSERT_NE(in, nullptr);
  EXPECT_EQ(in->direction, PortDirection::kInput);
  EXPECT_EQ(in->type_name, out->type_name);
  EXPECT_EQ(component::CheckCompatible(out->qos, in->qos), "");
}

TEST(ComponentOptionsCheck, EmptyNameIsRejected) {
  EXPECT_THROW(example::Talker(Options("")), InputError);
}

}  // namespace
}  // namespace ambidex::test
