#include "commands.h"

#include <spdlog/spdlog.h>

#include <chrono>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <sstream>
#include <thread>

#include "cairn/services/dds_client.h"
#include "cairn/services/json_codec.h"
#include "cairn/services/path_handler.h"
#include "cairn/services/render.h"
#include "cairn/services/runway.h"
#include "cairn/services/simulation.h"
#include "cairn/services/stewart_messages.h"
#include "cairn/services/tracking_messages.h"
#include "cairn/services/ginv_messages.h"
#include "cairn/perception/world_model.h"
#include "cairn/services/arm_map_output.h"
#include "cairn/services/map_service.h"
#include "cairn/services/arm_messages.h"
#include "cairn/services/arm_simulation.h"
#include "cairn/services/workspace_output.h"
#include "cairn/services/platform_render.h"

namespace cairn::app {

using namespace cairn::services;
using geometry::Vec2;

namespace {

constexpr int kExitOk = 0;
constexpr int kExitError = 1;
constexpr int kExitStatus = 3;  // a reply was produced but its status is not OK

int Fail(const std::string& message) {
  std::cerr << "cairn: " << message << "\n";
  return kExitError;
}

std::string DataDir(const std::string& given) { return given.empty() ? DefaultRunwayDir() : given; }

bool EnsureDir(const std::string& dir, std::string* error) {
  std::error_code ec;
  std::filesystem::create_directories(dir, ec);
  if (ec) *error = "cannot create " + dir + ": " + ec.message();
  return !ec;
}

Scene PlanScene(const std::vector<geometry::Ring>& craters, double radius, bool edges) {
  Scene scene;
  scene.craters = craters;
  planning::PreparedWorld world(craters, {radius, 0.02});
  scene.grown = world.graph().map().regions();
  if (edges) {
    for (const auto& [a, b] : world.graph().Edges())
      scene.visibility_edges.emplace_back(world.graph().map().vertex(a),
                                          world.graph().map().vertex(b));
  }
  return scene;
}

}  // namespace

namespace {

// Stewart queries share one shape: parse, answer embedded or through cairnd, print.
template <typename Req, typename Rep, typename Parse, typename Embedded, typename Remote,
          typename ToJson>
int RunStewartQuery(const std::string& text, const QueryArgs& args, const DdsConfig& dds,
                    Parse parse, Embedded embedded, Remote remote, ToJson to_json) {
  Req request;
  std::string error;
  if (!parse(text, &request, &error)) {
    std::cout << QueryErrorToJson(request.id, error) << std::endl;
    return kExitStatus;
  }
  Rep reply;
  if (args.server) {
    auto client = DdsClient::Create(dds, &error);
    if (!client) return Fail(error);
    auto answer = remote(*client, request, std::chrono::milliseconds(args.timeout_ms), &error);
    if (!answer) return Fail(error);
    reply = *answer;
  } else {
    reply = embedded(request);
  }
  std::cout << to_json(reply) << std::endl;
  return reply.status == QueryStatus::kOk ? kExitOk : kExitStatus;
}

}  // namespace

int RunQuery(const QueryArgs& args, const DdsConfig& dds) {
  std::string error;
  auto text = args.file == "-" ? std::optional<std::string>(std::string(
                                     std::istreambuf_iterator<char>(std::cin), {}))
                               : ReadFile(args.file, &error);
  if (!text) return Fail(error);
  auto type = RequestType(*text, &error);
  if (type && *type == "stewart_check") {
    return RunStewartQuery<StewartCheckRequestMsg, StewartCheckReplyMsg>(
        *text, args, dds, ParseStewartCheckRequest, HandleStewartCheck,
        [](DdsClient& c, const StewartCheckRequestMsg& r, std::chrono::milliseconds t,
           std::string* e) { return c.StewartCheck(r, t, e); },
        StewartCheckReplyToJson);
  }
  if (type && *type == "stewart_fk") {
    return RunStewartQuery<StewartFkRequestMsg, StewartFkReplyMsg>(
        *text, args, dds, ParseStewartFkRequest, HandleStewartFk,
        [](DdsClient& c, const StewartFkRequestMsg& r, std::chrono::milliseconds t,
           std::string* e) { return c.StewartFk(r, t, e); },
        StewartFkReplyToJson);
  }
  if (type && *type == "stewart_calibrate") {
    return RunStewartQuery<StewartCalibrateRequestMsg, StewartCalibrateReplyMsg>(
        *text, args, dds, ParseStewartCalibrateRequest, HandleStewartCalibrate,
        [](DdsClient& c, const StewartCalibrateRequestMsg& r, std::chrono::milliseconds t,
           std::string* e) { return c.StewartCalibrate(r, t, e); },
        StewartCalibrateReplyToJson);
  }
  if (type && *type == "stewart_workspace") {
    return RunStewartQuery<StewartWorkspaceRequestMsg, StewartWorkspaceReplyMsg>(
        *text, args, dds, ParseStewartWorkspaceRequest, HandleStewartWorkspace,
        [](DdsClient& c, const StewartWorkspaceRequestMsg& r, std::chrono::milliseconds t,
           std::string* e) { return c.StewartWorkspace(r, t, e); },
        StewartWorkspaceReplyToJson);
  }
  if (type && *type == "ginv") {
    return RunStewartQuery<GinvRequestMsg, GinvReplyMsg>(
        *text, args, dds, ParseGinvRequest, HandleGinv,
        [](DdsClient& c, const GinvRequestMsg& r, std::chrono::milliseconds t,
           std::string* e) { return c.Ginv(r, t, e); },
        GinvReplyToJson);
  }
  if (type && *type == "state_transfer") {
    return RunStewartQuery<StateTransferRequestMsg, StateTransferReplyMsg>(
        *text, args, dds, ParseStateTransferRequest, HandleStateTransfer,
        [](DdsClient& c, const StateTransferRequestMsg& r, std::chrono::milliseconds t,
           std::string* e) { return c.StateTransfer(r, t, e); },
        StateTransferReplyToJson);
  }
  if (type && *type == "null_space_step") {
    return RunStewartQuery<NullSpaceStepRequestMsg, NullSpaceStepReplyMsg>(
        *text, args, dds, ParseNullSpaceStepRequest, HandleNullSpaceStep,
        [](DdsClient& c, const NullSpaceStepRequestMsg& r, std::chrono::milliseconds t,
           std::string* e) { return c.NullSpaceStep(r, t, e); },
        NullSpaceStepReplyToJson);
  }
  if (type && *type == "singularity") {
    return RunStewartQuery<SingularityRequestMsg, SingularityReplyMsg>(
        *text, args, dds, ParseSingularityRequest, HandleSingularity,
        [](DdsClient& c, const SingularityRequestMsg& r, std::chrono::milliseconds t,
           std::string* e) { return c.Singularity(r, t, e); },
        SingularityReplyToJson);
  }
  if (type && *type == "map_query") {
    return RunStewartQuery<MapQueryRequestMsg, MapQueryReplyMsg>(
        *text, args, dds, ParseMapQueryRequest, HandleMapQueryFile,
        [](DdsClient& c, const MapQueryRequestMsg& r, std::chrono::milliseconds t,
           std::string* e) { return c.MapQuery(r, t, e); },
        MapQueryReplyToJson);
  }
  if (type && *type == "workspace_map") {
    return RunStewartQuery<WorkspaceMapRequestMsg, WorkspaceMapReplyMsg>(
        *text, args, dds, ParseWorkspaceMapRequest, HandleWorkspaceMap,
        [](DdsClient& c, const WorkspaceMapRequestMsg& r, std::chrono::milliseconds t,
           std::string* e) { return c.WorkspaceMap(r, t, e); },
        WorkspaceMapReplyToJson);
  }
  if (type && *type == "arc_length_estimate") {
    return RunStewartQuery<ArcLengthRequestMsg, ArcLengthReplyMsg>(
        *text, args, dds, ParseArcLengthRequest, HandleArcLength,
        [](DdsClient& c, const ArcLengthRequestMsg& r, std::chrono::milliseconds t,
           std::string* e) { return c.ArcLength(r, t, e); },
        ArcLengthReplyToJson);
  }
  if (type && *type == "predict") {
    return RunStewartQuery<PredictRequestMsg, PredictReplyMsg>(
        *text, args, dds, ParsePredictRequest, HandlePredict,
        [](DdsClient& c, const PredictRequestMsg& r, std::chrono::milliseconds t,
           std::string* e) { return c.Predict(r, t, e); },
        PredictReplyToJson);
  }
  if (type && *type == "predict_intercept") {
    return RunStewartQuery<InterceptRequestMsg, InterceptReplyMsg>(
        *text, args, dds, ParseInterceptRequest, HandleIntercept,
        [](DdsClient& c, const InterceptRequestMsg& r, std::chrono::milliseconds t,
           std::string* e) { return c.Intercept(r, t, e); },
        InterceptReplyToJson);
  }
  PathReplyMsg reply;
  PathRequestMsg request;
  if (!type) {
    reply.message = error;
    ParsePathRequest(*text, &request, &error);  // recover the id if there is one
    reply.id = request.id;
  } else if (*type != "path") {
    ParsePathRequest(*text, &request, &error);
    std::cout << QueryErrorToJson(request.id, "unknown query type \"" + *type +
                                                  "\"; known: path, stewart_check, stewart_fk, stewart_calibrate, stewart_workspace, arc_length_estimate, predict, predict_intercept, ginv, state_transfer, null_space_step, singularity, workspace_map, map_query")
              << std::endl;
    return kExitStatus;
  } else if (!ParsePathRequest(*text, &request, &error)) {
    reply.id = request.id;
    reply.message = error;
  } else if (args.server) {
    auto client = DdsClient::Create(dds, &error);
    if (!client) return Fail(error);
    auto answer = client->Path(request, std::chrono::milliseconds(args.timeout_ms), &error);
    if (!answer) return Fail(error);
    reply = *answer;
  } else {
    World world;
    std::vector<geometry::Ring> craters;
    if (!request.craters) {
      const std::string file =
          args.craters_file.empty() ? DefaultRunwayDir() + "/craters.json" : args.craters_file;
      auto crater_text = ReadFile(file, &error);
      if (!crater_text || !ParseCraters(*crater_text, &craters, &error)) return Fail(error);
      if (auto bad = world.SetCraters(std::move(craters), 1)) return Fail(file + ": " + *bad);
    }
    reply = HandlePath(request, world, MapFileFootprints(request.map));
  }
  std::cout << PathReplyToJson(reply) << std::endl;
  return reply.status == planning::PathStatus::kOk ? kExitOk : kExitStatus;
}

int RunSimulateScenario(const RunwayData& data, const Route& route, bool obstacles,
                        const std::string& out_dir, SimulationResult* out) {
  SimulationScenario scenario;
  scenario.craters = data.craters;
  scenario.start = route.start;
  scenario.goal = route.goal;
  scenario.vehicle = data.vehicle;
  if (obstacles) scenario.obstacles = data.obstacles;
  *out = RunSimulation(scenario);
  std::string error;
  const std::string stem = out_dir + "/drive_" + route.name;
  if (!WriteTraceCsv(*out, stem + ".csv", &error)) return Fail(error);
  Scene scene = PlanScene(data.craters, data.vehicle.radius + scenario.tracking_margin, false);
  scene.paths = out->plans;
  for (const auto& row : out->trace) scene.trace.push_back({row.x, row.y});
  for (const auto& o : scenario.obstacles) scene.obstacles.push_back(ObstacleAt(o, out->time));
  scene.title = "drive " + route.name + ": " + out->message + ", " +
                std::to_string(out->replans) + " replans";
  if (!RenderScene(scene, stem, &error)) return Fail(error);
  std::printf(
      "drive %-10s %s in %.1f s, %d replans, min crater clearance %.3f m, min obstacle "
      "clearance %.3f m -> %s.csv/.svg/.png\n",
      route.name.c_str(), out->reached_goal ? "reached goal" : "FAILED", out->time, out->replans,
      out->min_crater_clearance, scenario.obstacles.empty() ? 0.0 : out->min_obstacle_clearance,
      stem.c_str());
  return out->reached_goal ? kExitOk : kExitStatus;
}

int RunDemo(const DemoArgs& args) {
  std::string error;
  auto data = LoadRunway(DataDir(args.data_dir), &error);
  if (!data) return Fail(error);
  if (!EnsureDir(args.out_dir, &error)) return Fail(error);
  const double radius = data->vehicle.radius + SimulationScenario{}.tracking_margin;
  World world;
  if (auto bad = world.SetCraters(data->craters, 1)) return Fail(*bad);
  std::printf("runway: %zu craters, vehicle radius %.2f m, planning radius %.2f m\n",
              data->craters.size(), data->vehicle.radius, radius);
  int code = kExitOk;
  for (const Route& route : data->routes) {
    PathRequestMsg request;
    request.id = "demo-" + route.name;
    request.query = {route.start, route.goal, radius, 0.02};
    const auto t0 = std::chrono::steady_clock::now();
    const PathReplyMsg reply = HandlePath(request, world);
    const double ms =
        std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
    std::ofstream(args.out_dir + "/path_" + route.name + ".json") << PathReplyToJson(reply) << "\n";
    std::printf("path  %-10s (%.2f, %.2f) -> (%.2f, %.2f): %s, %zu vertices, length %.3f m "
                "(%.1f ms incl. graph build)\n",
                route.name.c_str(), route.start.x, route.start.y, route.goal.x, route.goal.y,
                std::string(planning::ToString(reply.status)).c_str(), reply.path.size(),
                reply.length, ms);
    if (reply.status != planning::PathStatus::kOk) code = kExitStatus;
    Scene scene = PlanScene(data->craters, radius, true);
    scene.paths = {reply.path};
    scene.title = "path " + route.name + ": length " + std::to_string(reply.length) + " m";
    if (!RenderScene(scene, args.out_dir + "/path_" + route.name, &error)) return Fail(error);
  }
  SimulationResult result;
  const int sim = RunSimulateScenario(*data, data->routes[1], true, args.out_dir, &result);
  if (sim != kExitOk) code = sim;
  SimulationResult paper;
  const int sim2 = RunSimulateScenario(*data, data->routes[0], false, args.out_dir, &paper);
  if (sim2 != kExitOk) code = sim2;
  std::printf("outputs in %s/\n", args.out_dir.c_str());
  // The world model: rebuild the bundled simulated drive (tools/make_world_log, Embree) into a map.
  {
    const std::string log = DataDir(args.data_dir) + "/../world/sensors.cairnlog";
    perception::WorldModel map(0.1);
    auto built = BuildMapFromLog(log, &map, nullptr, &error);
    if (!built) return Fail(error);
    if (!map.WriteBinary(args.out_dir + "/world.bt", &error)) return Fail(error);
    const auto st = map.Stats();
    std::printf("world %d sensor samples (sonar ring, Walsh stereo and a PUMA 560 skin, simulated with Embree) -> %s/world.bt: "
                "%zu occupied / %zu free leaves at %.2f m, %zu craters as columns\n",
                built->applied, args.out_dir.c_str(), st.occupied_leaves, st.free_leaves, st.resolution,
                map.craters().size());
  }
  return code;
}

int RunSimulate(const SimulateArgs& args) {
  std::string error;
  auto data = LoadRunway(DataDir(args.data_dir), &error);
  if (!data) return Fail(error);
  if (!EnsureDir(args.out_dir, &error)) return Fail(error);
  for (const Route& route : data->routes) {
    if (route.name != args.route) continue;
    SimulationResult result;
    return RunSimulateScenario(*data, route, args.obstacles, args.out_dir, &result);
  }
  return Fail("no route named '" + args.route + "' in the scenario");
}

int RunRender(const RenderArgs& args) {
  std::string error;
  const std::string file =
      args.craters_file.empty() ? DefaultRunwayDir() + "/craters.json" : args.craters_file;
  auto text = ReadFile(file, &error);
  std::vector<geometry::Ring> craters;
  if (!text || !ParseCraters(*text, &craters, &error)) return Fail(error);
  if (auto bad = planning::ValidateCraters(craters, {})) return Fail(file + ": " + *bad);
  Scene scene = PlanScene(craters, args.robot_radius, args.edges);
  for (const auto& reply_file : args.reply_files) {
    auto reply_text = ReadFile(reply_file, &error);
    PathReplyMsg reply;
    if (!reply_text || !ParsePathReply(*reply_text, &reply, &error)) return Fail(error);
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
  const auto parent = std::filesystem::path(args.out_stem).parent_path();
  if (!parent.empty() && !EnsureDir(parent.string(), &error)) return Fail(error);
  if (!RenderScene(scene, args.out_stem, &error)) return Fail(error);
  std::printf("wrote %s.svg and %s.png\n", args.out_stem.c_str(), args.out_stem.c_str());
  return kExitOk;
}

int RunWorkspace(const WorkspaceArgs& args) {
  std::string error;
  auto text = ReadFile(args.file, &error);
  if (!text) return Fail(error);
  StewartWorkspaceRequestMsg request;
  if (!ParseStewartWorkspaceRequest(*text, &request, &error)) {
    std::cout << QueryErrorToJson(request.id, error) << std::endl;
    return kExitStatus;
  }
  const StewartWorkspaceReplyMsg reply = HandleStewartWorkspace(request);
  std::cout << StewartWorkspaceReplyToJson(reply) << std::endl;
  if (reply.status != QueryStatus::kOk) return kExitStatus;
  const auto parent = std::filesystem::path(args.out_stem).parent_path();
  if (!parent.empty() && !EnsureDir(parent.string(), &error)) return Fail(error);
  if (!WriteWorkspaceFiles(reply.grid, args.out_stem, &error)) return Fail(error);
  std::fprintf(stderr, "wrote %s_xy.png, %s_xz.png, %s.bt\n", args.out_stem.c_str(),
               args.out_stem.c_str(), args.out_stem.c_str());
  return kExitOk;
}

int RunRenderPlatform(const RenderPlatformArgs& args) {
  std::string error;
  auto text = ReadFile(args.file, &error);
  if (!text) return Fail(error);
  StewartCheckRequestMsg request;
  if (!ParseStewartCheckRequest(*text, &request, &error)) return Fail(error);
  if (!request.pose) return Fail("render-platform needs a stewart_check request with a pose");
  const StewartCheckReplyMsg reply = HandleStewartCheck(request);
  if (reply.status != QueryStatus::kOk) return Fail(reply.message);
  const auto parent = std::filesystem::path(args.out_stem).parent_path();
  if (!parent.empty() && !EnsureDir(parent.string(), &error)) return Fail(error);
  if (!RenderPlatform(request.platform.platform, *request.pose, reply.violations, args.out_stem,
                      &error))
    return Fail(error);
  std::printf("wrote %s.png and %s.svg (%zu violations)\n", args.out_stem.c_str(),
              args.out_stem.c_str(), reply.violations.size());
  return kExitOk;
}

int RunSimulateTrack(const TrackSimulationOptions& options, const std::string& out_dir) {
  std::string error;
  if (!EnsureDir(out_dir, &error)) return Fail(error);
  const TrackSimulationResult r = SimulateTrack(options);
  if (!WriteTrackOutputs(r, out_dir, &error)) return Fail(error);
  std::printf("%d frames, %d measurements (%d missed), triangulation RMS %.2f mm\n", r.frames,
              r.measurements, r.missed, 1e3 * r.rms_triangulation);
  std::printf("position error now (after %.2f s latency), RMS: raw %.2f mm, paper's filter %.2f mm, "
              "Kalman CV %.2f mm (best q %g), Kalman CA %.2f mm (best q %g)\n",
              options.delay, 1e3 * r.rms_raw, 1e3 * r.rms_paper, 1e3 * r.rms_cv, r.cv_q,
              1e3 * r.rms_ca, r.ca_q);
  std::printf("wrote %s/track.csv, track_s.png, track_xy.png\n", out_dir.c_str());
  return kExitOk;
}

int RunSimulateArm(const SimulateArmArgs& args) {
  std::vector<std::string> arms;
  if (args.arm == "all") arms = {"planar3r", "rr1207"};
  else if (args.arm == "planar3r" || args.arm == "rr1207") arms = {args.arm};
  else return Fail("--arm must be planar3r, rr1207 or all");
  if (!(args.seconds > 0) || args.seconds > 600) return Fail("--seconds must be in (0, 600]");
  for (const auto& name : arms) {
    ArmSimConfig cfg = ArmScenario(name);
    cfg.skin_enabled = !args.no_skin;
    cfg.duration = args.seconds;
    const ArmSimResult r = SimulateArm(cfg);
    std::string error;
    if (!WriteArmSimFiles(cfg, r, args.out_dir, name, args.frame_every, &error)) return Fail(error);
    std::printf("%s: skin %s (%d elements), %zu steps, min clearance %.4f m, targets reached %d/%zu, "
                "task error mean %.4f m final %.4f m, steps in mode 1/2/3: %d/%d/%d\n",
                name.c_str(), cfg.skin_enabled ? "on" : "off", r.skin_elements, r.trace.size(), r.min_clearance,
                r.targets_reached, cfg.targets.size(), r.mean_task_error, r.final_task_error, r.steps_mode[1],
                r.steps_mode[2], r.steps_mode[3]);
  }
  std::printf("wrote %s/<arm>.csv and <arm>_NNNN.png frames\n", args.out_dir.c_str());
  return kExitOk;
}

int RunArmMap(const ArmMapArgs& args) {
  std::string error;
  auto text = ReadFile(args.file, &error);
  if (!text) return Fail(error);
  WorkspaceMapRequestMsg request;
  if (!ParseWorkspaceMapRequest(*text, &request, &error)) {
    std::cout << QueryErrorToJson(request.id, error) << std::endl;
    return kExitStatus;
  }
  const auto reply = HandleWorkspaceMap(request);
  if (reply.status != QueryStatus::kOk) {
    std::cout << WorkspaceMapReplyToJson(reply) << std::endl;
    return kExitStatus;
  }
  const auto dir = std::filesystem::path(args.out_stem).parent_path();
  if (!dir.empty() && !EnsureDir(dir.string(), &error)) return Fail(error);
  if (!WriteJointMapFiles(reply.map, args.out_stem, args.clip, &error)) return Fail(error);
  std::printf("%s\nwrote %s.png and %s.csv\n", reply.message.c_str(), args.out_stem.c_str(), args.out_stem.c_str());
  if (args.reachable > 0) {
    if (!request.chain) return Fail("--reachable needs a chain (not the laser tracker)");
    ArmChainMsg chain = *request.chain;
    if (!ResolveArmChain(&chain, &error)) return Fail(error);
    const auto samples = geometry::SampleReachableSet(chain.chain, request.rows, request.measure, args.reachable, 1993);
    if (!WriteReachableSet(samples, args.resolution, args.out_stem + ".bt", &error)) return Fail(error);
    std::printf("wrote %s.bt (%d seeded samples at %.3f m) and %s.bt.csv\n", args.out_stem.c_str(), args.reachable,
                args.resolution, args.out_stem.c_str());
  }
  return kExitOk;
}

int RunPublish(const PublishArgs& args, const DdsConfig& dds) {
  std::string error;
  auto text = ReadFile(args.craters_file, &error);
  std::vector<geometry::Ring> craters;
  if (!text || !ParseCraters(*text, &craters, &error)) return Fail(error);
  auto client = DdsClient::Create(dds, &error);
  if (!client) return Fail(error);
  if (!client->PublishCraters(args.world_id, args.version, craters, &error)) return Fail(error);
  // Transient-local: the sample is served to late joiners while we are alive; cairnd republishes
  // it once it has accepted it.
  std::this_thread::sleep_for(std::chrono::milliseconds(args.linger_ms));
  std::printf("published %zu craters as version %llu of world '%s'\n", craters.size(),
              args.version, args.world_id.c_str());
  return kExitOk;
}

}  // namespace cairn::app
