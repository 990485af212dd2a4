#pragma once
/// @file
/// The DDS domain participant of one process. Tests isolate themselves with a private domain id
/// (DomainLease) and the loopback-only configuration that CYCLONEDDS_URI names
/// (tests/dds/loopback.xml; ctest sets it).
#include <cstdint>
#include <optional>
#include <string>

#include "framework/runtime/transport/entity.hpp"
#include "framework/runtime/transport/security_files.hpp"

struct dds_topic_descriptor;  // Cyclone's dds_topic_descriptor_t

namespace ambidex::transport {

/// The largest DDS domain id (Cyclone's limit for the default port mapping).
inline constexpr std::uint32_t kMaxDomainId = 230;

/// One Cyclone DDS participant; parent of every topic, reader, writer and waitset made from it.
class Participant final {
 public:
  /// Creates a participant on `domain_id` (0..kMaxDomainId); the Cyclone configuration comes from
  /// the environment variable CYCLONEDDS_URI when set. With `security`, the participant uses
  /// Cyclone's DDS Security plugins with those files: it talks only to participants that
  /// authenticate with the same CA, encrypts what the governance document says, and may create
  /// readers and writers only on the topics its grant names (others throw TransportError).
  /// @throws InputError when a security file is missing or unreadable; TransportError when Cyclone
  /// refuses (bad domain id, bad configuration, a certificate or document that does not verify).
  explicit Participant(std::uint32_t domain_id = 0,
                       const std::optional<SecurityFiles>& security = std::nullopt);
  Participant(const Participant&) = delete;
  Participant& operator=(const Participant&) = delete;

  std::uint32_t domain_id() const { return domain_id_; }
  Handle handle() const { return entity_.get(); }
  bool secured() const { return secured_; }

 private:
  std::uint32_t domain_id_;
  bool secured_ = false;
  Entity entity_;
};

/// Creates the topic entity `topic` of type `descriptor` for one reader or writer. The topic keeps
/// Cyclone's default QoS: one participant may hold readers and writers of the same topic with
/// different QoS, and a second topic entity with other QoS is refused ("Inconsistent Policy"), so
/// the policies go on the reader / writer only.
/// @throws TransportError with Cyclone's text when the topic cannot be created.
Entity CreateTopic(const Participant& participant, const dds_topic_descriptor* descriptor,
                   const std::string& topic);

/// An exclusive lease on a DDS domain id for one test process, so that tests run in parallel
/// (ctest -j) never see each other's traffic. It holds an flock on
/// /tmp/ambidex-dds-domain-<id>.lock (released when the lease is destroyed or the process dies).
class DomainLease final {
 public:
  /// Takes the first free id in [first, last].
  /// @throws TransportError when every id in the range is taken.
  static DomainLease Acquire(std::uint32_t first = 1, std::uint32_t last = kMaxDomainId);
  ~DomainLease();
  DomainLease(DomainLease&& other) noexcept;
  DomainLease& operator=(DomainLease&&) = delete;
  DomainLease(const DomainLease&) = delete;

  std::uint32_t id() const { return id_; }

 private:
  DomainLease(std::uint32_t id, int fd) : id_(id), fd_(fd) {}
  std::uint32_t id_;
  int fd_;
};

}  // namespace ambidex::transport
