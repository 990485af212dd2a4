#pragma once
/// @file
/// AMBIDEX_REGISTER_MESSAGES: the line that makes a plugin's own message types known by name
/// to every tool while the plugin is loaded (`ambidex topic echo | pub`, recordings).
///
/// Usage, in ONE .cpp of the plugin (next to AMBIDEX_REGISTER_PLUGIN), after the header that
/// declares each type with AMBIDEX_MESSAGE_TYPE (framework/msgs/message_fields.hpp):
/// @code
///   AMBIDEX_REGISTER_MESSAGES(acme_msgs_Gain, acme_msgs_Reading);
/// @endcode
/// List the topic types; the structs they nest need AMBIDEX_MESSAGE_FIELDS only. A type name
/// that the framework defines is refused when the plugin loads (PluginError kDuplicateType).
#include <cstdint>
#include <iterator>
#include <vector>

#include "framework/msgs/message_fields.hpp"
#include "framework/runtime/plugin/message_abi.hpp"

namespace ambidex::plugin::internal {

/// The table entry of message type T.
template <transport::Message T>
ambidex_message_type MessageTypeOf() {
  return {transport::MessageTraits<T>::kTypeName, transport::MessageTraits<T>::Descriptor(),
          msgs::MessageFields<T>::Get()};
}

/// The IDL files compiled into this plugin (one list per plugin: hidden visibility).
inline std::vector<ambidex_idl_file>& IdlFiles() {
  static std::vector<ambidex_idl_file> files;
  return files;
}

/// Adds one IDL file to IdlFiles() when the plugin is loaded; ambidex_add_messages
/// (cmake/AmbidexMessages.cmake) generates one per file.
struct IdlFileEntry {
  IdlFileEntry(const char* path, const char* text) { IdlFiles().push_back({path, text}); }
};

}  // namespace ambidex::plugin::internal

#define AMBIDEX_INTERNAL_MESSAGE_TYPE(unused, c_type) \
  ::ambidex::plugin::internal::MessageTypeOf<c_type>(),

/// Defines the plugin's entry point `ambidex_messages_v1` listing the message types given, and
/// the IDL files linked into the plugin (ambidex_add_messages).
#define AMBIDEX_REGISTER_MESSAGES(...)                                                 \
  extern "C" __attribute__((visibility("default"))) const ambidex_messages_descriptor* \
  ambidex_messages_v1(void) {                                                          \
    static const ambidex_message_type ambidex_types[] = {                              \
        AMBIDEX_PP_FOR_EACH(AMBIDEX_INTERNAL_MESSAGE_TYPE, _, __VA_ARGS__)};           \
    const auto& ambidex_idl = ::ambidex::plugin::internal::IdlFiles();                 \
    static const ambidex_messages_descriptor ambidex_descriptor{                       \
        ::ambidex::plugin::kMessagesAbiVersion,                                        \
        ::ambidex::plugin::kMessagesLayoutFingerprint,                                 \
        static_cast<std::uint32_t>(std::size(ambidex_types)),                          \
        ambidex_types,                                                                 \
        static_cast<std::uint32_t>(ambidex_idl.size()),                                \
        ambidex_idl.data()};                                                           \
    return &ambidex_descriptor;                                                        \
  }                                                                                    \
  static_assert(true, "require a semicolon")
