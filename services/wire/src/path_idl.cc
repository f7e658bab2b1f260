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

}  // namespace cairn::services::detail
