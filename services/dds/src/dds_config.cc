#include "cairn/services/dds_config.h"

#include <arpa/inet.h>
#include <ifaddrs.h>
#include <netinet/in.h>

#include <cctype>
#include <cerrno>
#include <cstring>
#include <cstdio>
#include <filesystem>

#include <nlohmann/json.hpp>

#include "cairn/services/json_codec.h"
#include "cairn/services/json_keys.h"

namespace cairn::services {

Status CheckDdsPorts(const DdsConfig& c) {
  if (c.domain_id < 0 || c.domain_id > 232)
    return Error{"domain_id must be in [0, 232], got " + std::to_string(c.domain_id)};
  if (c.max_initial_peers_range < 1 || c.max_initial_peers_range > 120)
    return Error{"max_initial_peers_range must be in [1, 120], got " + std::to_string(c.max_initial_peers_range)};
  // RTPS's well-known ports (PB 7400, DG 250, PG 2, d3 11): the highest user unicast port probed.
  const long highest = 7400L + 250L * c.domain_id + 11 + 2L * (c.max_initial_peers_range - 1);
  if (highest > 65535)
    return Error{"domain_id " + std::to_string(c.domain_id) + " with max_initial_peers_range " +
                 std::to_string(c.max_initial_peers_range) + " needs UDP port " + std::to_string(highest) +
                 ", past 65535; lower either"};
  return Status();
}

Status CheckLocalInterface(const std::string& address) {
  CAIRN_RETURN_IF_ERROR(CheckIpv4(address, "interface"));
  ifaddrs* list = nullptr;
  if (getifaddrs(&list) != 0) return Error{std::string("cannot list this host's interfaces: ") + std::strerror(errno)};
  std::string present;
  bool found = false;
  for (const ifaddrs* i = list; i; i = i->ifa_next) {
    if (!i->ifa_addr || i->ifa_addr->sa_family != AF_INET) continue;
    char text[INET_ADDRSTRLEN] = {};
    inet_ntop(AF_INET, &reinterpret_cast<const sockaddr_in*>(i->ifa_addr)->sin_addr, text, sizeof text);
    found = found || address == text;
    present += (present.empty() ? "" : ", ") + std::string(text) + " (" + i->ifa_name + ")";
  }
  freeifaddrs(list);
  if (found) return Status();
  return Error{"interface " + address + " is not an address of this host (it has " +
               (present.empty() ? std::string("no IPv4 address") : present) + ")"};
}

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
    if (!j.is_object()) return Error{path + ": a DDS config is a JSON object"};
    // Strict: `{"domain": 201}` used to run on the default domain and end in "no cairnd answered".
    if (Status keys = CheckJsonKeys(j, {"domain_id", "profile", "initial_peers", "max_initial_peers_range",
                                        "discovery_servers", "interfaces", "shared_memory", "private_reply_topics",
                                        "udp_max_message_size", "partitions", "security"});
        !keys.ok())
      return Error{path + ": " + keys.message()};
    auto integer = [&](const char* key, int fallback, long long lo, long long hi) -> Result<int> {
      auto v = JsonInteger(j, key, fallback, lo, hi);
      if (!v) return Error{path + ": " + v.message()};
      return static_cast<int>(*v);
    };
    auto domain = integer("domain_id", config.domain_id, 0, 232);
    if (!domain) return domain.error();
    config.domain_id = *domain;
    if (j.contains("profile")) {
      auto profile = ParseProfile(j["profile"].get<std::string>());
      if (!profile) return Error{path + ": profile must be \"loopback\" or \"deployment\""};
      config.profile = *profile;
    }
    if (j.contains("initial_peers"))
      config.initial_peers = j["initial_peers"].get<std::vector<std::string>>();
    auto range = integer("max_initial_peers_range", config.max_initial_peers_range, 1, 120);
    if (!range) return range.error();
    config.max_initial_peers_range = *range;
    if (j.contains("discovery_servers"))
      config.discovery_servers = j["discovery_servers"].get<std::vector<std::string>>();
    if (j.contains("interfaces")) config.interfaces = j["interfaces"].get<std::vector<std::string>>();
    if (j.contains("shared_memory")) config.shared_memory = j["shared_memory"].get<bool>();
    if (j.contains("private_reply_topics")) config.private_reply_topics = j["private_reply_topics"].get<bool>();
    auto size = integer("udp_max_message_size", config.udp_max_message_size, 0, 65500);
    if (!size) return size.error();
    config.udp_max_message_size = *size;
    if (j.contains("partitions")) config.partitions = j["partitions"].get<std::vector<std::string>>();
    if (j.contains("security")) {
      const std::filesystem::path dir = j["security"].get<std::string>();
      config.security = (dir.is_absolute() ? dir : std::filesystem::path(path).parent_path() / dir).string();
    }
  } catch (const nlohmann::json::exception& e) {
    return Error{path + ": " + e.what()};
  }
  if (Status ports = CheckDdsPorts(config); !ports.ok()) return Error{path + ": " + ports.message()};
  for (const auto& server : config.discovery_servers)
    if (Status e = CheckDiscoveryServer(server); !e.ok()) return Error{path + ": " + e.message()};
  for (const auto& peer : config.initial_peers)
    if (Status e = CheckIpv4(peer, "initial peer"); !e.ok()) return Error{path + ": " + e.message()};
  return config;
}

}  // namespace cairn::services
