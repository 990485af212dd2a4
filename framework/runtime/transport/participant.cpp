#include "framework/runtime/transport/participant.hpp"

#include <fcntl.h>
#include <sys/file.h>
#include <unistd.h>

#include <dds/dds.h>
#include <fmt/format.h>

#include "framework/common/error.hpp"

namespace ambidex::transport {

Entity CreateTopic(const Participant& participant, const dds_topic_descriptor* descriptor,
                   const std::string& topic) {
  return Entity(CheckReturn(
      dds_create_topic(participant.handle(), descriptor, topic.c_str(), nullptr, nullptr),
      fmt::format("creating topic '{}'", topic)));
}

Participant::Participant(std::uint32_t domain_id) : domain_id_(domain_id) {
  if (domain_id > kMaxDomainId) {
    throw TransportError(fmt::format("domain id {} is outside [0, {}]", domain_id, kMaxDomainId));
  }
  entity_ = Entity(CheckReturn(dds_create_participant(domain_id, nullptr, nullptr),
                               fmt::format("creating a participant on domain {}", domain_id)));
}

DomainLease DomainLease::Acquire(std::uint32_t first, std::uint32_t last) {
  for (std::uint32_t id = first; id <= last; ++id) {
    const std::string path = fmt::format("/tmp/ambidex-dds-domain-{}.lock", id);
    const int fd = ::open(path.c_str(), O_RDWR | O_CREAT | O_CLOEXEC, 0666);
    if (fd < 0) continue;
    if (::flock(fd, LOCK_EX | LOCK_NB) == 0) return DomainLease(id, fd);
    ::close(fd);
  }
  throw TransportError(fmt::format("no free DDS domain id in [{}, {}] (all locked)", first, last));
}

DomainLease::DomainLease(DomainLease&& other) noexcept : id_(other.id_), fd_(other.fd_) {
  other.fd_ = -1;
}

DomainLease::~DomainLease() {
  if (fd_ >= 0) {
    ::flock(fd_, LOCK_UN);
    ::close(fd_);
  }
}

}  // namespace ambidex::transport
