#pragma once
/// @file
/// The message half of the plugin contract: a THIRD, optional `extern "C"` entry point,
/// `ambidex_messages_v1`, next to `ambidex_plugin_v2`, returning the plugin's own message types:
/// for each, its IDL name, its Cyclone topic descriptor and its field table
/// (framework/msgs/message_fields.hpp), and the texts of the IDL files that declare them. Its first
/// fields are its version and a layout fingerprint over the table types, checked by
/// PluginLibrary::Open. While the plugin is loaded its types are known by name to every tool
/// (framework/msgs/codec.hpp): `topic echo | pub`, recordings. Optional for the reason
/// planner_abi.hpp gives: a plugin without messages exports nothing more, and an old descriptor is
/// never read past its end.
///
/// Plugins do not write this by hand: AMBIDEX_REGISTER_MESSAGES (register_messages.hpp)
/// generates it.
#include <cstddef>
#include <cstdint>

#include "framework/msgs/message_fields.hpp"
#include "framework/runtime/plugin/layout_fingerprint.hpp"

struct dds_topic_descriptor;

extern "C" {

/// One message type a plugin provides.
struct ambidex_message_type {
  const char* type_name;  ///< "acme::msgs::Gain", unique over the framework and every plugin
  const dds_topic_descriptor* descriptor;
  const ambidex_message_struct* fields;
};

/// One IDL file of a plugin, as its #include lines name it ("acme.idl").
struct ambidex_idl_file {
  const char* path;
  const char* text;
};

/// What `ambidex_messages_v1()` returns. Owned by the plugin; valid while it is loaded.
struct ambidex_messages_descriptor {
  std::uint32_t abi_version;  ///< must stay the first field; equals kMessagesAbiVersion
  /// Must stay the second field (offset 8): kMessagesLayoutFingerprint of the plugin's build.
  std::uint64_t layout_fingerprint;
  std::uint32_t num_types;
  const ambidex_message_type* types;  ///< num_types entries
  /// The IDL files that declare them (for the schemas of recordings); may be 0 / null.
  std::uint32_t num_idl_files;
  const ambidex_idl_file* idl_files;
};

/// The type of the message entry point.
using ambidex_messages_entry_fn = const ambidex_messages_descriptor* (*)(void);

}  // extern "C"

namespace ambidex::plugin {

/// Bumped (with kMessagesEntrySymbol) whenever the table types change.
inline constexpr std::uint32_t kMessagesAbiVersion = 1;
/// The name of the optional message entry point of version 1.
inline constexpr const char* kMessagesEntrySymbol = "ambidex_messages_v1";
/// The message entry point name without the version number.
inline constexpr const char* kMessagesEntrySymbolPrefix = "ambidex_messages_v";

/// The layouts the message table depends on, and the numbering of the field kinds and shapes.
#define AMBIDEX_INTERNAL_MEMBER(type, member)    \
  ::ambidex::plugin::LayoutItem {                \
    offsetof(type, member), sizeof(type::member) \
  }
inline constexpr LayoutItem kMessagesLayout[] = {
    SizeAlign<ambidex_messages_descriptor>(),
    AMBIDEX_INTERNAL_MEMBER(ambidex_messages_descriptor, abi_version),
    AMBIDEX_INTERNAL_MEMBER(ambidex_messages_descriptor, layout_fingerprint),
    AMBIDEX_INTERNAL_MEMBER(ambidex_messages_descriptor, num_types),
    AMBIDEX_INTERNAL_MEMBER(ambidex_messages_descriptor, types),
    AMBIDEX_INTERNAL_MEMBER(ambidex_messages_descriptor, num_idl_files),
    AMBIDEX_INTERNAL_MEMBER(ambidex_messages_descriptor, idl_files),
    SizeAlign<ambidex_message_type>(),
    AMBIDEX_INTERNAL_MEMBER(ambidex_message_type, type_name),
    AMBIDEX_INTERNAL_MEMBER(ambidex_message_type, descriptor),
    AMBIDEX_INTERNAL_MEMBER(ambidex_message_type, fields),
    SizeAlign<ambidex_idl_file>(),
    AMBIDEX_INTERNAL_MEMBER(ambidex_idl_file, path),
    AMBIDEX_INTERNAL_MEMBER(ambidex_idl_file, text),
    SizeAlign<ambidex_message_struct>(),
    AMBIDEX_INTERNAL_MEMBER(ambidex_message_struct, type_name),
    AMBIDEX_INTERNAL_MEMBER(ambidex_message_struct, size),
    AMBIDEX_INTERNAL_MEMBER(ambidex_message_struct, num_fields),
    AMBIDEX_INTERNAL_MEMBER(ambidex_message_struct, fields),
    SizeAlign<ambidex_message_field>(),
    AMBIDEX_INTERNAL_MEMBER(ambidex_message_field, name),
    AMBIDEX_INTERNAL_MEMBER(ambidex_message_field, kind),
    AMBIDEX_INTERNAL_MEMBER(ambidex_message_field, shape),
    AMBIDEX_INTERNAL_MEMBER(ambidex_message_field, count),
    AMBIDEX_INTERNAL_MEMBER(ambidex_message_field, element_size),
    AMBIDEX_INTERNAL_MEMBER(ambidex_message_field, offset),
    AMBIDEX_INTERNAL_MEMBER(ambidex_message_field, nested),
    AMBIDEX_INTERNAL_MEMBER(ambidex_message_field, enum_names),
    AMBIDEX_INTERNAL_MEMBER(ambidex_message_field, num_enum_names),
    SizeAlign<msgs::internal::SequenceLayout>(),
    // The numbering of the kinds and shapes, every one.
    {AMBIDEX_FIELD_BOOL, AMBIDEX_FIELD_INT8},
    {AMBIDEX_FIELD_UINT8, AMBIDEX_FIELD_INT16},
    {AMBIDEX_FIELD_UINT16, AMBIDEX_FIELD_INT32},
    {AMBIDEX_FIELD_UINT32, AMBIDEX_FIELD_INT64},
    {AMBIDEX_FIELD_UINT64, AMBIDEX_FIELD_FLOAT},
    {AMBIDEX_FIELD_DOUBLE, AMBIDEX_FIELD_STRING},
    {AMBIDEX_FIELD_BOUNDED_STRING, AMBIDEX_FIELD_ENUM},
    {AMBIDEX_FIELD_STRUCT, AMBIDEX_FIELD_SCALAR},
    {AMBIDEX_FIELD_ARRAY, AMBIDEX_FIELD_SEQUENCE},
};
#undef AMBIDEX_INTERNAL_MEMBER
static_assert(offsetof(ambidex_messages_descriptor, abi_version) == 0 &&
                  offsetof(ambidex_messages_descriptor, layout_fingerprint) == 8,
              "the version and the fingerprint are read before anything else");
inline constexpr std::uint64_t kMessagesLayoutFingerprint = FingerprintLayout(kMessagesLayout);

}  // namespace ambidex::plugin
