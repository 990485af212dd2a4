#pragma once
/// @file
/// The Ambidex messages for C++: the idlc-generated C structs (ambidex_msgs_<Name>), their
/// MessageTraits, an owning Sample<T>, and helpers to fill strings and sequences with Cyclone's
/// allocator. Components include this header, never dds.h.
///
/// Memory rule (Cyclone's C mapping): strings and sequence buffers of a sample you publish are
/// owned by the sample and freed by Sample<T>'s destructor; the helpers below reuse a buffer when
/// it is large enough, so a sample reused for every publish does not allocate in steady state.
#include <chrono>
#include <cstdint>
#include <cstring>
#include <span>
#include <string>
#include <string_view>
#include <type_traits>
#include <vector>

#include "framework/msgs/common.h"
#include "framework/msgs/execution.h"
#include "framework/msgs/generic.h"
#include "framework/msgs/joints.h"
#include "framework/msgs/perception.h"
#include "framework/msgs/planning.h"
#include "framework/runtime/transport/message_traits.hpp"

AMBIDEX_MESSAGE(ambidex_msgs_Time, "ambidex::msgs::Time");
AMBIDEX_MESSAGE(ambidex_msgs_Header, "ambidex::msgs::Header");
AMBIDEX_MESSAGE(ambidex_msgs_Pose, "ambidex::msgs::Pose");
AMBIDEX_MESSAGE(ambidex_msgs_Clock, "ambidex::msgs::Clock");
AMBIDEX_MESSAGE(ambidex_msgs_ComponentStatus, "ambidex::msgs::ComponentStatus");
AMBIDEX_MESSAGE(ambidex_msgs_Counter, "ambidex::msgs::Counter");
AMBIDEX_MESSAGE(ambidex_msgs_Float64, "ambidex::msgs::Float64");
AMBIDEX_MESSAGE(ambidex_msgs_Float64Array, "ambidex::msgs::Float64Array");
AMBIDEX_MESSAGE(ambidex_msgs_Text, "ambidex::msgs::Text");
AMBIDEX_MESSAGE(ambidex_msgs_PoseStamped, "ambidex::msgs::PoseStamped");
AMBIDEX_MESSAGE(ambidex_msgs_JointState, "ambidex::msgs::JointState");
AMBIDEX_MESSAGE(ambidex_msgs_JointVelocityCommand, "ambidex::msgs::JointVelocityCommand");
AMBIDEX_MESSAGE(ambidex_msgs_JointTrajectory, "ambidex::msgs::JointTrajectory");
AMBIDEX_MESSAGE(ambidex_msgs_Shape, "ambidex::msgs::Shape");
AMBIDEX_MESSAGE(ambidex_msgs_ObjectPose, "ambidex::msgs::ObjectPose");
AMBIDEX_MESSAGE(ambidex_msgs_ObjectList, "ambidex::msgs::ObjectList");
AMBIDEX_MESSAGE(ambidex_msgs_Grasp, "ambidex::msgs::Grasp");
AMBIDEX_MESSAGE(ambidex_msgs_EefGrasps, "ambidex::msgs::EefGrasps");
AMBIDEX_MESSAGE(ambidex_msgs_Scene, "ambidex::msgs::Scene");
AMBIDEX_MESSAGE(ambidex_msgs_HandMarkerObservation, "ambidex::msgs::HandMarkerObservation");
AMBIDEX_MESSAGE(ambidex_msgs_Wrench, "ambidex::msgs::Wrench");
AMBIDEX_MESSAGE(ambidex_msgs_PlanRequest, "ambidex::msgs::PlanRequest");
AMBIDEX_MESSAGE(ambidex_msgs_PlanTimings, "ambidex::msgs::PlanTimings");
AMBIDEX_MESSAGE(ambidex_msgs_PlanResult, "ambidex::msgs::PlanResult");
AMBIDEX_MESSAGE(ambidex_msgs_PlanCancel, "ambidex::msgs::PlanCancel");
AMBIDEX_MESSAGE(ambidex_msgs_ExecuteRequest, "ambidex::msgs::ExecuteRequest");
AMBIDEX_MESSAGE(ambidex_msgs_ExecuteCancel, "ambidex::msgs::ExecuteCancel");
AMBIDEX_MESSAGE(ambidex_msgs_ExecutionStatus, "ambidex::msgs::ExecutionStatus");
AMBIDEX_MESSAGE(ambidex_msgs_ComplianceCommand, "ambidex::msgs::ComplianceCommand");
AMBIDEX_MESSAGE(ambidex_msgs_HandCommand, "ambidex::msgs::HandCommand");
AMBIDEX_MESSAGE(ambidex_msgs_HandState, "ambidex::msgs::HandState");

namespace ambidex::msgs {

/// An owned, zero-initialized message; frees its strings and sequences when destroyed.
template <transport::Message T>
class Sample final {
 public:
  Sample() { std::memset(&value_, 0, sizeof(T)); }
  ~Sample() {
    dds_sample_free(&value_, transport::MessageTraits<T>::Descriptor(), DDS_FREE_CONTENTS);
  }
  Sample(const Sample&) = delete;
  Sample& operator=(const Sample&) = delete;

  T& operator*() { return value_; }
  const T& operator*() const { return value_; }
  T* operator->() { return &value_; }
  const T* operator->() const { return &value_; }
  T& get() { return value_; }
  const T& get() const { return value_; }

 private:
  T value_;
};

/// Replaces the string `field` (owned by a sample) with a copy of `value`.
inline void SetString(char*& field, std::string_view value) {
  char* copy = static_cast<char*>(dds_alloc(value.size() + 1));
  std::memcpy(copy, value.data(), value.size());
  copy[value.size()] = '\0';
  dds_free(field);
  field = copy;
}

/// The text of a string field ("" for null).
inline std::string_view View(const char* field) {
  return field ? std::string_view(field) : "";
}

/// The elements of a sequence.
template <class Seq>
requires requires(const Seq& s) {
  s._buffer;
  s._length;
}
auto View(const Seq& seq) {
  using E = std::remove_pointer_t<decltype(seq._buffer)>;
  return std::span<const E>(seq._buffer, seq._length);
}

namespace internal {
template <class Seq>
void Reserve(Seq& seq, std::uint32_t n) {
  using E = std::remove_pointer_t<decltype(seq._buffer)>;
  if (seq._buffer != nullptr && seq._maximum >= n) return;
  auto* buffer = static_cast<E*>(dds_alloc(sizeof(E) * (n == 0 ? 1 : n)));  // zeroed
  if (seq._buffer != nullptr) {
    std::memcpy(static_cast<void*>(buffer), seq._buffer, sizeof(E) * seq._length);
    if (seq._release) dds_free(seq._buffer);
  }
  seq._buffer = buffer;
  seq._maximum = n;
  seq._release = true;
}
}  // namespace internal

/// Sets a sequence of plain values (double, int, bool) to `values`; reuses the buffer when large
/// enough (no allocation).
template <class Seq, class E = std::remove_pointer_t<decltype(Seq::_buffer)>>
requires std::is_trivially_copyable_v<E> &&
    (!std::is_pointer_v<E>)&&(!std::is_class_v<E>)void Assign(Seq& seq, std::span<const E> values) {
  internal::Reserve(seq, static_cast<std::uint32_t>(values.size()));
  if (!values.empty()) std::memcpy(seq._buffer, values.data(), sizeof(E) * values.size());
  seq._length = static_cast<std::uint32_t>(values.size());
}
template <class Seq, class E = std::remove_pointer_t<decltype(Seq::_buffer)>>
requires std::is_trivially_copyable_v<E> &&
    (!std::is_pointer_v<E>)&&(!std::is_class_v<E>)void Assign(Seq& seq,
                                                              const std::vector<E>& values) {
  Assign(seq, std::span<const E>(values));
}

/// Sets a sequence of strings to `values`.
void Assign(dds_sequence_string& seq, std::span<const std::string> values);
inline void Assign(dds_sequence_string& seq, const std::vector<std::string>& values) {
  Assign(seq, std::span<const std::string>(values));
}
/// Sets a sequence of strings to a copy of `from`; reuses the strings that are already equal.
void Assign(dds_sequence_string& seq, const dds_sequence_string& from);
/// Copies a sequence of strings.
std::vector<std::string> ToStrings(const dds_sequence_string& seq);

/// Resizes a sequence of message structs (ObjectPose, Grasp, ...): new elements are zeroed,
/// removed ones have their contents freed. Returns the elements for filling in.
template <class Seq, class E = std::remove_pointer_t<decltype(Seq::_buffer)>>
requires std::is_class_v<E> std::span<E> Resize(Seq& seq, std::uint32_t n) {
  for (std::uint32_t i = n; i < seq._length; ++i) {
    dds_sample_free(&seq._buffer[i], transport::MessageTraits<E>::Descriptor(), DDS_FREE_CONTENTS);
    std::memset(static_cast<void*>(&seq._buffer[i]), 0, sizeof(E));
  }
  internal::Reserve(seq, n);
  seq._length = n;
  return std::span<E>(seq._buffer, n);
}

/// Time conversions (nanoseconds since the clock's epoch).
inline ambidex_msgs_Time ToTime(std::chrono::nanoseconds t) {
  const auto ns = t.count();
  ambidex_msgs_Time out;
  out.sec = ns / 1'000'000'000;
  out.nanosec = static_cast<std::uint32_t>(ns % 1'000'000'000);
  return out;
}
inline std::chrono::nanoseconds FromTime(const ambidex_msgs_Time& t) {
  return std::chrono::nanoseconds(t.sec * 1'000'000'000 + static_cast<std::int64_t>(t.nanosec));
}

}  // namespace ambidex::msgs
