// Service-level hostile test (Hostile input, item 7): generated hostile variants of every docs
// example are sent to one real cairnd over DDS in batches; after every batch cairnd must be alive,
// its resident memory bounded, and a second client's valid path query answered correctly (equal
// to the embedded answer) within its usual time.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <random>
#include <sstream>

#include "cairn/services/arm_queries.h"
#include "cairn/services/dds_client.h"
#include "cairn/services/ginv_queries.h"
#include "cairn/services/json_codec.h"
#include "cairn/services/map_queries.h"
#include "cairn/services/path_queries.h"
#include "cairn/services/query_registry.h"
#include "cairn/services/stewart_queries.h"
#include "cairn/services/tracking_queries.h"
#include "cairn/sim/runway.h"
#include "common/sanitizers.h"
#include "cairn/testing/cairnd_process.h"
#include "cairn/testing/server.h"
#include "tools/hostile_variants.h"

namespace cairn::services {
namespace {

namespace fs = std::filesystem;
using namespace std::chrono_literals;
using nlohmann::json;

std::string Slurp(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}


TEST(HostileIntegrationTest, GeneratedHostileRequestsNeitherKillNorBloatNorBlockCairnd) {
  const int domain = cairn::testing::FreeDomain();  // not shared with tests running beside this one
  ASSERT_GE(domain, 0);
  testing::CairndProcess server;
  ASSERT_TRUE(server.Start({"--domain", std::to_string(domain), "--workers", "2", "--log-level", "error"}, 15s))
      << server.output();
  DdsConfig config;
  config.domain_id = domain;
  std::string error;
  auto hostile = DdsClient::Create(config);
  auto probe = DdsClient::Create(config);
  ASSERT_TRUE(hostile && probe) << hostile.message() << probe.message();
  ASSERT_TRUE(hostile->WaitForServer(15s) && probe->WaitForServer(15s));

  // The probe: the paper's path on the bundled runway, whose embedded answer is known.
  auto runway = sim::LoadRunway(sim::DefaultRunwayDir());
  ASSERT_TRUE(runway) << runway.message();
  World world;
  ASSERT_TRUE(world.SetCraters(runway->craters, 1).ok());
  PathRequestMsg path;
  path.query = {{0, 0}, {100 * sim::kFoot, 100 * sim::kFoot}, 2.45, 0.02};
  const PathReplyMsg expected = HandlePath(path, world);
  ASSERT_EQ(expected.status, QueryStatus::kOk);
  auto warm = probe->Call<PathQuery>(path, 30s);
  ASSERT_TRUE(warm && warm->status == QueryStatus::kOk);

  std::mt19937 rng(15);
  std::vector<std::pair<std::string, std::string>> requests;  // (type, text)
  for (const auto& e : fs::directory_iterator(std::string(CAIRN_SOURCE_DIR) + "/docs/examples")) {
    const std::string name = e.path().filename().string();
    if (e.path().extension() != ".json" || name.rfind("dds_", 0) == 0) continue;
    const std::string text = Slurp(e.path().string());
    // The request examples are the files with a "type" (bench_planners.json is a benchmark spec).
    const auto j = nlohmann::json::parse(text, nullptr, false);
    if (!j.is_object() || !j.contains("type")) continue;
    auto type = RequestType(text);
    ASSERT_TRUE(type) << name;
    for (auto& v : tools::HostileVariants(text, rng, cairn::testing::kUnderSanitizers ? 10 : 40)) requests.emplace_back(*type, v);
  }
  std::shuffle(requests.begin(), requests.end(), rng);
  ASSERT_GT(requests.size(), cairn::testing::kUnderSanitizers ? 200u : 800u);

  int sent = 0, answered = 0, refused_locally = 0;
  long peak_kib = 0;
  constexpr size_t kBatch = 40;
  for (size_t start = 0; start < requests.size(); start += kBatch) {
    for (size_t i = start; i < std::min(requests.size(), start + kBatch); ++i) {
      const std::string& type = requests[i].first;  // not structured bindings: captured below
      const std::string& text = requests[i].second;
      VisitQuery(type, [&](auto q) {
        using Q = decltype(q);
        typename Q::Request request;
        if (auto st = Q::ParseJson(text, &request); !st.ok()) {
          ++refused_locally;  // never leaves the client: the JSON boundary refused it
          return;
        }
        request.id = "hostile-" + std::to_string(i);
        ++sent;
        auto reply = hostile->Call<Q>(request, 60s);
        ASSERT_TRUE(reply) << type << " got no reply: " << text.substr(0, 300);
        EXPECT_EQ(reply->id, request.id);
        EXPECT_NE(reply->status, QueryStatus::kInternalError) << type << ": " << reply->message;
        ++answered;
      });
    }
    // After every batch: alive, memory bounded, and the probe answered as embedded, promptly.
    ASSERT_GT(server.pid(), 0);
    ASSERT_EQ(kill(server.pid(), 0), 0) << "cairnd died after batch " << start / kBatch << "\n" << server.output();
    const long rss = tools::RssKiB(server.pid());
    peak_kib = std::max(peak_kib, rss);
    EXPECT_LT(rss, 1536 * 1024) << "cairnd RSS " << rss << " KiB after batch " << start / kBatch;
    path.id = "probe-" + std::to_string(start);
    const auto t0 = std::chrono::steady_clock::now();
    auto reply = probe->Call<PathQuery>(path, 30s);
    const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    ASSERT_TRUE(reply) << reply.message();
    EXPECT_EQ(reply->status, QueryStatus::kOk);
    EXPECT_EQ(reply->length, expected.length);
    EXPECT_LT(seconds, cairn::testing::kUnderSanitizers ? 60.0 : 5.0) << "the probe waited behind the hostile batch";
  }
  EXPECT_EQ(answered, sent);
  std::cout << "hostile requests: " << requests.size() << " generated, " << refused_locally
            << " refused by the JSON boundary, " << sent << " sent over DDS, " << answered
            << " answered; cairnd peak RSS " << peak_kib / 1024 << " MiB\n";
  EXPECT_EQ(server.Stop(SIGTERM, 20s), 0) << server.output();
}

}  // namespace
}  // namespace cairn::services
