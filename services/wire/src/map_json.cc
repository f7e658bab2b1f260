// JSON forms of the map queries that are not their fields alone: bytes as base64 (docs/queries.md).
#include <openssl/evp.h>

#include <nlohmann/json.hpp>

#include "detail/json_custom.h"

namespace cairn::services {

void detail::JsonCustom<ByteString>::Read(const nlohmann::json& j, ByteString& v, const std::string& what) {
  if (!j.is_string()) throw JsonError{what + " must be a base64 string, got " + Shown(j)};
  const std::string& text = j.get_ref<const std::string&>();
  // OpenSSL's block decoder takes whole quads and counts padding as data: check the shape here,
  // so that its -1 means a character outside the alphabet.
  if (text.size() % 4 != 0) throw JsonError{what + " is not base64: its length " + std::to_string(text.size()) +
                                            " is not a multiple of 4"};
  size_t pad = 0;
  while (pad < 2 && pad < text.size() && text[text.size() - 1 - pad] == '=') ++pad;
  std::string out(text.size() / 4 * 3, '\0');
  const int n = EVP_DecodeBlock(reinterpret_cast<unsigned char*>(out.data()),
                                reinterpret_cast<const unsigned char*>(text.data()), static_cast<int>(text.size()));
  if (n < 0 || text.find('=') < text.size() - pad)
    throw JsonError{what + " is not base64: a character outside A-Z, a-z, 0-9, '+', '/' (or '=' before the end)"};
  out.resize(static_cast<size_t>(n) - pad);
  v.bytes = std::move(out);
}

nlohmann::json detail::JsonCustom<ByteString>::Write(const ByteString& v) {
  std::string out((v.bytes.size() + 2) / 3 * 4 + 1, '\0');  // EVP_EncodeBlock ends it with a NUL
  const int n = EVP_EncodeBlock(reinterpret_cast<unsigned char*>(out.data()),
                                reinterpret_cast<const unsigned char*>(v.bytes.data()), static_cast<int>(v.bytes.size()));
  out.resize(static_cast<size_t>(n));
  return out;
}

}  // namespace cairn::services
