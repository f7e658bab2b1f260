#pragma once
// How cairnd and its clients join DDS. The default profile keeps every packet on this machine:
// built-in transports off; UDPv4 bound to 127.0.0.1 only, unicast metatraffic and initial peers on
// 127.0.0.1 (no multicast anywhere); plus shared memory. The "deployment" profile uses Fast DDS's
// defaults (every interface, multicast discovery) and must be chosen explicitly.
#include <array>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "cairn/common/result.h"
#include "cairn/services/status.h"

namespace cairn::services {

enum class TransportProfile { kLoopback, kDeployment };

struct DdsConfig {
  int domain_id = 42;
  TransportProfile profile = TransportProfile::kLoopback;
  /// Deployment profile: discovery by unicast to these hosts (IPv4 addresses) instead of
  /// multicast — the multicast-free discovery that works with DDS Security on Fast DDS 2.9
  /// (its Discovery Server does not: docs/security.md).
  std::vector<std::string> initial_peers;
  /// Deployment profile: UDPv4 on these interface addresses only (no shared memory, no other
  /// interface); empty: Fast DDS's defaults (every interface, shared memory).
  std::vector<std::string> interfaces;
  /// Deployment profile: discovery through Fast DDS Discovery Servers ("IP:PORT"; the i-th is
  /// the server started with `fastdds discovery -i i -l IP -p PORT`) instead of multicast; this
  /// participant is their client. "GUIDPREFIX@IP:PORT" names the server's GUID prefix, for a
  /// server started with its own (a Fast DDS XML profile's <prefix>).
  std::vector<std::string> discovery_servers;
  /// Participant slots probed on each initial peer (Fast DDS maxInitialPeersRange).
  int max_initial_peers_range = 32;
  /// Loopback profile: also use Fast DDS's shared-memory transport (same-host peers). Off (the
  /// default since 2026-12-24), every packet goes over UDPv4 on 127.0.0.1. Fast DDS 2.9's shared
  /// memory is not robust to peers that die without cleaning up: after 150 clients were killed
  /// with SIGKILL mid-query, a new shared-memory client got no reply in 10 s while a UDP client was
  /// answered at once (docs/design.md, "Transports"; fixed upstream in 2.10+,
  /// eProsima/Fast-DDS#3759, which Debian 12 does not ship). `--shm` turns it on.
  bool shared_memory = false;
  /// Largest UDP datagram this participant sends [bytes] (0: Fast DDS's 65,500). Samples larger
  /// than it are fragmented by RTPS itself. Set it below the queue of a slow link (a `tc tbf`
  /// queue of 12.5 KB never passes a 64 KB datagram whole: docs/security.md, Faults.tbf).
  int udp_max_message_size = 0;
  std::string participant_name = "cairn";
  /// DDS partitions of every reader and writer (empty: the default partition). A shard of a
  /// sharded world is on "region/<name>" (docs/scale.md); endpoints match only within a shared
  /// partition.
  std::vector<std::string> partitions;
  /// DDS Security: a participant's folder made by `cairn security init/add` (empty: no security).
  /// Turns on the builtin PKI-DH authentication, Access-Permissions access control and
  /// AES-GCM-GMAC encryption with its files; a bad file stops the participant with the reason.
  std::string security;
  /// A client reads a query's replies on a topic of its own, cairn/<query>/reply/<its GUID
  /// prefix>, so that it never receives other clients' replies (docs/design.md, "Reply topics").
  /// Off, it reads the shared cairn/<query>/reply only, as clients before 2026-12-22 did; cairnd
  /// answers either kind. Ignored with discovery_servers (shared topics only there). No effect on
  /// cairnd.
  bool private_reply_topics = true;
};

/// Reads {"domain_id": 42, "profile": "loopback" | "deployment", "initial_peers": [...],
/// "max_initial_peers_range": 32, "shared_memory": true, "security": "DIR/NAME", "interfaces": [...], "discovery_servers": ["IP:PORT"],
/// "udp_max_message_size": 8192, "partitions": ["region/west"], "private_reply_topics": true};
/// missing fields
/// keep their defaults; a relative security folder is relative to the config file.
Result<DdsConfig> LoadDdsConfig(const std::string& path);
std::optional<TransportProfile> ParseProfile(const std::string& name);
/// "[GUIDPREFIX@]IP:PORT" of a discovery server, checked (IPv4 dotted quad, port 1-65535, the
/// prefix as 12 dot-separated hex bytes); the reason if not.
Status CheckDiscoveryServer(const std::string& address);
/// The domain id and the participant slots probed fit RTPS's UDP ports (<= 65535).
Status CheckDdsPorts(const DdsConfig& config);
/// An IPv4 address one of this host's interfaces has (getifaddrs); else why not, listing the
/// host's addresses. cairnd refuses to start on an interface it cannot use (Fast DDS filters it
/// out with a warning and runs with no transport).
Status CheckLocalInterface(const std::string& address);
/// An IPv4 dotted quad; "WHAT \"ADDRESS\" is not ..." if not.
Status CheckIpv4(const std::string& address, const std::string& what);
/// "44.53.00.5f.45.50.52.4f.53.49.4d.41" (Fast DDS's spelling of a GUID prefix) as bytes.
std::optional<std::array<uint8_t, 12>> ParseGuidPrefix(const std::string& text);

/// Topic names (part of the interface contract).
inline constexpr const char* kPathRequestTopic = "cairn/path/request";
inline constexpr const char* kPathReplyTopic = "cairn/path/reply";
inline constexpr const char* kCratersTopic = "cairn/world/craters";
inline constexpr const char* kCratersAckTopic = "cairn/world/craters_ack";
/// A crater set's version may exceed the installed one by at most this much: one set numbered
/// near 2^64 would otherwise refuse every later set ("versions must increase") until a restart.
inline constexpr uint64_t kMaxCraterVersionStep = 1000000;
inline constexpr const char* kSensorAckTopic = "cairn/sensors/ack";
inline constexpr const char* kTrackPointsTopic = "cairn/sensors/track_points";
inline constexpr const char* kTracksTopic = "cairn/tracks";

}  // namespace cairn::services
