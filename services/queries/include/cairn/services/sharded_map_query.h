#pragma once
// map_query over a sharded world (docs/scale.md): which shards a request must ask, and their
// answers merged into the one answer an unsharded cairnd gives. Pure functions of the messages,
// so the merge is tested without DDS; cairn/services/sharded_client.h sends and waits.
#include <string>
#include <utility>
#include <vector>

#include "cairn/services/map_messages.h"
#include "cairn/services/regions.h"

namespace cairn::services {

/// Region indices to ask (sorted, unique; never empty): the owner of an occupancy point; the
/// owners of the tiles a box, a slice or a ray's segment meets; every region for stats.
std::vector<int> ShardsFor(const RegionTable& table, const MapQueryRequestMsg& request);

/// One answer from the shards' (region index, reply) pairs, each shard having answered for its own
/// tiles only: a box's voxels concatenated; a slice's cells each from the owner of the cell; a
/// ray's nearest hit; an occupancy from the point's owner; stats summed (nodes, leaves, memory)
/// with the bounds' union. `seq` is the largest shard sequence number (each shard numbers its
/// own samples). A shard that did not answer OK makes the answer its status, message prefixed
/// with the region's name.
MapQueryReplyMsg MergeShardReplies(const RegionTable& table, const MapQueryRequestMsg& request,
                                   const std::vector<std::pair<int, MapQueryReplyMsg>>& replies);

}  // namespace cairn::services
