#pragma once
/// @file
/// AMBIDEX_REGISTER_PLANNERS: the one line that adds planner types to a plugin (the optional
/// `ambidex_planners_v2` entry point of framework/runtime/plugin/planner_abi.hpp). The table
/// carries plugin::kPlannerAbiVersion and the kPlannerLayoutFingerprint of planner.hpp as compiled
/// into the plugin; PlannerRegistry rejects a plugin whose fingerprint differs from its own.
///
/// Usage, in ONE .cpp of the plugin, next to its AMBIDEX_REGISTER_PLUGIN line (a plugin that
/// provides only planners still declares itself with `AMBIDEX_REGISTER_PLUGIN(name);`, without
/// component types, so that the component loader accepts it too):
/// @code
///   AMBIDEX_REGISTER_PLUGIN(acme);
///   AMBIDEX_REGISTER_PLANNERS(acme::Prm, acme::Est);
/// @endcode
/// Requirements on each listed type T:
///  - T derives publicly from ambidex::planners::Planner (planner.hpp) and is complete here;
///  - `static constexpr const char kName[] = "acme::prm";` (the name `--planner` takes) and
///    `static constexpr const char kDescription[] = "...";`;
///  - a constructor `explicit T(const ambidex::planners::PlannerSetup&)`; what it throws reaches
///    the caller of PlannerRegistry::Create (derive from std::exception: hidden visibility).
#include <array>
#include <memory>

#include "framework/runtime/plugin/planner_abi.hpp"
#include "plugins/planners/planner.hpp"

namespace ambidex::planners::internal {

template <class T>
std::unique_ptr<Planner> MakePlanner(const PlannerSetup& setup) {
  return std::make_unique<T>(setup);
}

/// The planner table; one static instance per plugin.
template <class... Ts>
class PlannerTable final {
 public:
  PlannerTable()
      : types_{ambidex_planner_type{Ts::kName, Ts::kDescription, &MakePlanner<Ts>}...},
        descriptor_{plugin::kPlannerAbiVersion, kPlannerLayoutFingerprint,
                    static_cast<std::uint32_t>(sizeof...(Ts)), types_.data()} {}
  const ambidex_planner_descriptor* descriptor() const { return &descriptor_; }

 private:
  std::array<ambidex_planner_type, sizeof...(Ts)> types_;
  ambidex_planner_descriptor descriptor_;
};

}  // namespace ambidex::planners::internal

/// Defines the plugin's planner entry point `ambidex_planners_v2` (see the file comment).
#define AMBIDEX_REGISTER_PLANNERS(...)                                                           \
  extern "C" __attribute__((visibility("default"))) const ambidex_planner_descriptor*            \
  ambidex_planners_v2(void) {                                                                    \
    static const ::ambidex::planners::internal::PlannerTable<__VA_ARGS__> ambidex_planner_table; \
    return ambidex_planner_table.descriptor();                                                   \
  }                                                                                              \
  static_assert(true, "require a semicolon")
