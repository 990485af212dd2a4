#include "framework/runtime/plugin/plugin_library.hpp"

#include "framework/common/error.hpp"
#include "framework/msgs/codec.hpp"
#include "framework/msgs/idl_schema.hpp"
#include "framework/runtime/plugin/abi_layout.hpp"
#include "framework/runtime/plugin/elf_symbols.hpp"

#include <cxxabi.h>
#include <dlfcn.h>

#include <cstdlib>
#include <system_error>
#include <vector>

#include <fmt/format.h>

namespace ambidex::plugin {
namespace {

/// The ABI generation N of an exported `<prefix>N` other than `current` (1..64), or 0;
/// `exports(name)` says whether the library exports `name`.
template <class Exports>
std::uint32_t OtherAbiGeneration(const Exports& exports, const char* prefix,
                                 std::uint32_t current) {
  for (std::uint32_t version = 1; version <= 64; ++version) {
    if (version == current) continue;
    if (exports(fmt::format("{}{}", prefix, version))) return version;
  }
  return 0;
}

/// kAbiMismatch for a library exporting `<prefix><built>` instead of `entry` (ABI `current`).
PluginError OtherGenerationError(const std::string& path, std::string_view what, const char* prefix,
                                 std::uint32_t built, std::uint32_t current, const char* entry) {
  return PluginError(PluginErrorKind::kAbiMismatch, path,
                     RebuildMessage(what, built, current) +
                         fmt::format(" (it exports {}{}, not {})", prefix, built, entry));
}

PluginError NoEntryPointError(const std::string& path) {
  return PluginError(
      PluginErrorKind::kNotAPlugin, path,
      fmt::format("no entry point '{}' (is AMBIDEX_REGISTER_PLUGIN missing?)", kEntrySymbol));
}

/// The refusals that need only the exported symbols, from the file's dynamic symbol table
/// BEFORE dlopen (which runs the library's static initializers and loads its dependencies: a
/// stale plugin must not run any code before it is refused). The same errors as the dlsym
/// checks in Open, which stay authoritative for what passes here.
/// The libstdc++ string ABI and the layout fingerprint the plugin exports as constants (a plugin
/// of an older ABI-2 header exports neither: its descriptor is checked after dlopen instead).
void CheckAbiConstantsInFile(const std::string& path, const ElfExports& exports) {
  if (const auto abi = exports.Constant(kStringAbiSymbol)) {
    const auto built = static_cast<std::int32_t>(static_cast<std::uint32_t>(*abi));
    if (built != kStringAbi) {
      throw PluginError(PluginErrorKind::kAbiMismatch, path,
                        fmt::format("built with _GLIBCXX_USE_CXX11_ABI={}, this Ambidex with {}: "
                                    "rebuild the plugin with the same standard library ABI",
                                    built, kStringAbi));
    }
  }
  if (const auto layout = exports.Constant(kLayoutSymbol);
      layout && *layout != kLayoutFingerprint) {
    throw PluginError(PluginErrorKind::kAbiMismatch, path,
                      FingerprintMessage("plugin", *layout, kLayoutFingerprint, kAbiVersion,
                                         "framework/runtime/plugin/abi_layout.hpp"));
  }
}

void CheckEntryPointsInFile(const std::string& path, const ElfExports& exports) {
  const auto has = [&](const std::string& name) { return exports.Has(name); };
  if (!exports.Has(kEntrySymbol)) {
    if (const std::uint32_t built = OtherAbiGeneration(has, kEntrySymbolPrefix, kAbiVersion)) {
      throw OtherGenerationError(path, "plugin", kEntrySymbolPrefix, built, kAbiVersion,
                                 kEntrySymbol);
    }
    throw NoEntryPointError(path);
  }
  CheckAbiConstantsInFile(path, exports);
  if (!exports.Has(kPlannerEntrySymbol)) {
    if (const std::uint32_t built =
            OtherAbiGeneration(has, kPlannerEntrySymbolPrefix, kPlannerAbiVersion)) {
      throw OtherGenerationError(path, "planner", kPlannerEntrySymbolPrefix, built,
                                 kPlannerAbiVersion, kPlannerEntrySymbol);
    }
  }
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
  // Refuse from the file alone what its symbols already refuse: nothing of it runs.
  CheckEntryPointsInFile(path, ReadElfExports(file));
  // A name without a slash would make dlopen search the library path instead of opening the
  // file just checked.
  const std::string load_path = path.find('/') == std::string::npos ? "./" + path : path;
  dlerror();
  void* handle = dlopen(load_path.c_str(), RTLD_NOW | RTLD_LOCAL);
  if (handle == nullptr) {
    const char* text = dlerror();
    throw ClassifyDlopenError(path, text ? text : "dlopen failed");
  }
  const auto dlsym_has = [&](const std::string& name) {
    return dlsym(handle, name.c_str()) != nullptr;
  };
  auto entry = reinterpret_cast<ambidex_plugin_entry_fn>(dlsym(handle, kEntrySymbol));
  if (entry == nullptr) {
    // A plugin of another ABI generation exports ambidex_plugin_v<N> (e.g. v1, built before the
    // layouts changed): say so instead of "not a plugin", and never call its entry point.
    // (Normally refused before dlopen by CheckEntryPointsInFile; dlsym stays authoritative.)
    if (const std::uint32_t built =
            OtherAbiGeneration(dlsym_has, kEntrySymbolPrefix, kAbiVersion)) {
      dlclose(handle);
      throw OtherGenerationError(path, "plugin", kEntrySymbolPrefix, built, kAbiVersion,
                                 kEntrySymbol);
    }
    dlclose(handle);
    throw NoEntryPointError(path);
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
                                         "framework/runtime/plugin/abi_layout.hpp"));
  }
  // The optional planner table (planner_abi.hpp): absent is fine, present must be well-formed.
  const ambidex_planner_descriptor* planners = nullptr;
  auto planner_entry =
      reinterpret_cast<ambidex_planners_entry_fn>(dlsym(handle, kPlannerEntrySymbol));
  if (planner_entry == nullptr) {
    if (const std::uint32_t built =
            OtherAbiGeneration(dlsym_has, kPlannerEntrySymbolPrefix, kPlannerAbiVersion)) {
      dlclose(handle);
      throw OtherGenerationError(path, "planner", kPlannerEntrySymbolPrefix, built,
                                 kPlannerAbiVersion, kPlannerEntrySymbol);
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
  const ambidex_messages_descriptor* messages = ReadMessageTable(handle, path);
  auto library = std::shared_ptr<PluginLibrary>(new PluginLibrary(handle, file, descriptor));
  library->planners_ = planners;
  library->RegisterMessages(messages);
  return library;
}

const ambidex_messages_descriptor* PluginLibrary::ReadMessageTable(void* handle,
                                                                   const std::string& path) {
  const auto dlsym_has = [&](const std::string& name) {
    return dlsym(handle, name.c_str()) != nullptr;
  };
  auto entry = reinterpret_cast<ambidex_messages_entry_fn>(dlsym(handle, kMessagesEntrySymbol));
  if (entry == nullptr) {
    if (const std::uint32_t built =
            OtherAbiGeneration(dlsym_has, kMessagesEntrySymbolPrefix, kMessagesAbiVersion)) {
      dlclose(handle);
      throw OtherGenerationError(path, "message", kMessagesEntrySymbolPrefix, built,
                                 kMessagesAbiVersion, kMessagesEntrySymbol);
    }
    return nullptr;
  }
  const ambidex_messages_descriptor* messages = entry();
  std::string detail;
  if (messages == nullptr) {
    detail = fmt::format("'{}' returned null", kMessagesEntrySymbol);
  } else if (messages->abi_version != kMessagesAbiVersion) {
    dlclose(handle);
    throw PluginError(PluginErrorKind::kAbiMismatch, path,
                      RebuildMessage("message", messages->abi_version, kMessagesAbiVersion));
  } else if (messages->layout_fingerprint != kMessagesLayoutFingerprint) {
    dlclose(handle);
    throw PluginError(
        PluginErrorKind::kAbiMismatch, path,
        FingerprintMessage("message", messages->layout_fingerprint, kMessagesLayoutFingerprint,
                           kMessagesAbiVersion, "framework/runtime/plugin/message_abi.hpp"));
  } else if (messages->num_types > 0 && messages->types == nullptr) {
    detail = fmt::format("'{}' lists message types but has no table", kMessagesEntrySymbol);
  }
  if (!detail.empty()) {
    dlclose(handle);
    throw PluginError(PluginErrorKind::kNotAPlugin, path, detail);
  }
  return messages;
}

void PluginLibrary::RegisterMessages(const ambidex_messages_descriptor* messages) {
  if (messages == nullptr) return;
  std::vector<msgs::MessageCodec> codecs;
  for (std::uint32_t i = 0; i < messages->num_types; ++i) {
    const ambidex_message_type& t = messages->types[i];
    codecs.push_back({t.type_name, t.descriptor, t.fields});
  }
  try {
    msgs::RegisterCodecs(this, codecs);
  } catch (const InputError& e) {
    throw PluginError(PluginErrorKind::kDuplicateType, path_.string(), e.what());
  }
  messages_ = messages;  // from here on the destructor unregisters
  std::vector<msgs::internal::IdlSource> idl;
  for (std::uint32_t i = 0; messages->idl_files != nullptr && i < messages->num_idl_files; ++i)
    idl.push_back({messages->idl_files[i].path, messages->idl_files[i].text});
  msgs::RegisterIdlSources(this, idl);
}

PluginLibrary::PluginLibrary(void* handle, std::filesystem::path path,
                             const ambidex_plugin_descriptor* descriptor)
    : handle_(handle), path_(std::move(path)), descriptor_(descriptor) {}

PluginLibrary::~PluginLibrary() {
  if (messages_ != nullptr) {
    msgs::UnregisterCodecs(this);
    msgs::UnregisterIdlSources(this);
  }
  if (handle_ != nullptr) dlclose(handle_);
}

}  // namespace ambidex::plugin
