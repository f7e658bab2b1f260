#pragma once
// Seeded hostile variants of a documented JSON request (issue "Hostile input"): the kinds of input
// that used to crash, wedge or exhaust Cairn. Shared by tools/hostile_run (the embedded run over
// `cairn query`, thousands of processes) and the service-level hostile integration test.
#include <fstream>
#include <nlohmann/json.hpp>
#include <random>
#include <string>
#include <vector>

namespace cairn::tools {

enum class HostileMix {
  kValues,  // parseable requests: an extreme number, or an array grown (what reaches cairnd over DDS)
  kAll,     // also text-level damage: 1e999, 80-digit integers, deep nesting, invalid UTF-8,
            // truncation, flipped bytes, wrong types, missing and duplicated fields, long strings
};

namespace detail {

inline void NumberLeaves(const nlohmann::json& j, const nlohmann::json::json_pointer& at,
                         std::vector<nlohmann::json::json_pointer>* out) {
  if (j.is_number()) out->push_back(at);
  if (j.is_array())
    for (size_t i = 0; i < j.size(); ++i) NumberLeaves(j[i], at / i, out);
  if (j.is_object())
    for (auto it = j.begin(); it != j.end(); ++it) NumberLeaves(it.value(), at / it.key(), out);
}

// Every non-empty array (to grow) and, separately, every value below the root (to retype).
inline void Nodes(const nlohmann::json& j, const nlohmann::json::json_pointer& at,
                  std::vector<nlohmann::json::json_pointer>* arrays, std::vector<nlohmann::json::json_pointer>* all) {
  if (!at.empty()) all->push_back(at);
  if (j.is_array() && !j.empty()) arrays->push_back(at);
  if (j.is_array())
    for (size_t i = 0; i < j.size(); ++i) Nodes(j[i], at / i, arrays, all);
  if (j.is_object())
    for (auto it = j.begin(); it != j.end(); ++it) Nodes(it.value(), at / it.key(), arrays, all);
}

// Byte offsets of number tokens and of string contents in a dumped document.
inline void Tokens(const std::string& text, std::vector<std::pair<size_t, size_t>>* numbers,
                   std::vector<std::pair<size_t, size_t>>* strings) {
  for (size_t i = 0; i < text.size();) {
    const char c = text[i];
    if (c == '"') {
      size_t j = i + 1;
      while (j < text.size() && text[j] != '"') j += text[j] == '\\' ? 2 : 1;
      strings->emplace_back(i + 1, j - i - 1);
      i = j + 1;
    } else if (c == '-' || (c >= '0' && c <= '9')) {
      size_t j = i;
      while (j < text.size() && std::string("+-.eE0123456789").find(text[j]) != std::string::npos) ++j;
      numbers->emplace_back(i, j - i);
      i = j;
    } else {
      ++i;
    }
  }
}

}  // namespace detail

/// `count` variants of `text` (a JSON request), the same for the same generator state.
inline std::vector<std::string> HostileVariants(const std::string& text, std::mt19937& rng, int count,
                                                HostileMix mix = HostileMix::kValues) {
  using nlohmann::json;
  const json doc = json::parse(text);
  std::vector<json::json_pointer> leaves, arrays, all;
  detail::NumberLeaves(doc, json::json_pointer(), &leaves);
  {
    std::vector<json::json_pointer> unused;
    detail::Nodes(doc, json::json_pointer(), &arrays, &unused);
    detail::Nodes(doc, json::json_pointer(), &unused, &all);
  }
  const std::vector<json> extremes = {0, -1, 1e300, -1e300, 1e-300, 1e6, 2147483647, -2147483647, 0.5, 64, "NaN", "Infinity"};
  std::vector<std::string> out;
  for (int k = 0; k < count; ++k) {
    const int kind = mix == HostileMix::kValues ? -1 : static_cast<int>(rng() % 10);
    if (kind < 3) {
      json v = doc;
      if (!arrays.empty() && (leaves.empty() || rng() % 4 == 0)) {
        const auto& at = arrays[rng() % arrays.size()];
        const json item = v[at][0];
        const size_t grow = std::vector<size_t>{10, 100, 2000}[rng() % 3];
        for (size_t i = 0; i < grow; ++i) v[at].push_back(item);
      } else if (!leaves.empty()) {
        v[leaves[rng() % leaves.size()]] = extremes[rng() % extremes.size()];
      }
      out.push_back(v.dump());
      continue;
    }
    if (kind == 3 && !all.empty()) {  // a value of the wrong type, or a field missing
      json v = doc;
      const auto at = all[rng() % all.size()];
      const std::vector<json> wrong = {nullptr, "x", json::object(), json::array(), true, -7, json::array({json::array({1})})};
      if (rng() % 3 == 0 && v[at.parent_pointer()].is_object()) {
        v[at.parent_pointer()].erase(at.back());
      } else {
        v[at] = wrong[rng() % wrong.size()];
      }
      out.push_back(v.dump());
      continue;
    }
    std::string t = doc.dump();
    std::vector<std::pair<size_t, size_t>> numbers, strings;
    detail::Tokens(t, &numbers, &strings);
    switch (kind) {
      case 4:  // out of double range, or more digits than any integer type holds
        if (!numbers.empty()) {
          const auto [at, n] = numbers[rng() % numbers.size()];
          const std::vector<std::string> big = {"1e999", "-1e999", "1e-999", std::string(80, '9'), "-" + std::string(80, '9')};
          t.replace(at, n, big[rng() % big.size()]);
        }
        break;
      case 5:  // nesting depth 10^2 .. 10^6 where a number was
        if (!numbers.empty()) {
          const auto [at, n] = numbers[rng() % numbers.size()];
          const size_t depth = std::vector<size_t>{100, 10000, 1000000}[rng() % 3];
          t.replace(at, n, std::string(depth, '[') + "1" + std::string(depth, ']'));
        }
        break;
      case 6:  // invalid UTF-8, NUL, or a megabyte in a string
        if (!strings.empty()) {
          const auto [at, n] = strings[rng() % strings.size()];
          const std::vector<std::string> bad = {"\xff", "\xc3", "a\xed\xa0\x80z", "\\u0000", "\\ud800", std::string(1 << 20, 'x')};
          t.replace(at, n, bad[rng() % bad.size()]);
        }
        break;
      case 7:  // cut anywhere
        t.resize(rng() % (t.size() + 1));
        break;
      case 8:  // three bytes changed
        for (int i = 0; i < 3 && !t.empty(); ++i) t[rng() % t.size()] = static_cast<char>(rng() % 256);
        break;
      default:  // a field given twice, the second time as garbage
        if (!t.empty() && t.back() == '}') t.insert(t.size() - 1, R"(,"id":[1,{"x":null}],"type":"path")");
        break;
    }
    out.push_back(t);
  }
  return out;
}

/// Resident memory of process `pid` [KiB] (VmRSS in /proc/PID/status), or -1 when it is gone:
/// what the hostile runs watch for bloat.
inline long RssKiB(int pid) {
  std::ifstream in("/proc/" + std::to_string(pid) + "/status");
  std::string line;
  while (std::getline(in, line))
    if (line.rfind("VmRSS:", 0) == 0) return std::stol(line.substr(6));
  return -1;
}

}  // namespace cairn::tools
