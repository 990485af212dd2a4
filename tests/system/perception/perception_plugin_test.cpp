// The perception plugin registers perception::Perception with its schema, and the example graph
// scenes/perception.yaml (simulation + perception + planning) validates against the plugins.
#include <gtest/gtest.h>

#include "framework/runtime/graph/graph_builder.hpp"
#include "framework/runtime/plugin/component_registry.hpp"

namespace ambidex::perception {
namespace {

void Load(plugin::ComponentRegistry& registry) {
  for (const char* name : {"perception", "simulation", "planning"}) {
    registry.LoadPlugin(std::string(AMBIDEX_BINARY_DIR "/plugins/libambidex_") + name +
                        "_plugin.so");
  }
}

TEST(PerceptionPluginTest, RegistersTheComponentWithItsSchema) {
  plugin::ComponentRegistry registry;
  Load(registry);
  const component::ComponentSchema* schema = registry.Find("perception::Perception");
  ASSERT_NE(schema, nullptr);
  for (const char* param :
       {"scene", "frame_rate_hz", "latency_s", "scene_rate_hz", "pixel_noise_std",
        "orientation_noise_std", "seed", "use_sim_time", "self_occlusion"}) {
    EXPECT_NE(schema->FindParam(param), nullptr) << param;
  }
  const struct {
    const char* port;
    const char* type;
    const char* topic;
  } ports[] = {
      {"true_joint_state", "ambidex::msgs::JointState", "sim/true_joint_state"},
      {"true_objects", "ambidex::msgs::ObjectList", "sim/true_objects"},
      {"joint_state", "ambidex::msgs::JointState", "robot/joint_state"},
      {"scene", "ambidex::msgs::Scene", "perception/scene"},
      {"hand_markers", "ambidex::msgs::HandMarkerObservation", "perception/hand_markers"},
  };
  for (const auto& p : ports) {
    const component::PortSpec* spec = schema->FindPort(p.port);
    ASSERT_NE(spec, nullptr) << p.port;
    EXPECT_EQ(spec->type_name, p.type) << p.port;
    EXPECT_EQ(spec->topic, p.topic) << p.port;
  }
  const component::PortSpec* scene = schema->FindPort("scene");
  EXPECT_EQ(scene->qos.reliability, component::Reliability::kReliable);
  EXPECT_EQ(scene->qos.durability, component::Durability::kTransientLocal);
  EXPECT_EQ(scene->qos.depth, 1);
}

TEST(PerceptionPluginTest, ThePerceptionGraphValidates) {
  plugin::ComponentRegistry registry;
  Load(registry);
  const graph::CheckedGraph g =
      graph::LoadAndValidate(AMBIDEX_SOURCE_DIR "/scenes/perception.yaml", {}, registry);
  std::string errors;
  for (const graph::Diagnostic& d : g.errors)
    errors += d.ToString() + "\n";
  EXPECT_TRUE(g.errors.empty()) << errors;
  // A bad value is caught before anything runs, naming the parameter.
  const graph::CheckedGraph bad = graph::LoadAndValidate(
      AMBIDEX_SOURCE_DIR "/scenes/perception.yaml", {{"frame_rate_hz", "-1"}}, registry);
  ASSERT_FALSE(bad.errors.empty());
  bool named = false;
  for (const graph::Diagnostic& d : bad.errors)
    named = named || d.message.find("frame_rate_hz") != std::string::npos;
  EXPECT_TRUE(named);
}

}  // namespace
}  // namespace ambidex::perception
