#pragma once
/// @file
/// The files DDS Security needs for one participant, and where `ambidex security init` puts them
/// (docs/security.md). A secured participant proves who it is with an identity certificate signed
/// by the identity CA, and may touch only the topics its grant in the signed permissions document
/// names; the signed governance document says what the domain protects. Cyclone's builtin
/// plugins (libdds_security_auth, _ac, _crypto) read the files when the participant is created.
#include <string>

namespace ambidex::transport {

/// Paths of the PEM and S/MIME files of one identity (each a plain path, not a "file:" URI).
struct SecurityFiles {
  std::string identity_ca;           ///< the CA that signs identities (PEM certificate)
  std::string identity_certificate;  ///< this participant's certificate (PEM)
  std::string private_key;           ///< its private key (PEM, unencrypted)
  std::string permissions_ca;        ///< the CA that signs the two documents (PEM certificate)
  std::string governance;            ///< the signed governance document (S/MIME)
  std::string permissions;           ///< the signed permissions document (S/MIME)
};

/// The identity name of a graph run whole in one OS process (`ambidex run GRAPH` without
/// --process): it is granted every topic of the graph.
inline constexpr const char* kWholeGraphIdentity = "ambidex";

/// The files of identity `identity` in `directory`, as `ambidex security init` lays them out:
/// ca.cert.pem (identity and permissions CA), governance.p7s, permissions.p7s and
/// identities/IDENTITY.{cert,key}.pem. Does not check that they exist.
SecurityFiles SecurityFilesIn(const std::string& directory, const std::string& identity);

/// The first of `files` that is not a readable regular file, or "" when all are.
std::string FirstMissingFile(const SecurityFiles& files);

}  // namespace ambidex::transport
