#pragma once
/// @file
/// Maps a generated C message type (ambidex_msgs_JointState) to its Cyclone topic descriptor and
/// its IDL type name ("ambidex::msgs::JointState"). framework/msgs/messages.hpp specializes it for
/// every Ambidex message with AMBIDEX_MESSAGE; a plugin with its own IDL does the same.
struct dds_topic_descriptor;  // Cyclone's dds_topic_descriptor_t

namespace ambidex::transport {

/// Specialized per message type: `static const dds_topic_descriptor* Descriptor()` and
/// `static constexpr const char* kTypeName`.
template <class T>
struct MessageTraits;

/// True for types with a MessageTraits specialization.
template <class T>
concept Message = requires {
  {MessageTraits<T>::Descriptor()};
  {MessageTraits<T>::kTypeName};
};

}  // namespace ambidex::transport

/// Declares MessageTraits for generated C type `c_type` (descriptor `c_type##_desc`) with IDL type
/// name `idl_name`. Use at global scope.
#define AMBIDEX_MESSAGE(c_type, idl_name)                                      \
  template <>                                                                  \
  struct ambidex::transport::MessageTraits<c_type> {                           \
    static const dds_topic_descriptor* Descriptor() { return &c_type##_desc; } \
    static constexpr const char* kTypeName = idl_name;                         \
  }
