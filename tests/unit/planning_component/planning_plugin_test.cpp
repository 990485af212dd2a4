// The planning plugin registers planning::MotionPlanning with its parameters and ports.
#include <gtest/gtest.h>

#include "framework/runtime/plugin/component_registry.hpp"

namespace ambidex::planning {
namespace {

TEST(PlanningPluginTest, RegistersTheComponentWithItsSchema) {
  plugin::ComponentRegistry registry;
  registry.LoadPlugin(AMBIDEX_BINARY_DIR "/plugins/libambidex_planning_plugin.so");
  const component::ComponentSchema* schema = registry.Find("planning::MotionPlanning");
  ASSERT_NE(schema, nullptr);
  for (const char* param :
       {"scene", "default_timeout_ms", "threads", "hip", "shortcuts", "ik_attempts"}) {
    EXPECT_NE(schema->FindParam(param), nullptr) << param;
  }
  for (const char* port : {"plan_request", "plan_cancel", "plan_result"}) {
    ASSERT_NE(schema->FindPort(port), nullptr) << port;
  }
  EXPECT_EQ(schema->FindPort("plan_request")->type_name, "ambidex::msgs::PlanRequest");
  EXPECT_EQ(schema->FindPort("plan_cancel")->type_name, "ambidex::msgs::PlanCancel");
  const component::PortSpec* result = schema->FindPort("plan_result");
  EXPECT_EQ(result->type_name, "ambidex::msgs::PlanResult");
  EXPECT_EQ(result->topic, "planning/plan_result");
  EXPECT_EQ(result->qos.reliability, component::Reliability::kReliable);
  EXPECT_EQ(result->qos.durability, component::Durability::kTransientLocal);
  EXPECT_EQ(schema->FindPort("plan_request")->qos.reliability, component::Reliability::kReliable);
}

}  // namespace
}  // namespace ambidex::planning
