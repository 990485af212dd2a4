#pragma once
/// @file
/// The field table of a message type: name, kind, shape and offset of each member of the
/// idlc-generated C struct, so that one generic codec (codec.hpp) reads and writes any message
/// as JSON / YAML, the framework's and a plugin's alike, with no codec written per type.
///
/// One macro next to each type declares it; the kinds come from the members' C++ types:
/// @code
///   AMBIDEX_MESSAGE_ENUM(acme_msgs_Mode, acme_msgs, MODE_OFF, MODE_ON);
///   AMBIDEX_MESSAGE_TYPE(acme_msgs_Gain, "acme::msgs::Gain", header, gain, mode, names);
/// @endcode
/// AMBIDEX_MESSAGE_TYPE declares the DDS traits (AMBIDEX_MESSAGE, for ports) and the field table;
/// AMBIDEX_MESSAGE_FIELDS declares the field table alone (a struct used only inside others).
/// List every member, in the IDL's order (at most 32 per macro). Supported members: boolean, the
/// integers, float, double, string, string<N>, enums declared with AMBIDEX_MESSAGE_ENUM, structs
/// declared with one of these macros, and one-dimensional arrays and sequences of those except
/// string<N>. A member of another kind (a union, @optional, a sequence of sequences) is a compile
/// error naming the macro; a plugin's table with members out of order or outside the struct, or
/// named otherwise than its DDS type, is refused when it loads. A member left out of the list is
/// not detected: it is missing from the JSON and refused as an unknown field on input.
///
/// The tables are plain C data, so that a plugin hands them to the framework through its
/// `ambidex_messages_v1` entry point (register_messages.hpp).
#include <cstddef>
#include <cstdint>
#include <iterator>
#include <type_traits>

#include "framework/runtime/transport/message_traits.hpp"

extern "C" {

/// The kind of one value of a field.
enum ambidex_field_kind : std::uint32_t {
  AMBIDEX_FIELD_BOOL = 1,
  AMBIDEX_FIELD_INT8,
  AMBIDEX_FIELD_UINT8,
  AMBIDEX_FIELD_INT16,
  AMBIDEX_FIELD_UINT16,
  AMBIDEX_FIELD_INT32,
  AMBIDEX_FIELD_UINT32,
  AMBIDEX_FIELD_INT64,
  AMBIDEX_FIELD_UINT64,
  AMBIDEX_FIELD_FLOAT,
  AMBIDEX_FIELD_DOUBLE,
  AMBIDEX_FIELD_STRING,          ///< char*, owned by the sample
  AMBIDEX_FIELD_BOUNDED_STRING,  ///< char[count]: string<count - 1>
  AMBIDEX_FIELD_ENUM,            ///< a 32-bit enum with values 0 .. num_enum_names - 1
  AMBIDEX_FIELD_STRUCT,          ///< a nested struct described by `nested`
};

/// How many values a field holds.
enum ambidex_field_shape : std::uint32_t {
  AMBIDEX_FIELD_SCALAR = 0,
  AMBIDEX_FIELD_ARRAY,     ///< `count` values in place
  AMBIDEX_FIELD_SEQUENCE,  ///< a dds_sequence_* {_maximum, _length, _buffer, _release}
};

struct ambidex_message_struct;

/// One member of a generated struct.
struct ambidex_message_field {
  const char* name;            ///< the IDL member name
  std::uint32_t kind;          ///< ambidex_field_kind of one value
  std::uint32_t shape;         ///< ambidex_field_shape
  std::uint32_t count;         ///< ARRAY: the number of values; BOUNDED_STRING: the char capacity
  std::uint32_t element_size;  ///< the bytes of one value
  std::size_t offset;          ///< offsetof the member
  const ambidex_message_struct* nested;  ///< STRUCT: the member's type
  const char* const* enum_names;         ///< ENUM: the enumerators, by value
  std::uint32_t num_enum_names;
};

/// A generated struct: its IDL name, size and members.
struct ambidex_message_struct {
  const char* type_name;  ///< "acme::msgs::Gain"
  std::size_t size;
  std::uint32_t num_fields;
  const ambidex_message_field* fields;
};

}  // extern "C"

namespace ambidex::msgs {

/// Specialized by AMBIDEX_MESSAGE_FIELDS: `static const ambidex_message_struct* Get()`.
template <class T>
struct MessageFields;

/// Specialized by AMBIDEX_MESSAGE_ENUM: `static constexpr const char* kNames[]`.
template <class E>
struct EnumNames;

namespace internal {

template <class T>
concept Sequence = requires(T s) {
  s._maximum;
  s._length;
  s._buffer;
  s._release;
};
template <class T>
concept WithFields = requires {
  MessageFields<T>::Get();
};
template <class T>
concept WithEnumNames = requires {
  EnumNames<T>::kNames;
};
template <class>
inline constexpr bool kUnsupported = false;

/// The layout every generated sequence has (read by the generic codec).
struct SequenceLayout {
  std::uint32_t _maximum;
  std::uint32_t _length;
  void* _buffer;
  bool _release;
};

template <class E>
constexpr std::uint32_t KindOf() {
  using std::is_same_v;
  if constexpr (is_same_v<E, bool>)
    return AMBIDEX_FIELD_BOOL;
  else if constexpr (is_same_v<E, char> || is_same_v<E, std::int8_t>)
    return AMBIDEX_FIELD_INT8;
  else if constexpr (is_same_v<E, std::uint8_t>)
    return AMBIDEX_FIELD_UINT8;
  else if constexpr (is_same_v<E, std::int16_t>)
    return AMBIDEX_FIELD_INT16;
  else if constexpr (is_same_v<E, std::uint16_t>)
    return AMBIDEX_FIELD_UINT16;
  else if constexpr (is_same_v<E, std::int32_t>)
    return AMBIDEX_FIELD_INT32;
  else if constexpr (is_same_v<E, std::uint32_t>)
    return AMBIDEX_FIELD_UINT32;
  else if constexpr (is_same_v<E, std::int64_t>)
    return AMBIDEX_FIELD_INT64;
  else if constexpr (is_same_v<E, std::uint64_t>)
    return AMBIDEX_FIELD_UINT64;
  else if constexpr (is_same_v<E, float>)
    return AMBIDEX_FIELD_FLOAT;
  else if constexpr (is_same_v<E, double>)
    return AMBIDEX_FIELD_DOUBLE;
  else if constexpr (is_same_v<E, char*>)
    return AMBIDEX_FIELD_STRING;
  else if constexpr (std::is_enum_v<E>) {
    static_assert(WithEnumNames<E>,
                  "AMBIDEX_MESSAGE_FIELDS: declare the enum of this member "
                  "with AMBIDEX_MESSAGE_ENUM first");
    static_assert(sizeof(E) == 4, "AMBIDEX_MESSAGE_FIELDS: enums are 32 bits in the C mapping");
    return AMBIDEX_FIELD_ENUM;
  } else if constexpr (WithFields<E>) {
    return AMBIDEX_FIELD_STRUCT;
  } else {
    static_assert(kUnsupported<E>,
                  "AMBIDEX_MESSAGE_FIELDS: a member of this type is not "
                  "supported; a nested struct needs AMBIDEX_MESSAGE_FIELDS first");
    return 0;
  }
}

/// Sets the kind of one value of `field` (and its enum names or nested struct).
template <class E>
void SetElement(ambidex_message_field& field) {
  field.kind = KindOf<E>();
  field.element_size = sizeof(E);
  if constexpr (std::is_enum_v<E>) {
    field.enum_names = EnumNames<E>::kNames;
    field.num_enum_names = static_cast<std::uint32_t>(std::size(EnumNames<E>::kNames));
  } else if constexpr (WithFields<E>) {
    field.nested = MessageFields<E>::Get();
  }
}

/// The table entry of a member of type M named `name` at `offset`.
template <class M>
ambidex_message_field Field(const char* name, std::size_t offset) {
  ambidex_message_field field{};
  field.name = name;
  field.offset = offset;
  field.shape = AMBIDEX_FIELD_SCALAR;
  if constexpr (std::is_array_v<M>) {
    static_assert(std::rank_v<M> == 1, "AMBIDEX_MESSAGE_FIELDS: arrays have one dimension");
    using E = std::remove_extent_t<M>;
    if constexpr (std::is_same_v<E, char>) {
      field.kind = AMBIDEX_FIELD_BOUNDED_STRING;
      field.count = static_cast<std::uint32_t>(std::extent_v<M>);
      field.element_size = field.count;
    } else {
      field.shape = AMBIDEX_FIELD_ARRAY;
      field.count = static_cast<std::uint32_t>(std::extent_v<M>);
      SetElement<E>(field);
    }
  } else if constexpr (Sequence<M>) {
    using E = std::remove_pointer_t<decltype(M::_buffer)>;
    static_assert(!Sequence<E>, "AMBIDEX_MESSAGE_FIELDS: sequences of sequences are not supported");
    static_assert(sizeof(M) == sizeof(SequenceLayout) &&
                  offsetof(M, _length) == offsetof(SequenceLayout, _length) &&
                  offsetof(M, _buffer) == offsetof(SequenceLayout, _buffer));
    field.shape = AMBIDEX_FIELD_SEQUENCE;
    SetElement<E>(field);
  } else {
    SetElement<M>(field);
  }
  return field;
}

/// True when the enumerators' values are 0, 1, ... in the order listed.
template <std::size_t N>
constexpr bool Consecutive(const long long (&values)[N]) {
  for (std::size_t i = 0; i < N; ++i)
    if (values[i] != static_cast<long long>(i)) return false;
  return true;
}

}  // namespace internal
}  // namespace ambidex::msgs

// AMBIDEX_PP_FOR_EACH(m, a, x, y, ...) expands to m(a, x) m(a, y) ... (up to 32 items).
#define AMBIDEX_PP_PARENS ()
#define AMBIDEX_PP_EXPAND(...) AMBIDEX_PP_EXPAND3(AMBIDEX_PP_EXPAND3(__VA_ARGS__))
#define AMBIDEX_PP_EXPAND3(...) AMBIDEX_PP_EXPAND2(AMBIDEX_PP_EXPAND2(__VA_ARGS__))
#define AMBIDEX_PP_EXPAND2(...) AMBIDEX_PP_EXPAND1(AMBIDEX_PP_EXPAND1(__VA_ARGS__))
#define AMBIDEX_PP_EXPAND1(...) AMBIDEX_PP_EXPAND0(AMBIDEX_PP_EXPAND0(__VA_ARGS__))
#define AMBIDEX_PP_EXPAND0(...) __VA_ARGS__
#define AMBIDEX_PP_FOR_EACH(m, a, ...) \
  __VA_OPT__(AMBIDEX_PP_EXPAND(AMBIDEX_PP_FOR_EACH_STEP(m, a, __VA_ARGS__)))
#define AMBIDEX_PP_FOR_EACH_STEP(m, a, x, ...) \
  m(a, x) __VA_OPT__(AMBIDEX_PP_FOR_EACH_AGAIN AMBIDEX_PP_PARENS(m, a, __VA_ARGS__))
#define AMBIDEX_PP_FOR_EACH_AGAIN() AMBIDEX_PP_FOR_EACH_STEP

#define AMBIDEX_INTERNAL_FIELD(c_type, member) \
  ::ambidex::msgs::internal::Field<decltype(c_type::member)>(#member, offsetof(c_type, member)),
#define AMBIDEX_INTERNAL_ENUM_NAME(prefix, e) #e,
#define AMBIDEX_INTERNAL_ENUM_VALUE(prefix, e) static_cast<long long>(prefix##_##e),

/// Declares the field table of generated C struct `c_type` with IDL name `idl_name`; list its
/// members in order. Use at global scope.
#define AMBIDEX_MESSAGE_FIELDS(c_type, idl_name, ...)                                       \
  template <>                                                                               \
  struct ambidex::msgs::MessageFields<c_type> {                                             \
    static const ambidex_message_struct* Get() {                                            \
      static const ambidex_message_field fields[] = {                                       \
          AMBIDEX_PP_FOR_EACH(AMBIDEX_INTERNAL_FIELD, c_type, __VA_ARGS__)};                \
      static const ambidex_message_struct table{                                            \
          idl_name, sizeof(c_type), static_cast<std::uint32_t>(std::size(fields)), fields}; \
      return &table;                                                                        \
    }                                                                                       \
  }

/// AMBIDEX_MESSAGE (the DDS traits) and AMBIDEX_MESSAGE_FIELDS of a topic type, in one line.
#define AMBIDEX_MESSAGE_TYPE(c_type, idl_name, ...) \
  AMBIDEX_MESSAGE(c_type, idl_name);                \
  AMBIDEX_MESSAGE_FIELDS(c_type, idl_name, __VA_ARGS__)

/// Declares the enumerator names of generated C enum `c_type`, whose enumerators are
/// `c_prefix`_NAME (the IDL module path: `acme_msgs`). List them in order; a compile error when
/// their values are not 0, 1, ... in that order. Use at global scope.
#define AMBIDEX_MESSAGE_ENUM(c_type, c_prefix, ...)                                          \
  template <>                                                                                \
  struct ambidex::msgs::EnumNames<c_type> {                                                  \
    static constexpr const char* kNames[] = {                                                \
        AMBIDEX_PP_FOR_EACH(AMBIDEX_INTERNAL_ENUM_NAME, c_prefix, __VA_ARGS__)};             \
    static constexpr long long kValues[] = {                                                 \
        AMBIDEX_PP_FOR_EACH(AMBIDEX_INTERNAL_ENUM_VALUE, c_prefix, __VA_ARGS__)};            \
    static_assert(::ambidex::msgs::internal::Consecutive(kValues),                           \
                  "AMBIDEX_MESSAGE_ENUM: list every enumerator, in the order of its value"); \
  }
