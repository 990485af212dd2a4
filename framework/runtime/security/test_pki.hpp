#pragma once
/// @file
/// A small certificate authority for DDS Security, made with OpenSSL's libcrypto: a self-signed
/// CA, identities it signs, and S/MIME signatures of the governance and permissions documents, in
/// the formats Cyclone's builtin plugins verify. It is a test CA (the role of the scripts that
/// ROS 2's sros2 runs): keys are unencrypted ECDSA P-256, and a real deployment brings its own CA.
#include <string>

namespace ambidex::security {

/// A PEM private key and its PEM certificate.
struct KeyAndCertificate {
  std::string key_pem;
  std::string certificate_pem;
};

/// Subjects are "CN=<common_name>,O=Ambidex" (RFC 2253 order), the form permissions grants name.
std::string SubjectName(const std::string& common_name);

/// A self-signed CA certificate (basicConstraints CA:TRUE; keyCertSign, and digitalSignature
/// because it also signs the documents), valid from an hour ago for `days` days.
/// @throws Error when OpenSSL fails.
KeyAndCertificate MakeCertificateAuthority(const std::string& common_name, int days);

/// An identity certificate for `common_name`, signed by `ca`, valid from an hour ago for `days`
/// days (CA:FALSE, digitalSignature).
/// @throws Error when OpenSSL fails or `ca` does not parse.
KeyAndCertificate MakeIdentity(const KeyAndCertificate& ca, const std::string& common_name,
                               int days);

/// `document` signed by `signer` as a detached S/MIME text message (what `openssl smime -sign
/// -text` writes), the form of governance.p7s and permissions.p7s.
/// @throws Error when OpenSSL fails or `signer` does not parse.
std::string SignSmime(const KeyAndCertificate& signer, const std::string& document);

/// The text of a signed S/MIME message when its signature verifies against `ca_certificate_pem`,
/// the signer's certificate chain and S/MIME signing purpose included; throws Error otherwise
/// (the checks Cyclone's access control makes). S/MIME signs text with CRLF line ends; the text is
/// returned with LF ones.
std::string VerifySmime(const std::string& signed_document, const std::string& ca_certificate_pem);

/// Whether `certificate_pem` is signed by `ca_certificate_pem` and valid now.
bool CertificateVerifies(const std::string& certificate_pem, const std::string& ca_certificate_pem);

}  // namespace ambidex::security
