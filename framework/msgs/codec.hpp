#pragma once
/// @file
/// Type-erased access to every message type by its IDL type name, for tools that do not know a
/// topic's type at compile time (`ambidex topic echo | pub | hz`, recordings): the topic
/// descriptor, JSON output and YAML (or JSON) input. One codec serves every type: it walks the
/// type's field table (message_fields.hpp). Field names are the IDL's, in its order; a Time is
/// {sec, nanosec}; a Pose is {position: [x, y, z], orientation: [x, y, z, w]} (the identity
/// when not given; a unit quaternion when given); enums are their IDL names.
///
/// The framework's types are always known. A plugin adds its own through its optional
/// `ambidex_messages_v1` entry point (register_messages.hpp): the plugin loader registers them
/// while the plugin is loaded (RegisterCodecs / UnregisterCodecs).
#include <cstddef>
#include <span>
#include <string>
#include <string_view>
#include <vector>

struct dds_topic_descriptor;
struct ambidex_message_struct;

namespace ambidex::msgs {

struct MessageCodec {
  const char* type_name;  ///< "ambidex::msgs::Counter"
  const dds_topic_descriptor* descriptor;
  const ambidex_message_struct* fields;

  /// One-line JSON of a sample (a pointer to the generated C struct).
  std::string ToJson(const void* sample) const;
  /// Fills a zeroed sample from YAML / JSON text; fields not given stay zero or empty (a Pose:
  /// the identity). Strings and sequences are allocated with Cyclone's allocator (free with
  /// FreeSample).
  /// @throws InputError naming the field on a bad value or an unknown field.
  void FromYaml(const std::string& text, void* sample) const;
};

/// The codec of `type_name`, or nullptr. The pointer stays valid while the type is registered.
const MessageCodec* FindCodec(std::string_view type_name);
/// Every message type known now: the framework's, then the registered ones.
std::vector<MessageCodec> AllCodecs();

/// Registers the message types of `owner` (a loaded plugin). A type the framework defines is
/// refused; one that another owner registered already is kept as it is (the same IDL type,
/// from another plugin linking the same messages).
/// @throws InputError naming the type when it is one of the framework's, or when an entry has
///         no name, descriptor or field table.
void RegisterCodecs(const void* owner, std::span<const MessageCodec> codecs);
/// Forgets the types `owner` registered (before its code is unloaded).
void UnregisterCodecs(const void* owner);

/// A zeroed sample of the codec's type; FreeSample releases it and its contents.
void* AllocSample(const MessageCodec& codec);
void FreeSample(const MessageCodec& codec, void* sample);

}  // namespace ambidex::msgs
