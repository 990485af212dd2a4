#include "framework/runtime/transport/participant.hpp"

#include <fcntl.h>
#include <sys/file.h>
#include <unistd.h>

#include <memory>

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

namespace {

// The participant QoS that loads Cyclone's builtin security plugins with `files` (the property
// names of the OMG DDS Security specification; Debian installs the plugins where Cyclone looks).
void SetSecurityProperties(dds_qos_t* qos, const SecurityFiles& files) {
  const auto uri = [](const std::string& path) { return "file:" + path; };
  const struct {
    const char* plugin;
    const char* library;
    const char* init;
    const char* finalize;
  } plugins[] = {
      {"auth", "dds_security_auth", "init_authentication", "finalize_authentication"},
      {"access", "dds_security_ac", "init_access_control", "finalize_access_control"},
      {"crypto", "dds_security_crypto", "init_crypto", "finalize_crypto"},
  };
  for (const auto& p : plugins) {
    dds_qset_prop(qos, fmt::format("dds.sec.{}.library.path", p.plugin).c_str(), p.library);
    dds_qset_prop(qos, fmt::format("dds.sec.{}.library.init", p.plugin).c_str(), p.init);
    dds_qset_prop(qos, fmt::format("dds.sec.{}.library.finalize", p.plugin).c_str(), p.finalize);
  }
  dds_qset_prop(qos, "dds.sec.auth.identity_ca", uri(files.identity_ca).c_str());
  dds_qset_prop(qos, "dds.sec.auth.identity_certificate", uri(files.identity_certificate).c_str());
  dds_qset_prop(qos, "dds.sec.auth.private_key", uri(files.private_key).c_str());
  dds_qset_prop(qos, "dds.sec.access.permissions_ca", uri(files.permissions_ca).c_str());
  dds_qset_prop(qos, "dds.sec.access.governance", uri(files.governance).c_str());
  dds_qset_prop(qos, "dds.sec.access.permissions", uri(files.permissions).c_str());
}

}  // namespace

Participant::Participant(std::uint32_t domain_id, const std::optional<SecurityFiles>& security)
    : domain_id_(domain_id), secured_(security.has_value()) {
  if (domain_id > kMaxDomainId) {
    throw TransportError(fmt::format("domain id {} is outside [0, {}]", domain_id, kMaxDomainId));
  }
  if (!security) {
    entity_ = Entity(CheckReturn(dds_create_participant(domain_id, nullptr, nullptr),
                                 fmt::format("creating a participant on domain {}", domain_id)));
    return;
  }
  if (const std::string missing = FirstMissingFile(*security); !missing.empty()) {
    throw InputError(fmt::format("DDS Security: {} is missing or unreadable", missing));
  }
  std::unique_ptr<dds_qos_t, void (*)(dds_qos_t*)> qos(dds_create_qos(), dds_delete_qos);
  SetSecurityProperties(qos.get(), *security);
  entity_ = Entity(
      CheckReturn(dds_create_participant(domain_id, qos.get(), nullptr),
                  fmt::format("creating a secured participant on domain {} with identity {} (its "
                              "certificate, key and grant must verify against {})",
                              domain_id, security->identity_certificate, security->identity_ca)));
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
