// Round trip of a path query through a real cairnd over Fast DDS on loopback (p50, p99), next
// to the same query answered embedded, in one run.
#include <benchmark/benchmark.h>

#include <algorithm>
#include <atomic>
#include <csignal>
#include <cstdio>
#include <cstdlib>
#include <memory>
#include <string_view>
#include <chrono>
#include <thread>

#include "cairn/services/dds_client.h"
#include "cairn/services/arm_messages.h"
#include "cairn/services/json_codec.h"
#include "cairn/services/path_queries.h"
#include "cairn/sim/runway.h"
#include "runway_files.h"
#include "cairn/testing/cairnd_process.h"

namespace cairn::services {
using namespace cairn::sim;  // NOLINT: kFoot
using cairn::app::DefaultRunwayDir;
using cairn::app::LoadRunway;

namespace {

using namespace std::chrono_literals;
constexpr int kDomain = 231;

PathRequestMsg PaperQuery() {
  PathRequestMsg r;
  r.query = {{0, 0}, {100 * kFoot, 100 * kFoot}, 2.45, 0.02};
  return r;
}

void SetPercentiles(benchmark::State& state, std::vector<double>& us) {
  if (us.empty()) return;
  std::sort(us.begin(), us.end());
  state.counters["p50_us"] = us[us.size() / 2];
  state.counters["p90_us"] = us[us.size() * 90 / 100];
  state.counters["p95_us"] = us[us.size() * 95 / 100];
  state.counters["p98_us"] = us[us.size() * 98 / 100];
  state.counters["p99_us"] = us[std::min(us.size() - 1, us.size() * 99 / 100)];
  state.counters["max_us"] = us.back();
}

// Round trips [us] of path query `r` over DDS, one per benchmark iteration (ids PREFIX0, PREFIX1,
// ...), `pause` between calls; a failed or non-OK reply ends the benchmark with its message.
std::vector<double> TimePathCalls(benchmark::State& state, DdsClient& client, PathRequestMsg r,
                                  const std::string& prefix, std::chrono::milliseconds pause) {
  std::vector<double> us;
  int i = 0;
  for (auto _ : state) {
    r.id = prefix + std::to_string(i++);
    const auto t0 = std::chrono::steady_clock::now();
    auto reply = client.Call<PathQuery>(r, 10s);
    us.push_back(std::chrono::duration<double, std::micro>(std::chrono::steady_clock::now() - t0).count());
    if (!reply || reply->status != QueryStatus::kOk) {
      state.SkipWithError((reply ? reply->message : reply.message()).c_str());
      break;
    }
    if (pause.count() > 0) std::this_thread::sleep_for(pause);
  }
  return us;
}

void BM_PathQueryEmbedded(benchmark::State& state) {
  auto data = LoadRunway(DefaultRunwayDir());
  World world;
  static_cast<void>(world.SetCraters(data->craters, 1));
  PathRequestMsg r = PaperQuery();
  HandlePath(r, world);  // build the graph once, as cairnd does on first use
  std::vector<double> us;
  int i = 0;
  for (auto _ : state) {
    r.id = "e" + std::to_string(i++);
    const auto t0 = std::chrono::steady_clock::now();
    auto reply = HandlePath(r, world);
    us.push_back(std::chrono::duration<double, std::micro>(std::chrono::steady_clock::now() - t0).count());
    benchmark::DoNotOptimize(reply.length);
  }
  SetPercentiles(state, us);
}

// `pause` between calls: 0 = back to back; the flood comparison below uses 5 ms, and its idle
// value must be taken with the same pause, since a paced client pays thread wake-ups that a
// back-to-back one does not (see the paced rows of service_load_bench).
// cairnd on `domain` (with `extra` flags) and a client matched with it, warmed by one path call
// (graph build, discovery settled); nullptr after SkipWithError when either fails.
std::unique_ptr<DdsClient> StartWarmServer(benchmark::State& state, testing::CairndProcess* server, int domain,
                                           std::vector<std::string> extra = {}) {
  std::vector<std::string> args = {"--domain", std::to_string(domain), "--log-level", "warn"};
  args.insert(args.end(), extra.begin(), extra.end());
  if (!server->Start(args, 15s)) {
    state.SkipWithError("cairnd did not start");
    return nullptr;
  }
  DdsConfig config;
  config.domain_id = domain;
  auto client = DdsClient::Create(config);
  if (!client || !client->WaitForServer(15s).ok()) {
    state.SkipWithError("no DDS match with cairnd");
    return nullptr;
  }
  PathRequestMsg r = PaperQuery();
  r.id = "warm";
  static_cast<void>((*client)->Call<PathQuery>(r, 10s));
  return std::move(*client);
}

void PathQueryDdsRoundTrip(benchmark::State& state, std::chrono::milliseconds pause) {
  testing::CairndProcess server;
  auto client = StartWarmServer(state, &server, kDomain);
  if (!client) return;
  PathRequestMsg r = PaperQuery();
  std::vector<double> us = TimePathCalls(state, *client, r, "b", pause);
  SetPercentiles(state, us);
  server.Stop(SIGTERM, 10s);
}

void BM_PathQueryDdsRoundTrip(benchmark::State& state) { PathQueryDdsRoundTrip(state, 0ms); }
// Idle reference of BM_PathQueryDdsUnderFlood: the same client, the same 5 ms pause, no flood.
void BM_PathQueryDdsPacedIdle(benchmark::State& state) { PathQueryDdsRoundTrip(state, 5ms); }

// The flood: 1000 x 1000 workspace maps (near the work budget, about 2 s each, 8 MB replies),
// four in flight at all times, from `flooder` until `stop`; returns the replies received.
int Flood(DdsClient& flooder, const std::atomic<bool>& stop) {
  WorkspaceMapRequestMsg heavy;
  static_cast<void>(ParseWorkspaceMapRequest(
      R"({"type":"workspace_map","chain":"rr1207","joints":[1,2],"cells":[1000,1000],"measure":"condition"})", &heavy));
  std::atomic<int> replies{0};
  std::vector<std::thread> flood;
  for (int k = 0; k < 4; ++k)
    flood.emplace_back([&, k] {
      for (int n = 0; !stop; ++n) {
        WorkspaceMapRequestMsg m = heavy;
        m.id = "flood-" + std::to_string(k) + "-" + std::to_string(n);
        if (flooder.Call<WorkspaceMapQuery>(m, 120s)) ++replies;
      }
    });
  for (auto& t : flood) t.join();
  return replies.load();
}

std::atomic<bool> flood_child_stop{false};
constexpr std::string_view kFloodReport = "flood_replies ";  // the child's last line: this, then the count

// `dds_roundtrip_bench --flood-child DOMAIN`: the flooding client as a process of its own, as a
// second client would be; floods until SIGTERM, then prints how many replies it received.
int FloodChild(int domain) {
  DdsConfig config;
  config.domain_id = domain;
  auto flooder = DdsClient::Create(config);
  if (!flooder || !flooder->WaitForQuery<WorkspaceMapQuery>(15s).ok()) return 2;
  std::signal(SIGTERM, [](int) { flood_child_stop = true; });
  std::printf("flooding\n");
  std::fflush(stdout);
  const int replies = Flood(**flooder, flood_child_stop);
  std::printf("%s%d\n", std::string(kFloodReport).c_str(), replies);
  return 0;
}

// The same round trip while a second client floods cairnd (2 workers) with maximal requests.
// The flooding client holds at most one worker, so the path queries keep the other.
// Hostile input, acceptance: p99 under flood <= 3x the idle p99 of the same paced client
// (BM_PathQueryDdsPacedIdle, same run). `separate_process`: the flooding client runs in a
// process of its own (as another client would); otherwise it is a second participant of this
// process, sharing its address space and allocator with the measured client.
void PathQueryDdsUnderFlood(benchmark::State& state, bool separate_process) {
  const int domain = kDomain + 1;
  testing::CairndProcess server;
  auto client = StartWarmServer(state, &server, domain, {"--workers", "2"});
  if (!client) return;
  PathRequestMsg r = PaperQuery();
  std::atomic<bool> stop{false};
  int flood_replies = 0;
  std::thread in_process;
  testing::CairndProcess child("/proc/self/exe");
  std::unique_ptr<DdsClient> flooder;
  if (separate_process) {
    if (!child.Start({"--flood-child", std::to_string(domain)}, 20s, "flooding")) {
      state.SkipWithError("the flooding process did not start");
      return;
    }
  } else {
    DdsConfig config;
    config.domain_id = domain;
    auto f = DdsClient::Create(config);
    if (!f || !f->WaitForQuery<WorkspaceMapQuery>(15s).ok()) {
      state.SkipWithError("no DDS match with cairnd");
      return;
    }
    flooder = std::move(*f);
    in_process = std::thread([&] { flood_replies = Flood(*flooder, stop); });
  }
  std::this_thread::sleep_for(500ms);  // the flood is running
  // 5 ms between calls spreads the samples over several flood requests.
  std::vector<double> us = TimePathCalls(state, *client, r, "f", 5ms);
  stop = true;
  if (in_process.joinable()) in_process.join();
  if (separate_process) {
    child.Stop(SIGTERM, 150s);
    const std::string out = child.output();
    const auto at = out.find(kFloodReport);
    if (at != std::string::npos) flood_replies = std::atoi(out.c_str() + at + kFloodReport.size());
  }
  SetPercentiles(state, us);
  state.counters["flood_replies"] = flood_replies;
  server.Stop(SIGTERM, 10s);
}

void BM_PathQueryDdsUnderFlood(benchmark::State& state) { PathQueryDdsUnderFlood(state, true); }
void BM_PathQueryDdsUnderFloodSameProcess(benchmark::State& state) { PathQueryDdsUnderFlood(state, false); }

BENCHMARK(BM_PathQueryEmbedded)->Unit(benchmark::kMicrosecond)->Iterations(2000);
BENCHMARK(BM_PathQueryDdsRoundTrip)->Unit(benchmark::kMicrosecond)->Iterations(2000);
BENCHMARK(BM_PathQueryDdsPacedIdle)->Unit(benchmark::kMicrosecond)->Iterations(3000);
BENCHMARK(BM_PathQueryDdsUnderFlood)->Unit(benchmark::kMicrosecond)->Iterations(3000);
BENCHMARK(BM_PathQueryDdsUnderFloodSameProcess)->Unit(benchmark::kMicrosecond)->Iterations(3000);

}  // namespace
}  // namespace cairn::services

int main(int argc, char** argv) {
  if (argc == 3 && std::string(argv[1]) == "--flood-child") return cairn::services::FloodChild(std::atoi(argv[2]));
  benchmark::Initialize(&argc, argv);
  if (benchmark::ReportUnrecognizedArguments(argc, argv)) return 1;
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  return 0;
}
