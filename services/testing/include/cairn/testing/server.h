#pragma once
// A cairnd for other people's tests (issue "First contact", item 6): starts the installed cairnd
// on a free DDS domain (loopback profile) with a fresh temporary data directory, waits until it
// is ready, and stops it and removes the directory when it goes out of scope.
//
//   cairn::testing::Server server;                 // find_package(Cairn) + Cairn::testing
//   ASSERT_TRUE(server.ok()) << server.error();
//   auto client = cairn::services::DdsClient::Create(server.dds_config());
//
// The same as a shell recipe is in docs/testing.md.
#include <netinet/in.h>
#include <signal.h>
#include <sys/socket.h>
#include <sys/un.h>
#include <unistd.h>

#include <chrono>
#include <cstddef>
#include <cstdlib>
#include <filesystem>
#include <algorithm>
#include <random>
#include <string>
#include <vector>

#include "cairn/services/dds_config.h"
#include "cairn/testing/cairnd_process.h"

namespace cairn::testing {

struct ServerOptions {
  std::string cairnd = kDefaultCairnd;  // executable (installed path, or found on PATH)
  std::vector<std::string> extra_args;  // more cairnd flags, e.g. {"--empty"} or {"--workers", "4"}
  std::chrono::milliseconds ready_timeout{30000};
  int domain = -1;  // -1: the first free one from a seeded random order
};

namespace detail {

// An abstract-namespace Unix socket named after `domain`, bound: while this process lives, no
// other process can bind the same name. Nothing on disk; it goes when the process does.
// Returns the socket (kept open), or -1 when another process holds the name.
inline int BindDomainName(int domain) {
  const int fd = socket(AF_UNIX, SOCK_DGRAM, 0);
  if (fd < 0) return -1;
  sockaddr_un addr{};
  addr.sun_family = AF_UNIX;
  const std::string name = "cairn-test-dds-domain-" + std::to_string(domain);
  std::copy(name.begin(), name.end(), addr.sun_path + 1);  // sun_path[0] == 0: abstract
  const auto size = static_cast<socklen_t>(offsetof(sockaddr_un, sun_path) + 1 + name.size());
  if (bind(fd, reinterpret_cast<sockaddr*>(&addr), size) != 0) {
    close(fd);
    return -1;
  }
  return fd;
}

inline bool PortFree(int domain) {
  const int fd = socket(AF_INET, SOCK_DGRAM, 0);
  if (fd < 0) return false;
  sockaddr_in addr{};
  addr.sin_family = AF_INET;
  addr.sin_port = htons(static_cast<uint16_t>(7400 + 250 * domain + 10));
  addr.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
  const bool free = bind(fd, reinterpret_cast<sockaddr*>(&addr), sizeof addr) == 0;
  close(fd);
  return free;
}

}  // namespace detail

/// Reserves DDS domain `domain` for this process, for its whole life, against every other
/// process that reserves domains so (FreeDomain, other Cairn test processes): false when another
/// holds it or a Cairn participant's discovery port of it is bound. A domain's port alone was not
/// enough: a test that stops its cairnd frees the port for a moment, and another test process
/// took the domain then (its cairnd answered the first test's client).
inline bool ReserveDomain(int domain) {
  const int fd = detail::BindDomainName(domain);
  if (fd < 0) return false;
  if (!detail::PortFree(domain)) {
    close(fd);
    return false;
  }
  return true;  // fd stays open: the reservation lasts as long as the process
}

/// A DDS domain no Cairn participant on this machine uses, reserved for this process
/// (ReserveDomain), tried in an order seeded by the process id (so concurrent test processes
/// spread out). -1 when none of 100..222 is free. Tests running side by side must not share a
/// domain. A test may also use the next three domains (d + 1 .. d + 3 stay within 225; 226..229
/// are the ROS 2 tests' own; every one is within 0..230, the domains Cairn's DDS Security grants): no domain within three of another process's reservation is given.
inline int FreeDomain() {
  std::vector<int> domains;
  for (int d = 100; d <= 222; ++d) domains.push_back(d);
  std::shuffle(domains.begin(), domains.end(), std::mt19937(static_cast<unsigned>(getpid())));
  for (int d : domains) {
    bool near_another = false;
    for (int n = d - 3; n <= d + 3 && !near_another; ++n) {
      if (n == d || n < 100 || n > 222) continue;
      const int probe = detail::BindDomainName(n);
      near_another = probe < 0;  // held: by another process, or by this one
      if (probe >= 0) close(probe);
    }
    if (!near_another && ReserveDomain(d)) return d;
  }
  return -1;
}

class Server {
 public:
  explicit Server(ServerOptions options = {}) : process_(options.cairnd) {
    domain_ = options.domain >= 0 ? options.domain : cairn::testing::FreeDomain();
    if (domain_ < 0) {
      error_ = "no free DDS domain on 127.0.0.1";
      return;
    }
    char pattern[] = "/tmp/cairn-testing-XXXXXX";
    if (!mkdtemp(pattern)) {
      error_ = "cannot create a temporary data directory";
      return;
    }
    data_dir_ = pattern;
    std::vector<std::string> args = {"--domain", std::to_string(domain_), "--data-dir", data_dir_,
                                     "--log-level", "warn"};
    args.insert(args.end(), options.extra_args.begin(), options.extra_args.end());
    ok_ = process_.Start(args, options.ready_timeout);
    if (!ok_) error_ = "cairnd (" + options.cairnd + ") did not get ready on domain " + std::to_string(domain_) +
                       ": " + process_.output();
  }
  Server(const Server&) = delete;
  Server& operator=(const Server&) = delete;
  ~Server() {
    Stop();
    if (!data_dir_.empty()) {
      std::error_code ec;
      std::filesystem::remove_all(data_dir_, ec);
    }
  }

  bool ok() const { return ok_; }
  const std::string& error() const { return error_; }
  int domain() const { return domain_; }
  const std::string& data_dir() const { return data_dir_; }
  /// A client configuration that reaches this server (Cairn's loopback profile, its domain).
  services::DdsConfig dds_config() const {
    services::DdsConfig config;
    config.domain_id = domain_;
    return config;
  }
  /// SIGTERM and wait (10 s): cairnd's exit code, or -1. Idempotent.
  int Stop() {
    if (!ok_) return -1;
    ok_ = false;
    return process_.Stop(SIGTERM, std::chrono::seconds(10));
  }
  /// cairnd's stdout and stderr so far.
  std::string output() const { return process_.output(); }

 private:

  CairndProcess process_;
  int domain_ = -1;
  std::string data_dir_, error_;
  bool ok_ = false;
};

}  // namespace cairn::testing
