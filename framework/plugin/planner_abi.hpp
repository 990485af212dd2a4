#pragma once
/// @file
/// The planner half of the plugin contract: a SECOND, optional `extern "C"` entry point,
/// `ambidex_planners_v1`, next to `ambidex_plugin_v1`, returning a table of planner types (name,
/// description, factory). ABI v1 of the component descriptor (plugin_abi.hpp) is unchanged.
///
/// Why a second entry point and not a table appended to ambidex_plugin_descriptor: a loader
/// cannot tell whether an old v1 descriptor ends before an appended field (it has no size
/// field), so reading it would run past the end of every existing plugin's descriptor. A symbol
/// is either exported or not: dlsym() answers that safely, old plugins keep loading unchanged,
/// and the planner table carries its own version as its first field.
///
/// The planner interface itself (planners::Planner, planners::PlannerSetup) lives with the
/// planners (plugins/planners/planner.hpp, on top of ambidex_planning); the framework only
/// stores the factories, so it does not depend on the planning library. Plugins do not write
/// this by hand: AMBIDEX_REGISTER_PLANNERS (plugins/planners/register_planners.hpp) generates it.
#include <cstdint>
#include <memory>

namespace ambidex::planners {
class Planner;
struct PlannerSetup;
}  // namespace ambidex::planners

namespace ambidex::plugin {

/// Bumped whenever ambidex_planner_descriptor, PlannerSetup or the Planner base changes layout.
inline constexpr std::uint32_t kPlannerAbiVersion = 1;

/// The name of the optional planner entry point of version 1.
inline constexpr const char* kPlannerEntrySymbol = "ambidex_planners_v1";

/// Builds one planner on the caller's problem setup (space + validators, owned by the caller).
using PlannerFactory = std::unique_ptr<planners::Planner> (*)(const planners::PlannerSetup&);

}  // namespace ambidex::plugin

extern "C" {

/// One planner type a plugin provides.
struct ambidex_planner_type {
  const char* name;         ///< e.g. "rrt_connect" or "acme::prm", unique over all plugins
  const char* description;  ///< one sentence for `ambidex plugins`; may be ""
  ambidex::plugin::PlannerFactory factory;
};

/// What `ambidex_planners_v1()` returns. Owned by the plugin; valid while it is loaded.
struct ambidex_planner_descriptor {
  std::uint32_t abi_version;  ///< must stay the first field; equals kPlannerAbiVersion
  std::uint32_t num_planners;
  const ambidex_planner_type* planners;  ///< num_planners entries
};

/// The type of the planner entry point.
using ambidex_planners_entry_fn = const ambidex_planner_descriptor* (*)(void);

}  // extern "C"
