#pragma once
// cairnd's DDS side: one participant, a request/reply topic pair per query, and the crater set
// as keyed transient-local world state. Fast DDS types stay behind the pimpl.
#include <memory>
#include <set>
#include <string>

#include "cairn/common/result.h"
#include "cairn/services/dds_config.h"
#include "cairn/services/world.h"

namespace cairn::services {

class MapService;

struct ServerOptions {
  DdsConfig dds;
  int worker_threads = 2;
  std::string world_id = "runway";
  /// The world map fed by cairn/sensors/* and served on cairn/map, cairn/map_query and
  /// cairn/world/map_updates (not owned; nullptr: no world-map topics).
  MapService* map = nullptr;
  /// Directory of map files that queries may name (`octree`, `map`) by plain file name; empty:
  /// none. cairnd never opens a path a client sends.
  std::string maps_dir;
  /// Time a request may take when it gives no `deadline_ms` [ms], counted from its arrival
  /// (queueing included); past it the reply is TIMEOUT. 0: no default.
  int default_deadline_ms = 10000;
  /// Queries whose handler throws on purpose (testing the INTERNAL_ERROR path: `--inject-fault`).
  std::set<std::string> fault_queries;
  /// Queries whose handler runs 60 s and checks no deadline, like a library loop that never
  /// returns (testing the bounded stop: `--inject-stall`).
  std::set<std::string> stall_queries;
};

class DdsServer {
 public:
  /// Starts serving; an Error names the DDS entity that could not be created.
  static Result<std::unique_ptr<DdsServer>> Start(const ServerOptions& options, World& world);
  ~DdsServer();
  /// Publishes the world's current crater set on cairn/world/craters (transient local).
  bool PublishWorldCraters();
  /// Stops the workers and deletes all DDS entities. Idempotent.
  void Stop();
  uint64_t requests_served() const;

 private:
  struct Impl;
  explicit DdsServer(std::unique_ptr<Impl> impl);
  std::unique_ptr<Impl> impl_;
};

}  // namespace cairn::services
