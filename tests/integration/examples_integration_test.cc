// Every request in docs/examples/ (acceptance of "One query, declared once"), driven by the query
// registry: it parses; its message survives message -> IDL -> message unchanged; the embedded
// reply survives reply -> IDL -> reply unchanged in its JSON form; and a real cairnd over DDS
// gives exactly the embedded reply. The map examples run against one map: the bundled drive log,
// built offline for the embedded side and replayed by cairnd from its --data-dir.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>

#include "common/files.h"
#include "common/status_testing.h"
#include "cairn/services/handlers.h"
#include "cairn/services/dds_client.h"
#include "cairn/services/detail/query_idl.h"
#include "cairn/services/json_codec.h"
#include "cairn/services/map_service.h"
#include "cairn/services/query_registry.h"
#include "cairn/testing/cairnd_process.h"
#include "cairn/testing/server.h"

namespace cairn::services {
namespace {

namespace fs = std::filesystem;
using namespace std::chrono_literals;

const std::string kExamples = std::string(CAIRN_SOURCE_DIR) + "/docs/examples";

// The request examples: every JSON file with a string "type" (the DDS profile files have none).
std::vector<std::string> RequestExamples() {
  std::vector<std::string> names;
  for (const auto& e : fs::directory_iterator(kExamples)) {
    if (e.path().extension() != ".json") continue;  // NOLINT
    const auto j = nlohmann::json::parse(cairn::testing::ReadFileBytes(e.path().string()), nullptr, false);
    if (j.is_object() && j.contains("type") && j["type"].is_string()) names.push_back(e.path().filename().string());
  }
  std::sort(names.begin(), names.end());
  return names;
}

// A domain no other test process is using (tests run side by side under ctest -j).
int TestDomain() {
  static const int domain = cairn::testing::FreeDomain();
  return domain;
}

// One cairnd (and one map) for every example: starting a server per example cost ~3 s each in
// Release and ~40 s under the sanitizers, most of the test command's time.
class ExamplesTest : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = ::testing::TempDir() + "/examples_" + std::to_string(getpid());
    fs::remove_all(dir_);
    fs::create_directories(dir_ + "/data");
    // One map for both sides: the bundled drive log.
    const std::string log = std::string(CAIRN_SOURCE_DIR) + "/data/world/sensors.cairnlog";
    fs::copy_file(log, dir_ + "/data/sensors.cairnlog");
    const auto built = BuildMapFromLog(log, &map_, nullptr);
    ASSERT_TRUE(built) << built.message();
    log_seq_ = static_cast<uint64_t>(built->applied);
    map_file_ = dir_ + "/world.bt";
    {
    const auto st = map_.WriteBinary(map_file_);
    ASSERT_TRUE(st.ok()) << st.message();
  }
    ASSERT_TRUE(server_.Start({"--domain", std::to_string(TestDomain()), "--data-dir", dir_ + "/data"}, 20s))
        << server_.output();
    DdsConfig config;
    config.domain_id = TestDomain();
    auto created = DdsClient::Create(config);
    ASSERT_TRUE(created) << created.message();
    client_ = std::move(*created);
    ASSERT_TRUE(cairn::testing::IsOk(client_->WaitForServer(15s)));
  }
  void TearDown() override {
    client_.reset();
    if (server_.pid() > 0) {
      EXPECT_EQ(server_.Stop(SIGTERM, 10s), 0) << server_.output();
    }
    fs::remove_all(dir_);
  }

  template <typename Q>
  void Check(const std::string& text) {
    typename Q::Request request;
    {
    const auto st = Q::ParseJson(text, &request);
    ASSERT_TRUE(st.ok()) << st.message();
  }
    // Message -> IDL -> message keeps everything the IDL carries.
    const auto idl = detail::ToIdl(request);
    EXPECT_TRUE(detail::ToIdl(detail::FromIdl(idl)) == idl) << "request IDL round trip";
    if constexpr (kJsonFromFields<typename Q::Request>) {
      // JSON -> message -> IDL -> message -> JSON is the identity (declared fields write the
      // request back; a JSON-only field such as an embedded query's map file is not on the wire).
      const std::string written = RequestFieldsToJson(request, Q::kName);
      typename Q::Request reread;
      ASSERT_TRUE(cairn::testing::IsOk(Q::ParseJson(written, &reread))) << "\n" << written;
      auto through_idl = detail::FromIdl(detail::ToIdl(reread));
      if constexpr (std::is_same_v<Q, PathQuery> || std::is_same_v<Q, MapQueryQuery> ||
                    std::is_same_v<Q, MapSnapshotQuery>)
        through_idl.map = reread.map;
      EXPECT_EQ(RequestFieldsToJson(through_idl, Q::kName), written) << "request JSON round trip";
    }
    // Embedded: the CLI's context (bundled runway, files allowed), the map examples on our map.
    World world;
    std::vector<geometry::Ring> craters;
    auto crater_file = ReadCraterFile(std::string(CAIRN_SOURCE_DIR) + "/data/runway/craters.json");
    ASSERT_TRUE(crater_file) << crater_file.message();
    craters = *crater_file;
    ASSERT_TRUE(world.SetCraters(craters, 1).ok());
    QueryContext context;
    context.world = &world;
    auto embedded_request = request;
    if constexpr (std::is_same_v<Q, PathQuery>) {
      if (!embedded_request.map.empty()) embedded_request.map = map_file_;
    }
    auto embedded = Answer<Q>(embedded_request, context);
    // The map examples: on the map as built in memory (a .bt file does not carry the crater
    // layer), at the sequence number cairnd reports after replaying the same log.
    if constexpr (std::is_same_v<Q, MapQueryQuery>) {
      embedded = HandleMapQuery(request, map_);
      embedded.seq = log_seq_;
    }
    if constexpr (std::is_same_v<Q, MapSnapshotQuery>) {
      embedded = HandleMap(request, map_);
      embedded.seq = log_seq_;
    }
    const std::string expected = Q::ToJson(embedded);
    EXPECT_EQ(Q::ToJson(detail::FromIdl(detail::ToIdl(embedded))), expected) << "reply IDL round trip";
    // cairnd over DDS: the same reply.
    auto remote = client_->template Call<Q>(request, 60s);
    ASSERT_TRUE(remote) << remote.message();
    if constexpr (std::is_same_v<Q, ArmPlanQuery>) {
      EXPECT_GT(remote->planning_time, 0.0);
      remote->planning_time = embedded.planning_time;  // a measurement, the one field that differs
    }
    EXPECT_EQ(Q::ToJson(*remote), expected);
  }

  std::string dir_, map_file_;
  perception::WorldModel map_{0.1};
  uint64_t log_seq_ = 0;
  testing::CairndProcess server_;
  std::unique_ptr<DdsClient> client_;
};

TEST_F(ExamplesTest, EachParsesRoundTripsAndCairndAgreesWithEmbedded) {
  const auto names = RequestExamples();
  ASSERT_GE(names.size(), QueryNames().size());
  for (const auto& name : names) {
    SCOPED_TRACE(name);  // a failure names its example
    const std::string text = cairn::testing::ReadFileBytes(kExamples + "/" + name);
    const auto type = RequestType(text);
    ASSERT_TRUE(type) << type.message();
    const bool known = VisitQuery(*type, [&](auto q) { Check<decltype(q)>(text); });
    EXPECT_TRUE(known) << "unknown type " << *type;
  }
}

// Every query in the registry has at least one example (so the test above covers all of them).
TEST(Examples, EveryRegisteredQueryHasAnExample) {
  std::set<std::string> covered;
  for (const auto& name : RequestExamples()) {
    if (auto type = RequestType(cairn::testing::ReadFileBytes(kExamples + "/" + name))) covered.insert(*type);
  }
  for (const auto& q : QueryNames()) EXPECT_TRUE(covered.count(q)) << "no docs/examples request of type " << q;
}

}  // namespace
}  // namespace cairn::services
