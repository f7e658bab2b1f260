#include "cairn/services/dds_config.h"

#include <cctype>
#include <cstdio>
#include <filesystem>

#include <nlohmann/json.hpp>

#include "cairn/services/json_codec.h"

namespace cairn::services {

std::optional<TransportProfile> ParseProfile(const std::string& name) {
  if (name == "loopback") return TransportProfile::kLoopback;
  if (name == "deployment") return TransportProfile::kDeployment;
  return std::nullopt;
}

Status CheckDiscoveryServer(const std::string& address) {
  const auto at = address.find('@');
  if (at != std::string::npos && !ParseGuidPrefix(address.substr(0, at)))
    return Error{"discovery server \"" + address +
                 "\": the part before @ is not a GUID prefix of 12 hex bytes (e.g. 44.53.00.5f.45.50.52.4f.53.49.4d.41)"};
  const std::string endpoint = at == std::string::npos ? address : address.substr(at + 1);
  const auto colon = endpoint.find(':');
  unsigned port = 0;
  char tail;
  if (colon == std::string::npos || !CheckIpv4(endpoint.substr(0, colon), "").ok() ||
      std::sscanf(endpoint.c_str() + colon, ":%u%c", &port, &tail) != 1 || port < 1 || port > 65535)
    return Error{"discovery server \"" + address + "\" is not [GUIDPREFIX@]IPv4:PORT (e.g. 10.0.0.5:11811)"};
  return Status();
}

Status CheckIpv4(const std::string& address, const std::string& what) {
  unsigned a, b, c, d;
  char tail;
  if (std::sscanf(address.c_str(), "%u.%u.%u.%u%c", &a, &b, &c, &d, &tail) != 4 || a > 255 || b > 255 || c > 255 ||
      d > 255)
    return Error{what + " \"" + address + "\" is not an IPv4 address (e.g. 10.0.0.5)"};
  return Status();
}

std::optional<std::array<uint8_t, 12>> ParseGuidPrefix(const std::string& text) {
  std::array<uint8_t, 12> prefix{};
  size_t pos = 0;
  for (size_t i = 0; i < prefix.size(); ++i) {
    if (i > 0) {
      if (pos >= text.size() || text[pos] != '.') return std::nullopt;
      ++pos;
    }
    int value = 0;
    for (int k = 0; k < 2; ++k, ++pos) {
      if (pos >= text.size() || !std::isxdigit(static_cast<unsigned char>(text[pos]))) return std::nullopt;
      value = value * 16 + (std::isdigit(static_cast<unsigned char>(text[pos])) ? text[pos] - '0' : std::tolower(text[pos]) - 'a' + 10);
    }
    prefix[i] = static_cast<uint8_t>(value);
  }
  if (pos != text.size()) return std::nullopt;
  return prefix;
}

Result<DdsConfig> LoadDdsConfig(const std::string& path) {
  auto text = ReadFile(path);
  if (!text) return text.error();
  DdsConfig config;
  try {
    const auto j = nlohmann::json::parse(*text);
    if (j.contains("domain_id")) config.domain_id = j["domain_id"].get<int>();
    if (j.contains("profile")) {
      auto profile = ParseProfile(j["profile"].get<std::string>());
      if (!profile) return Error{path + ": profile must be \"loopback\" or \"deployment\""};
      config.profile = *profile;
    }
    if (j.contains("initial_peers"))
      config.initial_peers = j["initial_peers"].get<std::vector<std::string>>();
    if (j.contains("max_initial_peers_range"))
      config.max_initial_peers_range = j["max_initial_peers_range"].get<int>();
    if (j.contains("discovery_servers"))
      config.discovery_servers = j["discovery_servers"].get<std::vector<std::string>>();
    if (j.contains("interfaces")) config.interfaces = j["interfaces"].get<std::vector<std::string>>();
    if (j.contains("shared_memory")) config.shared_memory = j["shared_memory"].get<bool>();
    if (j.contains("private_reply_topics")) config.private_reply_topics = j["private_reply_topics"].get<bool>();
    if (j.contains("udp_max_message_size")) config.udp_max_message_size = j["udp_max_message_size"].get<int>();
    if (j.contains("partitions")) config.partitions = j["partitions"].get<std::vector<std::string>>();
    if (j.contains("security")) {
      const std::filesystem::path dir = j["security"].get<std::string>();
      config.security = (dir.is_absolute() ? dir : std::filesystem::path(path).parent_path() / dir).string();
    }
  } catch (const nlohmann::json::exception& e) {
    return Error{path + ": " + e.what()};
  }
  if (config.domain_id < 0 || config.domain_id > 232) return Error{path + ": domain_id must be in [0, 232]"};
  for (const auto& server : config.discovery_servers)
    if (Status e = CheckDiscoveryServer(server); !e.ok()) return Error{path + ": " + e.message()};
  for (const auto& peer : config.initial_peers)
    if (Status e = CheckIpv4(peer, "initial peer"); !e.ok()) return Error{path + ": " + e.message()};
  return config;
}

}  // namespace cairn::services
