// Docs that match (issue "First contact", item 7): every request block of docs/queries.md is run
// embedded, as `cairn query` runs it, and every field of the reply block documented after it must
// be the program's (strings and booleans exactly, numbers to 1e-3 + 1e-6|x|, arrays of the same
// length, objects may show a subset of their keys).
#include <gtest/gtest.h>

#include <fstream>
#include <nlohmann/json.hpp>
#include <regex>
#include <sstream>

#include "cairn/services/handlers.h"
#include "cairn/services/json_codec.h"
#include "cairn/services/query_registry.h"
#include "cairn/services/world.h"
#include "cairn/sim/runway.h"
#include "runway_files.h"

namespace cairn::services {
namespace {

using nlohmann::json;

struct Block {
  std::string info;  // the fence's info string: "json", "json reply", "jsonc", ...
  std::string text;
  int line = 0;
};

std::vector<Block> FencedBlocks(const std::string& path) {
  std::ifstream in(path);
  std::vector<Block> out;
  std::string line;
  int n = 0;
  Block* open = nullptr;
  while (std::getline(in, line)) {
    ++n;
    if (line.rfind("```", 0) == 0) {
      if (open) {
        open = nullptr;
      } else {
        out.push_back({line.substr(3), "", n});
        open = &out.back();
      }
      continue;
    }
    if (open) open->text += line + "\n";
  }
  return out;
}

// Every leaf the documented reply shows, compared with the actual reply at the same place.
void ExpectShown(const json& doc, const json& actual, const std::string& at, int* leaves) {
  if (doc.is_object()) {
    ASSERT_TRUE(actual.is_object()) << at << ": documented an object, the program gives " << actual.dump();
    for (auto it = doc.begin(); it != doc.end(); ++it) {
      ASSERT_TRUE(actual.contains(it.key())) << at << "/" << it.key() << " is documented but not in the reply";
      ExpectShown(it.value(), actual[it.key()], at + "/" + it.key(), leaves);
    }
    return;
  }
  if (doc.is_array()) {
    ASSERT_TRUE(actual.is_array()) << at << ": documented an array, the program gives " << actual.dump();
    ASSERT_EQ(doc.size(), actual.size()) << at << ": documented length differs";
    for (size_t i = 0; i < doc.size(); ++i) ExpectShown(doc[i], actual[i], at + "/" + std::to_string(i), leaves);
    return;
  }
  ++*leaves;
  if (doc.is_number()) {
    ASSERT_TRUE(actual.is_number()) << at << ": documented " << doc << ", the program gives " << actual;
    const double d = doc.get<double>(), a = actual.get<double>();
    EXPECT_LE(std::abs(d - a), 1e-3 + 1e-6 * std::abs(d)) << at << ": documented " << doc << ", the program gives "
                                                          << geometry::FullPrecision(a);
    return;
  }
  EXPECT_EQ(doc, actual) << at;
}

TEST(DocsQueries, EveryRequestRunsAndEveryDocumentedReplyIsTheProgramsAnswer) {
  const std::string path = std::string(CAIRN_SOURCE_DIR) + "/docs/queries.md";
  const auto blocks = FencedBlocks(path);
  auto runway = app::LoadRunway(app::DefaultRunwayDir());
  ASSERT_TRUE(runway) << runway.message();
  World world;  // the CLI's world: the bundled runway
  ASSERT_TRUE(world.SetCraters(runway->craters, 1).ok());
  QueryContext context;
  context.world = &world;
  int requests = 0, replies = 0, leaves = 0;
  for (size_t b = 0; b < blocks.size(); ++b) {
    const Block& block = blocks[b];
    if (block.info != "json" && block.info != "json reply") continue;
    SCOPED_TRACE("docs/queries.md line " + std::to_string(block.line));
    const json doc = json::parse(block.text, nullptr, false);
    ASSERT_FALSE(doc.is_discarded()) << "a json block must be JSON (schemas with placeholders are jsonc)";
    if (block.info == "json reply") {
      ASSERT_GT(b, 0u);
      EXPECT_TRUE(json::parse(blocks[b - 1].text, nullptr, false).contains("type"))
          << "a reply block must follow its request block";
      continue;
    }
    if (!doc.is_object() || !doc.contains("type")) continue;  // other JSON (configs, shapes)
    ++requests;
    const std::string type = doc["type"].get<std::string>();
    std::optional<json> reply;
    const bool known = VisitQuery(type, [&](auto q) {
      using Q = decltype(q);
      typename Q::Request request;
      {
    const auto st = Q::ParseJson(block.text, &request);
    ASSERT_TRUE(st.ok()) << st.message();
  }
      // Through the registry as cairnd and `cairn query` answer: validated exactly once.
      const uint64_t before = detail::request_validations.load();
      reply = json::parse(Q::ToJson(Answer<Q>(request, context)));
      EXPECT_EQ(detail::request_validations.load(), before + 1) << type << ": validated more or less than once";
    });
    ASSERT_TRUE(known) << "unknown type " << type;
    ASSERT_TRUE(reply);
    EXPECT_EQ((*reply)["id"], doc.value("id", "")) << "the reply echoes the id";
    if (b + 1 < blocks.size() && blocks[b + 1].info == "json reply") {
      ++replies;
      ExpectShown(json::parse(blocks[b + 1].text), *reply, "", &leaves);
    }
  }
  // The page keeps its examples: a request per query family, most with their documented answer.
  EXPECT_GE(requests, 12);
  EXPECT_GE(replies, 10);
  std::printf("%d requests run, %d documented replies, %d fields checked\n", requests, replies, leaves);
}

}  // namespace
}  // namespace cairn::services
