#include "cairn/services/dds_security.h"

#include <openssl/err.h>
#include <openssl/pem.h>
#include <openssl/pkcs7.h>
#include <openssl/x509.h>
#include <openssl/x509_vfy.h>

#include <filesystem>
#include <memory>

namespace cairn::services {
namespace {

template <typename T, void (*Free)(T*)>
struct Deleter {
  void operator()(T* p) const { Free(p); }
};
using Bio = std::unique_ptr<BIO, Deleter<BIO, BIO_free_all>>;
using Cert = std::unique_ptr<X509, Deleter<X509, X509_free>>;
using Key = std::unique_ptr<EVP_PKEY, Deleter<EVP_PKEY, EVP_PKEY_free>>;
using Store = std::unique_ptr<X509_STORE, Deleter<X509_STORE, X509_STORE_free>>;
using StoreCtx = std::unique_ptr<X509_STORE_CTX, Deleter<X509_STORE_CTX, X509_STORE_CTX_free>>;
using Pkcs7 = std::unique_ptr<PKCS7, Deleter<PKCS7, PKCS7_free>>;

std::string OpenSslError() {
  const unsigned long e = ERR_get_error();
  ERR_clear_error();
  if (e == 0) return "no further detail";
  char buf[256];
  ERR_error_string_n(e, buf, sizeof buf);
  return buf;
}

Cert ReadCert(const std::string& path, std::string* why) {
  Bio in(BIO_new_file(path.c_str(), "r"));
  Cert c(in ? PEM_read_bio_X509(in.get(), nullptr, nullptr, nullptr) : nullptr);
  if (!c) *why = path + " is not a PEM certificate (" + OpenSslError() + ")";
  return c;
}

Store StoreOf(X509* ca) {
  Store s(X509_STORE_new());
  X509_STORE_add_cert(s.get(), ca);
  return s;
}

// S/MIME-signed document (openssl smime -sign -text): signature checked against the CA.
Status CheckSigned(const std::string& path, X509* ca, const std::string& ca_path) {
  Bio in(BIO_new_file(path.c_str(), "r"));
  if (!in) return Error{"cannot read " + path};
  BIO* content = nullptr;
  Pkcs7 p7(SMIME_read_PKCS7(in.get(), &content));
  Bio content_owner(content);
  if (!p7) return Error{path + " is not an S/MIME signed document (" + OpenSslError() + ")"};
  Store store = StoreOf(ca);
  Bio out(BIO_new(BIO_s_mem()));
  if (PKCS7_verify(p7.get(), nullptr, store.get(), content, out.get(), PKCS7_TEXT) != 1)
    return Error{"the signature of " + path + " does not verify against the permissions CA " + ca_path + " (" +
           OpenSslError() + ")"};
  return Status();
}

}  // namespace

SecurityFiles SecurityFilesIn(const std::string& dir) {
  const auto p = [&](const char* name) { return (std::filesystem::path(dir) / name).string(); };
  return {p("identity_ca.pem"), p("permissions_ca.pem"), p("governance.p7s"),
          p("cert.pem"),        p("key.pem"),            p("permissions.p7s")};
}

Status CheckSecurityFiles(const SecurityFiles& f) {
  for (const std::string* path : {&f.identity_ca, &f.permissions_ca, &f.governance, &f.certificate, &f.private_key,
                                  &f.permissions}) {
    std::error_code ec;
    if (!std::filesystem::is_regular_file(*path, ec)) return Error{"security file " + *path + " is missing"};
  }
  std::string why;
  Cert identity_ca = ReadCert(f.identity_ca, &why);
  if (!identity_ca) return Error{why};
  Cert permissions_ca = ReadCert(f.permissions_ca, &why);
  if (!permissions_ca) return Error{why};
  Cert cert = ReadCert(f.certificate, &why);
  if (!cert) return Error{why};
  // The chain and the validity period, as PKI-DH will check them.
  Store store = StoreOf(identity_ca.get());
  StoreCtx ctx(X509_STORE_CTX_new());
  X509_STORE_CTX_init(ctx.get(), store.get(), cert.get(), nullptr);
  if (X509_verify_cert(ctx.get()) != 1)
    return Error{"certificate " + f.certificate + " is refused by the identity CA " + f.identity_ca + ": " +
           X509_verify_cert_error_string(X509_STORE_CTX_get_error(ctx.get()))};
  Bio key_in(BIO_new_file(f.private_key.c_str(), "r"));
  Key key(key_in ? PEM_read_bio_PrivateKey(key_in.get(), nullptr, nullptr, nullptr) : nullptr);
  if (!key) return Error{f.private_key + " is not a PEM private key (" + OpenSslError() + ")"};
  if (X509_check_private_key(cert.get(), key.get()) != 1)
    return Error{"private key " + f.private_key + " does not belong to " + f.certificate};
  CAIRN_RETURN_IF_ERROR(CheckSigned(f.governance, permissions_ca.get(), f.permissions_ca));
  CAIRN_RETURN_IF_ERROR(CheckSigned(f.permissions, permissions_ca.get(), f.permissions_ca));
  return Status();
}

}  // namespace cairn::services
