// `cairn build-map` in one process (the MPI build and map-merge are build_map_mpi.cc).
#include "build_map.h"

#include <CLI/CLI.hpp>

#include <algorithm>
#include <cmath>
#include <chrono>
#include <filesystem>
#include <cstdio>
#include <iostream>
#include <nlohmann/json.hpp>
#include <sstream>

#include "cairn/geometry/polygon.h"
#include "cairn/perception/point_cloud_io.h"
#include "cairn/services/map_service.h"
#include "cairn/services/sensor_log.h"
#include "report.h"

namespace cairn::app {
namespace {

constexpr int kExitOk = 0, kExitFail = 1, kExitPartial = 3;

int Fail(const std::string& m) { return ReportFailure(m, kExitFail); }

// A one-line progress bar on stderr (only when stderr is a terminal or asked for).
void Progress(int done, int total, bool quiet) {
  if (quiet || total <= 0) return;
  const int width = 40, filled = static_cast<int>(width * static_cast<double>(done) / total);
  std::fprintf(stderr, "\r[%s%s] %d/%d", std::string(filled, '#').c_str(), std::string(width - filled, ' ').c_str(), done,
               total);
  if (done == total) std::fprintf(stderr, "\n");
}

CloudFilter g_cloud_filter = nullptr;
MpiBuild g_mpi_build = nullptr;
BagBuild g_bag_build = nullptr;

}  // namespace

void SetCloudFilter(CloudFilter filter) { g_cloud_filter = filter; }
bool NeedsCloudFilter(const BuildMapArgs& a) { return a.voxel > 0 || a.outlier_k > 0; }
void SetMpiBuild(MpiBuild build) { g_mpi_build = build; }
void SetBagBuild(BagBuild build) { g_bag_build = build; }
bool IsBagPath(const std::string& path) {
  std::error_code ec;  // a rosbag2 bag directory: metadata.yaml and its files
  return EndsWith(path, ".bag") || EndsWith(path, ".mcap") || EndsWith(path, ".db3") ||
         std::filesystem::is_regular_file(std::filesystem::path(path) / "metadata.yaml", ec);
}
bool HasBagInputs(const BuildMapArgs& a) { return std::any_of(a.inputs.begin(), a.inputs.end(), IsBagPath); }

CLI::App* AddBuildMapCommand(CLI::App& app, BuildMapArgs* a) {
  auto* bm = app.add_subcommand("build-map",
                                "build an OctoMap offline from Cairn sensor logs (.cairnlog), OctoMap "
                                "ScanGraphs (.graph) or point clouds (.pcd .ply .xyz .txt .dat, .bz2), in the "
                                "order given, or from ROS bags (ROS 1 .bag, ROS 2 .mcap, .db3 or bag directory: "
                                "PointCloud2, LaserScan and Range placed by /tf and /tf_static, docs/ros.md); --mpi under mpirun splits the work across ranks");
  bm->add_option("inputs", a->inputs, "logs, graphs, point clouds or bags")->required();
  bm->add_option("--topics", a->topics, "bags: the topics to read (default: every PointCloud2, LaserScan and Range topic)")
      ->delimiter(',');
  bm->add_option("--fixed-frame", a->fixed_frame, "bags: the map's frame (default: map if the TF tree has it, else odom)");
  bm->add_option("--tf-tolerance", a->tf_tolerance,
                 "bags: a sample up to this many seconds after its frame's newest transform uses it; beyond, it is "
                 "skipped and counted (never extrapolated)")
      ->check(CLI::Range(0.0, 3600.0));
  bm->add_option("--pointcloud-min-z", a->min_z,
                 "bags: drop PointCloud2 and LaserScan points below this z in the fixed frame [m] (octomap_server's "
                 "pointcloud_min_z)");
  bm->add_option("--pointcloud-max-z", a->max_z,
                 "bags: drop PointCloud2 and LaserScan points above this z in the fixed frame [m] (octomap_server's "
                 "pointcloud_max_z)");
  bm->add_option("--prob-hit", a->sensor_model.prob_hit, "hit probability of the sensor model (octomap_server's sensor_model.hit)");
  bm->add_option("--prob-miss", a->sensor_model.prob_miss, "miss probability (sensor_model.miss)");
  bm->add_option("--clamp-min", a->sensor_model.clamp_min, "lower clamping probability (sensor_model.min)");
  bm->add_option("--clamp-max", a->sensor_model.clamp_max, "upper clamping probability (sensor_model.max)");
  bm->add_flag("--filter-ground", a->filter_ground,
               "bags: PCL's plane segmentation finds each PointCloud2's ground in --base-frame; ground points only "
               "clear the rays to them, and the z band applies in that frame (octomap_server's filter_ground_plane)");
  bm->add_option("--base-frame", a->base_frame, "bags, --filter-ground: the robot's base frame (base_frame_id)");
  bm->add_option("--ground-distance", a->ground.distance, "--filter-ground: inlier distance to the plane [m] (ground_filter.distance)");
  bm->add_option("--ground-angle", a->ground.angle, "--filter-ground: the plane's tilt from level at most [rad] (ground_filter.angle)");
  bm->add_option("--ground-plane-distance", a->ground.plane_distance,
                 "--filter-ground: a plane this near the base frame's origin is the ground [m] (ground_filter.plane_distance)");
  bm->add_option("--out", a->out, "map file (.bt or .ot)")->each([a](const std::string&) { a->out_given = true; });
  bm->add_option("--res", a->resolution, "voxel size [m]");
  bm->add_option("--origin", a->origin, "sensor origin x,y,z of a single point cloud");
  bm->add_option("--max-range", a->max_range, "maximum ray length [m] (< 0: unlimited)");
  bm->add_flag("--plain", a->plain, "use OctoMap's insertPointCloud instead of Cairn's insertion");
  bm->add_flag("--quiet", a->quiet, "no progress bar");
  bm->add_option("--voxel", a->voxel, "point cloud: PCL voxel-grid leaf [m] before insertion (0: off)");
  bm->add_option("--outlier-k", a->outlier_k, "point cloud: PCL statistical outlier removal, neighbours (0: off)");
  bm->add_option("--outlier-std", a->outlier_std, "... and its stddev multiplier");
  bm->add_flag("--mpi", a->mpi,
               "run as one rank of an MPI job (mpirun -n N cairn build-map --mpi ...): readings dealt to ranks, "
               "each tile's updates applied by its owner in reading order; the map equals the one-process build");
  bm->add_option("--tile-depth", a->tile_depth, "--mpi: key depth of a tile (a subtree of 2^(16-depth) voxels a side)")
      ->check(CLI::Range(1, 15));
  bm->add_option("--batch", a->batch, "--mpi: readings per routing round")->check(CLI::Range(1, 100000));
  bm->add_option("--tiles", a->tiles,
                 "--mpi: write one .ot per tile and DIR/index.json instead of one gathered map (add --out for both)");
  return bm;
}


bool EndsWith(const std::string& s, const std::string& x) {
  return s.size() >= x.size() && s.compare(s.size() - x.size(), x.size(), x) == 0;
}

std::optional<Eigen::Vector3d> ParseOrigin(const std::string& text) {
  Eigen::Vector3d origin;
  char c1, c2;
  std::istringstream os(text);
  if (!(os >> origin.x() >> c1 >> origin.y() >> c2 >> origin.z()) || c1 != ',' || c2 != ',' || !origin.allFinite())
    return std::nullopt;
  return origin;
}

nlohmann::json StatsJson(const perception::MapStats& s) {
  return {{"resolution", s.resolution}, {"nodes", s.nodes}, {"leaves", s.leaves},
          {"occupied_leaves", s.occupied_leaves}, {"free_leaves", s.free_leaves},
          {"memory_bytes", s.memory_bytes}, {"bytes_per_node", s.nodes ? double(s.memory_bytes) / s.nodes : 0.0},
          {"min", {s.min.x(), s.min.y(), s.min.z()}}, {"max", {s.max.x(), s.max.y(), s.max.z()}}};
}

Result<std::vector<Eigen::Vector3d>> ReadCloudInput(const BuildMapArgs& a, const std::string& path,
                                                           nlohmann::json* filtered) {
  auto pts = perception::ReadPointCloud(path);
  if (!pts) return pts.error();
  if (NeedsCloudFilter(a)) {
    if (!g_cloud_filter) return Error{"--voxel and --outlier-k need PCL: run cairn-tools build-map"};
    CAIRN_RETURN_IF_ERROR(g_cloud_filter(a, &*pts, filtered));
  }
  return pts;
}

namespace {

// One input into the map; `r` gets what was read. *status becomes kExitPartial for a log with
// unreadable regions (built from the good records around them).
Status BuildFromInput(const BuildMapArgs& a, const std::string& input, perception::WorldModel* map,
                      nlohmann::json* r, int* status) {
  auto progress = [&](int done, int total) { Progress(done, total, a.quiet); };
  if (EndsWith(input, ".graph")) {
    auto n = map->InsertScanGraph(input, a.max_range, !a.plain, progress);
    if (!n) return n.error();
    (*r)["kind"] = "scan_graph";
    (*r)["scans"] = *n;
  } else if (EndsWith(input, ".cairnlog")) {
    auto b = services::BuildMapFromLog(input, map, progress);
    if (!b) return b.error();
    (*r)["kind"] = "cairn_log";
    (*r)["samples"] = b->applied;
    (*r)["good_bytes"] = b->good_bytes;
    (*r)["file_bytes"] = b->file_bytes;
    (*r)["skipped"] = b->skipped;
    (*r)["unreadable_regions"] = b->unreadable_regions;
    (*r)["unreadable_bytes"] = b->unreadable_bytes;
    if (!b->stop_reason.empty()) {
      (*r)["stopped"] = b->stop_reason;
      std::cerr << "cairn: " << input << " has " << b->unreadable_regions << " unreadable region(s), "
                << b->unreadable_bytes << " bytes (first: " << b->stop_reason << "); built from the " << b->applied
                << " good records behind and around them\n";
      *status = kExitPartial;
    }
    if (b->skipped > 0) {
      std::cerr << "cairn: " << input << ": " << b->skipped << " record(s) skipped:\n";
      nlohmann::json named = nlohmann::json::array();
      for (const auto& [seq, why] : b->skipped_records) {
        std::cerr << "  record seq " << seq << ": " << why << "\n";
        named.push_back({{"seq", seq}, {"reason", why}});
      }
      if (b->skipped > static_cast<int>(b->skipped_records.size()))
        std::cerr << "  (and " << b->skipped - static_cast<int>(b->skipped_records.size()) << " more)\n";
      (*r)["skipped_records"] = named;
    }
    if (b->applied == 0 && b->skipped > 0)
      return Error{input + ": no record could be applied (" + std::to_string(b->skipped) + " skipped; first: record seq " +
                   std::to_string(b->skipped_records.front().first) + ": " + b->skipped_records.front().second + ")"};
  } else {
    const auto origin = ParseOrigin(a.origin);
    if (!origin) return Error{"--origin must be x,y,z"};
    nlohmann::json filtered;
    auto pts = ReadCloudInput(a, input, &filtered);
    if (!pts) return pts.error();
    (*r)["kind"] = "point_cloud";
    (*r)["points"] = pts->size();
    if (!filtered.is_null()) (*r)["filtered"] = filtered;
    CAIRN_RETURN_IF_ERROR(map->InsertPointCloud(*pts, *origin, a.max_range, !a.plain));
    Progress(1, 1, a.quiet);
  }
  return Status();
}

}  // namespace

int RunBuildMap(const BuildMapArgs& a) {
  if (!(a.resolution > 0.001 && a.resolution < 100)) return Fail("--res must be in (0.001, 100) m, got " + geometry::FullPrecision(a.resolution));
  if (!EndsWith(a.out, ".bt") && !EndsWith(a.out, ".ot")) return Fail("--out must end in .bt or .ot");
  if (a.inputs.empty()) return Fail("give at least one input");
  if (a.mpi) return g_mpi_build ? g_mpi_build(a) : Fail("--mpi needs MPI: run cairn-tools build-map --mpi");
  if (!a.tiles.empty()) return Fail("--tiles needs --mpi (run under mpirun; -n 1 is one process)");
  const auto bag_count = std::count_if(a.inputs.begin(), a.inputs.end(), IsBagPath);
  if (bag_count > 0 && bag_count < static_cast<long>(a.inputs.size()))
    return Fail("bags (.bag, .mcap) are read together: give only bags, or no bag");
  if (bag_count == 0 && (!a.topics.empty() || !a.fixed_frame.empty() || a.tf_tolerance > 0 || !std::isinf(a.min_z) ||
                         !std::isinf(a.max_z)))
    return Fail("--topics, --fixed-frame, --tf-tolerance and --pointcloud-min/max-z apply to bags (.bag, .mcap, .db3) only");
  if (bag_count == 0 && a.filter_ground) return Fail("--filter-ground applies to bags (.bag, .mcap, .db3) only");
  if (a.filter_ground && a.plain) return Fail("--filter-ground needs Cairn's insertion: OctoMap's insertPointCloud (--plain) has no ground points");
  if (Status m = perception::ValidateSensorModel(a.sensor_model); !m.ok()) return Fail(m.message());
  if (a.sensor_model != perception::SensorModel{} && std::any_of(a.inputs.begin(), a.inputs.end(), [](const std::string& i) { return EndsWith(i, ".cairnlog"); }))
    return Fail("--prob-hit, --prob-miss, --clamp-min and --clamp-max do not apply to a Cairn log: its clouds carry the model they were applied with");
  perception::WorldModel map(a.resolution, a.sensor_model);
  nlohmann::json report;
  const auto t0 = std::chrono::steady_clock::now();
  int status = kExitOk;
  if (bag_count > 0) {
    report["input"] = a.inputs;
    if (!g_bag_build) return Fail("bags need ROS's libraries: run cairn-tools build-map");
    if (Status e = g_bag_build(a, &map, &report, &status); !e.ok())
      return ReportFailure(e.message(), status == kExitOk ? kExitFail : status);
  } else if (a.inputs.size() == 1) {
    report["input"] = a.inputs[0];
    if (Status e = BuildFromInput(a, a.inputs[0], &map, &report, &status); !e.ok()) return Fail(e.message());
  } else {
    report["input"] = a.inputs;
    for (const auto& input : a.inputs) {
      nlohmann::json part = {{"input", input}};
      if (Status e = BuildFromInput(a, input, &map, &part, &status); !e.ok()) return Fail(input + ": " + e.message());
      report["parts"].push_back(part);
    }
  }
  report["seconds"] = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  report["insertion"] = a.plain ? "octomap insertPointCloud" : "cairn";
  const Status written = EndsWith(a.out, ".bt") ? map.WriteBinary(a.out) : map.WriteFull(a.out);
  if (!written.ok()) return Fail(written.message());
  report["out"] = a.out;
  report["stats"] = StatsJson(map.Stats());
  std::cout << report.dump(2, ' ', false, nlohmann::json::error_handler_t::replace) << std::endl;
  return status;
}

}  // namespace cairn::app
