#pragma once
// The client of a sharded world (docs/scale.md): one DdsClient per region, each on the region's
// DDS partition. Sensor samples are routed to the shards that own the tiles their rays touch
// (computed here, as the shard computes them: exact, no geometric over-approximation); map
// queries are fanned out to the shards they touch, in parallel, and merged into one answer.
#include <chrono>
#include <memory>
#include <vector>

#include "cairn/services/dds_client.h"
#include "cairn/services/regions.h"
#include "cairn/services/sharded_map_query.h"

namespace cairn::services {

class ShardedClient {
 public:
  /// One participant per region: `base` with the region's partition added.
  static Result<std::unique_ptr<ShardedClient>> Create(RegionTable table, const DdsConfig& base);
  ~ShardedClient();

  const RegionTable& table() const { return table_; }
  int shards() const { return static_cast<int>(clients_.size()); }
  DdsClient& shard(int region) { return *clients_.at(static_cast<size_t>(region)); }

  /// The shards a sample must reach: the owners of its update's tiles; every shard for a crater
  /// set (each keeps the crater layer); shard 0 for a sample that updates nothing or that the
  /// map refuses (its shard answers with the reason).
  std::vector<int> Route(const SensorSample& sample) const;

  /// map_query across the shards (ShardsFor, MergeShardReplies); an Error when a shard it needs
  /// does not answer in time (the error names it).
  Result<MapQueryReplyMsg> MapQuery(const MapQueryRequestMsg& request, std::chrono::milliseconds timeout);

 private:
  ShardedClient(RegionTable table) : table_(std::move(table)), routing_map_(table_.resolution()) {}
  RegionTable table_;
  perception::WorldModel routing_map_;  // an empty map: computes updates, never holds any
  std::vector<std::unique_ptr<DdsClient>> clients_;
};

}  // namespace cairn::services
