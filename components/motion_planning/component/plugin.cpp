// The planning plugin's entry point: registers planning::MotionPlanning for graphs.
#include "components/motion_planning/component/motion_planning_component.hpp"
#include "framework/runtime/plugin/register.hpp"

AMBIDEX_REGISTER_PLUGIN(planning, ambidex::planning::MotionPlanningComponent);
