// `cairn-tools`: every `cairn` command — embedded queries, demo, simulation, rendering, a DDS
// client for cairnd, map building. The `cairn` front (cairn_front_main.cc) runs build-map itself
// and hands everything else to this program.
#include <CLI/CLI.hpp>
#include <cmath>
#include <cstdlib>
#include <string>
#include <iostream>
#include <spdlog/sinks/stdout_color_sinks.h>
#include <spdlog/spdlog.h>

#include "bench_planners.h"
#include "commands.h"
#include "map_commands.h"
#include "security_commands.h"
#include "command_registry.h"
#include "report.h"
#include "dds_flags.h"
#include "cairn/sim/track_simulation.h"

namespace {
// A subcommand that answers one request file (a positional `file`, or `positional`) and writes
// its outputs under --out.
CLI::App* FileCommand(cairn::app::CommandRegistry& commands, const char* name, const std::string& help, std::string* file,
                      const std::string& file_help, std::string* out,
                      const std::string& out_help = "output path without extension",
                      const char* positional = "file") {
  auto* command = commands.Add(name, help);
  command->add_option(positional, *file, file_help)->required();
  command->add_option("--out", *out, out_help);
  return command;
}

// A number option in [lo, hi]; NaN and the infinities are refused too (CLI::Range lets NaN pass,
// and `render --radius nan` then ended in an uncaught exception).
CLI::Validator FiniteRange(double lo, double hi) {
  return CLI::Validator(
      [lo, hi](std::string& text) -> std::string {
        double v = 0;
        size_t used = 0;
        try {
          v = std::stod(text, &used);
        } catch (const std::exception&) {
          return "must be a number, got " + text;
        }
        if (used != text.size() || !std::isfinite(v) || v < lo || v > hi)
          return "must be a finite number in [" + CLI::detail::to_string(lo) + ", " + CLI::detail::to_string(hi) +
                 "], got " + text;
        return "";
      },
      "[" + CLI::detail::to_string(lo) + " - " + CLI::detail::to_string(hi) + "]");
}

// Runs `run` with the DDS configuration of `flags`, or says why there is none (exit 1).
template <typename Run>
int WithDds(const cairn::app::DdsFlags& flags, Run run) {
  auto config = flags.Resolve();
  if (!config) return cairn::app::ReportFailure(config.message(), 1);  // JSON too under --json
  return run(*config);
}
}  // namespace

int Main(int argc, char** argv);

// Every failure a command foresees is a message and an exit code; one it does not (an exception
// from a library) is still a message, never SIGABRT.
int main(int argc, char** argv) {
  cairn::app::ApplyMemoryCeiling();
  try {
    return Main(argc, argv);
  } catch (const std::bad_alloc&) {
    return cairn::app::ReportFailure(cairn::app::OutOfMemoryMessage(), 1);
  } catch (const std::exception& e) {
    std::cerr << "cairn: internal error: " << e.what() << "\n";
  } catch (...) {
    std::cerr << "cairn: internal error (unknown exception)\n";
  }
  return 70;  // EX_SOFTWARE
}

int Main(int argc, char** argv) {
  using namespace cairn::app;
  CLI::App app{"cairn: world-model and geometry queries for field robots"};
  app.require_subcommand(1);
  app.option_defaults()->always_capture_default();  // inherited by the subcommands made below
  // CAIRN_LOG_LEVEL=debug shows, e.g., which DDS participants a `cairn query --server` finds.
  // Logs go to stderr: stdout carries the replies (one JSON line each with --lines).
  spdlog::set_default_logger(spdlog::stderr_color_mt("cairn"));
  const char* log_level = std::getenv("CAIRN_LOG_LEVEL");
  spdlog::set_level(log_level ? spdlog::level::from_str(log_level) : spdlog::level::warn);
  CommandRegistry commands(app);

  QueryArgs query;
  DdsFlags query_dds;
  auto* q = commands.Add("query", "answer a JSON request (see docs/queries.md)");
  q->add_option("files", query.files,
                 "request JSON files (answered in order, one pretty-printed reply each; --lines prints one JSON line "
                 "per reply), or - for stdin");
  q->add_option("--lines", query.lines, "JSON lines: one request per line, one reply per line, in order (- for stdin)");
  q->add_flag("--server", query.server, "send the request to a running cairnd over DDS");
  q->add_option("--craters", query.craters_file,
                "world crater set for embedded queries (default: bundled runway)");
  q->add_option("--timeout-ms", query.timeout_ms, "DDS reply timeout");
  q->add_option("--repeat", query.repeat,
                "send each request N times (ids ID-0 .. ID-N-1) and print one JSON line of round-trip statistics "
                "(p50/p90/p99/max in us, replies OK, not OK, lost) instead of the replies")
      ->check(CLI::Range(0, 10000000));
  q->add_option("--regions", query.regions,
                "with --server: a sharded world's region table (docs/scale.md); map_query is fanned out to the "
                "shards it touches and merged, other queries go to the first shard");
  query_dds.Add(q);

  DemoArgs demo;
  auto* d = commands.Add("demo", "plan and drive the bundled runway, write out/");
  d->add_option("--data", demo.data_dir, "runway data directory (default: data/runway)");
  d->add_option("--out", demo.out_dir, "output directory");

  SimulateArgs sim;
  auto* s = commands.Add("simulate", "drive a route by carrot navigation with sonar");
  s->add_option("--data", sim.data_dir, "runway data directory (default: data/runway)");
  s->add_option("--route", sim.route, "route name in scenario.json (paper, end_to_end)");
  bool no_obstacles = false;
  s->add_flag("--no-obstacles", no_obstacles, "drive without the unexpected obstacles");
  s->add_option("--out", sim.out_dir, "output directory for trace CSV and pictures");

  RenderArgs render;
  auto* r = commands.Add("render", "draw craters, grown obstacles, paths to SVG+PNG");
  r->add_option("--craters", render.craters_file, "crater JSON (default: bundled runway)");
  r->add_option("--reply", render.reply_files, "path reply JSON files to draw");
  r->add_option("--trace", render.trace_file, "trace CSV from simulate");
  // The path query's range: a radius of 1e200 crashed CGAL's Minkowski sum.
  r->add_option("--radius", render.robot_radius, "grow obstacles by this radius [m]")->check(FiniteRange(0, 1e4));
  r->add_flag("--edges", render.edges, "draw the visibility graph");
  r->add_option("--out", render.out_stem, "output path without extension");
  cairn::app::RenderMapArgs render_map;
  r->add_option("--map", render_map.map, "instead: draw a 2-D slice of this OctoMap (.bt/.ot)");
  r->add_option("--z", render_map.z, "slice height for --map [m]");
  r->add_flag("--top", render_map.top, "top view of --map (highest occupied voxel per column)");
  r->add_option("--z-band", render_map.z_band, "top view: only voxels with LO <= z <= HI [m]")->expected(2);
  std::string render_stewart;
  r->add_option("--stewart", render_stewart,
                "instead: draw the Stewart platform of this stewart_check request (with a pose), "
                "violated legs in red");

  WorkspaceArgs workspace;
  auto* ws = FileCommand(commands, "workspace",
                         "Stewart workspace: answer a stewart_workspace request and write PNG slices and an "
                         "OctoMap .bt",
                         &workspace.file, "stewart_workspace request JSON", &workspace.out_stem);

  RenderPlatformArgs render_platform;
  auto* rp = FileCommand(commands, "render-platform",
                         "draw a Stewart platform in a pose (stewart_check request), violated legs in red",
                         &render_platform.file, "stewart_check request JSON with a pose", &render_platform.out_stem);

  cairn::sim::TrackSimulationOptions track;
  std::string track_out = "out";
  bool track_no_shadow = false;
  auto* st = commands.Add("simulate-track",
                                "model train on an oval seen by two cameras (Allen et al. 1991): "
                                "motion energy, triangulation, the paper's filter vs Kalman");
  st->add_option("--seconds", track.seconds, "simulated time")->check(CLI::Range(0.1, 3600.0));
  st->add_option("--speed", track.speed, "train speed [m/s]");
  st->add_option("--seed", track.seed, "random seed");
  st->add_flag("--no-shadow", track_no_shadow, "no moving shadow");
  st->add_option("--out", track_out, "output directory");

  cairn::app::BuildMapArgs build_map;
  auto* bm = commands.Adopt(cairn::app::AddBuildMapCommand(app, &build_map));
  cairn::app::SetCloudFilter(cairn::app::PclCloudFilter);
  cairn::app::SetMpiBuild(cairn::app::RunBuildMapMpi);
  cairn::app::SetBagBuild(cairn::app::BuildFromBags);

  cairn::app::SecurityArgs security;
  auto* sec = commands.Add("security", "DDS Security setup (PKI-DH, Access-Permissions, AES-GCM-GMAC) with openssl");
  sec->require_subcommand(1);
  auto* sec_init = commands.Add("init", "identity and permissions CAs, a signed governance, one participant per role "
                                               "(DIR/server, DIR/operator, DIR/sensor, DIR/viewer)", sec);
  sec_init->add_option("dir", security.dir, "folder to make (existing CA files in DIR/ca are kept: a site CA)")->required();
  sec_init->add_option("--days", security.days, "validity of certificates and permissions")->check(CLI::Range(1, 36500));
  auto* sec_add = commands.Add("add", "issue one more participant in an initialised folder", sec);
  sec_add->add_option("name", security.name, "participant name (its folder, its certificate's CN)")->required();
  sec_add->add_option("--role", security.role, "server | operator | sensor | viewer")->required();
  sec_add->add_option("--dir", security.dir, "the folder of `cairn security init`");
  sec_add->add_option("--days", security.days, "validity of certificate and permissions")->check(CLI::Range(1, 36500));
  sec_add->add_flag("--replace", security.replace,
                    "issue anew over a participant that exists (new key, certificate and permissions)");

  cairn::app::MapMergeArgs map_merge;
  auto* mm = commands.Add("map-merge", "the tiles of build-map --mpi --tiles DIR as one map");
  mm->add_option("index", map_merge.index, "DIR/index.json")->required();
  mm->add_option("--out", map_merge.out, "map file (.bt or .ot)");

  cairn::app::StereoArgs stereo;
  auto* so = commands.Add("stereo",
                                "Walsh-coefficient stereo matching (Adjouadi et al. 2D/2) of a rectified pair "
                                "-> float disparity PFM (0 = no match) and JSON statistics");
  so->add_option("left", stereo.left, "left PNG")->required();
  so->add_option("right", stereo.right, "right PNG")->required();
  so->add_option("--max-disparity", stereo.max_disparity, "largest disparity searched [px]")->required();
  so->add_option("--sigma", stereo.sigma, "Gaussian pre-filter sigma [px]");
  so->add_option("--window", stereo.window, "Walsh window n (4, 8, 16)");
  so->add_option("--epsilon", stereo.epsilon, "consistency tolerance [px]");
  so->add_option("--threshold", stereo.threshold, "feature threshold: |a1| >= threshold * n");
  so->add_option("--threads", stereo.threads, "1 or 2: rows matched on two threads (the same disparities)");
  so->add_option("--out", stereo.out, "disparity image (.pfm)")
      ->check([](const std::string& v) { return v.size() > 4 && v.substr(v.size() - 4) == ".pfm" ? "" : "must end in .pfm (the disparity is written as a PFM)"; });
  so->add_option("--ground-truth", stereo.ground_truth, "disparity PNG to evaluate against (0 = unknown)");
  so->add_option("--mask", stereo.mask, "evaluate only where this PNG is non-zero");
  so->add_option("--cloud", stereo.cloud, "write the matches as a point cloud (.pcd or .ply), left-camera frame");
  so->add_option("--focal", stereo.focal, "focal length [px] (for --cloud)");
  so->add_option("--baseline", stereo.baseline, "baseline [m] (for --cloud)");
  so->add_option("--cx", stereo.cx, "principal point x [px] (default: image centre)");
  so->add_option("--cy", stereo.cy, "principal point y [px] (default: image centre)");
  so->add_option("--voxel", stereo.voxel, "PCL voxel-grid leaf for the cloud [m] (0: off)");
  so->add_option("--outlier-k", stereo.outlier_k, "PCL statistical outlier removal for the cloud, neighbours (0: off)");
  so->add_option("--outlier-std", stereo.outlier_std, "... and its stddev multiplier");

  cairn::app::RecordArgs record;
  cairn::app::DdsFlags record_dds;
  auto* rec = commands.Add("record", "write the live sensor topics (cairn/sensors/*) into a Cairn sensor log");
  rec->add_option("--out", record.out, "log file (.cairnlog; appended to if it exists)");
  rec->add_option("--seconds", record.seconds, "how long to record")->check(CLI::Range(0.001, 86400.0));
  rec->add_option("--max-samples", record.max_samples,
                  "stop after this many sensor samples and the crater set being served (waited for at most 5 s; 0: "
                  "no limit)");
  record_dds.Add(rec);

  cairn::app::MapSaveArgs map_save;
  cairn::app::DdsFlags map_save_dds;
  auto* ms = commands.Add("map-save", "cairnd's live map into a .bt file (the `map` query; octomap_server's octomap_saver)");
  ms->add_option("out", map_save.out, "map file to write (.bt)")->required();
  ms->add_option("--timeout", map_save.timeout, "seconds for cairnd to be found and answer")->capture_default_str();
  map_save_dds.Add(ms);

  cairn::app::PlayArgs play;
  cairn::app::DdsFlags play_dds;
  auto* pl = commands.Add("play", "publish a sensor log, ScanGraph or point cloud onto cairn/sensors/* and count the acknowledgements");
  pl->add_option("input", play.input, "sensor log (.cairnlog), OctoMap ScanGraph (.graph), point cloud (.pcd .ply .xyz .txt .dat, .bz2) or ROS bag (.bag, .mcap, .db3, bag directory: PointCloud2, LaserScan and Range placed by /tf, stamped as recorded)")->required();
  pl->add_option("--rate", play.rate, "time scale of the recorded stamps (2: twice as fast; 0: as fast as acknowledged)")
      ->check(CLI::Range(0.0, 1e6))->capture_default_str();
  pl->add_flag("--loop", play.loop, "start over at the end, until SIGINT/SIGTERM");
  pl->add_option("--rounds", play.rounds, "play the input this many times")->check(CLI::Range(1, 1000000));
  pl->add_option("--origin", play.origin, "sensor origin x,y,z of a single point cloud [m]")->capture_default_str();
  pl->add_option("--max-range", play.max_range, "max range of a graph's or cloud's rays [m] (-1: none)")->capture_default_str();
  pl->add_option("--ack-timeout", play.ack_timeout, "seconds to wait for each acknowledgement")
      ->check(CLI::Range(0.001, 3600.0))->capture_default_str();
  pl->add_option("--resend-after", play.resend_after,
                 "seconds before a sample still unacknowledged is published again with the same id (cairnd "
                 "acknowledges a repeat without applying it twice), until --ack-timeout")
      ->check(CLI::Range(0.01, 3600.0))->capture_default_str();
  pl->add_option("--readers", play.readers,
                 "readers of each sensor topic to wait for before the first sample (cairnd's; 2 with a `cairn "
                 "record` beside it, which otherwise misses what goes out before it matches)")
      ->check(CLI::Range(1, 64))->capture_default_str();
  pl->add_option("--world-id", play.world_id, "world key of the crater sets in a log")->capture_default_str();
  pl->add_option("--regions", play.regions,
                 "region table of a sharded world (docs/scale.md): each sample goes to the shards whose tiles it "
                 "touches, and counts as acknowledged when all of them acknowledged it");
  play_dds.Add(pl);

  std::string bag_info;
  auto* bi = commands.Add("bag-info", "a ROS bag's topics, types, message counts, time range and TF tree "
                                            "(as rosbag info / ros2 bag info); --json for one JSON document");
  bi->add_option("bag", bag_info, "ROS 1 bag (.bag) or ROS 2 bag (.mcap, .db3, bag directory)")->required();

  cairn::app::MapExportArgs map_export;
  auto* me = commands.Add("map-export", "occupied voxel centres of a map as PCD and/or PLY");
  me->add_option("map", map_export.map, "map file (.bt or .ot)")->required();
  me->add_option("--pcd", map_export.pcd, "PCD output");
  me->add_option("--ply", map_export.ply, "PLY output");

  cairn::app::SimulateArmArgs arm_sim;
  auto* sa = commands.Add("simulate-arm",
                                "redundant arms (planar PUMA 600, RR-1207 class) reaching targets among "
                                "moving spheres with a simulated sensor skin (Wegerif et al. 1D/1)");
  sa->add_option("--arm", arm_sim.arm, "planar3r, rr1207 or all");
  sa->add_flag("--no-skin", arm_sim.no_skin, "disable the skin (shows the collisions it prevents)");
  sa->add_option("--seconds", arm_sim.seconds, "simulated time per arm")->check(CLI::Range(0.01, 600.0));
  sa->add_option("--frame-every", arm_sim.frame_every, "write a PNG frame every N steps (10 ms)");
  sa->add_option("--out", arm_sim.out_dir, "output directory");

  cairn::app::ArmMapArgs arm_map;
  auto* am = FileCommand(commands, "arm-map",
                         "dexterity map over two joints with singular curves (workspace_map request) -> PNG + "
                         "CSV, optionally the reachable set as .bt",
                         &arm_map.file, "workspace_map request JSON", &arm_map.out_stem);
  am->add_option("--clip", arm_map.clip, "condition numbers above are drawn as this (2B/2 uses 100)");
  am->add_option("--reachable", arm_map.reachable, "also sample N configurations into STEM.bt")
      ->check(CLI::Range(0, 10000000));
  am->add_option("--resolution", arm_map.resolution, "voxel size of the reachable-set tree [m]")
      ->check(FiniteRange(0.001, 100));

  BenchPlannersArgs bench_planners;
  auto* bp = FileCommand(commands, "bench-planners",
                         "OMPL's Benchmark over crater worlds: the exact visibility graph beside OMPL's planners, "
                         "every run against the true optimum -> OMPL logs, summary.csv, pictures",
                         &bench_planners.spec, "benchmark spec JSON (docs/examples/bench_planners.json)",
                         &bench_planners.out_dir, "output directory", "spec");

  PublishArgs publish;
  DdsFlags publish_dds;
  auto* w = commands.Add("world", "world state over DDS");
  w->require_subcommand(1);
  auto* wp = commands.Add("publish", "publish a crater set on cairn/world/craters", w);
  wp->add_option("file", publish.craters_file, "crater JSON")->required();
  wp->add_option("--world-id", publish.world_id, "world key");
  wp->add_option("--version", publish.version, "crater set version (> current)")->capture_default_str();
  wp->add_option("--linger-ms", publish.linger_ms, "stay alive this long after cairnd answered")
      ->check(CLI::Range(0, 3600000))->capture_default_str();
  wp->add_option("--timeout", publish.timeout, "seconds to wait for cairnd's answer (exit 4 without one)")
      ->check(CLI::Range(0.001, 3600.0))->capture_default_str();
  publish_dds.Add(wp);

  // What each command runs (its exit code).
  commands.Runs(q, [&] { return WithDds(query_dds, [&](const auto& dds) { return RunQuery(query, dds); }); });
  commands.Runs(d, [&] { return RunDemo(demo); });
  commands.Runs(s, [&] {
    sim.obstacles = !no_obstacles;
    return RunSimulate(sim);
  });
  commands.Runs(r, [&] {
    if (!render_map.map.empty()) {
      if (render.out_stem != RenderArgs{}.out_stem) render_map.out_stem = render.out_stem;
      return cairn::app::RunRenderMap(render_map);
    }
    if (!render_stewart.empty()) return RunRenderPlatform({render_stewart, render.out_stem});
    return RunRender(render);
  });
  commands.Runs(ws, [&] { return RunWorkspace(workspace); });
  commands.Runs(rp, [&] { return RunRenderPlatform(render_platform); });
  commands.Runs(sa, [&] { return cairn::app::RunSimulateArm(arm_sim); });
  commands.Runs(bm, [&] { return cairn::app::RunBuildMap(build_map); });
  commands.Runs(mm, [&] { return cairn::app::RunMapMerge(map_merge); });
  commands.Runs(sec_init, [&] { return cairn::app::RunSecurityInit(security); });
  commands.Runs(sec_add, [&] { return cairn::app::RunSecurityAdd(security); });
  commands.Runs(me, [&] { return cairn::app::RunMapExport(map_export); });
  commands.Runs(bi, [&] { return cairn::app::RunBagInfo(bag_info); });
  commands.Runs(so, [&] {
    // `--cloud` alone writes the cloud only (it used to write out/disparity.pfm unasked too).
    stereo.write_disparity = so->get_option("--out")->count() > 0 || stereo.cloud.empty();
    return cairn::app::RunStereo(stereo);
  });
  commands.Runs(rec, [&] { return WithDds(record_dds, [&](const auto& dds) { return RunRecord(record, dds); }); });
  commands.Runs(ms, [&] { return WithDds(map_save_dds, [&](const auto& dds) { return RunMapSave(map_save, dds); }); });
  commands.Runs(pl, [&] { return WithDds(play_dds, [&](const auto& dds) { return RunPlay(play, dds); }); });
  commands.Runs(am, [&] { return cairn::app::RunArmMap(arm_map); });
  commands.Runs(bp, [&] { return RunBenchPlanners(bench_planners); });
  commands.Runs(st, [&] {
    track.shadow = !track_no_shadow;
    return RunSimulateTrack(track, track_out);
  });
  commands.Runs(wp, [&] { return WithDds(publish_dds, [&](const auto& dds) { return RunPublish(publish, dds); }); });
  app.set_version_flag("--version", std::string("cairn ") + CAIRN_VERSION);
  return commands.Run(argc, argv);
}
