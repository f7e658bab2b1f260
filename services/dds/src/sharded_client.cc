#include "cairn/services/sharded_client.h"

#include <future>

#include "cairn/services/sensor_log.h"

namespace cairn::services {

Result<std::unique_ptr<ShardedClient>> ShardedClient::Create(RegionTable table, const DdsConfig& base) {
  auto out = std::unique_ptr<ShardedClient>(new ShardedClient(std::move(table)));
  for (const auto& region : out->table_.regions()) {
    DdsConfig config = base;
    config.partitions.push_back(RegionTable::Partition(region.name));
    config.participant_name = base.participant_name + "-" + region.name;
    auto client = DdsClient::Create(config);
    if (!client) return Error{"shard " + region.name + ": " + client.message()};
    out->clients_.push_back(std::move(*client));
  }
  return out;
}

ShardedClient::~ShardedClient() = default;

std::vector<int> ShardedClient::Route(const SensorSample& s) const {
  if (s.kind == SampleKind::kCraters) {
    std::vector<int> all;
    for (int i = 0; i < shards(); ++i) all.push_back(i);
    return all;
  }
  std::vector<int> owners;
  if (ValidateSample(s, table_.resolution()).ok())
    if (auto update = SampleUpdate(s, routing_map_)) owners = table_.OwnersOf(*update);
  if (owners.empty()) owners = {0};
  return owners;
}

Result<MapQueryReplyMsg> ShardedClient::MapQuery(const MapQueryRequestMsg& request, std::chrono::milliseconds timeout) {
  const std::vector<int> asked = ShardsFor(table_, request);
  std::vector<std::future<Result<MapQueryReplyMsg>>> calls;
  for (int region : asked)
    calls.push_back(std::async(std::launch::async, [this, region, &request, timeout] {
      return clients_[static_cast<size_t>(region)]->Call<MapQueryQuery>(request, timeout);
    }));
  std::vector<std::pair<int, MapQueryReplyMsg>> replies;
  std::string missing;
  for (size_t k = 0; k < calls.size(); ++k) {
    auto reply = calls[k].get();
    const auto& name = table_.regions()[static_cast<size_t>(asked[k])].name;
    if (!reply) missing += (missing.empty() ? "" : "; ") + ("shard " + name + ": " + reply.message());
    else replies.emplace_back(asked[k], std::move(*reply));
  }
  if (!missing.empty()) return Error{missing};
  return MergeShardReplies(table_, request, replies);
}

}  // namespace cairn::services
