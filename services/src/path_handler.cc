#include "cairn/services/path_handler.h"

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
  try {
    std::shared_ptr<const planning::PreparedWorld> prepared;
    if (request.craters) {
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
  } catch (const std::exception& e) {
    // A broken invariant inside a library: report it, keep serving.
    reply.status = planning::PathStatus::kInvalidRequest;
    reply.message = std::string("internal error while planning: ") + e.what();
  }
  return reply;
}

}  // namespace cairn::services
