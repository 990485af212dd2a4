#pragma once
/// @file
/// The planner types known to a process: name -> factory, filled from the optional
/// `ambidex_planners_v2` entry point of plugins (planner_abi.hpp) or by hand. `ambidex plan
/// --planner NAME` creates its planner through it and `ambidex plugins` lists it. The framework
/// stores factories only; the Planner interface is plugins/planners/planner.hpp, which also
/// computes the planner layout fingerprint (planners::kPlannerLayoutFingerprint) that every
/// loaded planner table must carry: the default constructor takes it from there, so a TU that
/// creates a registry includes planner.hpp.
#include <cstdint>
#include <filesystem>
#include <map>
#include <memory>
#include <string>
#include <string_view>
#include <type_traits>
#include <vector>

#include "framework/runtime/plugin/planner_abi.hpp"
#include "framework/runtime/plugin/plugin_error.hpp"

namespace ambidex::plugin {

class PluginLibrary;

/// What the registry knows about one planner type.
struct PlannerInfo {
  std::string name;
  std::string description;
  std::string plugin;          ///< the plugin's name, or "" when registered by hand
  std::filesystem::path file;  ///< the plugin file, or empty
};

/// Not thread-safe: fill it first, then read it from any thread.
/// Lifetime: planners created through it must be destroyed before the registry (their code lives
/// in the plugin libraries the registry keeps loaded).
class PlannerRegistry final {
 public:
  /// A registry that accepts the planner tables of the layout its user was compiled with:
  /// planners::kPlannerLayoutFingerprint of plugins/planners/planner.hpp (found by
  /// argument-dependent lookup of PlannerLayoutFingerprint; a template only so that the
  /// framework never includes planner.hpp: include it where the registry is created).
  template <class P = planners::Planner>
  PlannerRegistry() : PlannerRegistry(PlannerLayoutFingerprint(std::type_identity<P>{})) {}
  /// A registry that accepts the planner tables whose layout fingerprint is
  /// `planner_layout_fingerprint` (tests use it to simulate another layout).
  explicit PlannerRegistry(std::uint64_t planner_layout_fingerprint);
  ~PlannerRegistry();
  PlannerRegistry(const PlannerRegistry&) = delete;
  PlannerRegistry& operator=(const PlannerRegistry&) = delete;

  /// Registers a planner type by hand.
  /// @throws PluginError kDuplicateType if `name` is registered already; InputError if `name`
  ///         is empty or `factory` is null.
  void Add(std::string name, std::string description, PlannerFactory factory);
  /// Loads one plugin file and registers all its planners (none when it has no planner entry
  /// point), or none of them on failure.
  /// @throws PluginError of any kind PluginLibrary::Open reports; kAbiMismatch naming the file
  ///         and both fingerprints when the planner table's layout fingerprint differs from
  ///         planner_layout_fingerprint(); kDuplicateType naming both origins; kNotAPlugin for
  ///         an entry without a name or factory.
  void LoadPlugin(const std::filesystem::path& file);
  /// Loads every plugin file found in `dirs` and returns the failures (the others register).
  std::vector<PluginError> LoadAll(const std::vector<std::filesystem::path>& dirs);

  /// The planner layout fingerprint loaded tables must carry.
  std::uint64_t planner_layout_fingerprint() const { return planner_layout_fingerprint_; }

  /// The planner `name`, or null.
  const PlannerInfo* Find(std::string_view name) const;
  /// Every planner, sorted by name.
  std::vector<PlannerInfo> List() const;
  /// The factory of planner `name`.
  /// @throws ambidex::InputError naming the known planners if `name` is unknown.
  PlannerFactory Factory(std::string_view name) const;
  /// Creates planner `name` on `setup` (which must outlive the planner). A template only so
  /// that planners::Planner (plugins/planners/planner.hpp) is complete where it is called: the
  /// framework itself never sees the planner interface.
  /// @throws ambidex::InputError naming the known planners if `name` is unknown; whatever the
  ///         planner's constructor throws.
  template <class P = planners::Planner>
  std::unique_ptr<P> Create(std::string_view name, const planners::PlannerSetup& setup) const {
    return Factory(name)(setup);
  }

 private:
  struct Entry {
    PlannerInfo info;
    PlannerFactory factory = nullptr;
    std::shared_ptr<PluginLibrary> library;  // keeps the factory's code loaded
  };
  std::uint64_t planner_layout_fingerprint_;
  std::map<std::string, Entry, std::less<>> entries_;
};

}  // namespace ambidex::plugin
