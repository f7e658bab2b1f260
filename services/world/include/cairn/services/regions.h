#pragma once
// A sharded live world (docs/scale.md): several cairnd, each owning the tiles of one region. A
// tile is an OctoMap subtree at a fixed key depth (the tiles of `cairn build-map --mpi`); a
// region is a box, and owns every tile whose centre it holds (the first such region in the
// table; a tile that no box holds belongs to the last region, so every voxel has exactly one
// owner). Tile-sized boxes keep a region a union of whole subtrees.
//
// regions.json:
//   {"resolution": 0.1, "tile_depth": 10,
//    "regions": [{"name": "west", "max": [0, 1e9, 1e9]}, {"name": "east"}]}
// `min`/`max` default to the whole map along each axis. Each region is served by the cairnd
// started with `--regions regions.json --shard NAME`, on DDS partition "region/NAME".
#include <Eigen/Core>
#include <cstdint>
#include <string>
#include <vector>

#include "cairn/common/result.h"
#include "cairn/perception/world_model.h"
#include "cairn/services/status.h"

namespace cairn::services {

struct Region {
  std::string name;
  Eigen::Vector3d min = Eigen::Vector3d::Constant(-1e300), max = Eigen::Vector3d::Constant(1e300);
};

class RegionTable {
 public:
  /// Parses and validates (names unique and plain, boxes ordered and finite where given,
  /// tile_depth 1..16, resolution as a map's); the message names the problem.
  static Result<RegionTable> FromJson(const std::string& text);
  static Result<RegionTable> Load(const std::string& path);

  double resolution() const { return resolution_; }
  int tile_depth() const { return tile_depth_; }
  const std::vector<Region>& regions() const { return regions_; }
  /// The index of region `name`, or -1.
  int IndexOf(const std::string& name) const;
  /// DDS partition of a region's shard.
  static std::string Partition(const std::string& name) { return "region/" + name; }

  /// The owner of a tile (Morton code at tile_depth), of a voxel's Morton code, of a point.
  int OwnerOfTile(uint64_t tile) const;
  int OwnerOfCode(uint64_t code) const { return OwnerOfTile(perception::SubtreeOf(code, tile_depth_)); }
  /// -1 outside the map's addressable cube.
  int OwnerOfPoint(const Eigen::Vector3d& p_W) const;
  /// Owners of the codes of an update (sorted, unique): the shards a sensor reading must go to.
  std::vector<int> OwnersOf(const perception::VoxelUpdate& update) const;
  /// Owners of every tile that meets the box [lo, hi] (sorted, unique): the shards a box or slice
  /// query must ask. Every region when the box spans more than `max_tiles` tiles.
  std::vector<int> OwnersOfBox(const Eigen::Vector3d& lo, const Eigen::Vector3d& hi, int64_t max_tiles = 1 << 16) const;
  /// Drops the codes of `update` that region `region` does not own (codes stay sorted).
  void KeepOwned(int region, perception::VoxelUpdate* update) const;

 private:
  double resolution_ = 0.1;
  int tile_depth_ = 10;
  std::vector<Region> regions_;
};

}  // namespace cairn::services
