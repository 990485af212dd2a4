#pragma once
/// @file
/// The planner half of the plugin contract: a SECOND, optional `extern "C"` entry point,
/// `ambidex_planners_v2`, next to `ambidex_plugin_v2`, returning a table of planner types (name,
/// description, factory) whose first fields are its version and its layout fingerprint
/// (planners::kPlannerLayoutFingerprint, plugins/planners/planner.hpp: PlannerSetup, Planner,
/// TerminationCondition, StateSpace, the validators, Path, ...). PluginLibrary::Open checks the
/// version (and reports an older `ambidex_planners_v1` as built against planner ABI 1);
/// PlannerRegistry checks the fingerprint against the one its user was compiled with.
///
/// Why a second entry point and not a table appended to ambidex_plugin_descriptor: a loader
/// cannot tell whether an old v1 descriptor ends before an appended field (it has no size
/// field), so reading it would run past the end of every existing plugin's descriptor. A symbol
/// is either exported or not: dlsym() answers that safely, a plugin without planners does not
/// export it, and the planner table carries its own version and fingerprint as its first fields.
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

/// Bumped (with kPlannerEntrySymbol) whenever ambidex_planner_descriptor or a planner boundary
/// type changes layout; the planner layout fingerprint catches a change that was not bumped.
inline constexpr std::uint32_t kPlannerAbiVersion = 2;

/// The name of the optional planner entry point of version 2.
inline constexpr const char* kPlannerEntrySymbol = "ambidex_planners_v2";

/// The planner entry point name without the version number: "ambidex_planners_v".
inline constexpr const char* kPlannerEntrySymbolPrefix = "ambidex_planners_v";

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

/// What `ambidex_planners_v2()` returns. Owned by the plugin; valid while it is loaded.
struct ambidex_planner_descriptor {
  std::uint32_t abi_version;  ///< must stay the first field; equals kPlannerAbiVersion
  /// Must stay the second field (offset 8): the plugin's planners::kPlannerLayoutFingerprint.
  std::uint64_t layout_fingerprint;
  std::uint32_t num_planners;
  const ambidex_planner_type* planners;  ///< num_planners entries
};

/// The type of the planner entry point.
using ambidex_planners_entry_fn = const ambidex_planner_descriptor* (*)(void);

}  // extern "C"
