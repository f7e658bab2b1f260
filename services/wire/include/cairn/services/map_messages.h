#pragma once
// `map_query`: occupancy at a point, ray cast, occupied voxels in a box, a 2-D occupancy slice,
// map statistics (proto/cairn.idl MapQuery*). Embedded, `"map": "file.bt|.ot"` names the map;
// through cairnd the live map answers.
#include <Eigen/Core>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "cairn/perception/world_model.h"
#include "cairn/services/fields.h"
#include "cairn/services/stewart_messages.h"  // QueryStatus

namespace cairn::services {

/// A `box` answer lists at most this many voxels (one reply; the wire's bound on the sequence);
/// a box that holds more says so in the message.
inline constexpr size_t kMaxBoxVoxels = 100000;

/// A `slice` answer has at most this many cells (2000 x 2000; one byte each on the wire).
inline constexpr size_t kMaxSliceCells = 4000000;

struct MapQueryRequestMsg {
  std::string id;
  std::string kind;  // occupancy | raycast | box | slice | stats
  std::string map;   // embedded only
  Eigen::Vector3d point = Eigen::Vector3d::Zero(), direction = Eigen::Vector3d::UnitX();
  double max_range = 10;
  Eigen::Vector3d min = Eigen::Vector3d::Zero(), max = Eigen::Vector3d::Zero();
  double z = 0;
};

/// A map source without acknowledgements (cairnd --ros2's topics): what it received and what
/// became of it (the `stats` reply's `ingest`).
struct IngestCountsMsg {
  std::string source;    // "ros2"
  int64_t received = 0;  // messages (clouds, scans, ranges)
  int64_t applied = 0;   // accepted into the map
  int64_t rejected = 0;  // undecodable, or refused by the map (reason logged)
  int64_t no_transform = 0;  // waited for a transform that never came, then dropped
  int64_t overflow = 0;      // dropped unapplied: too many waiting (best-effort publishers)
  int64_t lost = 0;          // lost in DDS before cairnd had them (SampleLostStatus)
  int64_t transforms = 0;    // loaded from /tf and /tf_static
  int64_t maps_published = 0;
};

struct MapQueryReplyMsg : ReplyHeader {
  std::string kind;  // the request's: the JSON reply holds only the fields of that kind
  int occupancy = -1;
  double probability = 0.5;
  bool hit = false;
  Eigen::Vector3d hit_point = Eigen::Vector3d::Zero();
  std::vector<Eigen::Vector3d> voxels;
  perception::OccupancyGrid grid;
  perception::MapStats stats;
  std::vector<IngestCountsMsg> ingest;  // stats: cairnd's unacknowledged sources
  uint64_t seq = 0;
};

CAIRN_FIELDS(MapQueryRequestMsg) {
  CAIRN_FIELD(id);
  CAIRN_FIELD(kind, Required());
  CAIRN_FIELD_JSON_ONLY(map);
  CAIRN_FIELD(point);
  CAIRN_FIELD(direction);
  CAIRN_FIELD(max_range);
  CAIRN_FIELD(min);
  CAIRN_FIELD(max);
  CAIRN_FIELD(z);
}

/// JSON: an object `grid`; IDL: grid_x0 ... and the cells as `grid`, in the reply itself.
CAIRN_FIELDS(perception::OccupancyGrid) {
  CAIRN_FIELD_IDL(x0, x0, grid_x0);
  CAIRN_FIELD_IDL(y0, y0, grid_y0);
  CAIRN_FIELD_IDL(resolution, resolution, grid_resolution);
  CAIRN_FIELD_IDL(width, width, grid_width);
  CAIRN_FIELD_IDL(height, height, grid_height);
  CAIRN_FIELD_IDL(data, data, grid, MaxSize(static_cast<int>(kMaxSliceCells)));
}
/// JSON: an object `stats`; IDL: its members in the reply itself.
CAIRN_FIELDS(perception::MapStats) {
  CAIRN_FIELD(resolution);
  CAIRN_FIELD(nodes);
  CAIRN_FIELD(leaves);
  CAIRN_FIELD(occupied_leaves);
  CAIRN_FIELD(free_leaves);
  CAIRN_FIELD(memory_bytes);
  CAIRN_FIELD(min);
  CAIRN_FIELD(max);
  CAIRN_FIELD(craters);
}
CAIRN_FIELDS(IngestCountsMsg) {
  CAIRN_FIELD(source);
  CAIRN_FIELD(received);
  CAIRN_FIELD(applied);
  CAIRN_FIELD(rejected);
  CAIRN_FIELD(no_transform);
  CAIRN_FIELD(overflow);
  CAIRN_FIELD(lost);
  CAIRN_FIELD(transforms);
  CAIRN_FIELD(maps_published);
}
CAIRN_FIELDS(MapQueryReplyMsg) {
  CAIRN_REPLY_HEADER_FIELDS();
  CAIRN_FIELD(kind, OmitEmpty());
  // Each kind's own fields only: a raycast reply used to carry "occupancy": -1, "probability":
  // 0.5 and an all-zero stats block beside "hit an occupied voxel".
  CAIRN_FIELD(occupancy, WrittenIf(self.kind == "occupancy"));
  CAIRN_FIELD(probability, WrittenIf(self.kind == "occupancy"));
  CAIRN_FIELD(hit, WrittenIf(self.kind == "raycast"));
  CAIRN_FIELD(hit_point, WrittenIf(self.hit));
  CAIRN_FIELD(voxels, WrittenIf(self.kind == "box") | MaxSize(static_cast<int>(kMaxBoxVoxels)));
  CAIRN_FIELD_IDL_FLAT(grid, grid, WrittenIf(self.grid.width > 0));
  CAIRN_FIELD_IDL_FLAT(stats, stats, WrittenIf(self.kind == "stats"));
  CAIRN_FIELD(ingest, WrittenIf(!self.ingest.empty()) | MaxSize(16));
  CAIRN_FIELD(seq);
}

CAIRN_NAMED_JSON_CODECS(MapQuery)

/// Bytes carried as they are: an IDL `sequence<octet>`, a base64 string (RFC 4648, padded) in
/// JSON.
struct ByteString {
  std::string bytes;
};

/// `map`: the whole map as one binary OctoMap stream, as octomap_server's `octomap_binary`
/// service answers (octomap_msgs/Octomap: id "OcTree", resolution, binary, data), with the
/// sequence number of the last sensor sample in it. Embedded, `"map": "file.bt|.ot"` names the
/// map; through cairnd the live map answers.
struct MapRequestMsg {
  std::string id;
  std::string map;  // embedded only
};
struct MapReplyMsg : ReplyHeader {
  std::string tree_id;  // "OcTree" (OctoMap's class id of the stream)
  double resolution = 0;
  bool binary = true;   // maximum-likelihood binary stream (OcTree::writeBinary), as `.bt` holds
  ByteString data;      // the stream itself: `data` written to a file is a .bt file
  uint64_t seq = 0;     // the last sensor sample applied (cairnd); 0 embedded
};

CAIRN_FIELDS(MapRequestMsg) {
  CAIRN_FIELD(id);
  CAIRN_FIELD_JSON_ONLY(map);
}
CAIRN_FIELDS(MapReplyMsg) {
  CAIRN_REPLY_HEADER_FIELDS();
  CAIRN_FIELD(tree_id);
  CAIRN_FIELD(resolution);
  CAIRN_FIELD(binary);
  CAIRN_FIELD(data);
  CAIRN_FIELD(seq);
}
CAIRN_NAMED_JSON_CODECS(Map)

}  // namespace cairn::services
