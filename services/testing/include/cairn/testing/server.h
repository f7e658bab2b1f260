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
#include <unistd.h>

#include <chrono>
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

/// A DDS domain no Cairn participant on this machine uses: one whose first participant's
/// unicast discovery port (7400 + 250 d + 10, RTPS's default port mapping) can be bound on
/// 127.0.0.1, tried in an order seeded by the process id (so concurrent test processes spread
/// out). -1 when none of 100..228 is free. Tests running side by side must not share a domain.
/// A test may also use the next three domains (d + 1 .. d + 3 stay within DDS's 232).
inline int FreeDomain() {
  std::vector<int> domains;
  for (int d = 100; d <= 228; ++d) domains.push_back(d);
  std::shuffle(domains.begin(), domains.end(), std::mt19937(static_cast<unsigned>(getpid())));
  for (int d : domains) {
    const int fd = socket(AF_INET, SOCK_DGRAM, 0);
    if (fd < 0) return -1;
    sockaddr_in addr{};
    addr.sin_family = AF_INET;
    addr.sin_port = htons(static_cast<uint16_t>(7400 + 250 * d + 10));
    addr.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
    const bool free = bind(fd, reinterpret_cast<sockaddr*>(&addr), sizeof addr) == 0;
    close(fd);
    if (free) return d;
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
