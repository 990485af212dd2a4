// The simulation plugin registers simulation::Simulation with its parameters and ports.
#include <gtest/gtest.h>

#include "framework/runtime/plugin/component_registry.hpp"

namespace ambidex::simulation {
namespace {

TEST(SimulationPluginTest, RegistersTheComponentWithItsSchema) {
  plugin::ComponentRegistry registry;
  registry.LoadPlugin(AMBIDEX_BINARY_DIR "/plugins/libambidex_simulation_plugin.so");
  const component::ComponentSchema* schema = registry.Find("simulation::Simulation");
  ASSERT_NE(schema, nullptr);
  for (const char* param :
       {"urdf", "scene", "realtime_factor", "watchdog_s", "encoder_offset_std", "seed"}) {
    EXPECT_NE(schema->FindParam(param), nullptr) << param;
  }
  for (const char* port : {"joint_velocity_command", "joint_state", "wrench_left", "wrench_right",
                           "clock", "true_joint_state", "true_objects"}) {
    EXPECT_NE(schema->FindPort(port), nullptr) << port;
  }
  EXPECT_EQ(schema->FindPort("joint_state")->type_name, "ambidex::msgs::JointState");
  EXPECT_EQ(schema->FindPort("clock")->topic, "clock");
}

}  // namespace
}  // namespace ambidex::simulation
