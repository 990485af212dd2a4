// The grasp task plugin's entry point: registers grasp_task::GraspTask for graphs.
#include "components/grasp_task/component/grasp_task_component.hpp"
#include "framework/runtime/plugin/register.hpp"

AMBIDEX_REGISTER_PLUGIN(grasp_task, ambidex::grasp_task::GraspTaskComponent);
