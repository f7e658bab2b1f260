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
#include "cairn/services/stewart_messages.h"  // QueryStatus

namespace cairn::services {

struct MapQueryRequestMsg {
  std::string id;
  std::string kind;  // occupancy | raycast | box | slice | stats
  std::string map;   // embedded only
  Eigen::Vector3d point = Eigen::Vector3d::Zero(), direction = Eigen::Vector3d::UnitX();
  double max_range = 10;
  Eigen::Vector3d min = Eigen::Vector3d::Zero(), max = Eigen::Vector3d::Zero();
  double z = 0;
};

struct MapQueryReplyMsg {
  std::string id;
  QueryStatus status = QueryStatus::kInvalidRequest;
  std::string message;
  int occupancy = -1;
  double probability = 0.5;
  bool hit = false;
  Eigen::Vector3d hit_point = Eigen::Vector3d::Zero();
  std::vector<Eigen::Vector3d> voxels;
  perception::OccupancyGrid grid;
  perception::MapStats stats;
  uint64_t seq = 0;
};

bool ParseMapQueryRequest(std::string_view json, MapQueryRequestMsg* out, std::string* error);
std::string MapQueryReplyToJson(const MapQueryReplyMsg& reply);

}  // namespace cairn::services
