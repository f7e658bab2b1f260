#pragma once
// Cairn's 3-D world model: an OctoMap occupancy octree (Hornung et al.) fused from range sensors,
// plus the crater polygons of the foundation issue as a 2-D layer and as occupied columns.
// OctoMap stays behind this interface (one translation unit includes it).
#include <Eigen/Core>
#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "cairn/common/result.h"
#include "cairn/geometry/polygon.h"

namespace cairn::perception {

/// Per-sensor inverse model (OctoMap's log-odds update). Defaults are OctoMap's.
struct SensorModel {
  double prob_hit = 0.7, prob_miss = 0.4;
  double clamp_min = 0.1192, clamp_max = 0.971;
  bool operator==(const SensorModel& o) const {
    return prob_hit == o.prob_hit && prob_miss == o.prob_miss && clamp_min == o.clamp_min && clamp_max == o.clamp_max;
  }
  bool operator!=(const SensorModel& o) const { return !(*this == o); }
};
Status ValidateSensorModel(const SensorModel& m);

enum class Occupancy { kUnknown = -1, kFree = 0, kOccupied = 1 };

struct MapStats {
  double resolution = 0;
  size_t nodes = 0, leaves = 0, occupied_leaves = 0, free_leaves = 0;
  size_t memory_bytes = 0;
  Eigen::Vector3d min = Eigen::Vector3d::Zero(), max = Eigen::Vector3d::Zero();
  int craters = 0;
};

/// 2-D occupancy slice like nav_msgs/OccupancyGrid: row-major from (x0, y0), -1 unknown, 0..100.
struct OccupancyGrid {
  double x0 = 0, y0 = 0, resolution = 0;
  int width = 0, height = 0;
  std::vector<int8_t> data;
};

/// One leaf of the map as OctoMap's leaf iterator gives it (crater columns composed in).
struct LeafView {
  Eigen::Vector3d center = Eigen::Vector3d::Zero();
  double size = 0;  // [m] edge length: resolution * 2^(16 - depth)
  int depth = 16;
  bool occupied = false;
};

/// A changed voxel (incremental map updates, like octomap_msgs updates).
struct VoxelChange {
  Eigen::Vector3d center;
  float log_odds;
};

/// One reading's effect on the tree: the key sets of OctoMap's computeUpdate as Morton codes
/// (the 16-bit key coordinates interleaved, x lowest; sorted, so every subtree of the octree is one
/// contiguous run), free and occupied disjoint (occupied wins within a reading), and the sensor
/// model that applies them. Computing it needs only the resolution, so a reading can be turned
/// into an update anywhere — on another MPI rank (`cairn build-map --mpi`) — and applied later.
struct VoxelUpdate {
  std::vector<uint64_t> free, occupied;
  SensorModel model;
};

/// One leaf of the octree: its key's Morton code, its depth (16 = a voxel) and its log-odds.
struct OctreeLeaf {
  uint64_t code = 0;
  int depth = 16;
  float log_odds = 0;
};

/// The Morton code of the subtree at `depth` (0..16) that holds the voxel with code `code`.
inline uint64_t SubtreeOf(uint64_t code, int depth) { return code >> (3 * (16 - depth)); }

/// Tiles (subtrees at a fixed key depth, `cairn build-map --mpi`, sharded cairnd): the metric box
/// [lo, hi) of tile `tile` at `depth` in a map of `resolution` (OctoMap keys are centred at 2^15).
std::pair<Eigen::Vector3d, Eigen::Vector3d> TileBox(uint64_t tile, int depth, double resolution);
/// The Morton code of the voxel holding `p_W` (OctoMap's coordToKey), or nothing outside the
/// tree's addressable cube or for a non-finite point.
std::optional<uint64_t> VoxelCodeOf(const Eigen::Vector3d& p_W, double resolution);

class WorldModel {
 public:
  explicit WorldModel(double resolution = 0.1, SensorModel model = {});
  ~WorldModel();
  WorldModel(WorldModel&&) noexcept;
  WorldModel& operator=(WorldModel&&) noexcept;

  double resolution() const;
  const SensorModel& sensor_model() const;

  /// Point cloud from `origin` (OctoMap's insertPointCloud semantics: rays clear free space,
  /// endpoints are occupied, occupied wins within one cloud; max_range < 0: unlimited). `fast`
  /// uses Cairn's insertion (two threads, sorted keys, lazy inner updates) with the same
  /// resulting occupancy; false calls OctoMap's own insertPointCloud.
  /// Invalid input (non-finite origin or points, > 50 million points) is refused with a message
  /// and the map stays as it was. The last `ground` points are ground (octomap_server's
  /// filter_ground_plane): the rays to them clear, they are not occupied (Cairn's insertion only;
  /// OctoMap's insertPointCloud has no such points).
  Status InsertPointCloud(const std::vector<Eigen::Vector3d>& points_W,
                          const Eigen::Vector3d& origin_W, double max_range = -1,
                          bool fast = true, const SensorModel* model = nullptr, size_t ground = 0);

  /// InsertPointCloud's work in two halves: the update (validated as InsertPointCloud does; the
  /// map is not touched), then applying it. Insert = Apply(Compute), bit for bit.
  Status ComputePointCloudUpdate(const std::vector<Eigen::Vector3d>& points_W,
                                 const Eigen::Vector3d& origin_W, double max_range,
                                 VoxelUpdate* update, const SensorModel* model = nullptr, size_t ground = 0) const;
  /// InsertPointCloud's refusals alone (cheap: no ray is cast).
  Status ValidatePointCloud(const std::vector<Eigen::Vector3d>& points_W,
                            const Eigen::Vector3d& origin_W, double max_range) const;
  /// UpdateVoxels' update: voxels outside the map's extent dropped, occupied wins.
  VoxelUpdate ComputeVoxelUpdate(const std::vector<Eigen::Vector3d>& free_W,
                                 const std::vector<Eigen::Vector3d>& occupied_W, const SensorModel& model) const;
  /// Applies an update (codes sorted and disjoint, as the Compute functions make them): OctoMap's
  /// updateNode on every key, inner nodes updated, the tree pruned.
  void ApplyUpdate(const VoxelUpdate& update);

  /// OctoMap ScanGraph log (.graph), inserted as graph2tree does: each scan transformed by its
  /// pose, sensor origin at the pose, insertPointCloud per scan. `progress(done, total)` is called
  /// after every scan. Returns the number of scans inserted, or an error (the map then holds the
  /// scans inserted before the failure).
  Result<int> InsertScanGraph(const std::string& path, double max_range, bool fast,
                                     const std::function<void(int, int)>& progress);

  /// Explicit per-voxel updates (sensor models that are not point clouds: sonar cones, skins).
  void UpdateVoxels(const std::vector<Eigen::Vector3d>& free_W, const std::vector<Eigen::Vector3d>& occupied_W,
                    const SensorModel& model);

  /// Crater polygons (validated): kept as a 2-D layer and written into the map as occupied
  /// columns from z = -depth to 0.
  Status SetCraters(const std::vector<geometry::Ring>& craters, double depth = 0.5);
  bool InCrater(geometry::Vec2 p) const;
  /// The crater layer after loading a snapshot: polygons and column bookkeeping, the tree as is.
  void RestoreCraterLayer(const std::vector<geometry::Ring>& craters, double depth);
  /// A shard of a sharded world keeps only the crater-column voxels it owns (`owned` of a voxel
  /// centre; docs/scale.md), like its sensor voxels: every shard kept every column, so merged
  /// `stats` counted each column once per shard. Unset: all of them. Set before the craters.
  void SetCraterColumnOwner(std::function<bool(const Eigen::Vector3d&)> owned);
  const std::vector<geometry::Ring>& craters() const;
  double crater_depth() const;

  Occupancy At(const Eigen::Vector3d& p_W, double* probability = nullptr) const;
  /// First occupied voxel centre along the ray within max_range (unknown space passes).
  std::optional<Eigen::Vector3d> CastRay(const Eigen::Vector3d& origin, const Eigen::Vector3d& direction,
                                         double max_range) const;
  std::vector<Eigen::Vector3d> OccupiedInBox(const Eigen::Vector3d& min_W, const Eigen::Vector3d& max_W,
                                             size_t limit = 1000000) const;
  /// Horizontal slice at height z over the box, cells of the map resolution.
  OccupancyGrid Slice(double z, double x0, double y0, double x1, double y1) const;
  MapStats Stats() const;

  /// Every leaf of the tree with the crater columns composed in, in OctoMap's leaf order.
  void ForEachLeaf(const std::function<void(const LeafView&)>& f) const;
  /// Every occupied leaf centre (for export) with its size.
  std::vector<std::pair<Eigen::Vector3d, double>> OccupiedLeaves() const;
  /// Occupied leaves (centre, edge length) of the sensor layer only — no crater columns — that
  /// overlap the box [lo, hi]; infinite bounds mean "the whole map" along that axis.
  std::vector<std::pair<Eigen::Vector3d, double>> SensorOccupiedLeaves(const Eigen::Vector3d& lo,
                                                                       const Eigen::Vector3d& hi) const;
  /// Change tracking (off by default: it costs a hash-map entry per touched voxel). When on,
  /// TakeChanges returns the leaves changed since the last call (incremental map updates).
  void EnableChangeTracking(bool on);
  std::vector<VoxelChange> TakeChanges();

  /// Files and streams hold the sensor tree with the crater columns written in.
  Status WriteBinary(const std::string& path) const;  // .bt
  Status WriteFull(const std::string& path) const;    // .ot
  std::string BinaryBytes() const;                                      // .bt stream
  std::string FullBytes() const;  // .ot stream of the sensor tree only (snapshots; craters apart)
  /// OcTree::writeData of the tree with the crater columns composed in: the .ot stream's data
  /// part, what octomap_msgs' fullMapToMsg puts in Octomap.data.
  std::string FullData() const;
  static Result<WorldModel> FromFullBytes(const std::string& bytes);
  static Result<WorldModel> Read(const std::string& path);  // .bt or .ot
  static Result<WorldModel> FromBinaryBytes(const std::string& bytes);

  /// The sensor tree's leaves (no crater columns), in OctoMap's leaf-iterator order.
  std::vector<OctreeLeaf> Leaves() const;
  /// Adds leaves of maps that cover disjoint subtrees (tiles of one map built apart), then makes
  /// inner nodes the maximum of their children and prunes, as OctoMap keeps a tree: leaves of
  /// all tiles added to an empty map give the map built in one piece, node for node. A leaf that
  /// overlaps one already present is an error naming it (the map is then partly merged).
  Status AddLeaves(const std::vector<OctreeLeaf>& leaves);

  /// Compares the occupancy of every voxel (unknown / free / occupied, and the log-odds within
  /// `tolerance`) with another map of the same resolution; `diff` names the first difference.
  bool SameOccupancy(const WorldModel& other, double tolerance, std::string* diff) const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace cairn::perception
