#pragma once
/// @file
/// The IDL that defines each message type, compiled into the framework so that a recording can
/// carry the schema of what it holds (MCAP's "omgidl" schema encoding): a generic tool such as
/// Foxglove then decodes the CDR messages with no copy of this repository.
#include <span>
#include <string>
#include <string_view>
#include <vector>

namespace ambidex::msgs {

/// The self-contained IDL text of `type_name` ("ambidex::msgs::JointState"): the file that
/// declares it, preceded by every file it includes (each once, dependencies first), without the
/// preprocessor lines. "" when no IDL file of the framework or of a loaded plugin declares it.
/// A type outside `ambidex::msgs` is looked up in the plugins' files first.
std::string IdlSchema(std::string_view type_name);

namespace internal {
struct IdlSource {
  const char* path;  ///< as the IDL's #include names it: "framework/msgs/common.idl"
  const char* text;
};
/// The framework's IDL files (generated from framework/msgs/*.idl).
const std::vector<IdlSource>& IdlSources();
}  // namespace internal

/// Adds the IDL files of `owner` (a loaded plugin, message_abi.hpp) to those IdlSchema() reads;
/// the texts must stay valid until UnregisterIdlSources(owner).
void RegisterIdlSources(const void* owner, std::span<const internal::IdlSource> sources);
void UnregisterIdlSources(const void* owner);

}  // namespace ambidex::msgs
