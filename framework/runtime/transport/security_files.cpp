#include "framework/runtime/transport/security_files.hpp"

#include <unistd.h>

#include <filesystem>

namespace ambidex::transport {

SecurityFiles SecurityFilesIn(const std::string& directory, const std::string& identity) {
  const std::filesystem::path dir(directory);
  const std::string ca = (dir / "ca.cert.pem").string();
  return SecurityFiles{
      .identity_ca = ca,
      .identity_certificate = (dir / "identities" / (identity + ".cert.pem")).string(),
      .private_key = (dir / "identities" / (identity + ".key.pem")).string(),
      .permissions_ca = ca,
      .governance = (dir / "governance.p7s").string(),
      .permissions = (dir / "permissions.p7s").string(),
  };
}

std::string FirstMissingFile(const SecurityFiles& files) {
  for (const std::string* f : {&files.identity_ca, &files.identity_certificate, &files.private_key,
                               &files.permissions_ca, &files.governance, &files.permissions}) {
    std::error_code ec;
    if (!std::filesystem::is_regular_file(*f, ec) || ::access(f->c_str(), R_OK) != 0) return *f;
  }
  return "";
}

}  // namespace ambidex::transport
