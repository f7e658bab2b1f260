#include "cairn/services/dds_security.h"

#include "cairn/perception/bounded_file.h"

#include <algorithm>
#include <cctype>
#include <cstdlib>
#include <openssl/err.h>
#include <openssl/pem.h>
#include <openssl/pkcs7.h>
#include <openssl/x509.h>
#include <openssl/x509_vfy.h>

#include <cstdio>
#include <map>
#include <ctime>
#include <filesystem>
#include <memory>
#include <optional>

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

// The security files are a few kilobytes; each is read once, through the bounded reader (a FIFO,
// a device, a directory or a symlink loop is named as such, never "missing"; a 300 MB
// permissions file is refused before OpenSSL parses it), and parsed from memory.
constexpr size_t kMaxSecurityFileBytes = 1u << 20;
std::map<std::string, std::string>& FileCache() {
  thread_local std::map<std::string, std::string> files;
  return files;
}
BIO* OpenText(const std::string& path) {
  const auto it = FileCache().find(path);
  if (it == FileCache().end()) return nullptr;
  return BIO_new_mem_buf(it->second.data(), static_cast<int>(it->second.size()));
}

// Never prompts: an encrypted key would make OpenSSL ask for a pass phrase on the terminal.
int NoPassphrase(char*, int, int, void*) { return -1; }

Cert ReadCert(const std::string& path, std::string* why) {
  Bio in(OpenText(path));
  Cert c(in ? PEM_read_bio_X509(in.get(), nullptr, nullptr, nullptr) : nullptr);
  if (!c) *why = path + " is not a PEM certificate (" + OpenSslError() + ")";
  return c;
}

Store StoreOf(X509* ca) {
  Store s(X509_STORE_new());
  X509_STORE_add_cert(s.get(), ca);
  return s;
}

// What a memory BIO holds.
std::string MemText(BIO* bio) {
  char* data = nullptr;
  const long n = BIO_get_mem_data(bio, &data);
  return std::string(data ? data : "", n > 0 ? static_cast<size_t>(n) : 0);
}

// S/MIME-signed document (openssl smime -sign -text): signature checked against the CA; the
// signed text in *signed_text.
Status CheckSigned(const std::string& path, X509* ca, const std::string& ca_path, std::string* signed_text = nullptr) {
  Bio in(OpenText(path));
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
  if (signed_text) *signed_text = MemText(out.get());
  return Status();
}

std::string TimeText(const ASN1_TIME* t) {
  Bio out(BIO_new(BIO_s_mem()));
  ASN1_TIME_print(out.get(), t);
  return MemText(out.get());
}

// The text between <tag> and </tag>, or "".
std::string Element(const std::string& xml, const std::string& tag) {
  const auto a = xml.find("<" + tag + ">");
  if (a == std::string::npos) return "";
  const auto from = a + tag.size() + 2;
  const auto b = xml.find("</" + tag + ">", from);
  return b == std::string::npos ? "" : xml.substr(from, b - from);
}

// "2026-12-20T00:33:47" (the OMG permissions schema's dateTime, UTC) as seconds since the epoch.
std::optional<std::time_t> PermissionsTime(const std::string& text) {
  std::tm tm{};
  char tail = 0;
  if (std::sscanf(text.c_str(), "%4d-%2d-%2dT%2d:%2d:%2d%c", &tm.tm_year, &tm.tm_mon, &tm.tm_mday, &tm.tm_hour,
                  &tm.tm_min, &tm.tm_sec, &tail) != 6)
    return std::nullopt;
  tm.tm_year -= 1900;
  tm.tm_mon -= 1;
  return timegm(&tm);
}

// A permissions document outside its <validity> is refused here, before Fast DDS's own check, so
// that the refusal names the document and its dates.
Status CheckPermissionsValidity(const std::string& path, const std::string& xml) {
  const std::string from = Element(xml, "not_before"), to = Element(xml, "not_after");
  const auto t_from = PermissionsTime(from), t_to = PermissionsTime(to);
  if (!t_from || !t_to) return Error{"permissions document " + path + " has no readable <validity> (not_before \"" + from +
                                     "\", not_after \"" + to + "\")"};
  const std::time_t now = std::time(nullptr);
  if (now < *t_from || now > *t_to)
    return Error{"permissions document " + path + " is not valid now: valid from " + from + " to " + to + " (UTC)"};
  return Status();
}

// The domains a governance or permissions document names (<domains> of each rule: <id>N</id>
// and <id_range><min>A</min><max>B</max></id_range>, an open range without <max>), as text
// ("0-230") and whether `domain` is among them. A DDS participant on a domain its documents do not
// name is refused by Fast DDS only as "cannot create DDS readers/writers".
Status CheckDomainNamed(const std::string& path, const std::string& xml, int domain) {
  std::string named;
  for (size_t at = xml.find("<domains>"); at != std::string::npos; at = xml.find("<domains>", at + 1)) {
    const size_t end = xml.find("</domains>", at);
    if (end == std::string::npos) break;
    const std::string block = xml.substr(at, end - at);
    for (size_t i = block.find("<id>"); i != std::string::npos; i = block.find("<id>", i + 1)) {
      const std::string id = Element(block.substr(i), "id");
      named += (named.empty() ? "" : ", ") + id;
      if (id == std::to_string(domain)) return Status();
    }
    for (size_t r = block.find("<id_range>"); r != std::string::npos; r = block.find("<id_range>", r + 1)) {
      const std::string range = Element(block.substr(r), "id_range");
      const std::string lo = Element(range, "min"), hi = Element(range, "max");
      named += (named.empty() ? "" : ", ") + lo + "-" + (hi.empty() ? "" : hi);
      char* lo_end = nullptr;
      char* hi_end = nullptr;
      const long a = std::strtol(lo.c_str(), &lo_end, 10);
      const long b = hi.empty() ? 232 : std::strtol(hi.c_str(), &hi_end, 10);
      if (!lo.empty() && *lo_end == 0 && (hi.empty() || *hi_end == 0) && a <= domain && domain <= b) return Status();
    }
  }
  return Error{"DDS domain " + std::to_string(domain) + " is not among the domains " + path + " names (" +
               (named.empty() ? "none" : named) +
               "; `cairn security init` writes 0-230, the most every DDS vendor's parser accepts): choose a "
               "domain it names, or issue documents for this one"};
}

}  // namespace

bool IsParticipantName(const std::string& name) {
  return !name.empty() && name.size() <= 64 && std::all_of(name.begin(), name.end(), [](char c) {
    return std::isalnum(static_cast<unsigned char>(c)) || c == '_' || c == '-';
  });
}

Result<std::string> CertificateSubject(const std::string& path) {
  auto text = perception::ReadRegularFile(path, kMaxSecurityFileBytes);
  if (!text) return Error{"security file " + text.message()};
  FileCache()[path] = std::move(*text);
  std::string why;
  Cert cert = ReadCert(path, &why);
  FileCache().erase(path);
  if (!cert) return Error{why};
  Bio out(BIO_new(BIO_s_mem()));
  X509_NAME_print_ex(out.get(), X509_get_subject_name(cert.get()), 0, XN_FLAG_RFC2253);
  return MemText(out.get());
}

SecurityFiles SecurityFilesIn(const std::string& dir) {
  const auto p = [&](const char* name) { return (std::filesystem::path(dir) / name).string(); };
  return {p("identity_ca.pem"), p("permissions_ca.pem"), p("governance.p7s"),
          p("cert.pem"),        p("key.pem"),            p("permissions.p7s")};
}

Status CheckSecurityFiles(const SecurityFiles& f, std::optional<int> domain) {
  FileCache().clear();
  struct Clear {
    ~Clear() { FileCache().clear(); }
  } clear_after;
  for (const std::string* path : {&f.identity_ca, &f.permissions_ca, &f.governance, &f.certificate, &f.private_key,
                                  &f.permissions}) {
    std::error_code ec;
    if (!std::filesystem::exists(std::filesystem::symlink_status(*path, ec)))
      return Error{"security file " + *path + " is missing"};
    auto text = perception::ReadRegularFile(*path, kMaxSecurityFileBytes);
    if (!text) return Error{"security file " + text.message()};
    FileCache()[*path] = std::move(*text);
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
  if (X509_verify_cert(ctx.get()) != 1) {
    const int e = X509_STORE_CTX_get_error(ctx.get());
    std::string reason = X509_verify_cert_error_string(e);
    if (e == X509_V_ERR_CERT_HAS_EXPIRED || e == X509_V_ERR_CERT_NOT_YET_VALID)
      reason += " (valid from " + TimeText(X509_get0_notBefore(cert.get())) + " to " +
                TimeText(X509_get0_notAfter(cert.get())) + ")";
    return Error{"certificate " + f.certificate + " is refused by the identity CA " + f.identity_ca + ": " + reason};
  }
  if (FileCache()[f.private_key].find("ENCRYPTED") != std::string::npos)
    return Error{"private key " + f.private_key +
                 " is encrypted: a participant's key must be readable without a pass phrase (Fast DDS asks for "
                 "none); decrypt it (openssl pkey -in KEY -out KEY) or issue a new one (cairn security add --replace)"};
  Bio key_in(OpenText(f.private_key));
  Key key(key_in ? PEM_read_bio_PrivateKey(key_in.get(), nullptr, NoPassphrase, nullptr) : nullptr);
  if (!key) return Error{f.private_key + " is not a PEM private key (" + OpenSslError() + ")"};
  if (X509_check_private_key(cert.get(), key.get()) != 1)
    return Error{"private key " + f.private_key + " does not belong to " + f.certificate};
  std::string governance, permissions;
  CAIRN_RETURN_IF_ERROR(CheckSigned(f.governance, permissions_ca.get(), f.permissions_ca, &governance));
  CAIRN_RETURN_IF_ERROR(CheckSigned(f.permissions, permissions_ca.get(), f.permissions_ca, &permissions));
  CAIRN_RETURN_IF_ERROR(CheckPermissionsValidity(f.permissions, permissions));
  if (domain) {
    CAIRN_RETURN_IF_ERROR(CheckDomainNamed(f.governance, governance, *domain));
    CAIRN_RETURN_IF_ERROR(CheckDomainNamed(f.permissions, permissions, *domain));
  }
  return Status();
}

}  // namespace cairn::services
