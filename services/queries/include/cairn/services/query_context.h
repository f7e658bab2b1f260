#pragma once
// What a query handler may read besides its request. Handlers never patch requests and never
// reach into the transport: cairnd and `cairn query` build a context and call the same handler.
#include <chrono>
#include <string>

#include "cairn/services/status.h"

namespace cairn::services {

class World;
class MapService;

struct QueryContext {
  /// The crater set and the tracks (cairnd's live world, or the CLI's runway). Thread-safe; its
  /// prepared-graph cache is the only state a query changes. Null: no world (requests must
  /// carry their craters; use_tracks sees no tracks).
  const World* world = nullptr;
  /// cairnd's live world map, read under its shared lock. Null: embedded, or cairnd --no-map.
  const MapService* map = nullptr;
  /// Embedded (`cairn query`): requests may name map files (`map`, `octree`) to read. In cairnd
  /// this is false: a served query never opens a path a client sends; only plain file names
  /// inside `maps_dir` (the operator's --maps-dir) are opened.
  bool open_client_files = true;
  std::string maps_dir;
  /// Time allowed for a request that gives no `deadline_ms` [ms]; 0: none (embedded default).
  int default_deadline_ms = 0;
  /// When the request arrived; deadlines count from here (cairnd: when the sample was received,
  /// so time spent queued counts too).
  std::chrono::steady_clock::time_point received = std::chrono::steady_clock::now();
};

/// The deadline of a request given its own `deadline_ms` (0: the context's default); max() when
/// neither sets one.
std::chrono::steady_clock::time_point Deadline(const QueryContext& context, int request_deadline_ms);

/// Resolves a map file named by a request under the context's policy: the path itself when
/// client files may be opened, else `maps_dir/name` for a plain name of a regular file inside it
/// (no '/', no "..", no symlink out). Returns the path or why not.
Result<std::string> ResolveMapFile(const QueryContext& context, const std::string& name);

}  // namespace cairn::services
