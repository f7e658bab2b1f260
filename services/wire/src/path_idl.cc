// IDL <-> message conversions for the path query and the shared IDL types.
#include "cairn/services/detail/idl_conversions.h"


#include <cmath>

namespace cairn::services::detail {



namespace {
proto::Point2 P(geometry::Vec2 p) {
  proto::Point2 out;
  out.x(p.x);
  out.y(p.y);
  return out;
}
geometry::Vec2 V(const proto::Point2& p) { return {p.x(), p.y()}; }
}  // namespace

proto::Vec3 ToIdl(const Eigen::Vector3d& v) {
  proto::Vec3 out;
  out.x(v.x());
  out.y(v.y());
  out.z(v.z());
  return out;
}
Eigen::Vector3d FromIdl(const proto::Vec3& v) { return {v.x(), v.y(), v.z()}; }
proto::QueryStatus ToIdl(QueryStatus s) {
  return static_cast<proto::QueryStatus>(static_cast<uint32_t>(s));
}
QueryStatus FromIdl(proto::QueryStatus s) {
  const auto v = static_cast<uint32_t>(s);
  // A value from a newer or foreign peer that this build does not know.
  return v <= static_cast<uint32_t>(QueryStatus::kTimeout) ? static_cast<QueryStatus>(v) : QueryStatus::kInternalError;
}

std::vector<proto::Polygon2> ToIdl(const std::vector<geometry::Ring>& craters) {
  std::vector<proto::Polygon2> out;
  out.reserve(craters.size());
  for (const auto& ring : craters) {
    proto::Polygon2 poly;
    poly.vertices().reserve(ring.size());
    for (const auto& p : ring) poly.vertices().push_back(P(p));
    out.push_back(std::move(poly));
  }
  return out;
}

std::vector<geometry::Ring> FromIdl(const std::vector<proto::Polygon2>& polygons) {
  std::vector<geometry::Ring> out;
  out.reserve(polygons.size());
  for (const auto& poly : polygons) {
    geometry::Ring ring;
    ring.reserve(poly.vertices().size());
    for (const auto& p : poly.vertices()) ring.push_back(V(p));
    out.push_back(std::move(ring));
  }
  return out;
}

proto::PathRequest ToIdl(const PathRequestMsg& msg) {
  proto::PathRequest idl;
  idl.id(msg.id);
  idl.start(P(msg.query.start));
  idl.goal(P(msg.query.goal));
  idl.robot_radius(msg.query.robot_radius);
  idl.chord_tolerance(msg.query.chord_tolerance);
  idl.has_craters(msg.craters.has_value());
  if (msg.craters) idl.craters(ToIdl(*msg.craters));
  for (const auto& m : msg.moving_obstacles) idl.moving_obstacles().push_back(ToIdl(m));
  idl.use_tracks(msg.use_tracks);
  idl.moving_horizon(msg.moving_horizon);
  idl.track_radius(msg.track_radius);
  idl.use_map(msg.use_map);
  idl.map_z_min(msg.map_z_min);
  idl.map_z_max(msg.map_z_max);
  idl.deadline_ms(msg.deadline_ms);
  idl.planner(msg.planner);
  idl.time_limit(msg.time_limit);
  idl.seed(msg.seed);
  idl.simplify(msg.simplify);
  idl.state_space(msg.state_space);
  idl.turning_radius(msg.turning_radius);
  idl.start_yaw(msg.start_yaw);
  idl.goal_yaw(msg.goal_yaw);
  return idl;
}

proto::MovingObstacle ToIdl(const MovingObstacleMsg& m) {
  proto::MovingObstacle o;
  o.id(m.id);
  o.t(m.t);
  o.x(m.position.x()), o.y(m.position.y()), o.z(m.position.z());
  o.vx(m.velocity.x()), o.vy(m.velocity.y()), o.vz(m.velocity.z());
  o.curvature(m.curvature);
  o.radius(m.radius);
  return o;
}

MovingObstacleMsg FromIdl(const proto::MovingObstacle& o) {
  MovingObstacleMsg m;
  m.id = o.id();
  m.t = o.t();
  m.position = Eigen::Vector3d(o.x(), o.y(), o.z());
  m.velocity = Eigen::Vector3d(o.vx(), o.vy(), o.vz());
  m.curvature = o.curvature();
  m.radius = o.radius();
  return m;
}

PathRequestMsg FromIdl(const proto::PathRequest& idl) {
  PathRequestMsg msg;
  msg.id = idl.id();
  msg.query.start = V(idl.start());
  msg.query.goal = V(idl.goal());
  msg.query.robot_radius = idl.robot_radius();
  // 0 on the wire means "not set" (IDL has no optional); anything else is validated as given.
  msg.query.chord_tolerance = idl.chord_tolerance() == 0.0 ? 0.02 : idl.chord_tolerance();
  if (idl.has_craters()) msg.craters = FromIdl(idl.craters());
  for (const auto& m : idl.moving_obstacles()) msg.moving_obstacles.push_back(FromIdl(m));
  msg.use_tracks = idl.use_tracks();
  msg.moving_horizon = idl.moving_horizon() <= 0 ? 5.0 : idl.moving_horizon();
  msg.track_radius = idl.track_radius() <= 0 ? 0.5 : idl.track_radius();
  msg.use_map = idl.use_map();
  // Both 0 on the wire: not set (defaults). Anything else is validated as given.
  if (idl.map_z_min() != 0.0 || idl.map_z_max() != 0.0) msg.map_z_min = idl.map_z_min(), msg.map_z_max = idl.map_z_max();
  msg.deadline_ms = idl.deadline_ms() > 0 ? idl.deadline_ms() : 0;
  if (!idl.planner().empty()) msg.planner = idl.planner();
  msg.time_limit = idl.time_limit() <= 0 ? 1.0 : idl.time_limit();
  msg.seed = idl.seed() == 0 ? 1 : idl.seed();
  msg.simplify = idl.simplify();
  msg.state_space = idl.state_space().empty() ? "R2" : idl.state_space();
  msg.turning_radius = idl.turning_radius();
  msg.start_yaw = idl.start_yaw();
  msg.goal_yaw = idl.goal_yaw();
  return msg;
}

proto::PathReply ToIdl(const PathReplyMsg& msg) {
  proto::PathReply idl;
  idl.id(msg.id);
  idl.status(ToIdl(msg.status));
  idl.message(msg.message);
  for (const auto& p : msg.path) idl.path().push_back(P(p));
  idl.length(msg.length);
  idl.planner(msg.planner);
  idl.planning_time(msg.planning_time);
  return idl;
}

PathReplyMsg FromIdl(const proto::PathReply& idl) {
  PathReplyMsg msg;
  msg.id = idl.id();
  msg.status = FromIdl(idl.status());
  msg.message = idl.message();
  for (const auto& p : idl.path()) msg.path.push_back(V(p));
  msg.length = idl.length();
  msg.planner = idl.planner();
  msg.planning_time = idl.planning_time();
  return msg;
}

}  // namespace cairn::services::detail
