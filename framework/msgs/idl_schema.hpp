#pragma once
/// @file
/// The IDL that defines each message type, compiled into the framework so that a recording can
/// carry the schema of what it holds (MCAP's "omgidl" schema encoding): a generic tool such as
/// Foxglove then decodes the CDR messages with no copy of this repository.
#include <string>
#include <string_view>
#include <vector>

namespace ambidex::msgs {

/// The self-contained IDL text of `type_name` ("ambidex::msgs::JointState"): the file that
/// declares it, preceded by every file it includes (each once, dependencies first), without the
/// preprocessor lines. "" when no IDL file of the framework declares the type.
std::string IdlSchema(std::string_view type_name);

namespace internal {
struct IdlSource {
  const char* path;  ///< as the IDL's #include names it: "framework/msgs/common.idl"
  const char* text;
};
/// The framework's IDL files (generated from framework/msgs/*.idl).
const std::vector<IdlSource>& IdlSources();
}  // namespace internal

}  // namespace ambidex::msgs
