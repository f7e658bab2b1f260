// Live ingestion, cairnd --ros2 beside Cairn's own sensor topic (issue "ROS 2 on the wire"): the
// same clouds at 10 cm into a fresh in-memory cairnd each, in the same run.
//   Cairn topic  `cairn play scans.bag --rate 0`: cairn/sensors/pointcloud, each cloud
//                acknowledged (the path Cairn's own clients take).
//   ROS 2 topic  a ROS 2 node written on Fast DDS publishes the bag's /tf_static, /tf and clouds
//                (reliable, keep all: nothing lost, the writer waits when cairnd is behind) on
//                rt/cloud_in; the clock stops when the `stats` query says every cloud is applied.
// The bag is write_ros1_bags.py's robot driving 10 passes through a box room: 201 clouds of
// 10,000 points. Counters: clouds_per_s, points_per_s.
#include <benchmark/benchmark.h>

#include <chrono>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <thread>

#include "cairn/services/dds_client.h"
#include "cairn/services/query_registry.h"
#include "cairn/testing/cairnd_process.h"
#include "ros2/fastdds_ros2_node.h"
#include "ros2/ros2_json_messages.h"

namespace {

using namespace std::chrono_literals;
using namespace cairn::services;
using nlohmann::json;
namespace sm = ::sensor_msgs::msg::dds_;
constexpr int kCairnDomain = 203, kRosDomain = 204;
constexpr int kPoints = 10000;

std::string Run(const std::string& cmd) {
  FILE* p = popen(cmd.c_str(), "r");
  std::string out;
  char buf[4096];
  size_t n;
  while (p && (n = fread(buf, 1, sizeof buf, p)) > 0) out.append(buf, n);
  if (p) pclose(p);
  return out;
}

const std::string& Dir() {
  static const std::string dir = [] {
    const std::string d = (std::filesystem::temp_directory_path() / "cairn_ros2_ingest_bench").string();
    std::filesystem::create_directories(d);
    if (!std::filesystem::exists(d + "/scans.json"))
      Run("/usr/bin/python3 " + std::string(CAIRN_SOURCE_DIR) + "/tests/bags/write_ros1_bags.py " + d +
          " --repeat 10 --points " + std::to_string(kPoints));
    return d;
  }();
  return dir;
}

bool StartCairnd(cairn::testing::CairndProcess* cairnd, bool ros2) {
  std::vector<std::string> args = {"--domain", std::to_string(kCairnDomain), "--empty", "--log-level", "warn",
                                   "--map-resolution", "0.1"};
  if (ros2) args.insert(args.end(), {"--ros2", "--ros2-domain", std::to_string(kRosDomain), "--ros2-map-period", "5"});
  return cairnd->Start(args, 15s);
}

void BM_CairnSensorTopic(benchmark::State& state) {
  const std::string bag = Dir() + "/scans.bag";
  for (auto _ : state) {
    cairn::testing::CairndProcess cairnd(CAIRND_PATH);
    if (!StartCairnd(&cairnd, false)) return state.SkipWithError("cairnd did not start");
    const json out = json::parse(Run(std::string(CAIRN_PATH) + " play " + bag + " --rate 0 --domain " +
                                     std::to_string(kCairnDomain) + " 2>/dev/null"));
    const double clouds = out["acknowledged"].get<double>(), seconds = out["seconds"].get<double>();
    state.SetIterationTime(seconds);
    state.counters["clouds"] = clouds;
    state.counters["clouds_per_s"] = clouds / seconds;
    state.counters["points_per_s"] = clouds * kPoints / seconds;
  }
}

using cairn::ros2_testing::CloudFrom;
using cairn::ros2_testing::TfFrom;

IngestCountsMsg Counts(DdsClient& client) {
  MapQueryRequestMsg q;
  q.kind = "stats";
  auto reply = client.Call<MapQueryQuery>(q, 10s);
  return reply && reply->ingest.size() == 1 ? reply->ingest[0] : IngestCountsMsg{};
}

void BM_Ros2Topic(benchmark::State& state) {
  // The bag's messages, decoded before the clock starts.
  std::ifstream f(Dir() + "/scans.json");
  std::stringstream text;
  text << f.rdbuf();
  const json scenario = json::parse(text.str());
  std::vector<std::pair<std::string, ::tf2_msgs::msg::dds_::TFMessage_>> tfs;
  std::vector<std::pair<size_t, sm::PointCloud2_>> clouds;  // after how many transforms
  for (const auto& m : scenario) {
    if (m["topic"] == "/points") clouds.push_back({tfs.size(), CloudFrom(m["message"])});
    else tfs.push_back({m["topic"], TfFrom(m["message"])});
  }
  for (auto _ : state) {
    cairn::testing::CairndProcess cairnd(CAIRND_PATH);
    if (!StartCairnd(&cairnd, true)) return state.SkipWithError("cairnd did not start");
    DdsConfig config;
    config.domain_id = kCairnDomain;
    auto client = DdsClient::Create(config);
    if (!client) return state.SkipWithError("no Cairn client");
    cairn::ros2_testing::Node node(kRosDomain, "ingest_bench");
    auto* statics = node.Writer<::tf2_msgs::msg::dds_::TFMessage_PubSubType>(
        "rt/tf_static", cairn::ros2_testing::WriterQos(true, true, 1));
    auto* tf = node.Writer<::tf2_msgs::msg::dds_::TFMessage_PubSubType>("rt/tf",
                                                                         cairn::ros2_testing::WriterQos(true, false, 100));
    auto qos = cairn::ros2_testing::WriterQos(true, false, 1);
    qos.history().kind = eprosima::fastdds::dds::KEEP_ALL_HISTORY_QOS;
    qos.resource_limits().max_samples = 64;
    qos.reliability().max_blocking_time = eprosima::fastrtps::Duration_t(60, 0);
    auto* cloud_writer = node.Writer<sm::PointCloud2_PubSubType>("rt/cloud_in", qos);
    using cairn::ros2_testing::AwaitReader;
    if (!statics || !tf || !cloud_writer || !AwaitReader(statics, 20s) || !AwaitReader(tf, 20s) ||
        !AwaitReader(cloud_writer, 20s))
      return state.SkipWithError("no ROS 2 match");
    std::this_thread::sleep_for(1s);  // both sides matched (a reliable writer repairs the rest)
    const auto t0 = std::chrono::steady_clock::now();
    size_t next_tf = 0;
    for (auto& [after, cloud] : clouds) {
      for (; next_tf < after; ++next_tf) (tfs[next_tf].first == "/tf" ? tf : statics)->write(&tfs[next_tf].second);
      cloud_writer->write(&cloud);
    }
    for (; next_tf < tfs.size(); ++next_tf) (tfs[next_tf].first == "/tf" ? tf : statics)->write(&tfs[next_tf].second);
    IngestCountsMsg c;
    const auto done = [&] {
      c = Counts(**client);
      return c.applied + c.rejected + c.no_transform + c.overflow >= static_cast<int64_t>(clouds.size());
    };
    // Polled every 250 ms: a `stats` query walks the whole tree, and polling it every 10 ms took a
    // third of cairnd's CPU (perf). The figure is late by at most 0.25 s of about 10.
    while (!done() && std::chrono::steady_clock::now() - t0 < 120s) std::this_thread::sleep_for(250ms);
    const int64_t applied = c.applied;
    if (applied != static_cast<int64_t>(clouds.size()))
      return state.SkipWithError(("only " + std::to_string(applied) + " of " + std::to_string(clouds.size()) +
                                  " clouds applied (received " + std::to_string(c.received) + ", rejected " +
                                  std::to_string(c.rejected) + ", no transform " + std::to_string(c.no_transform) +
                                  ", overflow " + std::to_string(c.overflow) + ")")
                                     .c_str());
    const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    state.SetIterationTime(seconds);
    state.counters["clouds"] = static_cast<double>(applied);
    state.counters["clouds_per_s"] = applied / seconds;
    state.counters["points_per_s"] = applied * double{kPoints} / seconds;
  }
}

BENCHMARK(BM_CairnSensorTopic)->Iterations(3)->UseManualTime()->Unit(benchmark::kSecond);
BENCHMARK(BM_Ros2Topic)->Iterations(3)->UseManualTime()->Unit(benchmark::kSecond);

}  // namespace

BENCHMARK_MAIN();
