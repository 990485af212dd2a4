#pragma once
/// @file
/// Type-erased access to every Ambidex message by its IDL type name, for tools that do not know
/// a topic's type at compile time (`ambidex topic echo | pub | hz`): the topic descriptor, JSON
/// output and YAML (or JSON) input. Field names are the IDL's; Time is {sec, nanosec}; Pose is
/// {position: [x, y, z], orientation: [x, y, z, w]}; enums are their IDL names.
#include <cstddef>
#include <string>
#include <string_view>
#include <vector>

struct dds_topic_descriptor;

namespace ambidex::msgs {

struct MessageCodec {
  const char* type_name;  ///< "ambidex::msgs::Counter"
  const dds_topic_descriptor* descriptor;
  /// One-line JSON of a sample (a pointer to the generated C struct).
  std::string (*to_json)(const void* sample);
  /// Fills a zeroed sample from YAML / JSON text; fields not given stay zero or empty.
  /// Strings and sequences are allocated with Cyclone's allocator (free with FreeSample).
  /// @throws InputError naming the field on a bad value or an unknown field.
  void (*from_yaml)(const std::string& text, void* sample);
};

/// The codec of `type_name`, or nullptr.
const MessageCodec* FindCodec(std::string_view type_name);
/// Every message type (for messages and `--help`).
const std::vector<MessageCodec>& AllCodecs();

/// A zeroed sample of the codec's type; FreeSample releases it and its contents.
void* AllocSample(const MessageCodec& codec);
void FreeSample(const MessageCodec& codec, void* sample);

}  // namespace ambidex::msgs
