// The plugin `ambidex_planners`: the planners shipped with Ambidex, registered through the same
// planner entry point a third-party plugin uses (no component types).
#include "framework/runtime/plugin/register.hpp"
#include "plugins/planners/register_planners.hpp"
#include "plugins/planners/rrt_connect_planner.hpp"

AMBIDEX_REGISTER_PLUGIN(planners);
AMBIDEX_REGISTER_PLANNERS(ambidex::planners::RrtConnectPlanner);
