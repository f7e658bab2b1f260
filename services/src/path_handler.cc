#include "cairn/services/path_handler.h"

#include <cmath>
#include <exception>

namespace cairn::services {

PathReplyMsg HandlePath(const PathRequestMsg& request, World& world) {
  PathReplyMsg reply;
  reply.id = request.id;
  reply.status = planning::PathStatus::kInvalidRequest;
  if (auto error = planning::ValidateQuery(request.query, world.limits())) {
    reply.message = *error;
    return reply;
  }
  const geometry::GrowthOptions growth{request.query.robot_radius, request.query.chord_tolerance};
  // Moving obstacles: their predicted footprints join the craters for this query.
  std::vector<MovingObstacleMsg> moving = request.moving_obstacles;
  for (size_t i = 0; i < moving.size(); ++i)
    if (auto error = ValidateMovingObstacle(moving[i], static_cast<int>(i))) {
      reply.message = *error;
      return reply;
    }
  if (!(request.moving_horizon >= 0 && request.moving_horizon <= 600) ||
      !(request.track_radius > 0 && std::isfinite(request.track_radius))) {
    reply.message = "moving_horizon must be in [0, 600] s and track_radius positive";
    return reply;
  }
  if (request.use_tracks)
    for (auto m : world.moving_obstacles()) {
      m.radius = request.track_radius;
      moving.push_back(m);
    }
  std::vector<geometry::Ring> footprints;
  for (const auto& m : moving)
    for (auto& ring : FootprintPolygons(m, request.moving_horizon)) footprints.push_back(std::move(ring));
  try {
    std::shared_ptr<const planning::PreparedWorld> prepared;
    if (!footprints.empty()) {
      std::vector<geometry::Ring> craters = request.craters ? *request.craters : world.craters();
      if (request.craters)
        if (auto error = planning::ValidateCraters(craters, world.limits())) {
          reply.message = *error;
          return reply;
        }
      craters.insert(craters.end(), footprints.begin(), footprints.end());
      if (auto error = planning::ValidateCraters(craters, world.limits())) {
        reply.message = "with the moving obstacles' footprints: " + *error;
        return reply;
      }
      prepared = std::make_shared<const planning::PreparedWorld>(std::move(craters), growth);
    } else if (request.craters) {
      if (auto error = planning::ValidateCraters(*request.craters, world.limits())) {
        reply.message = *error;
        return reply;
      }
      prepared = std::make_shared<const planning::PreparedWorld>(*request.craters, growth);
    } else {
      prepared = world.Prepared(growth);
    }
    const planning::PathResult result = prepared->Query(request.query.start, request.query.goal);
    reply.status = result.status;
    reply.message = result.message;
    reply.path = result.path;
    reply.length = result.length;
    if (!footprints.empty())
      reply.message += " (" + std::to_string(moving.size()) + " moving obstacles, " +
                       std::to_string(footprints.size()) + " footprint polygons over " +
                       geometry::FullPrecision(request.moving_horizon) + " s)";
  } catch (const std::exception& e) {
    // A broken invariant inside a library: report it, keep serving.
    reply.status = planning::PathStatus::kInvalidRequest;
    reply.message = std::string("internal error while planning: ") + e.what();
  }
  return reply;
}

}  // namespace cairn::services
