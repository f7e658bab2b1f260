// `cairnd`: the long-running Cairn service on Fast DDS.
#include <CLI/CLI.hpp>
#include <atomic>
#include <chrono>
#include <csignal>
#include <cstdlib>
#include <functional>
#include <thread>
#include <iostream>
#include <pthread.h>
#include <spdlog/spdlog.h>

#include "cairn/services/dds_server.h"
#include "cairn/services/json_codec.h"
#include "cairn/services/map_service.h"
#include "cairn/services/data_paths.h"
#include "cairn/services/query_registry.h"
#include "cairn/services/regions.h"
#include "cairn/services/ros2_bridge.h"
#include "cairn/services/ros2_params.h"
#include "dds_flags.h"

namespace {
/// SIGINT/SIGTERM stop cairnd within this, whatever its workers are doing.
constexpr std::chrono::milliseconds kStopBound{2000};
}  // namespace

int main(int argc, char** argv) {
  using namespace cairn;
  CLI::App app{"cairnd: Cairn world-model and geometry service (Fast DDS)"};
  app.option_defaults()->always_capture_default();  // --help shows every default
  app::DdsFlags dds_flags;
  dds_flags.Add(&app);
  std::string craters_file;
  bool empty_world = false;
  services::ServerOptions options;
  std::string log_level = "info";
  app.add_option("--craters", craters_file, "initial crater set (default: bundled runway)");
  app.add_flag("--empty", empty_world, "start with no craters");
  app.add_option("--world-id", options.world_id, "key of the crater set on cairn/world/craters");
  app.add_option("--workers", options.worker_threads, "query worker threads")
      ->check(CLI::Range(1, 64));
  app.add_option("--log-level", log_level, "trace, debug, info, warn, error");
  services::MapService::Options map_options;
  bool no_map = false;
  app.add_option("--data-dir", map_options.data_dir,
                 "world map directory: sensor log + snapshots, recovered at start (default: map in memory only)");
  app.add_option("--map-resolution", map_options.resolution, "world map voxel size [m]");
  app.add_option("--snapshot-every", map_options.snapshot_every, "accepted samples between map snapshots")
      ->check(CLI::Range(0, 1000000));
  app.add_flag("--no-map", no_map, "do not serve the world map topics");
  app.add_option("--maps-dir", options.maps_dir,
                 "directory of map files (.bt/.ot) that queries may name by plain file name (default: none; "
                 "cairnd never opens a path a client sends)")
      ->check(CLI::ExistingDirectory);
  app.add_option("--deadline-ms", options.default_deadline_ms,
                 "time a query may take when its request gives no deadline_ms, queueing included [ms]; "
                 "past it the reply is TIMEOUT (0: none)")
      ->check(CLI::Range(0, services::kMaxDeadlineMs));
  std::string regions_file, shard;
  app.add_option("--regions", regions_file,
                 "region table of a sharded world (docs/scale.md); with --shard, this cairnd keeps only its "
                 "region's tiles and serves DDS partition region/NAME");
  app.add_option("--shard", shard, "the region of --regions this cairnd owns");
  std::vector<std::string> faults;
  app.add_option("--inject-fault", faults,
                 "testing: make this query's handler throw, to exercise INTERNAL_ERROR replies (repeatable)")
      ->check(CLI::IsMember(services::QueryNames()));
  std::vector<std::string> stalls;
  app.add_option("--inject-stall", stalls,
                 "testing: make this query's handler run 60 s ignoring its deadline, to exercise the bounded "
                 "stop (repeatable)")
      ->check(CLI::IsMember(services::QueryNames()));
  bool ros2 = false;
  services::Ros2BridgeOptions ros2_options;
  std::string ros_domain_env;  // ROS_DOMAIN_ID, checked when --ros2 is on and --ros2-domain is not given
  if (const char* domain = std::getenv("ROS_DOMAIN_ID")) ros_domain_env = domain;
  app.add_flag("--ros2", ros2,
               "also be a ROS 2 node without ROS: read PointCloud2 + /tf, /tf_static and publish /octomap_binary "
               "on ROS_DOMAIN_ID (docs/ros.md)");
  app.add_option("--ros2-domain", ros2_options.domain_id, "ROS 2 domain (default: $ROS_DOMAIN_ID, else 0)");
  app.add_option("--ros2-clouds", ros2_options.clouds, "PointCloud2 topics (octomap_server's cloud_in)")
      ->delimiter(',');
  app.add_option("--ros2-frame-id", ros2_options.frame_id, "the map's frame (octomap_server's frame_id)");
  app.add_option("--ros2-map-period", ros2_options.map_period, "least time between two published maps [s]");
  app.add_option("--ros2-tf-wait", ros2_options.tf_wait, "how long a cloud waits for its transform [s]");
  app.add_option("--ros2-max-range", ros2_options.max_range, "octomap_server's sensor_model/max_range [m] (< 0: none)");
  app.add_option("--ros2-min-z", ros2_options.min_z, "octomap_server's pointcloud_min_z [m]");
  app.add_option("--ros2-max-z", ros2_options.max_z, "octomap_server's pointcloud_max_z [m]");
  app.add_option("--ros2-scans", ros2_options.scans, "sensor_msgs/LaserScan topics")->delimiter(',');
  app.add_option("--ros2-ranges", ros2_options.ranges, "sensor_msgs/Range topics (ultrasonic cones)")->delimiter(',');
  app.add_option("--ros2-occupancy-min-z", ros2_options.occupancy_min_z,
                 "octomap_server's occupancy_min_z: lowest leaves of /projected_map and the markers [m]");
  app.add_option("--ros2-occupancy-max-z", ros2_options.occupancy_max_z, "octomap_server's occupancy_max_z [m]");
  app.add_option("--ros2-latch", ros2_options.latch,
                 "octomap_server's latch: map topics transient local (true) or volatile (false)");
  app.add_option("--ros2-filter-speckles", ros2_options.filter_speckles,
                 "octomap_server's filter_speckles: lone occupied voxels left out of /projected_map and the markers");
  app.add_option("--ros2-prob-hit", ros2_options.sensor_model.prob_hit, "octomap_server's sensor_model/hit");
  app.add_option("--ros2-prob-miss", ros2_options.sensor_model.prob_miss, "octomap_server's sensor_model/miss");
  app.add_option("--ros2-clamp-min", ros2_options.sensor_model.clamp_min, "octomap_server's sensor_model/min");
  app.add_option("--ros2-clamp-max", ros2_options.sensor_model.clamp_max, "octomap_server's sensor_model/max");
  app.add_option("--ros2-filter-ground", ros2_options.filter_ground,
                 "octomap_server's filter_ground_plane: PCL's plane segmentation finds each cloud's ground in the base "
                 "frame; ground points only clear the rays to them");
  app.add_option("--ros2-base-frame", ros2_options.base_frame, "octomap_server's base_frame_id");
  app.add_option("--ros2-ground-distance", ros2_options.ground.distance, "octomap_server's ground_filter/distance [m]");
  app.add_option("--ros2-ground-angle", ros2_options.ground.angle, "octomap_server's ground_filter/angle [rad]");
  app.add_option("--ros2-ground-plane-distance", ros2_options.ground.plane_distance,
                 "octomap_server's ground_filter/plane_distance [m]");
  std::string ros2_params, ros2_node;
  app.add_option("--ros2-params", ros2_params,
                 "octomap_server's ROS 2 parameter file (YAML): its parameters over the defaults, the --ros2-* "
                 "flags given over it (docs/ros.md)")
      ->check(CLI::ExistingFile);
  app.add_option("--ros2-node", ros2_node, "the node of --ros2-params to read (default: its only node, or octomap_server)");
  app.set_version_flag("--version", std::string("cairnd ") + CAIRN_VERSION);
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    if (e.get_exit_code() == 0) return app.exit(e);
    std::cerr << "cairnd: " << e.what() << " (--help lists the options)\n";
    return 1;  // a usage error, like every other refusal to start
  }
  if (ros2 && !ros_domain_env.empty() && !app.get_option("--ros2-domain")->count()) {
    size_t used = 0;
    try {
      ros2_options.domain_id = std::stoi(ros_domain_env, &used);
    } catch (const std::exception&) {
      used = 0;
    }
    if (used != ros_domain_env.size()) {
      std::cerr << "cairnd: ROS_DOMAIN_ID must be a whole number in [0, 232], got '" << ros_domain_env << "'\n";
      return 1;
    }
  }
  if (!ros2)
    for (const CLI::Option* option : app.get_options())
      if (option->count() && option->get_name().rfind("--ros2-", 0) == 0) {
        std::cerr << "cairnd: " << option->get_name() << " needs --ros2\n";
        return 1;
      }
  if (ros2 && !ros2_params.empty()) {
    const services::Ros2BridgeOptions flags = ros2_options;
    auto file = services::ReadOctomapServerParams(ros2_params, flags, ros2_node);
    if (!file) {
      std::cerr << "cairnd: " << file.message() << "\n";
      return 1;
    }
    ros2_options = file->bridge;
    // A flag given on the command line wins over the file, as a ROS 2 command-line parameter does.
    // `field` is a member pointer, or a lambda reaching a member of a member.
    const auto keep = [&](const char* flag, auto field) {
      if (app.get_option(flag)->count()) std::invoke(field, ros2_options) = std::invoke(field, flags);
    };
    using O = services::Ros2BridgeOptions;
    keep("--ros2-frame-id", &O::frame_id);
    keep("--ros2-max-range", &O::max_range);
    keep("--ros2-min-z", &O::min_z);
    keep("--ros2-max-z", &O::max_z);
    keep("--ros2-occupancy-min-z", &O::occupancy_min_z);
    keep("--ros2-occupancy-max-z", &O::occupancy_max_z);
    keep("--ros2-latch", &O::latch);
    keep("--ros2-filter-speckles", &O::filter_speckles);
    keep("--ros2-filter-ground", &O::filter_ground);
    keep("--ros2-base-frame", &O::base_frame);
    keep("--ros2-prob-hit", [](auto& o) -> auto& { return o.sensor_model.prob_hit; });
    keep("--ros2-prob-miss", [](auto& o) -> auto& { return o.sensor_model.prob_miss; });
    keep("--ros2-clamp-min", [](auto& o) -> auto& { return o.sensor_model.clamp_min; });
    keep("--ros2-clamp-max", [](auto& o) -> auto& { return o.sensor_model.clamp_max; });
    keep("--ros2-ground-distance", [](auto& o) -> auto& { return o.ground.distance; });
    keep("--ros2-ground-angle", [](auto& o) -> auto& { return o.ground.angle; });
    keep("--ros2-ground-plane-distance", [](auto& o) -> auto& { return o.ground.plane_distance; });
    if (file->resolution && !app.get_option("--map-resolution")->count()) map_options.resolution = *file->resolution;
    for (const auto& note : file->notes) spdlog::info("{}: {}", ros2_params, note);
  }
  if (ros2) {
    auto localhost = services::Ros2LocalhostOnly(std::getenv("ROS_LOCALHOST_ONLY"),
                                                 std::getenv("ROS_AUTOMATIC_DISCOVERY_RANGE"));
    if (!localhost) {
      std::cerr << "cairnd: " << localhost.message() << "\n";
      return 1;
    }
    ros2_options.localhost_only = *localhost;
    if (const std::string bad = services::CheckRos2BridgeOptions(ros2_options); !bad.empty()) {
      std::cerr << "cairnd: " << bad << "\n";
      return 1;
    }
  }
  options.fault_queries.insert(faults.begin(), faults.end());
  options.stall_queries.insert(stalls.begin(), stalls.end());
  spdlog::set_level(spdlog::level::from_str(log_level));

  auto config = dds_flags.Resolve();
  if (!config) {
    std::cerr << "cairnd: " << config.message() << "\n";
    return 1;
  }
  options.dds = *config;
  if (regions_file.empty() != shard.empty()) {
    std::cerr << "cairnd: --regions and --shard go together\n";
    return 1;
  }
  if (!regions_file.empty()) {
    auto table = services::RegionTable::Load(regions_file);
    if (!table) {
      std::cerr << "cairnd: " << table.message() << "\n";
      return 1;
    }
    map_options.shard = table->IndexOf(shard);
    if (map_options.shard < 0) {
      std::cerr << "cairnd: --shard " << shard << " is not a region of " << regions_file << "\n";
      return 1;
    }
    if (!app.get_option("--map-resolution")->count()) map_options.resolution = table->resolution();
    map_options.regions = std::move(*table);
    options.dds.partitions.push_back(services::RegionTable::Partition(shard));
  }

  services::World world;
  if (!empty_world) {
    const std::string file =
        craters_file.empty() ? services::DefaultRunwayDir() + "/craters.json" : craters_file;
    auto craters = services::ReadCraterFile(file);
    if (!craters) {
      std::cerr << "cairnd: " << craters.message() << "\n";
      return 1;
    }
    if (Status bad = world.SetCraters(std::move(*craters), 1); !bad.ok()) {
      std::cerr << "cairnd: " << file << ": " << bad.message() << "\n";
      return 1;
    }
  }

  // Block the termination signals in every thread (DDS threads inherit the mask) and wait for
  // them here, so shutdown runs on the main thread in a well-defined order.
  sigset_t signals;
  sigemptyset(&signals);
  sigaddset(&signals, SIGINT);
  sigaddset(&signals, SIGTERM);
  pthread_sigmask(SIG_BLOCK, &signals, nullptr);

  std::unique_ptr<services::MapService> map;
  if (!no_map) {
    auto opened = services::MapService::Open(map_options);
    if (!opened) {
      std::cerr << "cairnd: " << opened.message() << "\n";
      return 1;
    }
    map = std::move(*opened);
    options.map = map.get();
    // The crater set the map last fused, with its version, outranks --craters and the bundled
    // set: after a restart the planner plans around the same craters the map holds, and older
    // versions stay refused.
    if (auto logged = map->crater_set(); logged.version > 0) {
      if (Status bad = world.SetCraters(logged.craters, logged.version); !bad.ok()) {
        std::cerr << "cairnd: the crater set version " << logged.version << " in " << map_options.data_dir
                  << " cannot be installed for planning: " << bad.message() << "\n";
        return 1;
      }
      spdlog::info("crater set version {} ({} craters) restored from {}", logged.version, logged.craters.size(),
                   map_options.data_dir);
    }
    if (!map_options.data_dir.empty())
      spdlog::info("world map: {} (resolution {} m), restored to seq {}: {} from the snapshot, {} replayed from "
                   "the log{}",
                   map_options.data_dir, map_options.resolution, map->last_seq(), map->snapshot_seq(),
                   map->recovered_samples(),
                   map->skipped_samples() ? ", " + std::to_string(map->skipped_samples()) + " skipped" : std::string());
  }
  auto server = services::DdsServer::Start(options, world);
  if (!server) {
    std::cerr << "cairnd: " << server.message() << "\n";
    return 1;
  }
  server->PublishWorldCraters();
  std::unique_ptr<services::Ros2Bridge> bridge;
  if (ros2) {
    if (!map) {
      std::cerr << "cairnd: --ros2 needs the world map (drop --no-map)\n";
      return 1;
    }
    auto started = services::Ros2Bridge::Start(ros2_options, options.dds, map.get());
    if (!started) {
      std::cerr << "cairnd: " << started.message() << "\n";
      return 1;
    }
    bridge = std::move(*started);
    spdlog::info("ROS 2: domain {}{}, {} cloud, {} scan, {} range topics; the map on rt/octomap_binary, "
                 "rt/octomap_full, rt/projected_map, rt/occupied_cells_vis_array in frame {}",
                 ros2_options.domain_id, ros2_options.localhost_only ? " (localhost only)" : "",
                 ros2_options.clouds.size(), ros2_options.scans.size(), ros2_options.ranges.size(),
                 ros2_options.frame_id);
  }
  std::cout << "cairnd ready: domain " << options.dds.domain_id << ", profile "
            << (options.dds.profile == services::TransportProfile::kLoopback ? "loopback"
                                                                             : "deployment")
            << ", " << world.craters().size() << " craters"
            << (map ? ", world map seq " + std::to_string(map->last_seq()) : std::string())
            << (shard.empty() ? std::string() : ", shard " + shard) << std::endl;
  int signal_number = 0;
  sigwait(&signals, &signal_number);
  spdlog::info("signal {} received, shutting down", signal_number);
  // Stop waits for the workers' current queries. One that does not end (a library loop that
  // checks no deadline) must not keep cairnd alive: after kStopBound it exits anyway. Every
  // acknowledged sample is already in the log (fdatasync before the acknowledgement).
  static std::atomic<bool> stopped{false};
  std::thread watchdog([] {
    std::this_thread::sleep_for(kStopBound);
    if (stopped) return;
    std::cout << "cairnd stopped: a worker was still busy " << kStopBound.count()
              << " ms after the signal; exiting without waiting for it" << std::endl;
    std::_Exit(0);
  });
  watchdog.detach();
  bridge.reset();  // its listeners feed the map: gone before the server and the map
  server->Stop();
  stopped = true;
  std::cout << "cairnd stopped after " << server->requests_served() << " requests" << std::endl;
  return 0;
}
