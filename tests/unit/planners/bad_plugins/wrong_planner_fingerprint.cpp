// The current planner entry point and version, but a planner layout fingerprint that is not the
// host's (a planner plugin built against planning headers whose layouts changed without a
// version bump): PlannerRegistry must reject it naming the file and both fingerprints.
#include "framework/runtime/plugin/planner_abi.hpp"
#include "framework/runtime/plugin/register.hpp"

AMBIDEX_REGISTER_PLUGIN(wrong_planner_fingerprint);

extern "C" __attribute__((visibility("default"))) const ambidex_planner_descriptor*
ambidex_planners_v2(void) {
  static const ambidex_planner_descriptor d{ambidex::plugin::kPlannerAbiVersion,
                                            0xfedcba9876543210ull, 0, nullptr};
  return &d;
}
