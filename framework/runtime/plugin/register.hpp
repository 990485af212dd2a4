#pragma once
/// @file
/// AMBIDEX_REGISTER_PLUGIN: the one line that turns a shared library into an Ambidex plugin.
///
/// Usage, on the last line of ONE .cpp of the plugin (after including the component headers):
/// @code
///   AMBIDEX_REGISTER_PLUGIN(example, example::Talker, example::Listener);
/// @endcode
///
/// Requirements on each listed type T:
///  - T derives publicly from ambidex::component::Component and is complete at the macro;
///  - T has a constructor `explicit T(const ambidex::component::ComponentOptions&)` that only
///    declares parameters and ports (the loader calls it with `runtime == nullptr` to read the
///    schema); an exception thrown there is reported as "factory threw" with its message;
///  - the type name the graphs use is `T::kType` when T declares
///    `static constexpr const char kType[] = "ns::Name";`, else the spelling in the macro
///    (without a leading "::"), so spell the qualified name, e.g. `example::Talker`;
///  - an optional `static constexpr const char kDescription[] = "...";` is shown by
///    `ambidex plugins`;
///  - no template arguments with commas in the list (use an alias).
/// Requirements on the plugin:
///  - plugin_name is an identifier (or a string literal);
///  - the macro appears once per shared library;
///  - build with hidden visibility (`ambidex_add_plugin()` in cmake/AmbidexPlugin.cmake does):
///    only the entry point `ambidex_plugin_v2` is exported, so two plugins never clash on a
///    symbol. Consequence: do not throw exception types defined only in a plugin and expect the
///    host to catch them by type; derive from std::exception (the message is kept).
/// The descriptor carries kAbiVersion and the layout fingerprint this plugin was compiled with
/// (abi_layout.hpp); the loader rejects a plugin whose fingerprint differs from its own.
#include <array>
#include <concepts>
#include <cstdint>
#include <memory>
#include <string>
#include <string_view>
#include <vector>

#include "framework/runtime/component/component.hpp"
#include "framework/runtime/component/component_options.hpp"
#include "framework/runtime/plugin/abi_layout.hpp"
#include "framework/runtime/plugin/plugin_abi.hpp"

namespace ambidex::plugin::internal {

/// The factory stored in the descriptor for type T.
template <class T>
std::unique_ptr<component::Component> Make(const component::ComponentOptions& options) {
  return std::make_unique<T>(options);
}

template <class T>
std::string TypeNameOf(std::string_view spelled) {
  if constexpr (requires {
                  { T::kType } -> std::convertible_to<std::string_view>;
                }) {
    return std::string(std::string_view(T::kType));
  } else {
    return std::string(spelled);
  }
}

template <class T>
std::string DescriptionOf() {
  if constexpr (requires {
                  { T::kDescription } -> std::convertible_to<std::string_view>;
                }) {
    return std::string(std::string_view(T::kDescription));
  } else {
    return "";
  }
}

/// Splits the stringified macro list "a::B, c::D" into trimmed names without a leading "::".
inline std::vector<std::string_view> SplitTypeList(std::string_view list) {
  std::vector<std::string_view> out;
  while (!list.empty()) {
    const std::size_t comma = list.find(',');
    std::string_view item = list.substr(0, comma);
    while (!item.empty() && item.front() == ' ')
      item.remove_prefix(1);
    while (!item.empty() && item.back() == ' ')
      item.remove_suffix(1);
    if (item.starts_with("::")) item.remove_prefix(2);
    out.push_back(item);
    if (comma == std::string_view::npos) break;
    list.remove_prefix(comma + 1);
  }
  return out;
}

/// Removes the quotes around a plugin name given as a string literal.
inline std::string_view UnquotePluginName(std::string_view name) {
  if (name.size() >= 2 && name.front() == '"' && name.back() == '"')
    return name.substr(1, name.size() - 2);
  return name;
}

/// The descriptor and the storage its pointers refer to; one static instance per plugin.
template <class... Ts>
class DescriptorHolder final {
 public:
  DescriptorHolder(std::string_view plugin_name, std::string_view spelled_types)
      : name_(UnquotePluginName(plugin_name)) {
    const std::vector<std::string_view> spelled = SplitTypeList(spelled_types);
    std::size_t i = 0;
    ((type_names_[i] = TypeNameOf<Ts>(i < spelled.size() ? spelled[i] : std::string_view{}),
      descriptions_[i] = DescriptionOf<Ts>(), factories_[i] = &Make<Ts>, ++i),
     ...);
    for (std::size_t k = 0; k < sizeof...(Ts); ++k) {
      types_[k] =
          ambidex_component_type{type_names_[k].c_str(), descriptions_[k].c_str(), factories_[k]};
    }
    descriptor_ =
        ambidex_plugin_descriptor{kAbiVersion, kLayoutFingerprint, name_.c_str(),
                                  static_cast<std::uint32_t>(sizeof...(Ts)), types_.data()};
  }
  DescriptorHolder(const DescriptorHolder&) = delete;
  DescriptorHolder& operator=(const DescriptorHolder&) = delete;

  const ambidex_plugin_descriptor* descriptor() const { return &descriptor_; }

 private:
  std::string name_;
  std::array<std::string, sizeof...(Ts)> type_names_;
  std::array<std::string, sizeof...(Ts)> descriptions_;
  std::array<ComponentFactory, sizeof...(Ts)> factories_{};
  std::array<ambidex_component_type, sizeof...(Ts)> types_{};
  ambidex_plugin_descriptor descriptor_{};
};

}  // namespace ambidex::plugin::internal

/// Defines the plugin's entry point `ambidex_plugin_v2` (see the file comment for requirements),
/// and the constants the loader reads from the file before dlopen() (plugin_abi.hpp).
#define AMBIDEX_REGISTER_PLUGIN(plugin_name, ...)                                                  \
  extern "C" __attribute__((visibility("default"))) const std::uint64_t ambidex_plugin_v2_layout = \
      ::ambidex::plugin::kLayoutFingerprint;                                                       \
  extern "C" __attribute__((visibility("default")))                                                \
  const std::int32_t ambidex_plugin_v2_string_abi = ::ambidex::plugin::kStringAbi;                 \
  extern "C" __attribute__((visibility("default"))) const ambidex_plugin_descriptor*               \
  ambidex_plugin_v2(void) {                                                                        \
    static const ::ambidex::plugin::internal::DescriptorHolder<__VA_ARGS__> ambidex_holder(        \
        #plugin_name, #__VA_ARGS__);                                                               \
    return ambidex_holder.descriptor();                                                            \
  }                                                                                                \
  static_assert(true, "require a semicolon")
