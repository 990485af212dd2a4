// The reactive plugin registers reactive::Reactive with its parameters and ports.
#include <gtest/gtest.h>

#include "framework/runtime/plugin/component_registry.hpp"

namespace ambidex::reactive {
namespace {

TEST(ReactivePluginTest, RegistersTheComponentWithItsSchema) {
  plugin::ComponentRegistry registry;
  registry.LoadPlugin(AMBIDEX_BINARY_DIR "/plugins/libambidex_reactive_plugin.so");
  const component::ComponentSchema* schema = registry.Find("reactive::Reactive");
  ASSERT_NE(schema, nullptr);
  for (const char* param : {"scene", "force_deadband", "collision_force", "collision_force_rate",
                            "force_gain", "reference", "mapping", "held_object_mass"}) {
    EXPECT_NE(schema->FindParam(param), nullptr) << param;
  }
  for (const char* port :
       {"wrench_left", "wrench_right", "joint_state", "status", "hand_state", "compliance"}) {
    EXPECT_NE(schema->FindPort(port), nullptr) << port;
  }
  EXPECT_EQ(schema->FindPort("compliance")->topic, "reactive/compliance");
  EXPECT_EQ(schema->FindPort("compliance")->type_name, "ambidex::msgs::ComplianceCommand");
  EXPECT_EQ(schema->FindPort("status")->topic, "execution/status");
}

}  // namespace
}  // namespace ambidex::reactive
