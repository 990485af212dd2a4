#include "framework/msgs/codec.hpp"

#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <limits>
#include <list>
#include <mutex>
#include <utility>

#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include "framework/common/error.hpp"
#include "framework/msgs/messages.hpp"

namespace ambidex::msgs {
namespace {

using nlohmann::json;

// ---- YAML -> JSON (scalars typed by their spelling) ----
json FromYamlNode(const YAML::Node& node) {
  switch (node.Type()) {
    case YAML::NodeType::Sequence: {
      json out = json::array();
      for (const auto& child : node)
        out.push_back(FromYamlNode(child));
      return out;
    }
    case YAML::NodeType::Map: {
      json out = json::object();
      for (const auto& kv : node) {
        if (!kv.first.IsScalar())
          throw InputError(
              fmt::format("line {}: a key must be a string", kv.first.Mark().line + 1));
        out[kv.first.Scalar()] = FromYamlNode(kv.second);
      }
      return out;
    }
    case YAML::NodeType::Scalar: {
      const std::string text = node.Scalar();
      if (node.Tag() == "!") return text;  // quoted
      std::int64_t i;
      std::uint64_t u;
      double d;
      bool b;
      if (YAML::convert<std::int64_t>::decode(node, i)) return i;
      if (YAML::convert<std::uint64_t>::decode(node, u)) return u;
      if (YAML::convert<double>::decode(node, d)) return d;
      if (YAML::convert<bool>::decode(node, b)) return b;
      return text;
    }
    default:
      return nullptr;
  }
}

// ---- field helpers ----
void Expect(bool ok, const std::string& field, const char* what) {
  if (!ok) throw InputError("field '" + field + "': expected " + what);
}
std::string Sub(const std::string& where, const char* key) {
  return where.empty() ? key : where + "." + key;
}
// A value as the message names it: NaN as nan (JSON would write null).
std::string Spelling(const json& v) {
  // The text may hold any bytes (`topic pub` input): invalid UTF-8 is shown as U+FFFD.
  return v.is_number_float() ? fmt::format("{}", v.get<double>())
                             : v.dump(-1, ' ', false, json::error_handler_t::replace);
}
double Num(const json& v, const std::string& f) {
  Expect(v.is_number(), f, "a number");
  const double d = v.get<double>();
  if (!std::isfinite(d))
    throw InputError("field '" + f + "': expected a finite number, got " + Spelling(v));
  return d;
}
// An integer field of type T: an integer within T's range (no wrap of -1 into an unsigned).
template <class T>
T Int(const json& v, const std::string& f) {
  const bool fits = v.is_number_unsigned()
                        ? std::in_range<T>(v.get<std::uint64_t>())
                        : v.is_number_integer() && std::in_range<T>(v.get<std::int64_t>());
  if (!fits) {
    throw InputError(fmt::format("field '{}': expected an integer in [{}, {}], got {}", f,
                                 std::numeric_limits<T>::min(), std::numeric_limits<T>::max(),
                                 Spelling(v)));
  }
  return v.is_number_unsigned() ? static_cast<T>(v.get<std::uint64_t>())
                                : static_cast<T>(v.get<std::int64_t>());
}
std::string Item(const std::string& field, std::size_t i) {
  return field + "[" + std::to_string(i) + "]";
}

// ---- the field tables, read generically ----
using ordered = nlohmann::ordered_json;
using Bytes = const unsigned char*;

template <class T>
T Load(Bytes p) {
  T v;
  std::memcpy(&v, p, sizeof(T));
  return v;
}
template <class T>
void Store(unsigned char* p, T v) {
  std::memcpy(p, &v, sizeof(T));
}
const internal::SequenceLayout& SequenceAt(Bytes p) {
  return *reinterpret_cast<const internal::SequenceLayout*>(p);
}
// True for the framework's own `T` named `type_name` (its layout, not only its name).
template <class T>
bool Is(const ambidex_message_struct& s, std::string_view type_name) {
  return s.type_name != nullptr && type_name == s.type_name && s.size == sizeof(T);
}

ordered StructToJson(const ambidex_message_struct& s, Bytes p);

ordered ValueToJson(const ambidex_message_field& f, Bytes p) {
  switch (f.kind) {
    case AMBIDEX_FIELD_BOOL:
      return Load<bool>(p);
    case AMBIDEX_FIELD_INT8:
      return Load<std::int8_t>(p);
    case AMBIDEX_FIELD_UINT8:
      return Load<std::uint8_t>(p);
    case AMBIDEX_FIELD_INT16:
      return Load<std::int16_t>(p);
    case AMBIDEX_FIELD_UINT16:
      return Load<std::uint16_t>(p);
    case AMBIDEX_FIELD_INT32:
      return Load<std::int32_t>(p);
    case AMBIDEX_FIELD_UINT32:
      return Load<std::uint32_t>(p);
    case AMBIDEX_FIELD_INT64:
      return Load<std::int64_t>(p);
    case AMBIDEX_FIELD_UINT64:
      return Load<std::uint64_t>(p);
    case AMBIDEX_FIELD_FLOAT:
      return Load<float>(p);
    case AMBIDEX_FIELD_DOUBLE:
      return Load<double>(p);
    case AMBIDEX_FIELD_STRING:
      return std::string(View(Load<const char*>(p)));
    case AMBIDEX_FIELD_BOUNDED_STRING: {
      const char* text = reinterpret_cast<const char*>(p);
      return std::string(text, strnlen(text, f.count));
    }
    case AMBIDEX_FIELD_ENUM: {
      const auto value = Load<std::uint32_t>(p);
      if (value < f.num_enum_names) return f.enum_names[value];
      return value;
    }
    case AMBIDEX_FIELD_STRUCT:
      return StructToJson(*f.nested, p);
    default:
      return nullptr;
  }
}

ordered FieldToJson(const ambidex_message_field& f, Bytes base) {
  Bytes p = base + f.offset;
  if (f.shape == AMBIDEX_FIELD_SCALAR) return ValueToJson(f, p);
  std::uint32_t n = f.count;
  if (f.shape == AMBIDEX_FIELD_SEQUENCE) {
    const internal::SequenceLayout& seq = SequenceAt(p);
    n = seq._buffer == nullptr ? 0 : seq._length;
    p = static_cast<Bytes>(seq._buffer);
  }
  ordered out = ordered::array();
  for (std::uint32_t i = 0; i < n; ++i)
    out.push_back(ValueToJson(f, p + std::size_t{i} * f.element_size));
  return out;
}

ordered StructToJson(const ambidex_message_struct& s, Bytes p) {
  ordered out = ordered::object();
  for (std::uint32_t i = 0; i < s.num_fields; ++i)
    out[s.fields[i].name] = FieldToJson(s.fields[i], p);
  return out;
}

void StructFromJson(const ambidex_message_struct& s, const json& j, const std::string& where,
                    unsigned char* p);

std::string EnumChoices(const ambidex_message_field& f) {
  std::string out;
  for (std::uint32_t i = 0; i < f.num_enum_names; ++i)
    out += (i == 0 ? "" : i + 1 == f.num_enum_names ? " or " : ", ") + std::string(f.enum_names[i]);
  return out;
}

template <class T>
void StoreInt(const json& v, const std::string& where, unsigned char* p) {
  Store(p, Int<T>(v, where));
}

void ValueFromJson(const ambidex_message_field& f, const json& v, const std::string& where,
                   unsigned char* p) {
  switch (f.kind) {
    case AMBIDEX_FIELD_BOOL:
      Expect(v.is_boolean(), where, "true or false");
      return Store(p, v.get<bool>());
    case AMBIDEX_FIELD_INT8:
      return StoreInt<std::int8_t>(v, where, p);
    case AMBIDEX_FIELD_UINT8:
      return StoreInt<std::uint8_t>(v, where, p);
    case AMBIDEX_FIELD_INT16:
      return StoreInt<std::int16_t>(v, where, p);
    case AMBIDEX_FIELD_UINT16:
      return StoreInt<std::uint16_t>(v, where, p);
    case AMBIDEX_FIELD_INT32:
      return StoreInt<std::int32_t>(v, where, p);
    case AMBIDEX_FIELD_UINT32:
      return StoreInt<std::uint32_t>(v, where, p);
    case AMBIDEX_FIELD_INT64:
      return StoreInt<std::int64_t>(v, where, p);
    case AMBIDEX_FIELD_UINT64:
      return StoreInt<std::uint64_t>(v, where, p);
    case AMBIDEX_FIELD_FLOAT: {
      const double d = Num(v, where);
      if (std::abs(d) > std::numeric_limits<float>::max())
        throw InputError(fmt::format("field '{}': {} is out of the range of a float", where, d));
      return Store(p, static_cast<float>(d));
    }
    case AMBIDEX_FIELD_DOUBLE:
      return Store(p, Num(v, where));
    case AMBIDEX_FIELD_STRING: {
      Expect(v.is_string(), where, "a string");
      char* field = Load<char*>(p);
      SetString(field, v.get<std::string>());
      return Store(p, field);
    }
    case AMBIDEX_FIELD_BOUNDED_STRING: {
      Expect(v.is_string(), where, "a string");
      const auto text = v.get<std::string>();
      if (text.size() + 1 > f.count)
        throw InputError(fmt::format("field '{}': at most {} characters, got {}", where,
                                     f.count - 1, text.size()));
      std::memset(p, 0, f.count);
      std::memcpy(p, text.data(), text.size());
      return;
    }
    case AMBIDEX_FIELD_ENUM:
      for (std::uint32_t i = 0; i < f.num_enum_names; ++i)
        if (v.is_string() && v.get<std::string>() == f.enum_names[i]) return Store(p, i);
      throw InputError(
          fmt::format("field '{}': expected {}, got {}", where, EnumChoices(f), Spelling(v)));
    case AMBIDEX_FIELD_STRUCT:
      return StructFromJson(*f.nested, v, where, p);
    default:
      throw InputError("field '" + where + "': a member kind this Ambidex cannot write");
  }
}

// Sets the defaults of a zeroed struct that are not zero: the identity of every Pose in place.
void InitStruct(const ambidex_message_struct& s, unsigned char* p) {
  if (Is<ambidex_msgs_Pose>(s, "ambidex::msgs::Pose"))
    Store(p + offsetof(ambidex_msgs_Pose, orientation[3]), 1.0);
  for (std::uint32_t i = 0; i < s.num_fields; ++i) {
    const ambidex_message_field& f = s.fields[i];
    if (f.kind != AMBIDEX_FIELD_STRUCT || f.shape == AMBIDEX_FIELD_SEQUENCE) continue;
    const std::uint32_t n = f.shape == AMBIDEX_FIELD_ARRAY ? f.count : 1;
    for (std::uint32_t k = 0; k < n; ++k)
      InitStruct(*f.nested, p + f.offset + std::size_t{k} * f.element_size);
  }
}

void SequenceFromJson(const ambidex_message_field& f, const json& v, const std::string& where,
                      unsigned char* p) {
  Expect(v.is_array(), where, "a list");
  auto& seq = *reinterpret_cast<internal::SequenceLayout*>(p);
  const auto n = static_cast<std::uint32_t>(v.size());
  auto* buffer = static_cast<unsigned char*>(dds_alloc(std::size_t{f.element_size} * (n ? n : 1)));
  seq = internal::SequenceLayout{n, n, buffer, true};
  for (std::uint32_t i = 0; i < n; ++i) {
    unsigned char* e = buffer + std::size_t{i} * f.element_size;
    if (f.kind == AMBIDEX_FIELD_STRUCT) InitStruct(*f.nested, e);
    ValueFromJson(f, v[i], Item(where, i), e);
  }
}

void FieldFromJson(const ambidex_message_field& f, const json& v, const std::string& where,
                   unsigned char* base) {
  unsigned char* p = base + f.offset;
  if (f.shape == AMBIDEX_FIELD_SEQUENCE) return SequenceFromJson(f, v, where, p);
  if (f.shape == AMBIDEX_FIELD_SCALAR) return ValueFromJson(f, v, where, p);
  if (!v.is_array() || v.size() != f.count)
    throw InputError(fmt::format("field '{}': expected a list of {} values", where, f.count));
  for (std::uint32_t i = 0; i < f.count; ++i)
    ValueFromJson(f, v[i], Item(where, i), p + std::size_t{i} * f.element_size);
}

// The constraints of the framework's own types that their C layout cannot say.
void CheckStruct(const ambidex_message_struct& s, const std::string& where, Bytes p) {
  if (Is<ambidex_msgs_Time>(s, "ambidex::msgs::Time")) {
    Expect(Load<std::uint32_t>(p + offsetof(ambidex_msgs_Time, nanosec)) < 1'000'000'000,
           Sub(where, "nanosec"), "an integer in [0, 1e9)");
  } else if (Is<ambidex_msgs_Pose>(s, "ambidex::msgs::Pose")) {
    const auto pose = Load<ambidex_msgs_Pose>(p);
    const double* q = pose.orientation;
    const double norm = std::sqrt(q[0] * q[0] + q[1] * q[1] + q[2] * q[2] + q[3] * q[3]);
    if (std::abs(norm - 1.0) > 1e-6) {
      throw InputError(
          fmt::format("field '{}': expected a unit quaternion [x, y, z, w], got one of norm {}",
                      Sub(where, "orientation"), norm));
    }
  }
}

void StructFromJson(const ambidex_message_struct& s, const json& j, const std::string& where,
                    unsigned char* p) {
  Expect(j.is_object(), where.empty() ? "(message)" : where, "a map");
  for (const auto& [key, value] : j.items()) {
    const ambidex_message_field* field = nullptr;
    for (std::uint32_t i = 0; i < s.num_fields && field == nullptr; ++i)
      if (key == s.fields[i].name) field = &s.fields[i];
    const std::string path = where.empty() ? key : where + "." + key;
    if (field == nullptr) throw InputError("unknown field '" + path + "'");
    FieldFromJson(*field, value, path, p);
  }
  CheckStruct(s, where, p);
}

template <class T>
MessageCodec Make() {
  return {transport::MessageTraits<T>::kTypeName, transport::MessageTraits<T>::Descriptor(),
          MessageFields<T>::Get()};
}

const std::vector<MessageCodec>& FrameworkCodecs() {
  static const std::vector<MessageCodec> codecs = {
      Make<ambidex_msgs_Counter>(),
      Make<ambidex_msgs_Float64>(),
      Make<ambidex_msgs_Float64Array>(),
      Make<ambidex_msgs_Text>(),
      Make<ambidex_msgs_PoseStamped>(),
      Make<ambidex_msgs_Clock>(),
      Make<ambidex_msgs_ComponentStatus>(),
      Make<ambidex_msgs_JointState>(),
      Make<ambidex_msgs_JointVelocityCommand>(),
      Make<ambidex_msgs_JointTrajectory>(),
      Make<ambidex_msgs_Wrench>(),
      Make<ambidex_msgs_HandMarkerObservation>(),
      Make<ambidex_msgs_ObjectList>(),
      Make<ambidex_msgs_Scene>(),
      Make<ambidex_msgs_PlanRequest>(),
      Make<ambidex_msgs_PlanResult>(),
      Make<ambidex_msgs_PlanCancel>(),
      Make<ambidex_msgs_ExecuteRequest>(),
      Make<ambidex_msgs_ExecuteCancel>(),
      Make<ambidex_msgs_ExecutionStatus>(),
      Make<ambidex_msgs_ComplianceCommand>(),
      Make<ambidex_msgs_HandCommand>(),
      Make<ambidex_msgs_HandState>(),
  };
  return codecs;
}

// The bytes a field takes in its struct.
std::size_t Extent(const ambidex_message_field& f) {
  if (f.shape == AMBIDEX_FIELD_SEQUENCE) return sizeof(internal::SequenceLayout);
  if (f.shape == AMBIDEX_FIELD_ARRAY) return std::size_t{f.count} * f.element_size;
  return f.element_size;
}

// Refuses a field table the generic codec cannot walk safely: members out of order, overlapping
// or outside the struct, unknown kinds or shapes, an enum without names, a struct without its
// table (a plugin's table is plain data from another build).
void CheckTable(const ambidex_message_struct& s, const char* type_name, int depth) {
  const auto bad = [&](const char* member, const char* why) {
    throw InputError(fmt::format("message type '{}': member '{}' of its field table {}", type_name,
                                 member ? member : "?", why));
  };
  if (depth > 16) bad(s.type_name, "nests structs more than 16 deep");
  if (s.num_fields > 0 && s.fields == nullptr) bad(s.type_name, "has no fields");
  std::size_t end = 0;
  for (std::uint32_t i = 0; i < s.num_fields; ++i) {
    const ambidex_message_field& f = s.fields[i];
    if (f.name == nullptr) bad(nullptr, "has no name");
    if (f.kind < AMBIDEX_FIELD_BOOL || f.kind > AMBIDEX_FIELD_STRUCT)
      bad(f.name, "has no known kind");
    if (f.shape > AMBIDEX_FIELD_SEQUENCE) bad(f.name, "has no known shape");
    if (f.offset < end || f.offset + Extent(f) > s.size) bad(f.name, "lies outside its struct");
    end = f.offset + Extent(f);
    if (f.kind == AMBIDEX_FIELD_ENUM && (f.enum_names == nullptr || f.num_enum_names == 0))
      bad(f.name, "is an enum without names");
    if (f.kind == AMBIDEX_FIELD_STRUCT) {
      if (f.nested == nullptr || f.nested->size != f.element_size)
        bad(f.name, "is a struct without its table");
      CheckTable(*f.nested, type_name, depth + 1);
    }
  }
}

// The types plugins registered; a list, so that pointers to its codecs stay valid.
struct Registered {
  const void* owner;
  MessageCodec codec;
};
std::mutex registered_mutex;
std::list<Registered> registered;

}  // namespace

std::string MessageCodec::ToJson(const void* sample) const {
  // A string field may hold any bytes (a recording from elsewhere): invalid UTF-8 becomes U+FFFD
  // instead of an exception.
  return StructToJson(*fields, static_cast<Bytes>(sample))
      .dump(-1, ' ', false, ordered::error_handler_t::replace);
}

void MessageCodec::FromYaml(const std::string& text, void* sample) const {
  YAML::Node node;
  try {
    node = YAML::Load(text);
  } catch (const YAML::Exception& e) {
    throw InputError(std::string("message text does not parse: ") + e.what());
  }
  const json j = node.IsNull() ? json::object() : FromYamlNode(node);
  // A sample filled before (a reused one) starts over: its contents are released first.
  dds_sample_free(sample, descriptor, DDS_FREE_CONTENTS);
  std::memset(sample, 0, descriptor->m_size);
  auto* p = static_cast<unsigned char*>(sample);
  InitStruct(*fields, p);
  StructFromJson(*fields, j, "", p);
}

std::vector<MessageCodec> AllCodecs() {
  std::vector<MessageCodec> out = FrameworkCodecs();
  std::lock_guard lock(registered_mutex);
  for (const Registered& r : registered)
    if (std::none_of(out.begin(), out.end(), [&](const MessageCodec& c) {
          return std::string_view(c.type_name) == r.codec.type_name;
        }))
      out.push_back(r.codec);
  return out;
}

const MessageCodec* FindCodec(std::string_view type_name) {
  for (const auto& c : FrameworkCodecs())
    if (type_name == c.type_name) return &c;
  std::lock_guard lock(registered_mutex);
  for (const Registered& r : registered)
    if (type_name == r.codec.type_name) return &r.codec;
  return nullptr;
}

void RegisterCodecs(const void* owner, std::span<const MessageCodec> codecs) {
  for (const MessageCodec& c : codecs) {
    if (c.type_name == nullptr || c.descriptor == nullptr || c.fields == nullptr)
      throw InputError("a message type without a name, a descriptor or a field table");
    if (std::string_view(c.type_name).starts_with("ambidex::msgs::")) {
      throw InputError(fmt::format(
          "message type '{}' is the framework's own (the module ambidex::msgs is reserved)",
          c.type_name));
    }
    const char* dds_name = c.descriptor->m_typename;
    if (dds_name == nullptr || std::string_view(dds_name) != c.type_name ||
        c.fields->type_name == nullptr || std::string_view(c.fields->type_name) != c.type_name) {
      throw InputError(fmt::format(
          "message type '{}': its DDS type is '{}' and its field table's "
          "'{}' (AMBIDEX_MESSAGE_TYPE names it differently)",
          c.type_name, dds_name ? dds_name : "", c.fields->type_name ? c.fields->type_name : ""));
    }
    CheckTable(*c.fields, c.type_name, 0);
    if (c.descriptor->m_size != c.fields->size)
      throw InputError(
          fmt::format("message type '{}': its field table has {} bytes, its DDS "
                      "type {}",
                      c.type_name, c.fields->size, c.descriptor->m_size));
  }
  std::lock_guard lock(registered_mutex);
  for (const MessageCodec& c : codecs) {
    for (const Registered& r : registered) {
      if (std::string_view(r.codec.type_name) == c.type_name &&
          r.codec.fields->size != c.fields->size) {
        throw InputError(
            fmt::format("message type '{}' is registered already with another "
                        "layout ({} bytes, not {})",
                        c.type_name, r.codec.fields->size, c.fields->size));
      }
    }
  }
  for (const MessageCodec& c : codecs)
    registered.push_back({owner, c});
}

void UnregisterCodecs(const void* owner) {
  std::lock_guard lock(registered_mutex);
  registered.remove_if([&](const Registered& r) { return r.owner == owner; });
}

void* AllocSample(const MessageCodec& codec) {
  return dds_alloc(codec.descriptor->m_size);  // zeroed
}

void FreeSample(const MessageCodec& codec, void* sample) {
  dds_sample_free(sample, codec.descriptor, DDS_FREE_ALL);
}

}  // namespace ambidex::msgs
