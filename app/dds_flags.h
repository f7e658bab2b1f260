#pragma once
// DDS flags shared by `cairn` and `cairnd`: --config FILE, --domain N, --profile NAME.
#include <CLI/CLI.hpp>
#include <cstdlib>
#include <optional>
#include <string>
#include <vector>

#include "cairn/common/result.h"
#include "cairn/services/dds_config.h"

namespace cairn::app {

struct DdsFlags {
  std::string config_file;
  std::optional<int> domain;
  std::string profile;
  bool no_shm = false, shm = false;
  std::string security;
  std::vector<std::string> interfaces;
  std::vector<std::string> discovery_servers;
  std::vector<std::string> peers;
  int udp_max_message = 0;
  std::vector<std::string> partitions;

  void Add(CLI::App* app) {
    app->add_option("--config", config_file, "DDS config JSON (domain_id, profile, initial_peers)");
    app->add_option("--domain", domain, "DDS domain id (overrides the config file)")
        ->check(CLI::Range(0, 232));
    app->add_option("--profile", profile,
                    "transport profile: loopback (default, nothing leaves this host) or "
                    "deployment (Fast DDS defaults, real interfaces)")
        ->check(CLI::IsMember({"loopback", "deployment"}));
    app->add_flag("--no-shm", no_shm, "loopback profile: UDPv4 on 127.0.0.1 only, no shared memory (the default)");
    app->add_flag("--shm", shm,
                  "loopback profile: also Fast DDS's shared-memory transport (faster for large replies, but Fast "
                  "DDS 2.9's shared memory does not survive peers killed with kill -9)")
        ->excludes("--no-shm");
    app->add_option("--interface", interfaces,
                    "deployment profile: UDPv4 on this interface address only (repeatable; no shared memory)");
    app->add_option("--discovery-server", discovery_servers,
                    "deployment profile: discover through Fast DDS discovery servers IP:PORT[,IP:PORT] "
                    "(the i-th started as `fastdds discovery -i i -l IP -p PORT`) instead of multicast")
        ->delimiter(',');
    app->add_option("--peer", peers,
                    "deployment profile: discover by unicast to this host's address only (repeatable; "
                    "\"initial_peers\" in the config): no multicast, no discovery server; works with --security")
        ->allow_extra_args(false);
    app->add_option("--udp-max-message", udp_max_message,
                    "largest UDP datagram to send [bytes] (0: Fast DDS's 65500); below a slow link's queue, "
                    "RTPS fragments samples itself")
        ->check(CLI::Range(0, 65500));
    app->add_option("--partition", partitions,
                    "DDS partition of every reader and writer (repeatable; a shard of a sharded world is "
                    "region/NAME, docs/scale.md)")
        ->allow_extra_args(false);  // one name per flag: never swallows the files after it
    app->add_option("--security", security,
                    "DDS Security: this participant's folder from `cairn security init/add` (DIR/NAME): "
                    "authentication, access control and encryption on");
  }

  Result<services::DdsConfig> Resolve() const {
    services::DdsConfig config;
    if (!config_file.empty()) {
      auto loaded = services::LoadDdsConfig(config_file);
      if (!loaded) return loaded.error();
      config = *loaded;
    }
    // CAIRN_DOMAIN_ID, as ROS 2's ROS_DOMAIN_ID: every command of a shell on one domain without
    // a flag each (the README's test runs its commands so). --domain still wins.
    if (const char* env = std::getenv("CAIRN_DOMAIN_ID"); env && *env) {
      char* end = nullptr;
      const long v = std::strtol(env, &end, 10);
      if (*end != '\0' || v < 0 || v > 232)
        return Error{"CAIRN_DOMAIN_ID must be a domain id in [0, 232], got \"" + std::string(env) + "\""};
      config.domain_id = static_cast<int>(v);
    }
    if (domain) config.domain_id = *domain;
    if (!profile.empty()) config.profile = *services::ParseProfile(profile);
    if (no_shm) config.shared_memory = false;
    if (shm) config.shared_memory = true;
    if (!security.empty()) config.security = security;
    if (!interfaces.empty()) config.interfaces = interfaces;
    if (!discovery_servers.empty()) config.discovery_servers = discovery_servers;
    if (!peers.empty()) config.initial_peers = peers;
    if (udp_max_message > 0) config.udp_max_message_size = udp_max_message;
    if (!partitions.empty()) config.partitions = partitions;
    for (const auto& p : config.partitions)
      if (p.empty() || p.size() > 200 || p.find_first_of("*?[]\\") != std::string::npos)
        return Error{"a DDS partition must be 1-200 characters without wildcards (* ? [ ] \\), got \"" + p + "\""};
    if (config.udp_max_message_size != 0 && !(config.udp_max_message_size >= 1024 && config.udp_max_message_size <= 65500))
      return Error{"udp_max_message_size must be 0 or in [1024, 65500] bytes, got " + std::to_string(config.udp_max_message_size)};
    for (const auto& server : config.discovery_servers)
      CAIRN_RETURN_IF_ERROR(services::CheckDiscoveryServer(server));
    if (!config.discovery_servers.empty() && config.profile != services::TransportProfile::kDeployment)
      return Error{"--discovery-server needs --profile deployment"};
    for (const auto& peer : config.initial_peers)
      CAIRN_RETURN_IF_ERROR(services::CheckIpv4(peer, "peer"));
    if (!config.initial_peers.empty() && config.profile != services::TransportProfile::kDeployment)
      return Error{"--peer (\"initial_peers\") needs --profile deployment; loopback finds its peers on 127.0.0.1"};
    if (!config.initial_peers.empty() && !config.discovery_servers.empty())
      return Error{"--peer and --discovery-server are two ways to discover without multicast: give one"};
    if (!config.interfaces.empty() && config.profile != services::TransportProfile::kDeployment)
      return Error{"--interface (\"interfaces\") needs --profile deployment; loopback is 127.0.0.1 only"};
    for (const auto& address : config.interfaces) CAIRN_RETURN_IF_ERROR(services::CheckLocalInterface(address));
    CAIRN_RETURN_IF_ERROR(services::CheckDdsPorts(config));
    return config;
  }
};

}  // namespace cairn::app
