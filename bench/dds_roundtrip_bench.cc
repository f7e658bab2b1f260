// Round trip of a path query through a real cairnd over Fast DDS on loopback (p50, p99), next
// to the same query answered embedded, in one run.
#include <benchmark/benchmark.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <thread>

#include "cairn/services/dds_client.h"
#include "cairn/services/arm_messages.h"
#include "cairn/services/json_codec.h"
#include "cairn/services/path_queries.h"
#include "cairn/sim/runway.h"
#include "cairn/testing/cairnd_process.h"

namespace cairn::services {
using namespace cairn::sim;  // NOLINT: LoadRunway, kFoot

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

void BM_PathQueryDdsRoundTrip(benchmark::State& state) {
  testing::CairndProcess server;
  if (!server.Start({"--domain", std::to_string(kDomain), "--log-level", "warn"}, 15s)) {
    state.SkipWithError("cairnd did not start");
    return;
  }
  DdsConfig config;
  config.domain_id = kDomain;
  auto client = DdsClient::Create(config);
  if (!client || !client->WaitForServer(15s)) {
    state.SkipWithError("no DDS match with cairnd");
    return;
  }
  PathRequestMsg r = PaperQuery();
  r.id = "warm";
  static_cast<void>(client->Call<PathQuery>(r, 10s));  // graph build + discovery settle
  std::vector<double> us = TimePathCalls(state, **client, r, "b", std::chrono::milliseconds(0));
  SetPercentiles(state, us);
  server.Stop(SIGTERM, 10s);
}

// The same round trip while a second client floods cairnd (2 workers) with maximal requests:
// 1000 x 1000 workspace maps (near the work budget, about 2 s each), four in flight at all
// times. The flooding client holds at most one worker, so the path queries keep the other.
// Hostile input, acceptance: p99 under flood <= 3x the idle p99 above (same run).
void BM_PathQueryDdsUnderFlood(benchmark::State& state) {
  testing::CairndProcess server;
  if (!server.Start({"--domain", std::to_string(kDomain + 1), "--log-level", "warn", "--workers", "2"}, 15s)) {
    state.SkipWithError("cairnd did not start");
    return;
  }
  DdsConfig config;
  config.domain_id = kDomain + 1;
  auto client = DdsClient::Create(config);
  auto flooder = DdsClient::Create(config);
  if (!client || !flooder || !client->WaitForServer(15s) || !flooder->WaitForServer(15s)) {
    state.SkipWithError("no DDS match with cairnd");
    return;
  }
  PathRequestMsg r = PaperQuery();
  r.id = "warm";
  static_cast<void>(client->Call<PathQuery>(r, 10s));
  WorkspaceMapRequestMsg heavy;
  static_cast<void>(ParseWorkspaceMapRequest(
      R"({"type":"workspace_map","chain":"rr1207","joints":[1,2],"cells":[1000,1000],"measure":"condition"})", &heavy));
  std::atomic<bool> stop{false};
  std::atomic<int> flood_replies{0};
  std::vector<std::thread> flood;
  for (int k = 0; k < 4; ++k)
    flood.emplace_back([&, k] {
      for (int n = 0; !stop; ++n) {
        WorkspaceMapRequestMsg m = heavy;
        m.id = "flood-" + std::to_string(k) + "-" + std::to_string(n);
        if (flooder->Call<WorkspaceMapQuery>(m, 120s)) ++flood_replies;
      }
    });
  std::this_thread::sleep_for(500ms);  // the flood is running
  // 5 ms between calls spreads the samples over several flood requests.
  std::vector<double> us = TimePathCalls(state, **client, r, "f", 5ms);
  stop = true;
  for (auto& t : flood) t.join();
  SetPercentiles(state, us);
  state.counters["flood_replies"] = flood_replies.load();
  server.Stop(SIGTERM, 10s);
}

BENCHMARK(BM_PathQueryEmbedded)->Unit(benchmark::kMicrosecond)->Iterations(2000);
BENCHMARK(BM_PathQueryDdsRoundTrip)->Unit(benchmark::kMicrosecond)->Iterations(2000);
BENCHMARK(BM_PathQueryDdsUnderFlood)->Unit(benchmark::kMicrosecond)->Iterations(1000);

}  // namespace
}  // namespace cairn::services

BENCHMARK_MAIN();
