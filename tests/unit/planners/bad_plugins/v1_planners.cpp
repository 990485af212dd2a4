// A current component descriptor next to a planner table of planner ABI 1 (exported as
// ambidex_planners_v1, the ABI 1 table layout without a fingerprint): the loader must report
// "built against planner ABI 1" from the symbol alone and never call it (calling it aborts).
#include <cstdint>
#include <cstdlib>

#include "framework/runtime/plugin/register.hpp"

AMBIDEX_REGISTER_PLUGIN(v1_planners);

namespace {
struct V1PlannerTable {  // ambidex_planner_descriptor of planner ABI 1
  std::uint32_t abi_version;
  std::uint32_t num_planners;
  const void* planners;
};
}  // namespace

extern "C" __attribute__((visibility("default"))) const void* ambidex_planners_v1(void) {
  static const V1PlannerTable table{1, 0, nullptr};
  std::abort();
  return &table;
}
