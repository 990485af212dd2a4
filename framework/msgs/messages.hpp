#pragma once
/// @file
/// The Ambidex messages for C++: the idlc-generated C structs (ambidex_msgs_<Name>), their
/// MessageTraits and field tables (AMBIDEX_MESSAGE_TYPE, message_fields.hpp), an owning Sample<T>,
/// and helpers to fill strings and sequences with Cyclone's allocator. Components include this
/// header, never dds.h.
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
#include "framework/msgs/message_fields.hpp"
#include "framework/msgs/perception.h"
#include "framework/msgs/planning.h"

AMBIDEX_MESSAGE_TYPE(ambidex_msgs_Time, "ambidex::msgs::Time", sec, nanosec);
AMBIDEX_MESSAGE_TYPE(ambidex_msgs_Header, "ambidex::msgs::Header", stamp, frame_id);
AMBIDEX_MESSAGE_TYPE(ambidex_msgs_Pose, "ambidex::msgs::Pose", position, orientation);
AMBIDEX_MESSAGE_TYPE(ambidex_msgs_Clock, "ambidex::msgs::Clock", sim_time);
AMBIDEX_MESSAGE_TYPE(ambidex_msgs_ComponentStatus, "ambidex::msgs::ComponentStatus", header, name,
                     type_name, state, message);
AMBIDEX_MESSAGE_TYPE(ambidex_msgs_Counter, "ambidex::msgs::Counter", seq, stamp);
AMBIDEX_MESSAGE_TYPE(ambidex_msgs_Float64, "ambidex::msgs::Float64", header, data);
AMBIDEX_MESSAGE_TYPE(ambidex_msgs_Float64Array, "ambidex::msgs::Float64Array", header, data);
AMBIDEX_MESSAGE_TYPE(ambidex_msgs_Text, "ambidex::msgs::Text", header, data);
AMBIDEX_MESSAGE_TYPE(ambidex_msgs_PoseStamped, "ambidex::msgs::PoseStamped", header, pose);
AMBIDEX_MESSAGE_TYPE(ambidex_msgs_JointState, "ambidex::msgs::JointState", header, names, position,
                     velocity, effort);
AMBIDEX_MESSAGE_TYPE(ambidex_msgs_JointVelocityCommand, "ambidex::msgs::JointVelocityCommand",
                     header, names, velocity);
AMBIDEX_MESSAGE_TYPE(ambidex_msgs_JointTrajectory, "ambidex::msgs::JointTrajectory", header, names,
                     waypoint_count, waypoints, time_from_start);
AMBIDEX_MESSAGE_ENUM(ambidex_msgs_ShapeKind, ambidex_msgs, SHAPE_BOX, SHAPE_CYLINDER, SHAPE_SPHERE,
                     SHAPE_CAPSULE);
AMBIDEX_MESSAGE_TYPE(ambidex_msgs_Shape, "ambidex::msgs::Shape", kind, dimensions);
AMBIDEX_MESSAGE_TYPE(ambidex_msgs_ObjectPose, "ambidex::msgs::ObjectPose", name, pose, shape);
AMBIDEX_MESSAGE_TYPE(ambidex_msgs_ObjectList, "ambidex::msgs::ObjectList", header, objects);
AMBIDEX_MESSAGE_TYPE(ambidex_msgs_Grasp, "ambidex::msgs::Grasp", name, pose);
AMBIDEX_MESSAGE_TYPE(ambidex_msgs_EefGrasps, "ambidex::msgs::EefGrasps", eef, grasps);
AMBIDEX_MESSAGE_TYPE(ambidex_msgs_Scene, "ambidex::msgs::Scene", header, obstacles, target, grasps);
AMBIDEX_MESSAGE_TYPE(ambidex_msgs_HandMarkerObservation, "ambidex::msgs::HandMarkerObservation",
                     header, eef, position, visible);
AMBIDEX_MESSAGE_TYPE(ambidex_msgs_Wrench, "ambidex::msgs::Wrench", header, force, torque);
AMBIDEX_MESSAGE_ENUM(ambidex_msgs_PlanMode, ambidex_msgs, PLAN_GRASP, PLAN_JOINTS);
AMBIDEX_MESSAGE_TYPE(ambidex_msgs_PlanRequest, "ambidex::msgs::PlanRequest", header, id, mode, eef,
                     grasp, goal_names, goal_positions, timeout_s, seed, start_names,
                     start_positions, scene_frames);
AMBIDEX_MESSAGE_TYPE(ambidex_msgs_PlanTimings, "ambidex::msgs::PlanTimings", planning_ms,
                     smoothing_ms, total_ms);
AMBIDEX_MESSAGE_TYPE(ambidex_msgs_PlanResult, "ambidex::msgs::PlanResult", header, id, success,
                     reason, eef, grasp, path, timings, has_target, target);
AMBIDEX_MESSAGE_TYPE(ambidex_msgs_PlanCancel, "ambidex::msgs::PlanCancel", id);
AMBIDEX_MESSAGE_TYPE(ambidex_msgs_ExecuteRequest, "ambidex::msgs::ExecuteRequest", header, id, eef,
                     grasp, path, visual_correction, compliance, has_planned_target,
                     planned_target);
AMBIDEX_MESSAGE_TYPE(ambidex_msgs_ExecuteCancel, "ambidex::msgs::ExecuteCancel", id);
AMBIDEX_MESSAGE_ENUM(ambidex_msgs_ExecutionState, ambidex_msgs, EXEC_IDLE, EXEC_RUNNING,
                     EXEC_PAUSED, EXEC_SUCCEEDED, EXEC_FAILED, EXEC_STOPPED);
AMBIDEX_MESSAGE_TYPE(ambidex_msgs_ExecutionStatus, "ambidex::msgs::ExecutionStatus", header, id,
                     state, reason, progress, segment, names, temporary_goal, cspace_delta, command,
                     visual_error, visual_correction_active);
AMBIDEX_MESSAGE_ENUM(ambidex_msgs_ComplianceMode, ambidex_msgs, COMPLIANCE_IDLE, COMPLIANCE_YIELD,
                     COMPLIANCE_STOP);
AMBIDEX_MESSAGE_TYPE(ambidex_msgs_ComplianceCommand, "ambidex::msgs::ComplianceCommand", header,
                     eef, mode, names, velocity_offset, force, torque);
AMBIDEX_MESSAGE_ENUM(ambidex_msgs_HandAction, ambidex_msgs, HAND_OPEN, HAND_CLOSE);
AMBIDEX_MESSAGE_TYPE(ambidex_msgs_HandCommand, "ambidex::msgs::HandCommand", header, id, eef,
                     action);
AMBIDEX_MESSAGE_TYPE(ambidex_msgs_HandState, "ambidex::msgs::HandState", header, eef, closed,
                     grasped_object, last_command_id);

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
