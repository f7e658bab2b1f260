#include "commands.h"
#include "report.h"

#include <spdlog/spdlog.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <sstream>
#include <thread>
#include <type_traits>

#include <nlohmann/json.hpp>

#include "cairn/services/handlers.h"
#include "cairn/services/dds_client.h"
#include "cairn/services/sharded_client.h"
#include "cairn/services/json_codec.h"
#include "cairn/services/query_registry.h"
#include "cairn/render/scene_render.h"
#include "cairn/sim/runway.h"
#include "runway_files.h"
#include "cairn/sim/simulation.h"
#include "cairn/services/stewart_messages.h"
#include "cairn/services/tracking_messages.h"
#include "cairn/services/ginv_messages.h"
#include "cairn/perception/world_model.h"
#include "cairn/render/dexterity_map_render.h"
#include "cairn/services/map_service.h"
#include "cairn/services/arm_messages.h"
#include "cairn/sim/arm_simulation.h"
#include "cairn/render/workspace_render.h"
#include "cairn/render/platform_render.h"

namespace cairn::app {

using namespace cairn::services;
using namespace cairn::sim;
using namespace cairn::render;
using geometry::Vec2;

namespace {

constexpr int kExitOk = 0;
constexpr int kExitError = 1;
constexpr int kExitStatus = 3;  // a reply was produced but its status is not OK

int Fail(const std::string& message) { return ReportFailure(message, kExitError); }

std::string DataDir(const std::string& given) { return given.empty() ? DefaultRunwayDir() : given; }

Status EnsureDir(const std::string& dir) {
  std::error_code ec;
  std::filesystem::create_directories(dir, ec);
  if (ec) return Error{"cannot create " + dir + ": " + ec.message()};
  return Status();
}

// Creates the folder an output stem or file lives in (nothing to do for a bare name).
Status EnsureParentDir(const std::string& path) {
  const auto dir = std::filesystem::path(path).parent_path();
  return dir.empty() ? Status() : EnsureDir(dir.string());
}

Scene PlanScene(const std::vector<geometry::Ring>& craters, double radius, bool edges) {
  Scene scene;
  scene.craters = craters;
  planning::PreparedWorld world(craters, {radius, 0.02});
  scene.grown = world.graph().map().regions();
  scene.grown_by = radius;
  if (edges) {
    for (const auto& [a, b] : world.graph().Edges())
      scene.visibility_edges.emplace_back(world.graph().map().vertex(a),
                                          world.graph().map().vertex(b));
  }
  return scene;
}

}  // namespace

namespace {

// Embedded answers use the same handlers as cairnd; the context holds the CLI's world (the
// bundled runway or --craters, for path queries without craters of their own) and lets requests
// name map files.
template <typename Q>
Result<typename Q::Reply> AnswerEmbedded(const typename Q::Request& request, const QueryArgs& args) {
  QueryContext context;
  World world;
  if constexpr (std::is_same_v<Q, PathQuery>) {
    if (!request.craters) {
      const std::string file = args.craters_file.empty() ? DefaultRunwayDir() + "/craters.json" : args.craters_file;
      auto craters = ReadCraterFile(file);
      if (!craters) return craters.error();
      if (Status bad = world.SetCraters(std::move(*craters), 1); !bad.ok()) return Error{file + ": " + bad.message()};
    }
  }
  context.world = &world;
  return Answer<Q>(request, context);
}

// Replies as the handlers format them, or on one line (--lines: one reply per line).
std::string Print(const std::string& json, const QueryArgs& args) {
  if (!args.compact) return json;
  const auto j = nlohmann::json::parse(json, nullptr, false);
  return j.is_discarded() ? json : j.dump(-1, ' ', false, nlohmann::json::error_handler_t::replace);
}

// The exit code of one reply (0 OK, 3 another status), added to the reply object under --json,
// as every other command's JSON summary carries it.
std::string PrintReply(const std::string& json, const QueryArgs& args, int exit_code) {
  if (!JsonOutput()) return Print(json, args);
  auto j = nlohmann::json::parse(json, nullptr, false);
  if (j.is_discarded() || !j.is_object()) return Print(json, args);
  j["exit_code"] = exit_code;
  return j.dump(args.compact ? -1 : 2, ' ', false, nlohmann::json::error_handler_t::replace);
}

// One request document, answered embedded or by cairnd; prints the reply (JSON) and returns the
// exit code.
// `--repeat N`: the request N times (ids ID-k), one JSON line of round-trip statistics [us] — a
// latency probe across hosts, with and without security (scripts/bench-hosts). Exit 0 when
// every reply was OK.
template <typename Q>
int RepeatQuery(typename Q::Request request, const QueryArgs& args, DdsClient* client) {
  const std::string id = request.id.empty() ? std::string(Q::kName) : request.id;
  std::vector<double> us;
  int not_ok = 0, lost = 0;
  std::string last_message;
  if (args.server) {  // discovery and the first write's race with it are not the round trip
    request.id = id + "-warmup";
    static_cast<void>(client->Call<Q>(request, std::chrono::milliseconds(args.timeout_ms)));
  }
  for (int k = 0; k < args.repeat; ++k) {
    request.id = id + "-" + std::to_string(k);
    const auto t0 = std::chrono::steady_clock::now();
    auto reply = args.server ? client->Call<Q>(request, std::chrono::milliseconds(args.timeout_ms))
                             : AnswerEmbedded<Q>(request, args);
    const double t = std::chrono::duration<double, std::micro>(std::chrono::steady_clock::now() - t0).count();
    if (!reply) {
      ++lost;
      last_message = reply.message();
    } else if (reply->status != QueryStatus::kOk) {
      ++not_ok;
      last_message = reply->message;
    } else {
      us.push_back(t);
    }
  }
  std::sort(us.begin(), us.end());
  const auto at = [&](double p) { return us.empty() ? 0.0 : us[std::min(us.size() - 1, static_cast<size_t>(p * us.size()))]; };
  nlohmann::json j = {{"type", Q::kName}, {"id", id},         {"repeat", args.repeat}, {"ok", us.size()},
                      {"not_ok", not_ok}, {"lost", lost},     {"p50_us", at(0.5)},     {"p90_us", at(0.9)},
                      {"p99_us", at(0.99)}, {"max_us", us.empty() ? 0.0 : us.back()}, {"server", args.server}};
  if (!last_message.empty()) j["last_failure"] = last_message;
  std::cout << j.dump(-1, ' ', false, nlohmann::json::error_handler_t::replace) << std::endl;
  return lost ? kExitError : not_ok ? kExitStatus : kExitOk;
}

template <typename Q>
int RunOneQuery(const std::string& text, const QueryArgs& args, const DdsConfig& dds, DdsClient* client,
                ShardedClient* sharded) {
  typename Q::Request request;
  if (auto st = Q::ParseJson(text, &request); !st.ok()) {
    std::cout << Print(Q::ToJson(StatusReply<Q>(request.id, QueryStatus::kInvalidRequest, st.message())), args) << std::endl;
    return kExitStatus;
  }
  if (args.server) {
    if (const auto local = JsonOnlyFieldsSet(request); !local.empty()) {
      std::cout << Print(Q::ToJson(StatusReply<Q>(request.id, QueryStatus::kInvalidRequest,
                                                  "\"" + local.front() + "\" is read by an embedded query only: cairnd "
                                                  "never opens a file a client names (it answers from its live map; a "
                                                  "path uses it with \"use_map\": true); drop it with --server")),
                         args)
                << std::endl;
      return kExitStatus;
    }
  }
  std::unique_ptr<DdsClient> own;
  if (args.server && !client) {
    auto created = DdsClient::Create(dds);
    if (!created) return Fail(created.message());
    own = std::move(*created);
    client = own.get();
  }
  if (args.repeat > 0) return RepeatQuery<Q>(request, args, client);
  const auto timeout = std::chrono::milliseconds(args.timeout_ms);
  Result<typename Q::Reply> reply = Error{"not asked"};
  if constexpr (std::is_same_v<Q, MapQueryQuery>) {
    if (sharded) reply = sharded->MapQuery(request, timeout);  // fanned out to the shards, merged
  }
  if (!sharded || !std::is_same_v<Q, MapQueryQuery>)
    reply = args.server ? client->Call<Q>(request, timeout) : AnswerEmbedded<Q>(request, args);
  if (!reply) {
    if (!args.compact) return Fail(reply.message());
    // A JSON-lines caller reads one reply per request, so a transport failure is a reply too.
    std::cout << Print(Q::ToJson(StatusReply<Q>(request.id, QueryStatus::kInternalError, reply.message())), args)
              << std::endl;
    return kExitError;
  }
  const int code = reply->status == QueryStatus::kOk ? kExitOk : kExitStatus;
  std::cout << PrintReply(Q::ToJson(*reply), args, code) << std::endl;
  return code;
}

std::string KnownQueryList() {
  std::string out;
  for (const auto& name : QueryNames()) out += (out.empty() ? "" : ", ") + name;
  return out;
}

}  // namespace

namespace {

// One request document: its reply on one line of stdout; the exit code it earns.
int AnswerDocument(const std::string& text, const QueryArgs& args, const DdsConfig& dds, DdsClient* client,
                   ShardedClient* sharded) {
  auto type = RequestType(text);
  if (!type) {
    // Not even a typed object: answer in the common reply shape, echoing an id if one is readable.
    PathRequestMsg request;
    static_cast<void>(ParsePathRequest(text, &request));  // only to recover the id
    std::cout << Print(QueryErrorToJson(request.id, type.message()), args) << std::endl;
    return kExitStatus;
  }
  int code = kExitError;
  const bool known = VisitQuery(*type, [&](auto q) { code = RunOneQuery<decltype(q)>(text, args, dds, client, sharded); });
  if (!known) {
    PathRequestMsg request;
    static_cast<void>(ParsePathRequest(text, &request));  // only to recover the id
    std::cout << Print(QueryErrorToJson(request.id, "unknown query type \"" + *type + "\"; known: " + KnownQueryList()),
                       args)
              << std::endl;
    return kExitStatus;
  }
  return code;
}

// The exit code of several answers: an error (1) outranks a non-OK status (3), which outranks 0.
int Worst(int a, int b) {
  if (a == kExitError || b == kExitError) return kExitError;
  return std::max(a, b);
}

}  // namespace

int RunQuery(const QueryArgs& args, const DdsConfig& dds) {
  if (args.files.empty() && args.lines.empty()) return Fail("give request files, or --lines FILE|-");
  if (!args.lines.empty() && !args.files.empty()) return Fail("give request files or --lines, not both");
  // One DDS participant for every request: discovery is paid once, not per request.
  std::unique_ptr<DdsClient> client;
  std::unique_ptr<ShardedClient> sharded;
  if (!args.regions.empty()) {
    // A sharded world: one participant per shard; queries other than map_query go to the first.
    if (!args.server) return Fail("--regions needs --server (embedded queries answer from one map)");
    if (args.repeat > 0) return Fail("--repeat measures one cairnd; it does not take --regions");
    auto table = RegionTable::Load(args.regions);
    if (!table) return Fail(table.message());
    auto created = ShardedClient::Create(std::move(*table), dds);
    if (!created) return Fail(created.message());
    sharded = std::move(*created);
  } else if (args.server) {
    auto created = DdsClient::Create(dds);
    if (!created) return Fail(created.message());
    client = std::move(*created);
  }
  DdsClient* first = sharded ? &sharded->shard(0) : client.get();
  int code = kExitOk;
  if (!args.lines.empty()) {
    std::istringstream file;
    if (args.lines != "-") {
      // ReadFile refuses FIFOs and devices like every other reader (no request may wedge the CLI).
      auto text = ReadFile(args.lines);
      if (!text) return Fail(text.message());
      file.str(std::move(*text));
    }
    std::istream& in = args.lines == "-" ? std::cin : file;
    std::string line;
    int n = 0;
    while (std::getline(in, line)) {
      ++n;
      if (line.find_first_not_of(" \t\r") == std::string::npos) continue;  // blank lines are not requests
      QueryArgs one_line = args;
      one_line.compact = true;
      code = Worst(code, AnswerDocument(line, one_line, dds, first, sharded.get()));
    }
    if (n == 0) return Fail(args.lines + " holds no requests");
    return code;
  }
  for (const auto& f : args.files) {
    auto text = f == "-" ? Result<std::string>(std::string(std::istreambuf_iterator<char>(std::cin), {})) : ReadFile(f);
    if (!text) {
      code = Worst(code, Fail(text.message()));
      continue;
    }
    code = Worst(code, AnswerDocument(*text, args, dds, first, sharded.get()));
  }
  return code;
}

namespace {

std::string FormatMetres(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.3f m", v);
  return buf;
}

std::string FormatSeconds(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.1f s", v);
  return buf;
}

// Commands that read one kind of request file refuse another kind by name.
Status CheckType(const std::string& text, const char* expected, const std::string& command) {
  auto type = RequestType(text);
  if (!type) return type.error();
  if (*type == expected) return Status();
  return Error{command + " needs a \"" + expected + "\" request, got \"" + *type + "\""};
}

// Reads `file` as a request of query Q for `command`. False with *exit_code set (and the error
// reported: a refused request as a reply on stdout, like `cairn query`) when it cannot be used.
template <typename Q>
bool ReadRequestFile(const std::string& file, const std::string& command, typename Q::Request* request,
                     int* exit_code) {
  auto text = ReadFile(file);
  if (!text) return *exit_code = Fail(text.message()), false;
  if (auto st = CheckType(*text, Q::kName, command); !st.ok()) return *exit_code = Fail(st.message()), false;
  if (auto st = Q::ParseJson(*text, request); !st.ok()) {
    std::cout << QueryErrorToJson(request->id, st.message()) << std::endl;
    return *exit_code = kExitStatus, false;
  }
  return true;
}

}  // namespace

int RunSimulateScenario(const RunwayData& data, const Route& route, bool obstacles,
                        const std::string& out_dir, SimulationResult* out, Report* report) {
  SimulationScenario scenario;
  scenario.craters = data.craters;
  scenario.start = route.start;
  scenario.goal = route.goal;
  scenario.vehicle = data.vehicle;
  if (obstacles) scenario.obstacles = data.obstacles;
  *out = RunSimulation(scenario);
  const std::string stem = out_dir + "/drive_" + route.name;
  if (auto st = WriteTraceCsv(*out, stem + ".csv"); !st.ok()) return Fail(st.message());
  Scene scene = PlanScene(data.craters, data.vehicle.radius + scenario.tracking_margin, false);
  scene.paths = out->plans;
  for (const auto& row : out->trace) scene.trace.push_back({row.x, row.y});
  for (const auto& o : scenario.obstacles) scene.obstacles.push_back(ObstacleAt(o, out->time));
  scene.title = "drive " + route.name + ": " + out->message + " in " + FormatSeconds(out->time) + ", " +
                std::to_string(out->replans) + " replans";
  if (!scenario.obstacles.empty()) scene.notes.push_back("obstacles shown at t = " + FormatSeconds(out->time));
  if (auto st = RenderScene(scene, stem); !st.ok()) return Fail(st.message());
  nlohmann::json drive = {{"route", route.name},
                          {"reached_goal", out->reached_goal},
                          {"message", out->message},
                          {"time", out->time},
                          {"replans", out->replans},
                          {"min_crater_clearance", out->min_crater_clearance},
                          {"files", {stem + ".csv", stem + ".svg", stem + ".png"}}};
  // "no obstacles": there is no clearance to report (null), not a clearance of 0.
  drive["min_obstacle_clearance"] = scenario.obstacles.empty() ? nlohmann::json() : nlohmann::json(out->min_obstacle_clearance);
  (*report)["drives"].push_back(drive);
  report->Say(
      "drive %-10s %s in %.1f s, %d replans, min crater clearance %.3f m, %s -> %s.csv/.svg/.png\n",
      route.name.c_str(), out->reached_goal ? "reached goal" : "FAILED", out->time, out->replans,
      out->min_crater_clearance,
      scenario.obstacles.empty() ? "no obstacles"
                                 : ("min obstacle clearance " + FormatMetres(out->min_obstacle_clearance)).c_str(),
      stem.c_str());
  return out->reached_goal ? kExitOk : kExitStatus;
}

int RunDemo(const DemoArgs& args) {
  auto data = LoadRunway(DataDir(args.data_dir));
  if (!data) return Fail(data.message());
  if (auto st = EnsureDir(args.out_dir); !st.ok()) return Fail(st.message());
  const double radius = data->vehicle.radius + SimulationScenario{}.tracking_margin;
  World world;
  if (Status bad = world.SetCraters(data->craters, 1); !bad.ok()) return Fail(bad.message());
  Report report;
  report["craters"] = data->craters.size();
  report["vehicle_radius"] = data->vehicle.radius;
  report["planning_radius"] = radius;
  report["out_dir"] = args.out_dir;
  report.Say("runway: %zu craters, vehicle radius %.2f m, planning radius %.2f m\n",
             data->craters.size(), data->vehicle.radius, radius);
  int code = kExitOk;
  bool graph_built = false;  // the first route builds the visibility graph; the others reuse it
  for (const Route& route : data->routes) {
    PathRequestMsg request;
    request.id = "demo-" + route.name;
    request.query = {route.start, route.goal, radius, 0.02};
    const auto t0 = std::chrono::steady_clock::now();
    const PathReplyMsg reply = HandlePath(request, world);
    const double ms =
        std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
    std::ofstream(args.out_dir + "/path_" + route.name + ".json") << PathReplyToJson(reply) << "\n";
    report["paths"].push_back({{"route", route.name},
                               {"status", std::string(ToString(reply.status))},
                               {"vertices", reply.path.size()},
                               {"length", reply.length},
                               {"ms", ms},
                               {"graph", graph_built ? "reused" : "built"},
                               {"files", {args.out_dir + "/path_" + route.name + ".json",
                                          args.out_dir + "/path_" + route.name + ".svg",
                                          args.out_dir + "/path_" + route.name + ".png"}}});
    report.Say("path  %-10s (%.2f, %.2f) -> (%.2f, %.2f): %s, %zu vertices, length %.3f m "
               "(%.1f ms, %s)\n",
               route.name.c_str(), route.start.x, route.start.y, route.goal.x, route.goal.y,
               std::string(ToString(reply.status)).c_str(), reply.path.size(), reply.length, ms,
               graph_built ? "on the graph built for the first route" : "graph build included");
    graph_built = true;
    if (reply.status != QueryStatus::kOk) code = kExitStatus;
    Scene scene = PlanScene(data->craters, radius, true);
    scene.paths = {reply.path};
    scene.title = "path " + route.name + ": length " + FormatMetres(reply.length);
    if (auto st = RenderScene(scene, args.out_dir + "/path_" + route.name); !st.ok()) return Fail(st.message());
  }
  SimulationResult result;
  const int sim = RunSimulateScenario(*data, data->routes[1], true, args.out_dir, &result, &report);
  if (sim != kExitOk) code = sim;
  SimulationResult paper;
  const int sim2 = RunSimulateScenario(*data, data->routes[0], false, args.out_dir, &paper, &report);
  if (sim2 != kExitOk) code = sim2;
  report.Say("outputs in %s/\n", args.out_dir.c_str());
  // The world model: rebuild the bundled simulated drive (tools/make_world_log, Embree) into a map.
  {
    const std::string log = DataDir(args.data_dir) + "/../world/sensors.cairnlog";
    perception::WorldModel map(0.1);
    auto built = BuildMapFromLog(log, &map, nullptr);
    if (!built) return Fail(built.message());
    if (auto st = map.WriteBinary(args.out_dir + "/world.bt"); !st.ok()) return Fail(st.message());
    const auto st = map.Stats();
    report["world"] = {{"samples", built->applied},     {"file", args.out_dir + "/world.bt"},
                       {"occupied_leaves", st.occupied_leaves}, {"free_leaves", st.free_leaves},
                       {"resolution", st.resolution},     {"craters", map.craters().size()}};
    report.Say("world %d sensor samples (sonar ring, Walsh stereo and a PUMA 560 skin, simulated with Embree) -> %s/world.bt: "
               "%zu occupied / %zu free leaves at %.2f m, %zu craters as columns\n",
               built->applied, args.out_dir.c_str(), st.occupied_leaves, st.free_leaves, st.resolution,
               map.craters().size());
  }
  return report.Done(code);
}

int RunSimulate(const SimulateArgs& args) {
  auto data = LoadRunway(DataDir(args.data_dir));
  if (!data) return Fail(data.message());
  if (auto st = EnsureDir(args.out_dir); !st.ok()) return Fail(st.message());
  for (const Route& route : data->routes) {
    if (route.name != args.route) continue;
    SimulationResult result;
    Report report;
    return report.Done(RunSimulateScenario(*data, route, args.obstacles, args.out_dir, &result, &report));
  }
  return Fail("no route named '" + args.route + "' in the scenario");
}

int RunRender(const RenderArgs& args) {
  const std::string file =
      args.craters_file.empty() ? DefaultRunwayDir() + "/craters.json" : args.craters_file;
  auto craters = ReadCraterFile(file);
  if (!craters) return Fail(craters.message());
  if (Status bad = planning::ValidateCraters(*craters, {}); !bad.ok()) return Fail(file + ": " + bad.message());
  Scene scene = PlanScene(*craters, args.robot_radius, args.edges);
  for (const auto& reply_file : args.reply_files) {
    auto reply_text = ReadFile(reply_file);
    if (!reply_text) return Fail(reply_text.message());
    PathReplyMsg reply;
    if (auto st = ParsePathReply(*reply_text, &reply); !st.ok()) return Fail(st.message());
    scene.paths.push_back(reply.path);
  }
  if (!args.trace_file.empty()) {
    std::ifstream in(args.trace_file);
    if (!in) return Fail("cannot open " + args.trace_file);
    std::string line;
    std::getline(in, line);  // header
    while (std::getline(in, line)) {
      std::stringstream ss(line);
      std::string t, x, y;
      if (std::getline(ss, t, ',') && std::getline(ss, x, ',') && std::getline(ss, y, ','))
        scene.trace.push_back({std::stod(x), std::stod(y)});
    }
  }
  if (auto st = EnsureParentDir(args.out_stem); !st.ok()) return Fail(st.message());
  if (auto st = RenderScene(scene, args.out_stem); !st.ok()) return Fail(st.message());
  Report report;
  report["files"] = {args.out_stem + ".svg", args.out_stem + ".png"};
  report["craters"] = craters->size();
  report["paths"] = scene.paths.size();
  report["trace_points"] = scene.trace.size();
  report.Say("wrote %s.svg and %s.png\n", args.out_stem.c_str(), args.out_stem.c_str());
  return report.Done(kExitOk);
}

int RunWorkspace(const WorkspaceArgs& args) {
  StewartWorkspaceRequestMsg request;
  if (int code; !ReadRequestFile<StewartWorkspaceQuery>(args.file, "cairn workspace", &request, &code)) return code;
  const StewartWorkspaceReplyMsg reply = Answer<StewartWorkspaceQuery>(request, QueryContext{});
  std::cout << StewartWorkspaceReplyToJson(reply) << std::endl;
  if (reply.status != QueryStatus::kOk) return kExitStatus;
  if (auto st = EnsureParentDir(args.out_stem); !st.ok()) return Fail(st.message());
  if (auto st = WriteWorkspaceFiles(reply.grid, args.out_stem); !st.ok()) return Fail(st.message());
  std::fprintf(stderr, "wrote %s_xy.png, %s_xz.png, %s.bt\n", args.out_stem.c_str(),
               args.out_stem.c_str(), args.out_stem.c_str());
  return kExitOk;
}

int RunRenderPlatform(const RenderPlatformArgs& args) {
  auto text = ReadFile(args.file);
  if (!text) return Fail(text.message());
  if (auto st = CheckType(*text, "stewart_check", "cairn render --stewart"); !st.ok()) return Fail(st.message());
  StewartCheckRequestMsg request;
  if (auto st = ParseStewartCheckRequest(*text, &request); !st.ok()) return Fail(st.message());
  if (!request.pose) return Fail("render-platform needs a stewart_check request with a pose");
  const StewartCheckReplyMsg reply = Answer<StewartCheckQuery>(request, QueryContext{});
  if (reply.status != QueryStatus::kOk) return Fail(reply.message);
  if (auto st = EnsureParentDir(args.out_stem); !st.ok()) return Fail(st.message());
  if (auto st = RenderPlatform(request.platform.platform, *request.pose, reply.violations, args.out_stem); !st.ok())
    return Fail(st.message());
  Report report;
  report["files"] = {args.out_stem + ".png", args.out_stem + ".svg"};
  report["violations"] = nlohmann::json::array();
  for (const auto& v : reply.violations) report["violations"].push_back({{"constraint", v.constraint}, {"legs", v.legs}, {"margin", v.margin}});
  report.Say("wrote %s.png and %s.svg (%zu violations)\n", args.out_stem.c_str(), args.out_stem.c_str(),
             reply.violations.size());
  return report.Done(kExitOk);
}

int RunSimulateTrack(const TrackSimulationOptions& options, const std::string& out_dir) {
  std::string error;
  if (auto st = EnsureDir(out_dir); !st.ok()) return Fail(st.message());
  const TrackSimulationResult r = SimulateTrack(options);
  if (auto st = WriteTrackOutputs(r, out_dir); !st.ok()) return Fail(st.message());
  Report report;
  report["frames"] = r.frames;
  report["measurements"] = r.measurements;
  report["missed"] = r.missed;
  report["delay"] = options.delay;
  report["rms"] = {{"triangulation", r.rms_triangulation}, {"raw", r.rms_raw}, {"paper", r.rms_paper},
                   {"kalman_cv", r.rms_cv}, {"kalman_ca", r.rms_ca}};  // [m]
  report["kalman_q"] = {{"cv", r.cv_q}, {"ca", r.ca_q}};
  report["files"] = {out_dir + "/track.csv", out_dir + "/track_s.png", out_dir + "/track_xy.png"};
  report.Say("%d frames, %d measurements (%d missed), triangulation RMS %.2f mm\n", r.frames, r.measurements,
             r.missed, 1e3 * r.rms_triangulation);
  report.Say("position error now (after %.2f s latency), RMS: raw %.2f mm, paper's filter %.2f mm, "
             "Kalman CV %.2f mm (best q %g), Kalman CA %.2f mm (best q %g)\n",
             options.delay, 1e3 * r.rms_raw, 1e3 * r.rms_paper, 1e3 * r.rms_cv, r.cv_q, 1e3 * r.rms_ca, r.ca_q);
  report.Say("wrote %s/track.csv, track_s.png, track_xy.png\n", out_dir.c_str());
  return report.Done(kExitOk);
}

int RunSimulateArm(const SimulateArmArgs& args) {
  std::vector<std::string> arms;
  if (args.arm == "all") arms = {"planar3r", "rr1207"};
  else if (args.arm == "planar3r" || args.arm == "rr1207") arms = {args.arm};
  else return Fail("--arm must be planar3r, rr1207 or all");
  if (!(args.seconds > 0) || args.seconds > 600) return Fail("--seconds must be in (0, 600]");
  Report report;
  for (const auto& name : arms) {
    ArmSimConfig cfg = ArmScenario(name);
    cfg.skin_enabled = !args.no_skin;
    cfg.duration = args.seconds;
    const ArmSimResult r = SimulateArm(cfg);
    std::string error;
    if (auto st = WriteArmSimFiles(cfg, r, args.out_dir, name, args.frame_every); !st.ok()) return Fail(st.message());
    report["arms"].push_back({{"arm", name},
                              {"skin", cfg.skin_enabled},
                              {"skin_elements", r.skin_elements},
                              {"steps", r.trace.size()},
                              {"min_clearance", r.min_clearance},
                              {"targets_reached", r.targets_reached},
                              {"targets", cfg.targets.size()},
                              {"mean_task_error", r.mean_task_error},
                              {"final_task_error", r.final_task_error},
                              {"steps_in_mode", {r.steps_mode[1], r.steps_mode[2], r.steps_mode[3]}},
                              {"csv", args.out_dir + "/" + name + ".csv"}});
    report.Say("%s: skin %s (%d elements), %zu steps, min clearance %.4f m, targets reached %d/%zu, "
               "task error mean %.4f m final %.4f m, steps in mode 1/2/3: %d/%d/%d\n",
               name.c_str(), cfg.skin_enabled ? "on" : "off", r.skin_elements, r.trace.size(), r.min_clearance,
               r.targets_reached, cfg.targets.size(), r.mean_task_error, r.final_task_error, r.steps_mode[1],
               r.steps_mode[2], r.steps_mode[3]);
  }
  report["out_dir"] = args.out_dir;
  report.Say("wrote %s/<arm>.csv and <arm>_NNNN.png frames\n", args.out_dir.c_str());
  return report.Done(kExitOk);
}

int RunArmMap(const ArmMapArgs& args) {
  WorkspaceMapRequestMsg request;
  if (int code; !ReadRequestFile<WorkspaceMapQuery>(args.file, "cairn arm-map", &request, &code)) return code;
  const auto reply = HandleWorkspaceMap(request);
  if (reply.status != QueryStatus::kOk) {
    std::cout << WorkspaceMapReplyToJson(reply) << std::endl;
    return kExitStatus;
  }
  if (auto st = EnsureParentDir(args.out_stem); !st.ok()) return Fail(st.message());
  std::string unit_i = "rad", unit_j = "rad";  // the laser tracker's swept joints are revolute
  if (request.chain) {
    ArmChainMsg chain = *request.chain;
    if (ResolveArmChain(&chain).ok()) {
      auto unit = [&](int joint) {
        return joint >= 0 && joint < static_cast<int>(chain.chain.joints.size()) &&
                       chain.chain.joints[joint].type == geometry::JointType::kPrismatic
                   ? "m"
                   : "rad";
      };
      unit_i = unit(reply.map.spec.joint_i);
      unit_j = unit(reply.map.spec.joint_j);
    }
  }
  if (auto st = WriteJointMapFiles(reply.map, args.out_stem, args.clip, unit_i, unit_j); !st.ok())
    return Fail(st.message());
  Report report;
  report["message"] = reply.message;
  report["files"] = {args.out_stem + ".png", args.out_stem + ".csv"};
  report["singular_cells"] = reply.map.singular_cells.size();
  report.Say("%s\nwrote %s.png and %s.csv\n", reply.message.c_str(), args.out_stem.c_str(), args.out_stem.c_str());
  if (args.reachable > 0) {
    if (!request.chain) return Fail("--reachable needs a chain (not the laser tracker)");
    ArmChainMsg chain = *request.chain;
    if (auto st = ResolveArmChain(&chain); !st.ok()) return Fail(st.message());
    const auto samples = geometry::SampleReachableSet(chain.chain, request.rows, request.measure, args.reachable, 1993);
    if (auto st = WriteReachableSet(samples, args.resolution, args.out_stem + ".bt"); !st.ok()) return Fail(st.message());
    report["reachable"] = {{"samples", args.reachable}, {"resolution", args.resolution},
                           {"files", {args.out_stem + ".bt", args.out_stem + ".bt.csv"}}};
    report.Say("wrote %s.bt (%d seeded samples at %.3f m) and %s.bt.csv\n", args.out_stem.c_str(), args.reachable,
               args.resolution, args.out_stem.c_str());
  }
  return report.Done(kExitOk);
}

int RunPublish(const PublishArgs& args, const DdsConfig& dds) {
  constexpr int kExitNoServer = 4;
  if (!(args.timeout > 0 && args.timeout <= 3600)) return Fail("--timeout must be in (0, 3600] s");
  auto craters = ReadCraterFile(args.craters_file);
  if (!craters) return Fail(craters.message());
  auto client = DdsClient::Create(dds);
  if (!client) return Fail(client.message());
  const auto wait = std::chrono::milliseconds(static_cast<int64_t>(args.timeout * 1000));
  if (auto st = client->PublishCraters(args.world_id, args.version, *craters, wait); !st.ok())
    return Fail(st.message());
  nlohmann::json report = {{"world_id", args.world_id}, {"version", args.version}, {"craters", craters->size()}};
  int code = kExitOk;
  if (const auto ack = client->WaitCraterAck(args.world_id, args.version, wait)) {
    report["status"] = ack->accepted ? "accepted" : "rejected";
    report["message"] = ack->message;
    code = ack->accepted ? kExitOk : kExitStatus;
  } else {
    report["status"] = "no_server";
    report["message"] = client->CraterServerPresent()
                            ? "cairnd did not answer within " + geometry::FullPrecision(args.timeout) + " s"
                            : "no cairnd serves cairn/world/craters on this domain (waited " +
                                  geometry::FullPrecision(args.timeout) + " s)";
    code = kExitNoServer;
  }
  report["exit_code"] = code;
  std::cout << report.dump(-1, ' ', false, nlohmann::json::error_handler_t::replace) << std::endl;
  // Transient-local: the set is served to late joiners while we are alive; cairnd republishes an
  // installed set itself, so lingering is only for sets nobody has installed yet.
  if (args.linger_ms > 0) std::this_thread::sleep_for(std::chrono::milliseconds(args.linger_ms));
  return code;
}

}  // namespace cairn::app
