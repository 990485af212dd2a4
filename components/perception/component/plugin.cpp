// The perception plugin's entry point: registers perception::Perception for graphs.
#include "components/perception/component/perception_component.hpp"
#include "framework/runtime/plugin/register.hpp"

AMBIDEX_REGISTER_PLUGIN(perception, ambidex::perception::PerceptionComponent);
