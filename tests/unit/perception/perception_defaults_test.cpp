// The Perception component's defaults that the visual correction relies on.
#include <gtest/gtest.h>

#include "components/perception/component/perception_component.hpp"

namespace ambidex::perception {
namespace {

// The execution's visual correction takes the perceived target from perception/scene, one noisy
// localisation per message. Its final alignment averages the marker frames; the target's noise
// (a few mm in depth) is averaged too only when every frame brings a new target sample. At the
// old 2 Hz, 30 averaged marker frames shared one or two target samples: demo seeds ended 6-7 mm
// from the grasp (kitchen 4, kitchen_right_blocked 7 and 20).
TEST(PerceptionDefaultsTest, TheSceneGoesOutWithEveryCameraFrame) {
  component::ComponentOptions o;
  o.name = "perception";
  PerceptionComponent c(o);
  EXPECT_GE(c.GetParam<double>("scene_rate_hz"), c.GetParam<double>("frame_rate_hz"));
}

}  // namespace
}  // namespace ambidex::perception
