#include "framework/plugin/plugin_library.hpp"

#include "framework/plugin/abi_layout.hpp"

#include <cxxabi.h>
#include <dlfcn.h>

#include <cstdlib>
#include <system_error>

#include <fmt/format.h>

namespace ambidex::plugin {
namespace {

/// The ABI generation N of an exported `<prefix>N` other than `current` (1..64), or 0.
std::uint32_t OtherAbiGeneration(void* handle, const char* prefix, std::uint32_t current) {
  for (std::uint32_t version = 1; version <= 64; ++version) {
    if (version == current) continue;
    if (dlsym(handle, fmt::format("{}{}", prefix, version).c_str()) != nullptr) return version;
  }
  return 0;
}

}  // namespace

std::string RebuildMessage(std::string_view what, std::uint32_t built, std::uint32_t loads) {
  return fmt::format("built against {} ABI {}, this Ambidex loads ABI {}; rebuild the plugin{}",
                     what, built, loads,
                     built > loads ? " against this Ambidex or use a newer Ambidex" : "");
}

std::string FingerprintMessage(std::string_view what, std::uint64_t plugin_fingerprint,
                               std::uint64_t expected, std::uint32_t abi_version,
                               std::string_view layout_list) {
  return fmt::format(
      "{} layout fingerprint {:#018x} differs from this Ambidex's {:#018x} (both ABI {}: a type "
      "listed in {} changed layout, or another standard library / compiler ABI was used); "
      "rebuild the plugin against the headers of this Ambidex",
      what, plugin_fingerprint, expected, abi_version, layout_list);
}

std::string Demangle(const std::string& symbol) {
  int status = 0;
  char* out = abi::__cxa_demangle(symbol.c_str(), nullptr, nullptr, &status);
  if (status != 0 || out == nullptr) return symbol;
  std::string result(out);
  std::free(out);
  return result;
}

PluginError ClassifyDlopenError(const std::string& path, const std::string& text) {
  static constexpr std::string_view kUndefined = "undefined symbol: ";
  if (const auto at = text.find(kUndefined); at != std::string::npos) {
    std::string symbol = text.substr(at + kUndefined.size());
    if (const auto end = symbol.find_first_of(" ,\t\n("); end != std::string::npos)
      symbol.resize(end);
    const std::string pretty = Demangle(symbol);
    return PluginError(PluginErrorKind::kUndefinedSymbol, path,
                       pretty == symbol ? symbol : fmt::format("{} ({})", pretty, symbol));
  }
  if (text.find("invalid ELF header") != std::string::npos ||
      text.find("file too short") != std::string::npos ||
      text.find("not an ELF") != std::string::npos) {
    return PluginError(PluginErrorKind::kNotAPlugin, path,
                       fmt::format("not a shared library ({})", text));
  }
  return PluginError(PluginErrorKind::kLoadFailed, path, text);
}

std::shared_ptr<PluginLibrary> PluginLibrary::Open(const std::filesystem::path& file) {
  const std::string path = file.string();
  std::error_code ec;
  if (!std::filesystem::is_regular_file(file, ec)) {
    throw PluginError(PluginErrorKind::kFileNotFound, path, "no such file");
  }
  dlerror();
  void* handle = dlopen(path.c_str(), RTLD_NOW | RTLD_LOCAL);
  if (handle == nullptr) {
    const char* text = dlerror();
    throw ClassifyDlopenError(path, text ? text : "dlopen failed");
  }
  auto entry = reinterpret_cast<ambidex_plugin_entry_fn>(dlsym(handle, kEntrySymbol));
  if (entry == nullptr) {
    // A plugin of another ABI generation exports ambidex_plugin_v<N> (e.g. v1, built before the
    // layouts changed): say so instead of "not a plugin", and never call its entry point.
    if (const std::uint32_t built = OtherAbiGeneration(handle, kEntrySymbolPrefix, kAbiVersion)) {
      dlclose(handle);
      throw PluginError(
          PluginErrorKind::kAbiMismatch, path,
          RebuildMessage("plugin", built, kAbiVersion) +
              fmt::format(" (it exports {}{}, not {})", kEntrySymbolPrefix, built, kEntrySymbol));
    }
    dlclose(handle);
    throw PluginError(
        PluginErrorKind::kNotAPlugin, path,
        fmt::format("no entry point '{}' (is AMBIDEX_REGISTER_PLUGIN missing?)", kEntrySymbol));
  }
  const ambidex_plugin_descriptor* descriptor = entry();
  if (descriptor == nullptr) {
    dlclose(handle);
    throw PluginError(PluginErrorKind::kNotAPlugin, path,
                      fmt::format("'{}' returned null", kEntrySymbol));
  }
  if (descriptor->abi_version != kAbiVersion) {
    const std::uint32_t got = descriptor->abi_version;
    dlclose(handle);
    throw PluginError(PluginErrorKind::kAbiMismatch, path,
                      RebuildMessage("plugin", got, kAbiVersion) +
                          fmt::format(" (the abi_version of its '{}' descriptor)", kEntrySymbol));
  }
  if (descriptor->layout_fingerprint != kLayoutFingerprint) {
    const std::uint64_t got = descriptor->layout_fingerprint;
    dlclose(handle);
    throw PluginError(PluginErrorKind::kAbiMismatch, path,
                      FingerprintMessage("plugin", got, kLayoutFingerprint, kAbiVersion,
                                         "framework/plugin/abi_layout.hpp"));
  }
  // The optional planner table (planner_abi.hpp): absent is fine, present must be well-formed.
  const ambidex_planner_descriptor* planners = nullptr;
  auto planner_entry =
      reinterpret_cast<ambidex_planners_entry_fn>(dlsym(handle, kPlannerEntrySymbol));
  if (planner_entry == nullptr) {
    if (const std::uint32_t built =
            OtherAbiGeneration(handle, kPlannerEntrySymbolPrefix, kPlannerAbiVersion)) {
      dlclose(handle);
      throw PluginError(PluginErrorKind::kAbiMismatch, path,
                        RebuildMessage("planner", built, kPlannerAbiVersion) +
                            fmt::format(" (it exports {}{}, not {})", kPlannerEntrySymbolPrefix,
                                        built, kPlannerEntrySymbol));
    }
  } else {
    planners = planner_entry();
    const char* problem = nullptr;
    std::string detail;
    if (planners == nullptr) {
      problem = "returned null";
    } else if (planners->abi_version != kPlannerAbiVersion) {
      detail = RebuildMessage("planner", planners->abi_version, kPlannerAbiVersion) +
               fmt::format(" (the abi_version of its '{}' table)", kPlannerEntrySymbol);
    } else if (planners->num_planners > 0 && planners->planners == nullptr) {
      problem = "lists planners but has no planner table";
    }
    if (problem != nullptr || !detail.empty()) {
      dlclose(handle);
      if (!detail.empty()) throw PluginError(PluginErrorKind::kAbiMismatch, path, detail);
      throw PluginError(PluginErrorKind::kNotAPlugin, path,
                        fmt::format("'{}' {}", kPlannerEntrySymbol, problem));
    }
  }
  auto library = std::shared_ptr<PluginLibrary>(new PluginLibrary(handle, file, descriptor));
  library->planners_ = planners;
  return library;
}

PluginLibrary::PluginLibrary(void* handle, std::filesystem::path path,
                             const ambidex_plugin_descriptor* descriptor)
    : handle_(handle), path_(std::move(path)), descriptor_(descriptor) {}

PluginLibrary::~PluginLibrary() {
  if (handle_ != nullptr) dlclose(handle_);
}

}  // namespace ambidex::plugin
