#pragma once
// CLI commands of the world model: build-map, map-export, map-save, render --map, record, play.
#include <Eigen/Core>
#include <nlohmann/json_fwd.hpp>
#include <optional>
#include <string>
#include <vector>

#include "cairn/common/result.h"
#include "cairn/perception/world_model.h"
#include "cairn/services/dds_config.h"
#include "build_map.h"

namespace cairn::app {

/// build-map's point-cloud clean-up with PCL (voxel grid, statistical outliers), for SetCloudFilter.
Status PclCloudFilter(const BuildMapArgs& a, std::vector<Eigen::Vector3d>* points, nlohmann::json* counts);

struct MapExportArgs {
  std::string map;
  std::string pcd, ply;
};
int RunMapExport(const MapExportArgs& args);

struct RenderMapArgs {
  std::string map;
  double z = 0;
  std::string out_stem = "out/map_slice";
  bool top = false;  // top view: highest occupied voxel per column instead of a slice
  std::vector<double> z_band;  // top view: only voxels with LO <= z <= HI (empty: the whole map)
};
int RunRenderMap(const RenderMapArgs& args);

struct StereoArgs {
  std::string left, right, out = "out/disparity.pfm";
  bool write_disparity = true;  // false with --cloud and no --out: only what was asked is written
  int max_disparity = 64, window = 8;
  int threads = 1;  // 1 or 2: rows split between two threads (same disparities)
  double sigma = 1.0, epsilon = 1.0, threshold = 1.0;
  std::string ground_truth, mask;  // optional: Middlebury-style evaluation
  // Optional point cloud of the matches (left-camera frame: x right, y down, z forward).
  std::string cloud;                // .pcd or .ply
  double focal = 0, baseline = 0;   // pixels, metres: both needed for --cloud
  double cx = -1, cy = -1;          // principal point (default: image centre)
  double voxel = 0;                 // PCL voxel filter leaf [m] (0: off)
  int outlier_k = 0;                // PCL statistical outlier removal: neighbours (0: off)
  double outlier_std = 1.0;         // ... and the stddev multiplier
};
int RunStereo(const StereoArgs& args);

struct RecordArgs {
  std::string out = "out/recorded.cairnlog";
  double seconds = 10;
  int max_samples = 0;
};
int RunRecord(const RecordArgs& args, const services::DdsConfig& dds);

// `cairn map-save`: cairnd's live map into a .bt file (octomap_server's octomap_saver).
struct MapSaveArgs {
  std::string out;
  double timeout = 20;  // seconds for cairnd to be found and answer
};
int RunMapSave(const MapSaveArgs& args, const services::DdsConfig& dds);

// `cairn play`: a sensor log, ScanGraph or point cloud onto cairn/sensors/* (like a bag player).
struct PlayArgs {
  std::string input;             // .cairnlog | .graph | point cloud
  double rate = 1.0;             // time scale of the recorded stamps (0: as fast as acknowledged)
  bool loop = false;             // start over at the end until SIGINT/SIGTERM
  int rounds = 1;                // play the input this many times (a bounded --loop)
  std::string origin = "0,0,0";  // sensor origin of a single point cloud
  double max_range = -1;         // of a graph's or cloud's rays (-1: none)
  double ack_timeout = 10;       // seconds to wait for each acknowledgement
  double resend_after = 5;       // seconds before an unacknowledged sample is published again (same id)
  std::string world_id = "runway";  // key of crater sets (log records of craters)
  std::string regions;           // region table of a sharded world: each sample to the shards it touches
  int readers = 1;               // readers of each sensor topic to wait for (cairnd; 2 with a recorder)
};
int RunPlay(const PlayArgs& args, const services::DdsConfig& dds);

}  // namespace cairn::app
