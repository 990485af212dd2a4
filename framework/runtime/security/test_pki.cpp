#include "framework/runtime/security/test_pki.hpp"

#include <openssl/bio.h>
#include <openssl/bn.h>
#include <openssl/err.h>
#include <openssl/evp.h>
#include <openssl/pem.h>
#include <openssl/pkcs7.h>
#include <openssl/x509.h>
#include <openssl/x509v3.h>

#include <memory>

#include <fmt/format.h>

#include "framework/common/error.hpp"

namespace ambidex::security {
namespace {

template <class T, void (*Free)(T*)>
struct Deleter {
  void operator()(T* p) const { Free(p); }
};
template <class T, void (*Free)(T*)>
using Owned = std::unique_ptr<T, Deleter<T, Free>>;

void FreeBio(BIO* b) {
  BIO_free_all(b);
}
void FreeStore(X509_STORE* s) {
  X509_STORE_free(s);
}
void FreeStoreCtx(X509_STORE_CTX* c) {
  X509_STORE_CTX_free(c);
}
void FreeCerts(STACK_OF(X509) * s) {
  sk_X509_free(s);
}

using Bio = Owned<BIO, FreeBio>;
using Key = Owned<EVP_PKEY, EVP_PKEY_free>;
using Cert = Owned<X509, X509_free>;
using Pkcs7 = Owned<PKCS7, PKCS7_free>;

[[noreturn]] void Fail(const std::string& what) {
  char text[256] = "no OpenSSL error";
  if (const unsigned long e = ERR_get_error(); e != 0) ERR_error_string_n(e, text, sizeof text);
  ERR_clear_error();
  throw Error(fmt::format("{}: {}", what, text));
}

template <class T>
T* Check(T* p, const char* what) {
  if (p == nullptr) Fail(what);
  return p;
}
void Check(int ok, const char* what) {
  if (ok <= 0) Fail(what);
}

Bio MemoryBio(const std::string& text) {
  return Bio(Check(BIO_new_mem_buf(text.data(), static_cast<int>(text.size())), "BIO_new_mem_buf"));
}

std::string Drain(BIO* bio) {
  char* data = nullptr;
  const long n = BIO_get_mem_data(bio, &data);
  return std::string(data, static_cast<std::size_t>(n));
}

Key ReadKey(const std::string& pem) {
  Bio in = MemoryBio(pem);
  return Key(Check(PEM_read_bio_PrivateKey(in.get(), nullptr, nullptr, nullptr), "a PEM key"));
}
Cert ReadCertificate(const std::string& pem) {
  Bio in = MemoryBio(pem);
  return Cert(Check(PEM_read_bio_X509(in.get(), nullptr, nullptr, nullptr), "a PEM certificate"));
}

KeyAndCertificate ToPem(EVP_PKEY* key, X509* cert) {
  Bio key_out(Check(BIO_new(BIO_s_mem()), "BIO_new"));
  Check(PEM_write_bio_PrivateKey(key_out.get(), key, nullptr, nullptr, 0, nullptr, nullptr),
        "writing a PEM key");
  Bio cert_out(Check(BIO_new(BIO_s_mem()), "BIO_new"));
  Check(PEM_write_bio_X509(cert_out.get(), cert), "writing a PEM certificate");
  return {Drain(key_out.get()), Drain(cert_out.get())};
}

void AddExtension(X509* cert, X509* issuer, int nid, const char* value) {
  X509V3_CTX ctx;
  X509V3_set_ctx(&ctx, issuer, cert, nullptr, nullptr, 0);
  X509_EXTENSION* ext = Check(X509V3_EXT_conf_nid(nullptr, &ctx, nid, value), "an extension");
  const int ok = X509_add_ext(cert, ext, -1);
  X509_EXTENSION_free(ext);
  Check(ok, "X509_add_ext");
}

// A v3 certificate for a fresh P-256 key with subject `common_name`, not yet signed; `issuer`
// null makes it self-issued.
Cert NewCertificate(EVP_PKEY* key, const std::string& common_name, X509* issuer, int days) {
  Cert cert(Check(X509_new(), "X509_new"));
  Check(X509_set_version(cert.get(), 2), "X509_set_version");
  Owned<BIGNUM, BN_free> serial(Check(BN_new(), "BN_new"));
  Check(BN_rand(serial.get(), 64, BN_RAND_TOP_ANY, BN_RAND_BOTTOM_ANY), "BN_rand");
  Check(BN_to_ASN1_INTEGER(serial.get(), X509_get_serialNumber(cert.get())), "the serial number");
  Check(X509_gmtime_adj(X509_getm_notBefore(cert.get()), -3600), "notBefore");
  Check(X509_gmtime_adj(X509_getm_notAfter(cert.get()), static_cast<long>(days) * 86400),
        "notAfter");
  Check(X509_set_pubkey(cert.get(), key), "X509_set_pubkey");
  X509_NAME* name = X509_get_subject_name(cert.get());
  const auto add = [&](const char* field, const std::string& value) {
    Check(X509_NAME_add_entry_by_txt(name, field, MBSTRING_UTF8,
                                     reinterpret_cast<const unsigned char*>(value.c_str()), -1, -1,
                                     0),
          "a subject field");
  };
  add("O", "Ambidex");
  add("CN", common_name);
  Check(X509_set_issuer_name(cert.get(), issuer != nullptr ? X509_get_subject_name(issuer) : name),
        "X509_set_issuer_name");
  return cert;
}

}  // namespace

std::string SubjectName(const std::string& common_name) {
  return fmt::format("CN={},O=Ambidex", common_name);
}

KeyAndCertificate MakeCertificateAuthority(const std::string& common_name, int days) {
  Key key(Check(EVP_EC_gen("P-256"), "generating a P-256 key"));
  Cert cert = NewCertificate(key.get(), common_name, nullptr, days);
  AddExtension(cert.get(), cert.get(), NID_basic_constraints, "critical,CA:TRUE");
  AddExtension(cert.get(), cert.get(), NID_key_usage,
               "critical,digitalSignature,keyCertSign,cRLSign");
  AddExtension(cert.get(), cert.get(), NID_subject_key_identifier, "hash");
  Check(X509_sign(cert.get(), key.get(), EVP_sha256()), "signing the CA certificate");
  return ToPem(key.get(), cert.get());
}

KeyAndCertificate MakeIdentity(const KeyAndCertificate& ca, const std::string& common_name,
                               int days) {
  const Key ca_key = ReadKey(ca.key_pem);
  const Cert ca_cert = ReadCertificate(ca.certificate_pem);
  Key key(Check(EVP_EC_gen("P-256"), "generating a P-256 key"));
  Cert cert = NewCertificate(key.get(), common_name, ca_cert.get(), days);
  AddExtension(cert.get(), ca_cert.get(), NID_basic_constraints, "critical,CA:FALSE");
  AddExtension(cert.get(), ca_cert.get(), NID_key_usage, "critical,digitalSignature");
  Check(X509_sign(cert.get(), ca_key.get(), EVP_sha256()), "signing an identity certificate");
  return ToPem(key.get(), cert.get());
}

std::string SignSmime(const KeyAndCertificate& signer, const std::string& document) {
  const Key key = ReadKey(signer.key_pem);
  const Cert cert = ReadCertificate(signer.certificate_pem);
  const int flags = PKCS7_DETACHED | PKCS7_TEXT | PKCS7_STREAM;
  Bio in = MemoryBio(document);
  Pkcs7 p7(Check(PKCS7_sign(cert.get(), key.get(), nullptr, in.get(), flags), "PKCS7_sign"));
  Bio out(Check(BIO_new(BIO_s_mem()), "BIO_new"));
  Check(SMIME_write_PKCS7(out.get(), p7.get(), in.get(), flags), "SMIME_write_PKCS7");
  return Drain(out.get());
}

std::string VerifySmime(const std::string& signed_document, const std::string& ca_certificate_pem) {
  const Cert ca = ReadCertificate(ca_certificate_pem);
  Bio in = MemoryBio(signed_document);
  BIO* content = nullptr;
  Pkcs7 p7(Check(SMIME_read_PKCS7(in.get(), &content), "reading an S/MIME document"));
  Bio content_owner(content);
  Owned<STACK_OF(X509), FreeCerts> certs(Check(sk_X509_new_null(), "sk_X509_new_null"));
  sk_X509_push(certs.get(), ca.get());
  Owned<X509_STORE, FreeStore> store(Check(X509_STORE_new(), "X509_STORE_new"));
  Check(X509_STORE_add_cert(store.get(), ca.get()), "X509_STORE_add_cert");
  Bio out(Check(BIO_new(BIO_s_mem()), "BIO_new"));
  // The signer's chain and its S/MIME signing purpose are verified too, as older Cyclone
  // releases (Debian 12's 0.10) do.
  Check(PKCS7_verify(p7.get(), certs.get(), store.get(), content, out.get(),
                     PKCS7_TEXT | PKCS7_NOINTERN),
        "the S/MIME signature does not verify");
  std::string text = Drain(out.get());  // S/MIME text is signed with CRLF line ends
  std::string lf;
  lf.reserve(text.size());
  for (std::size_t i = 0; i < text.size(); ++i)
    if (!(text[i] == '\r' && i + 1 < text.size() && text[i + 1] == '\n')) lf += text[i];
  return lf;
}

bool CertificateVerifies(const std::string& certificate_pem,
                         const std::string& ca_certificate_pem) {
  const Cert ca = ReadCertificate(ca_certificate_pem);
  const Cert cert = ReadCertificate(certificate_pem);
  Owned<X509_STORE, FreeStore> store(Check(X509_STORE_new(), "X509_STORE_new"));
  Check(X509_STORE_add_cert(store.get(), ca.get()), "X509_STORE_add_cert");
  Owned<X509_STORE_CTX, FreeStoreCtx> ctx(Check(X509_STORE_CTX_new(), "X509_STORE_CTX_new"));
  Check(X509_STORE_CTX_init(ctx.get(), store.get(), cert.get(), nullptr), "X509_STORE_CTX_init");
  const bool ok = X509_verify_cert(ctx.get()) == 1;
  ERR_clear_error();
  return ok;
}

}  // namespace ambidex::security
