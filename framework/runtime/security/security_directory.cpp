#include "framework/runtime/security/security_directory.hpp"

#include <fcntl.h>
#include <unistd.h>

#include <chrono>
#include <ctime>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>

#include <fmt/format.h>

#include "framework/common/error.hpp"
#include "framework/runtime/executor/runtime.hpp"
#include "framework/runtime/graph/graph_validator.hpp"
#include "framework/runtime/security/test_pki.hpp"
#include "framework/runtime/transport/security_files.hpp"

namespace ambidex::security {
namespace fs = std::filesystem;
namespace {

bool IsSubjectSafe(const std::string& name) {
  if (name.empty()) return false;
  for (const char c : name) {
    const bool ok = (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9') ||
                    c == '_' || c == '-' || c == '.';
    if (!ok) return false;
  }
  return true;
}

Grant NewGrant(const std::string& name) {
  const component::RuntimeOptions runtime_defaults;
  Grant g{.name = name, .subject = SubjectName(name), .publish = {}, .subscribe = {}};
  g.publish.insert(runtime_defaults.status_topic);
  g.subscribe.insert(runtime_defaults.clock_topic);
  return g;
}

std::string ReadFile(const fs::path& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InputError(fmt::format("{}: cannot be read", path.string()));
  std::ostringstream text;
  text << in.rdbuf();
  return text.str();
}

void WriteFile(const fs::path& path, const std::string& text, mode_t mode) {
  const std::string tmp = path.string() + ".tmp";
  const int fd = ::open(tmp.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, mode);
  bool ok = fd >= 0;
  for (std::size_t done = 0; ok && done < text.size();) {
    const ssize_t n = ::write(fd, text.data() + done, text.size() - done);
    ok = n > 0;
    if (ok) done += static_cast<std::size_t>(n);
  }
  if (fd >= 0) ok = (::close(fd) == 0) && ok;
  std::error_code ec;
  if (ok) fs::rename(tmp, path, ec);
  if (!ok || ec) {
    fs::remove(tmp, ec);
    throw InputError(fmt::format("{}: cannot be written", path.string()));
  }
}

std::string UtcText(std::chrono::system_clock::time_point t) {
  const std::time_t s = std::chrono::system_clock::to_time_t(t);
  std::tm tm{};
  gmtime_r(&s, &tm);
  char text[32];
  std::strftime(text, sizeof text, "%Y-%m-%dT%H:%M:%S", &tm);
  return text;
}

// The directory's CA, or a new one; InputError when only half of it is there.
KeyAndCertificate LoadOrMakeCa(const fs::path& dir, const SecurityInitOptions& options,
                               bool& made) {
  const fs::path cert = dir / "ca.cert.pem", key = dir / "ca.key.pem";
  const bool has_cert = fs::exists(cert), has_key = fs::exists(key);
  if (has_cert != has_key) {
    throw InputError(fmt::format("{}: {} is there without {}; remove it or restore the other",
                                 dir.string(), (has_cert ? cert : key).filename().string(),
                                 (has_cert ? key : cert).filename().string()));
  }
  made = !has_cert;
  if (has_cert) return {ReadFile(key), ReadFile(cert)};
  KeyAndCertificate ca = MakeCertificateAuthority("Ambidex test CA", options.days);
  WriteFile(key, ca.key_pem, 0600);
  WriteFile(cert, ca.certificate_pem, 0644);
  return ca;
}

}  // namespace

std::vector<Grant> GraphGrants(const graph::GraphModel& graph,
                               const plugin::ComponentRegistry& registry) {
  std::vector<Grant> grants;
  Grant whole = NewGrant(transport::kWholeGraphIdentity);
  for (const graph::ProcessDecl& p : graph.processes) {
    if (!IsSubjectSafe(p.name)) {
      throw InputError(
          fmt::format("{}: process '{}' cannot be a DDS Security identity: use only "
                      "letters, digits, '_', '-' and '.'",
                      p.location.ToString(), p.name));
    }
    if (p.name == transport::kWholeGraphIdentity && graph.processes.size() > 1) {
      throw InputError(fmt::format(
          "{}: process '{}' has the name of the whole graph's identity; rename the process",
          p.location.ToString(), p.name));
    }
    grants.push_back(NewGrant(p.name));
  }
  std::map<const graph::ComponentDecl*, Grant*> grant_of;
  for (std::size_t i = 0; i < graph.processes.size(); ++i)
    for (const graph::ComponentDecl& c : graph.processes[i].components)
      grant_of[&c] = &grants[i];
  for (const graph::Endpoint& e : graph::ResolveEndpoints(graph, registry)) {
    const bool out = e.port->direction == component::PortDirection::kOutput;
    (out ? grant_of.at(e.component)->publish : grant_of.at(e.component)->subscribe).insert(e.topic);
    (out ? whole.publish : whole.subscribe).insert(e.topic);
  }
  // The whole graph in one process reads what it writes; a tool or test that watches the graph
  // can use this identity too.
  whole.subscribe.insert(whole.publish.begin(), whole.publish.end());
  if (graph.processes.size() != 1 || graph.processes[0].name != whole.name) grants.push_back(whole);
  return grants;
}

SecurityInitReport InitSecurityDirectory(const std::string& directory,
                                         const std::vector<Grant>& grants,
                                         const SecurityInitOptions& options) {
  if (options.days < 1) throw InputError(fmt::format("days {} must be at least 1", options.days));
  const fs::path dir(directory);
  std::error_code ec;
  fs::create_directories(dir / "identities", ec);
  if (ec) {
    throw InputError(fmt::format("{}: cannot create the directory: {}", directory, ec.message()));
  }
  SecurityInitReport report;
  const KeyAndCertificate ca = LoadOrMakeCa(dir, options, report.new_ca);
  for (const Grant& g : grants) {
    const transport::SecurityFiles files = transport::SecurityFilesIn(directory, g.name);
    if (!report.new_ca && fs::exists(files.identity_certificate) && fs::exists(files.private_key) &&
        CertificateVerifies(ReadFile(files.identity_certificate), ca.certificate_pem)) {
      report.kept_identities.push_back(g.name);
      continue;
    }
    const KeyAndCertificate id = MakeIdentity(ca, g.name, options.days);
    WriteFile(files.private_key, id.key_pem, 0600);
    WriteFile(files.identity_certificate, id.certificate_pem, 0644);
    report.new_identities.push_back(g.name);
  }
  const auto now = std::chrono::system_clock::now();
  const std::string governance = GovernanceXml(options.first_domain, options.last_domain);
  const std::string permissions = PermissionsXml(
      grants, options.first_domain, options.last_domain, UtcText(now - std::chrono::hours(1)),
      UtcText(now + std::chrono::hours(24) * options.days));
  WriteFile(dir / "governance.xml", governance, 0644);
  WriteFile(dir / "permissions.xml", permissions, 0644);
  WriteFile(dir / "governance.p7s", SignSmime(ca, governance), 0644);
  WriteFile(dir / "permissions.p7s", SignSmime(ca, permissions), 0644);
  return report;
}

}  // namespace ambidex::security
