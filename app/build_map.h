#pragma once
// `cairn build-map` and `cairn map-merge`: offline map building. build_map.cc is linked by the
// lean `cairn` front (OctoMap and the sensor log only: no DDS, PCL, MPI, OMPL or CGAL) and by
// cairn-tools, which adds the MPI build and map-merge (build_map_mpi.cc) and PCL's filters.
#include <Eigen/Core>
#include <limits>
#include <nlohmann/json_fwd.hpp>
#include <optional>
#include <string>
#include <vector>

#include "cairn/common/result.h"
#include "cairn/perception/ground_filter.h"
#include "cairn/perception/world_model.h"

namespace CLI {
class App;
}

namespace cairn::app {

struct BuildMapArgs {
  // .graph | .cairnlog | point cloud (.pcd .ply .xyz .txt .dat, .bz2), inserted in this order;
  // or ROS 1 bags (.bag), read together in record-time order
  std::vector<std::string> inputs;
  std::string out = "map.bt";  // .bt or .ot
  bool out_given = false;      // --out on the command line (with --tiles: also write the gathered map)
  double resolution = 0.1;
  std::string origin = "0,0,0";  // sensor origin for a single point cloud
  double max_range = -1;
  bool plain = false;         // OctoMap's insertPointCloud instead of Cairn's insertion
  bool quiet = false;         // no progress bar
  // PCL clean-up of a single point cloud before insertion (0: off).
  double voxel = 0;
  int outlier_k = 0;
  double outlier_std = 1.0;
  // --mpi (under mpirun): readings dealt out to ranks, updates routed to the owners of tiles.
  bool mpi = false;
  int tile_depth = 10;   // key depth of a tile: a tile is a whole subtree of 2^(16 - depth) voxels a side
  int batch = 8;         // readings per routing round (MPI_Alltoallv)
  std::string tiles;     // directory: one .ot per tile + index.json instead of one gathered map
  // ROS bags (docs/ros.md): the topics to read (empty: every PointCloud2 / LaserScan topic), the
  // fixed frame (empty: map, else odom) and how far past its newest transform a sample may lie.
  std::vector<std::string> topics;
  std::string fixed_frame;
  double tf_tolerance = 0;
  // octomap_server's pointcloud_min_z / pointcloud_max_z [m], in the fixed frame (bags only).
  double min_z = -std::numeric_limits<double>::infinity();
  double max_z = std::numeric_limits<double>::infinity();
  // octomap_server's sensor_model.{hit,miss,min,max}: the inverse sensor model of the point clouds,
  // graphs and bag samples read (OctoMap's by default). A Cairn log's clouds carry their own.
  perception::SensorModel sensor_model;
  // octomap_server's filter_ground_plane, base_frame_id and ground_filter.* (bags only; the z band
  // then applies in the base frame).
  bool filter_ground = false;
  std::string base_frame = "base_footprint";
  perception::GroundFilterOptions ground;
};
int RunBuildMap(const BuildMapArgs& args);
/// build-map --mpi (build_map_mpi.cc, the cairn_app_build_map_mpi library).
int RunBuildMapMpi(const BuildMapArgs& args);
/// RunBuildMap hands --mpi to the function set here (cairn-tools sets RunBuildMapMpi; the lean
/// `cairn` front links no MPI and hands such builds to cairn-tools).
using MpiBuild = int (*)(const BuildMapArgs& args);
void SetMpiBuild(MpiBuild build);
/// build-map of ROS bags (build_map_bags.cc, the cairn_app_build_map_bags library): the bags'
/// samples into `map`, what was read into `report`; *status 2 when the bags hold nothing to read.
Status BuildFromBags(const BuildMapArgs& args, perception::WorldModel* map, nlohmann::json* report, int* status);
/// RunBuildMap hands bags to the function set here (cairn-tools sets BuildFromBags; the lean front
/// hands a build with bags to cairn-tools, see HasBagInputs).
using BagBuild = Status (*)(const BuildMapArgs& args, perception::WorldModel* map, nlohmann::json* report, int* status);
void SetBagBuild(BagBuild build);
bool IsBagPath(const std::string& path);
/// `cairn bag-info BAG`: topics, types, counts, time range and TF tree, as `rosbag info` shows.
int RunBagInfo(const std::string& path);
bool HasBagInputs(const BuildMapArgs& args);
/// The point cloud input as build-map inserts it (read, then PCL clean-up when asked); `filtered`
/// gets the filter's counts.
Result<std::vector<Eigen::Vector3d>> ReadCloudInput(const BuildMapArgs& a, const std::string& path,
                                                           nlohmann::json* filtered);

/// PCL's clean-up of a point cloud (cairn-tools sets it; the lean `cairn` front has no PCL and
/// hands a build that asks for it to cairn-tools, see NeedsCloudFilter).
using CloudFilter = Status (*)(const BuildMapArgs& a, std::vector<Eigen::Vector3d>* points, nlohmann::json* counts);
void SetCloudFilter(CloudFilter filter);
bool NeedsCloudFilter(const BuildMapArgs& a);

/// The build-map subcommand with every option (both executables parse it the same way).
CLI::App* AddBuildMapCommand(CLI::App& app, BuildMapArgs* args);
bool EndsWith(const std::string& s, const std::string& suffix);
std::optional<Eigen::Vector3d> ParseOrigin(const std::string& text);
nlohmann::json StatsJson(const perception::MapStats& s);

// `cairn map-merge INDEX.json --out FILE`: the tiles of build-map --tiles as one map.
struct MapMergeArgs {
  std::string index, out = "map.bt";
};
int RunMapMerge(const MapMergeArgs& args);

}  // namespace cairn::app
