#include "framework/plugin/plugin_library.hpp"

#include <cxxabi.h>
#include <dlfcn.h>

#include <cstdlib>
#include <system_error>

#include <fmt/format.h>

namespace ambidex::plugin {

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
    // A plugin of another ABI generation exports ambidex_plugin_v<N>: say so instead of "not a
    // plugin".
    for (int version = 2; version <= 16; ++version) {
      if (static_cast<std::uint32_t>(version) == kAbiVersion) continue;
      if (dlsym(handle, fmt::format("ambidex_plugin_v{}", version).c_str()) != nullptr) {
        dlclose(handle);
        throw PluginError(
            PluginErrorKind::kAbiMismatch, path,
            fmt::format("expected ABI version {}, got {} (it exports ambidex_plugin_v{})",
                        kAbiVersion, version, version));
      }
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
    throw PluginError(
        PluginErrorKind::kAbiMismatch, path,
        fmt::format("expected ABI version {}, got {} (rebuild the plugin against this framework)",
                    kAbiVersion, got));
  }
  if (descriptor->num_types > 0 && descriptor->types == nullptr) {
    dlclose(handle);
    throw PluginError(PluginErrorKind::kNotAPlugin, path,
                      "the descriptor lists types but has no type table");
  }
  // The optional planner table (planner_abi.hpp): absent is fine, present must be well-formed.
  const ambidex_planner_descriptor* planners = nullptr;
  if (auto planner_entry =
          reinterpret_cast<ambidex_planners_entry_fn>(dlsym(handle, kPlannerEntrySymbol))) {
    planners = planner_entry();
    const char* problem = nullptr;
    std::string detail;
    if (planners == nullptr) {
      problem = "returned null";
    } else if (planners->abi_version != kPlannerAbiVersion) {
      detail = fmt::format("'{}': expected planner ABI version {}, got {} (rebuild the plugin)",
                           kPlannerEntrySymbol, kPlannerAbiVersion, planners->abi_version);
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
