#include "cairn/services/path_queries.h"

#include "cairn/services/map_service.h"

#include <algorithm>
#include <cassert>
#include <cmath>
#include <exception>
#include <optional>

#include "cairn/planning/path_planners.h"

namespace cairn::services {

MapFootprintSource MapFileFootprints(const std::string& path) {
  return [path](const perception::FootprintOptions& o, std::vector<geometry::Ring>* out) -> Status {
    if (path.empty()) return Error{"use_map without a live map needs \"map\": a .bt or .ot file (or use --server)"};
    auto map = perception::WorldModel::Read(path);
    if (!map) return map.error();
    return perception::MapFootprints(*map, o, out);
  };
}

// The query within the world's limits, a known planner and its time limit, the state space and
// its parameters, the moving obstacles, the horizon and track radius, and the request's own
// craters. What depends on the world as it is when the request is planned (the craters with the
// moving obstacles' and the map's footprints) stays in the handler.
Status Validate(const PathRequestMsg& request, const QueryContext& context) {
  static const World kNoWorld;
  const World& world = context.world ? *context.world : kNoWorld;
  CAIRN_RETURN_IF_ERROR(planning::ValidateQuery(request.query, world.limits()));
  auto planner = planning::PathPlanners().Get(request.planner);
  if (!planner) return planner.error();
  if ((*planner)->spends_budget() && !(request.time_limit > 0 && request.time_limit <= 3600))
    return Error{"time_limit must be in (0, 3600] s, got " + geometry::FullPrecision(request.time_limit)};
  if ((*planner)->spends_budget() && request.seed == 0) return Error{"seed must be positive"};
  if (request.state_space != "R2") {
    if (!(*planner)->plans_in(request.state_space))
      return Error{"state_space \"" + request.state_space + "\" needs an OMPL planner (" + request.planner +
                   " plans in R2); known: " + planning::SamplingPlannerList()};
    const std::string bad = planning::CheckStateSpace(
        {request.state_space, request.turning_radius, request.start_yaw, request.goal_yaw});
    if (!bad.empty()) return Error{bad};
  }
  for (size_t i = 0; i < request.moving_obstacles.size(); ++i)
    CAIRN_RETURN_IF_ERROR(ValidateMovingObstacle(request.moving_obstacles[i], static_cast<int>(i)));
  if (!(request.moving_horizon >= 0 && request.moving_horizon <= 600) ||
      !(request.track_radius > 0 && std::isfinite(request.track_radius)))
    return Error{"moving_horizon must be in [0, 600] s and track_radius positive"};
  if (request.craters) CAIRN_RETURN_IF_ERROR(planning::ValidateCraters(*request.craters, world.limits()));
  return Status();
}

PathReplyMsg HandlePath(const PathRequestMsg& request, const World& world, const MapFootprintSource& map_source,
                        std::chrono::steady_clock::time_point deadline) {
  PathReplyMsg reply;
  reply.id = request.id;
  reply.status = QueryStatus::kInvalidRequest;
  const planning::PathPlanner* found = planning::PathPlanners().Find(request.planner);
  assert(found && "HandlePath takes a validated request (Answer<Q>)");
  const planning::PathPlanner& planner = *found;
  const bool curved = request.state_space != "R2";
  // Curved motions are checked as polylines within kCurveChordTolerance of the curve: two more
  // tolerances of growth keep the curve itself at the full robot radius.
  const geometry::GrowthOptions growth{
      request.query.robot_radius + (curved ? 2 * planning::kCurveChordTolerance : 0.0), request.query.chord_tolerance};
  // Moving obstacles: their predicted footprints join the craters for this query.
  std::vector<MovingObstacleMsg> moving = request.moving_obstacles;
  if (request.use_tracks)
    for (auto m : world.moving_obstacles()) {
      m.radius = request.track_radius;
      moving.push_back(m);
    }
  std::vector<geometry::Ring> footprints;
  for (const auto& m : moving)
    for (auto& ring : FootprintPolygons(m, request.moving_horizon)) footprints.push_back(std::move(ring));
  size_t map_obstacles = 0;
  if (request.use_map) {
    if (!map_source) {
      reply.message = "use_map: this cairnd keeps no world map (started with --no-map)";
      return reply;
    }
    std::vector<geometry::Ring> from_map;
    if (Status st = map_source({request.map_z_min, request.map_z_max, 1.0, 10000}, &from_map); !st.ok()) {
      reply.message = "use_map: " + st.message();
      return reply;
    }
    map_obstacles = from_map.size();
    for (auto& ring : from_map) footprints.push_back(std::move(ring));
  }
  try {
    planning::VisibilityGraphOptions graph_options;
    graph_options.deadline = deadline;
    // The request's own crater list (its craters and/or footprints), or none: the world's.
    std::optional<std::vector<geometry::Ring>> local;
    if (!footprints.empty()) {
      std::vector<geometry::Ring> craters = request.craters ? *request.craters : world.craters();
      craters.insert(craters.end(), footprints.begin(), footprints.end());
      if (Status error = planning::ValidateCraters(craters, world.limits()); !error.ok()) {
        reply.message = "with the moving obstacles' and the map's footprints: " + error.message();
        return reply;
      }
      local = std::move(craters);
    } else if (request.craters) {
      local = *request.craters;
    }
    // OMPL needs only the grown obstacles: for a request's own craters no visibility graph is
    // built (the world's prepared graph is cached, so its map comes for free).
    std::shared_ptr<const planning::PreparedWorld> prepared;
    std::optional<planning::ObstacleMap> local_map;
    if (!local) {
      prepared = world.Prepared(growth, deadline);
    } else if (planner.needs_graph()) {
      prepared = std::make_shared<const planning::PreparedWorld>(std::move(*local), growth, graph_options);
    } else if (auto grown = geometry::GrowObstaclesBefore(*local, growth, deadline, nullptr)) {
      local_map.emplace(std::move(*grown));
    } else {  // past the deadline while growing: the empty, unfinished graph answers TIMEOUT
      graph_options.deadline = std::chrono::steady_clock::time_point::min();
      prepared = std::make_shared<const planning::PreparedWorld>(std::vector<geometry::Ring>{}, growth, graph_options);
    }
    const planning::ObstacleMap* map =
        local_map ? &*local_map : prepared->graph().complete() ? &prepared->graph().map() : nullptr;
    reply.planner = request.planner;
    planning::PathResult result;
    if (!map) {
      result = prepared->Query(request.query.start, request.query.goal);  // an unfinished build: TIMEOUT
    } else {
      planning::PathProblem problem;
      problem.obstacles = map;
      problem.graph = prepared ? &prepared->graph() : nullptr;
      problem.start = request.query.start, problem.goal = request.query.goal;
      problem.space = {request.state_space, request.turning_radius, request.start_yaw, request.goal_yaw};
      problem.seed = request.seed;
      problem.simplify = request.simplify;
      result = planner.Solve(problem, {request.time_limit, deadline});
    }
    reply.planning_time = result.planning_time;
    reply.status = result.status;
    reply.message = result.message;
    reply.path = result.path;
    reply.length = result.length;
    if (!moving.empty())
      reply.message += " (" + std::to_string(moving.size()) + " moving obstacles, " +
                       std::to_string(footprints.size() - map_obstacles) + " footprint polygons over " +
                       geometry::FullPrecision(request.moving_horizon) + " s)";
    if (request.use_map) reply.message += " (" + std::to_string(map_obstacles) + " obstacles from the map)";
  } catch (const std::exception& e) {
    // A broken invariant inside a library: report it, keep serving.
    reply.status = QueryStatus::kInternalError;
    reply.message = std::string("internal error while planning: ") + e.what();
  }
  return reply;
}

PathReplyMsg Handle(const PathRequestMsg& request, const QueryContext& context) {
  static const World kNoWorld;
  const World& world = context.world ? *context.world : kNoWorld;
  MapFootprintSource source;
  if (context.map) {
    source = [map = context.map](const perception::FootprintOptions& o, std::vector<geometry::Ring>* out) {
      return map->Read([&](const perception::WorldModel& m) { return perception::MapFootprints(m, o, out); });
    };
  } else if (request.use_map && !request.map.empty()) {
    auto path = ResolveMapFile(context, request.map);
    if (!path) {
      PathReplyMsg reply;
      reply.id = request.id;
      reply.message = "use_map: " + path.message();
      return reply;
    }
    source = MapFileFootprints(*path);
  } else if (context.open_client_files) {
    source = MapFileFootprints(request.map);
  }
  return HandlePath(request, world, source, Deadline(context, request.deadline_ms));
}

}  // namespace cairn::services
