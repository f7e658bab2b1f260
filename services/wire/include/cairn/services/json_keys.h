#pragma once
// Strict JSON documents: a key that is not one of the document's own is an error naming the
// nearest known key, never ignored. Queries (detail/json_request.h) and every document a command
// or cairnd reads (DDS configs, region tables, tiles indexes, bench specs) share this, so a
// misspelt `"domain"` for `"domain_id"` says so instead of running on the default domain.
#include <algorithm>
#include <initializer_list>
#include <nlohmann/json.hpp>
#include <string>
#include <string_view>
#include <vector>

#include "cairn/common/result.h"

namespace cairn::services {

/// Edit distance between two field names (for "did you mean").
inline size_t EditDistance(std::string_view a, std::string_view b) {
  std::vector<size_t> row(b.size() + 1);
  for (size_t k = 0; k <= b.size(); ++k) row[k] = k;
  for (size_t i = 1; i <= a.size(); ++i) {
    size_t diagonal = row[0];
    row[0] = i;
    for (size_t k = 1; k <= b.size(); ++k) {
      const size_t above = row[k];
      row[k] = std::min({row[k] + 1, row[k - 1] + 1, diagonal + (a[i - 1] == b[k - 1] ? 0 : 1)});
      diagonal = above;
    }
  }
  return row[b.size()];
}

/// "" when every key of object `j` is in `known`; else "unknown field WHERE.KEY; did you mean
/// NEAREST?" (or the list of known fields when none is near). Not an object: "".
template <typename Keys>
std::string UnknownKeyMessage(const nlohmann::json& j, const Keys& known, const std::string& where = "") {
  if (!j.is_object()) return "";
  for (auto it = j.begin(); it != j.end(); ++it) {
    const std::string& key = it.key();
    bool found = false;
    std::string_view nearest;
    double best = 1e300;
    for (std::string_view k : known) {
      if (k == key) {
        found = true;
        break;
      }
      // A key that is the start of a known one ("domain" for "domain_id") is nearly as near as
      // a one-letter typo ("tile" is nearer "tiles" than "tile_depth").
      const bool prefix = !key.empty() && (k.rfind(key, 0) == 0 || std::string_view(key).rfind(k, 0) == 0);
      const double edits = static_cast<double>(EditDistance(key, k));
      const double d = prefix ? std::min(edits, 1.5) : edits;
      if (d < best) best = d, nearest = k;
    }
    if (found) continue;
    std::string message = "unknown field " + (where.empty() ? "" : where + ".") + key;
    if (!nearest.empty() && best <= static_cast<double>(std::max<size_t>(2, key.size() / 3))) {
      message += "; did you mean " + std::string(nearest) + "?";
    } else {
      message += "; known fields:";
      for (std::string_view k : known) message += " " + std::string(k);
    }
    return message;
  }
  return "";
}

/// The integer at `j[key]` (absent: `fallback`) within [lo, hi]; a float, a string, or a number
/// out of range is an error naming `key`. nlohmann's get<int> casts a float such as 5.5e106
/// to int (undefined behaviour: the documents fuzzer's regression-dds-config-huge-domain).
inline Result<long long> JsonInteger(const nlohmann::json& j, const char* key, long long fallback, long long lo,
                                     long long hi) {
  if (!j.is_object() || !j.contains(key)) return fallback;
  const auto& v = j.at(key);
  long long out = 0;
  if (v.is_number_unsigned()) {
    const auto u = v.get<unsigned long long>();
    if (u > static_cast<unsigned long long>(hi)) return Error{std::string(key) + " must be an integer in [" + std::to_string(lo) + ", " + std::to_string(hi) + "]"};
    out = static_cast<long long>(u);
  } else if (v.is_number_integer()) {
    out = v.get<long long>();
  } else {
    return Error{std::string(key) + " must be an integer in [" + std::to_string(lo) + ", " + std::to_string(hi) + "], got " +
                 v.dump().substr(0, 40)};
  }
  if (out < lo || out > hi)
    return Error{std::string(key) + " must be an integer in [" + std::to_string(lo) + ", " + std::to_string(hi) + "], got " +
                 std::to_string(out)};
  return out;
}

/// UnknownKeyMessage as a Status.
inline Status CheckJsonKeys(const nlohmann::json& j, std::initializer_list<std::string_view> known,
                            const std::string& where = "") {
  std::string message = UnknownKeyMessage(j, known, where);
  if (message.empty()) return Status();
  return Error{std::move(message)};
}

}  // namespace cairn::services
