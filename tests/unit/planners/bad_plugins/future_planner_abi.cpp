// A plugin whose planner table claims a future planner ABI: the loader must report an ABI
// mismatch instead of reading a layout it does not know.
#include "framework/runtime/plugin/planner_abi.hpp"
#include "framework/runtime/plugin/register.hpp"

AMBIDEX_REGISTER_PLUGIN(future_planners);

extern "C" __attribute__((visibility("default"))) const ambidex_planner_descriptor*
ambidex_planners_v2(void) {
  static const ambidex_planner_descriptor d{99, 0, 0, nullptr};
  return &d;
}
