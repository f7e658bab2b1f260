#pragma once
// Subcommands of the `cairn` CLI; each returns the process exit code.
#include <string>
#include <vector>

#include "cairn/services/dds_config.h"
#include "cairn/sim/track_simulation.h"

namespace cairn::app {

struct QueryArgs {
  std::vector<std::string> files;  // each a request document ("-": stdin), answered in order
  std::string lines;               // JSON lines (one request per line; "-": stdin)
  bool server = false;
  std::string craters_file;  // world crater set for embedded queries (default: bundled runway)
  int timeout_ms = 10000;
  bool compact = false;  // each reply on one line (set for --lines)
  int repeat = 0;        // > 0: send each request this many times, print round-trip statistics only
  std::string regions;   // with server: a sharded world's region table (map_query fanned out)
};
int RunQuery(const QueryArgs& args, const services::DdsConfig& dds);

struct DemoArgs {
  std::string data_dir;
  std::string out_dir = "out";
};
int RunDemo(const DemoArgs& args);

struct SimulateArgs {
  std::string data_dir;
  std::string route = "end_to_end";
  bool obstacles = true;
  std::string out_dir = "out";
};
int RunSimulate(const SimulateArgs& args);

struct RenderArgs {
  std::string craters_file;
  std::vector<std::string> reply_files;
  std::string trace_file;
  double robot_radius = 0.0;
  bool edges = false;
  std::string out_stem = "out/render";
};
int RunRender(const RenderArgs& args);

struct WorkspaceArgs {
  std::string file;
  std::string out_stem = "out/workspace";
};
int RunWorkspace(const WorkspaceArgs& args);

struct RenderPlatformArgs {
  std::string file;  // a stewart_check request with a pose
  std::string out_stem = "out/platform";
};
int RunRenderPlatform(const RenderPlatformArgs& args);

int RunSimulateTrack(const sim::TrackSimulationOptions& options, const std::string& out_dir);

struct SimulateArmArgs {
  std::string arm = "all";  // planar3r | rr1207 | all
  bool no_skin = false;
  double seconds = 20;
  int frame_every = 100;
  std::string out_dir = "out/arm";
};
int RunSimulateArm(const SimulateArmArgs& args);

struct ArmMapArgs {
  std::string file;          // workspace_map request
  std::string out_stem = "out/arm_map";
  double clip = 100;         // condition numbers above are drawn as this (2B/2)
  int reachable = 0;         // > 0: also sample this many configurations into out_stem.bt
  double resolution = 0.05;
};
int RunArmMap(const ArmMapArgs& args);

struct PublishArgs {
  std::string craters_file;
  std::string world_id = "runway";
  unsigned long long version = 1;
  int linger_ms = 0;     // stay alive after cairnd answered (the set stays served while we live)
  double timeout = 10;   // seconds to wait for cairnd's answer
};
/// Exit codes: 0 installed, 3 refused by cairnd (its reason printed), 4 no cairnd answered.
int RunPublish(const PublishArgs& args, const services::DdsConfig& dds);

}  // namespace cairn::app
