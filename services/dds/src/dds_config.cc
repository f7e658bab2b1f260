#include "cairn/services/dds_config.h"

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
  const auto colon = address.rfind(':');
  unsigned a, b, c, d, port;
  char tail;
  if (colon == std::string::npos ||
      std::sscanf(address.c_str(), "%u.%u.%u.%u:%u%c", &a, &b, &c, &d, &port, &tail) != 5 || a > 255 || b > 255 ||
      c > 255 || d > 255 || port < 1 || port > 65535)
    return Error{"discovery server \"" + address + "\" is not IPv4:PORT (e.g. 10.0.0.5:11811)"};
  return Status();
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
  return config;
}

}  // namespace cairn::services
