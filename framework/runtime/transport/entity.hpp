#pragma once
/// @file
/// RAII ownership of one Cyclone DDS entity handle. Cyclone's entities form a tree (participant ->
/// topic/reader/writer -> condition) and dds_delete() deletes children recursively; an Entity
/// deletes its handle when destroyed, so members must be declared parent first (destroyed last).
#include <cstdint>
#include <string_view>

namespace ambidex::transport {

/// The raw handle type (dds_entity_t); only framework/runtime/transport/ interprets it.
using Handle = std::int32_t;

/// Throws TransportError("<what>: <dds_strretcode(rc)>") when rc < 0; returns rc otherwise.
std::int32_t CheckReturn(std::int32_t rc, std::string_view what);

/// Owns one entity handle; move-only.
class Entity final {
 public:
  Entity() = default;
  explicit Entity(Handle handle) : handle_(handle) {}
  ~Entity() { Reset(); }
  Entity(Entity&& other) noexcept : handle_(other.handle_) { other.handle_ = 0; }
  Entity& operator=(Entity&& other) noexcept;
  Entity(const Entity&) = delete;
  Entity& operator=(const Entity&) = delete;

  /// Deletes the entity (and its children) now; a no-op when empty.
  void Reset();
  Handle get() const { return handle_; }
  explicit operator bool() const { return handle_ > 0; }

 private:
  Handle handle_ = 0;
};

}  // namespace ambidex::transport
