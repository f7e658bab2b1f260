#include "db3_reader.h"

#include <sqlite3.h>

#include <map>
#include <memory>

namespace cairn::bags::detail {
namespace {

struct Topic {
  std::string name, type, encoding;
};

std::string Text(sqlite3_stmt* st, int column) {
  const unsigned char* t = sqlite3_column_text(st, column);
  return t ? reinterpret_cast<const char*>(t) : "";
}

}  // namespace

Status ForEachDb3Message(const std::string& path, const std::function<Status(const Db3Message&)>& visit) {
  sqlite3* raw = nullptr;
  // Read-only and immutable: no journal, no lock file beside someone's bag.
  const std::string uri = "file:" + path + "?immutable=1";
  if (sqlite3_open_v2(uri.c_str(), &raw, SQLITE_OPEN_READONLY | SQLITE_OPEN_URI, nullptr) != SQLITE_OK) {
    const std::string why = raw ? sqlite3_errmsg(raw) : "out of memory";
    sqlite3_close(raw);
    return Error{path + ": not a readable SQLite bag: " + why};
  }
  std::unique_ptr<sqlite3, decltype(&sqlite3_close)> db(raw, sqlite3_close);
  auto prepare = [&](const char* sql) -> Result<std::unique_ptr<sqlite3_stmt, decltype(&sqlite3_finalize)>> {
    sqlite3_stmt* st = nullptr;
    if (sqlite3_prepare_v2(db.get(), sql, -1, &st, nullptr) != SQLITE_OK)
      return Error{path + ": not a rosbag2 SQLite bag (" + sqlite3_errmsg(db.get()) + ")"};
    return std::unique_ptr<sqlite3_stmt, decltype(&sqlite3_finalize)>(st, sqlite3_finalize);
  };
  std::map<int64_t, Topic> topics;
  {
    auto prepared = prepare("SELECT id, name, type, serialization_format FROM topics");
    if (!prepared) return prepared.error();
    sqlite3_stmt* st = prepared.value().get();
    int rc;
    while ((rc = sqlite3_step(st)) == SQLITE_ROW)
      topics[sqlite3_column_int64(st, 0)] = {Text(st, 1), Text(st, 2), Text(st, 3)};
    if (rc != SQLITE_DONE) return Error{path + ": reading its topics: " + sqlite3_errmsg(db.get())};
  }
  auto prepared = prepare("SELECT topic_id, timestamp, data FROM messages ORDER BY timestamp");
  if (!prepared) return prepared.error();
  sqlite3_stmt* st = prepared.value().get();
  int rc;
  while ((rc = sqlite3_step(st)) == SQLITE_ROW) {
    auto topic = topics.find(sqlite3_column_int64(st, 0));
    if (topic == topics.end())
      return Error{path + ": a message of topic id " + std::to_string(sqlite3_column_int64(st, 0)) +
                   ", which the topics table does not hold"};
    const auto* data = static_cast<const uint8_t*>(sqlite3_column_blob(st, 2));
    const int size = sqlite3_column_bytes(st, 2);
    const int64_t t = sqlite3_column_int64(st, 1);
    CAIRN_RETURN_IF_ERROR(visit({topic->second.name, topic->second.type, topic->second.encoding, data,
                                 static_cast<size_t>(size), t > 0 ? static_cast<uint64_t>(t) : 0}));
  }
  if (rc != SQLITE_DONE) return Error{path + ": reading its messages: " + sqlite3_errmsg(db.get())};
  return Status();
}

}  // namespace cairn::bags::detail
