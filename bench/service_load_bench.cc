// The service under load (issue "Performance as users see it", item 3): one real cairnd on
// loopback (2 workers, the default), N concurrent clients — each its own DDS participant and
// thread, as N robots would be — sending requests back to back for CAIRN_LOAD_SECONDS (default
// 20) each, and 16 clients paced at 25, 100 and 200 requests/s each (BM_PathPaced). Per run: queries/s, round trip p50 / p99 / p99.9, lost replies (calls that timed out)
// and unexpected ones (a second reply to one request, counted by the client), and, in the same
// run, the embedded handler's own time for the same request and cairnd's CPU time per query. Path queries on the bundled runway
// use cairnd's prepared graph; stewart_check is the bundled example. The UDP-only runs (cairnd
// --no-shm, clients without shared memory) split the transport's share.
#include <benchmark/benchmark.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cstdlib>
#include <fstream>
#include <iterator>
#include <sstream>
#include <thread>
#include <unistd.h>

#include "cairn/services/dds_client.h"
#include "cairn/services/handlers.h"
#include "cairn/services/json_codec.h"
#include "cairn/services/world.h"
#include "cairn/sim/runway.h"
#include "runway_files.h"
#include "cairn/testing/cairnd_process.h"

namespace cairn::services {
namespace {

using namespace std::chrono_literals;
using Clock = std::chrono::steady_clock;
constexpr int kDomain = 229;

double Seconds() {
  const char* s = std::getenv("CAIRN_LOAD_SECONDS");
  return s ? std::max(0.5, std::atof(s)) : 20.0;
}

// CPU time [s] process `pid` has used so far (user + system, from /proc/PID/stat).
double CpuSeconds(pid_t pid) {
  std::ifstream in("/proc/" + std::to_string(pid) + "/stat");
  std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  const size_t after_name = text.rfind(')');
  if (after_name == std::string::npos) return 0;
  std::istringstream fields(text.substr(after_name + 2));
  std::string field;
  double utime = 0, stime = 0;
  for (int i = 3; i <= 15 && fields >> field; ++i) {  // fields 14 and 15: utime, stime in ticks
    if (i == 14) utime = std::atof(field.c_str());
    if (i == 15) stime = std::atof(field.c_str());
  }
  return (utime + stime) / static_cast<double>(sysconf(_SC_CLK_TCK));
}

double Percentile(std::vector<double>& v, double p) {
  if (v.empty()) return 0;
  std::sort(v.begin(), v.end());
  return v[std::min(v.size() - 1, static_cast<size_t>(p * v.size()))];
}

PathRequestMsg PathRequest() {
  PathRequestMsg r;
  r.query = {{0, 0}, {100 * sim::kFoot, 100 * sim::kFoot}, 2.45, 0.02};  // the paper's route (2A/1)
  return r;
}

StewartCheckRequestMsg StewartRequest() {
  std::ifstream in(std::string(CAIRN_SOURCE_DIR) + "/docs/examples/stewart_check.json");
  std::stringstream text;
  text << in.rdbuf();
  StewartCheckRequestMsg r;
  static_cast<void>(StewartCheckQuery::ParseJson(text.str(), &r));
  return r;
}

// The embedded handler's time [us] for the same request (p50 of 2000), in this process.
template <typename Q>
double EmbeddedMicros(const typename Q::Request& request) {
  World world;
  auto runway = app::LoadRunway(app::DefaultRunwayDir());
  static_cast<void>(world.SetCraters(runway->craters, 1));
  QueryContext context;
  context.world = &world;
  static_cast<void>(Handle(request, context));  // the graph, prepared once as cairnd does
  std::vector<double> us;
  for (int i = 0; i < 2000; ++i) {
    const auto t0 = Clock::now();
    auto reply = Handle(request, context);
    us.push_back(std::chrono::duration<double, std::micro>(Clock::now() - t0).count());
    benchmark::DoNotOptimize(reply.status);
  }
  return Percentile(us, 0.5);
}

// rate: each client's requests per second (0: back to back). Paced, a client sends at fixed times
// (phases spread over the period) and each round trip is timed from the time its request was
// due, so a late reply also charges the requests it delayed (no coordinated omission).
struct Load {
  bool udp_only = false;
  double rate = 0;               // requests/s per client; 0: back to back
  bool private_replies = true;   // DdsConfig::private_reply_topics (false: the shared reply topic)
};

template <typename Q>
void RunLoad(benchmark::State& state, const typename Q::Request& request, Load load = {}) {
  const bool udp_only = load.udp_only;
  const double rate = load.rate;
  const int clients = static_cast<int>(state.range(0));
  const int domain = kDomain - (udp_only ? 1 : 0);
  std::vector<std::string> args = {"--domain", std::to_string(domain), "--log-level", "warn"};
  if (udp_only) args.push_back("--no-shm");
  testing::CairndProcess server;
  if (!server.Start(args, 15s)) {
    state.SkipWithError("cairnd did not start");
    return;
  }
  DdsConfig config;
  config.domain_id = domain;
  config.shared_memory = !udp_only;
  config.private_reply_topics = load.private_replies;
  std::vector<std::unique_ptr<DdsClient>> pool;
  for (int c = 0; c < clients; ++c) {
    auto client = DdsClient::Create(config);
    if (!client || !(*client)->WaitForServer(20s).ok()) {
      state.SkipWithError("a client found no cairnd");
      return;
    }
    auto warm = request;
    warm.id = "warm-" + std::to_string(c);
    static_cast<void>((*client)->template Call<Q>(warm, 10s));  // discovery settled, graph prepared
    pool.push_back(std::move(*client));
  }
  const double seconds = Seconds();
  std::vector<std::vector<double>> us(clients);
  std::vector<int> lost(clients, 0), failed(clients, 0);
  double server_cpu = 0;
  for (auto _ : state) {
    const double cpu_before = CpuSeconds(server.pid());
    std::atomic<bool> go{false};
    std::vector<std::thread> threads;
    for (int c = 0; c < clients; ++c)
      threads.emplace_back([&, c] {
        while (!go) std::this_thread::yield();
        const auto start = Clock::now();
        const auto end = start + std::chrono::duration<double>(seconds);
        const auto period = std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(rate > 0 ? 1.0 / rate : 0.0));
        auto r = request;
        for (int n = 0; Clock::now() < end; ++n) {
          r.id = std::to_string(c) + "-" + std::to_string(n);
          auto t0 = Clock::now();
          if (rate > 0) {
            t0 = start + period * c / clients + period * n;  // when this request is due
            std::this_thread::sleep_until(t0);
          }
          auto reply = pool[c]->template Call<Q>(r, 5s);
          const double t = std::chrono::duration<double, std::micro>(Clock::now() - t0).count();
          if (!reply) ++lost[c];
          else if (reply->status != QueryStatus::kOk || reply->id != r.id) ++failed[c];
          else us[c].push_back(t);
        }
      });
    go = true;
    for (auto& t : threads) t.join();
    server_cpu = CpuSeconds(server.pid()) - cpu_before;
  }
  std::vector<double> all;
  int lost_total = 0, failed_total = 0;
  uint64_t unexpected = 0;
  for (int c = 0; c < clients; ++c) {
    all.insert(all.end(), us[c].begin(), us[c].end());
    lost_total += lost[c];
    failed_total += failed[c];
    unexpected += pool[c]->UnexpectedReplies();
  }
  state.counters["qps"] = all.size() / seconds;
  state.counters["p50_us"] = Percentile(all, 0.5);
  state.counters["p99_us"] = Percentile(all, 0.99);
  state.counters["p999_us"] = Percentile(all, 0.999);
  state.counters["replies"] = static_cast<double>(all.size());
  state.counters["lost"] = lost_total;
  state.counters["not_ok"] = failed_total;
  state.counters["unexpected"] = static_cast<double>(unexpected);
  state.counters["embedded_us"] = EmbeddedMicros<Q>(request);
  // cairnd's own CPU per answered query (both its cores' time; the clients' is not in it).
  state.counters["cairnd_cpu_us"] = all.empty() ? 0 : server_cpu * 1e6 / static_cast<double>(all.size());
  pool.clear();
  server.Stop(SIGTERM, 10s);
}

void BM_PathUnderLoad(benchmark::State& state) { RunLoad<PathQuery>(state, PathRequest()); }
void BM_StewartCheckUnderLoad(benchmark::State& state) { RunLoad<StewartCheckQuery>(state, StewartRequest()); }
void BM_PathUnderLoadUdpOnly(benchmark::State& state) { RunLoad<PathQuery>(state, PathRequest(), {true}); }
// The clients read the shared reply topic, as before 2026-12-22: every reply reaches every
// client's reader (the peer of BM_PathUnderLoad in the same run).
void BM_PathUnderLoadSharedReplyTopic(benchmark::State& state) {
  RunLoad<PathQuery>(state, PathRequest(), {false, 0, false});
}
// Clients that each ask at a fixed rate (range(1) per second), as robots replanning do: the round
// trip at a given load rather than at saturation, where N clients back to back can only see
// N / throughput on average (Little's law).
void BM_PathPaced(benchmark::State& state) {
  RunLoad<PathQuery>(state, PathRequest(), {false, static_cast<double>(state.range(1))});
}
void BM_PathPacedSharedReplyTopic(benchmark::State& state) {
  RunLoad<PathQuery>(state, PathRequest(), {false, static_cast<double>(state.range(1)), false});
}

BENCHMARK(BM_PathUnderLoad)->Arg(1)->Arg(4)->Arg(16)->Iterations(1)->Unit(benchmark::kSecond)->UseRealTime();
BENCHMARK(BM_StewartCheckUnderLoad)->Arg(1)->Arg(4)->Arg(16)->Iterations(1)->Unit(benchmark::kSecond)->UseRealTime();
BENCHMARK(BM_PathUnderLoadUdpOnly)->Arg(1)->Arg(16)->Iterations(1)->Unit(benchmark::kSecond)->UseRealTime();
BENCHMARK(BM_PathPaced)->Args({1, 100})->Args({16, 25})->Args({16, 100})->Args({16, 200})->Iterations(1)->Unit(benchmark::kSecond)->UseRealTime();
BENCHMARK(BM_PathUnderLoadSharedReplyTopic)->Arg(4)->Arg(16)->Iterations(1)->Unit(benchmark::kSecond)->UseRealTime();
BENCHMARK(BM_PathPacedSharedReplyTopic)->Args({16, 25})->Args({16, 200})->Iterations(1)->Unit(benchmark::kSecond)->UseRealTime();

}  // namespace
}  // namespace cairn::services

BENCHMARK_MAIN();
