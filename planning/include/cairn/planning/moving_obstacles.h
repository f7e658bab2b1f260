#pragma once
// Moving obstacles in the world model (Allen et al. 1991 tracks; the vehicle's and the arm's
// "unexpected objects, stationary or moving"): each is a disc/sphere of `radius` travelling on
// its predicted constant-curvature arc (eqs. 4-5). Planners see its predicted footprint: the
// region it sweeps over a horizon.
#include <Eigen/Core>
#include <optional>
#include <string>
#include <vector>

#include "cairn/common/result.h"
#include "cairn/geometry/polygon.h"

namespace cairn::planning {

struct MovingObstacle {
  std::string id;
  double t = 0;  // time of the estimate (tracks: the last sample's time)
  Eigen::Vector3d position = Eigen::Vector3d::Zero(), velocity = Eigen::Vector3d::Zero();
  double curvature = 0;  // 1/m, in the xy plane, positive turning left
  double radius = 0.5;   // m: the object's footprint radius
};

/// Ok when usable: finite numbers, radius in (0, 1000] m, within 1e7 m, slower than 1000 m/s.
Status ValidateMovingObstacle(const MovingObstacle& m, int index);

/// Predicted centre `tau` seconds after the estimate.
Eigen::Vector3d PredictMovingObstacle(const MovingObstacle& m, double tau);

/// The footprint over [0, horizon]: regular `sides`-gons circumscribing the disc (grown by the
/// arc's sagitta) every `dt` seconds (at most 1.5 radii of travel apart), and the convex hull of
/// each consecutive pair, so that their union covers the region the disc sweeps.
std::vector<geometry::Ring> FootprintPolygons(const MovingObstacle& m, double horizon, double dt = 0.25,
                                              int sides = 12);

}  // namespace cairn::planning
