#include "cairn/planning/moving_obstacles.h"

#include <gtest/gtest.h>

#include "cairn/services/handlers.h"

namespace cairn::services {
namespace {

MovingObstacleMsg Walker() {
  MovingObstacleMsg m;
  m.id = "walker";
  m.position = Eigen::Vector3d(10, -4, 0);
  m.velocity = Eigen::Vector3d(0, 1.2, 0);  // crossing the straight line y = 0 northward
  m.radius = 0.6;
  return m;
}

TEST(MovingObstacles, ConstantCurvatureMatchesTheCircle) {
  MovingObstacleMsg m;
  m.position = Eigen::Vector3d(1, 0, 0.2);
  m.velocity = Eigen::Vector3d(0, 0.5, 0.01);
  m.curvature = 1.0;  // unit circle about the origin, counter-clockwise
  for (double t : {0.0, 0.7, 2.0, 6.0}) {
    const Eigen::Vector3d p = PredictMovingObstacle(m, t);
    EXPECT_NEAR(p.x(), std::cos(0.5 * t), 1e-12);
    EXPECT_NEAR(p.y(), std::sin(0.5 * t), 1e-12);
    EXPECT_NEAR(p.z(), 0.2 + 0.01 * t, 1e-12);
  }
}

// Every point of the disc at every time within the horizon lies inside some footprint polygon.
TEST(MovingObstacles, FootprintCoversTheSweptDisc) {
  MovingObstacleMsg m = Walker();
  m.curvature = 0.2;
  const auto rings = FootprintPolygons(m, 5.0);
  for (double t = 0; t <= 5.0; t += 0.01) {
    const Eigen::Vector3d c = PredictMovingObstacle(m, t);
    for (int k = 0; k < 16; ++k) {
      const double a = 2 * M_PI * k / 16;
      const geometry::Vec2 p{c.x() + 0.999 * m.radius * std::cos(a), c.y() + 0.999 * m.radius * std::sin(a)};
      bool inside = false;
      for (const auto& r : rings) inside |= geometry::RingContains(r, p);
      ASSERT_TRUE(inside) << "t " << t << " k " << k;
    }
  }
}

// A path query keeps clear of a moving obstacle's predicted footprint; without it the path goes
// straight through where the obstacle will be.
TEST(MovingObstacles, PathAvoidsThePredictedFootprint) {
  World world;
  PathRequestMsg r;
  r.id = "walk";
  r.query = {{0, 0}, {20, 0}, 0.5, 0.02};
  const auto plain = HandlePath(r, world);
  ASSERT_EQ(plain.status, QueryStatus::kOk) << plain.message;
  EXPECT_NEAR(plain.length, 20.0, 1e-9);
  r.moving_obstacles = {Walker()};
  r.moving_horizon = 8;
  const auto avoid = HandlePath(r, world);
  ASSERT_EQ(avoid.status, QueryStatus::kOk) << avoid.message;
  EXPECT_GT(avoid.length, 20.0 + 1e-3);
  // Every segment stays robot_radius + radius away from every predicted centre.
  for (double t = 0; t <= 8; t += 0.02) {
    const Eigen::Vector3d c = PredictMovingObstacle(Walker(), t);
    for (size_t i = 0; i + 1 < avoid.path.size(); ++i) {
      const auto a = avoid.path[i], b = avoid.path[i + 1];
      const double d = geometry::SegmentSegmentDistance(a, b, {c.x(), c.y()}, {c.x(), c.y()});
      EXPECT_GE(d, 0.5 + 0.6 - 1e-6) << "t " << t;
    }
  }
  EXPECT_NE(avoid.message.find("moving obstacles"), std::string::npos) << avoid.message;
  // Tracks held by the world are used only when asked.
  PathRequestMsg tracked;
  tracked.query = r.query;
  tracked.moving_horizon = 8;
  world.UpdateMovingObstacle(Walker());
  EXPECT_NEAR(HandlePath(tracked, world).length, 20.0, 1e-9);
  tracked.use_tracks = true;
  tracked.track_radius = 0.6;
  EXPECT_NEAR(HandlePath(tracked, world).length, avoid.length, 1e-9);
}

TEST(MovingObstacles, BadMovingObstaclesAreRejected) {
  World world;
  QueryContext context;
  context.world = &world;
  PathRequestMsg r;
  r.query = {{0, 0}, {20, 0}, 0.5, 0.02};
  auto m = Walker();
  m.radius = 0;
  r.moving_obstacles = {m};
  EXPECT_EQ(Answer<PathQuery>(r, context).status, QueryStatus::kInvalidRequest);
  m = Walker();
  m.velocity.x() = NAN;
  r.moving_obstacles = {m};
  EXPECT_EQ(Answer<PathQuery>(r, context).status, QueryStatus::kInvalidRequest);
  r.moving_obstacles = {Walker()};
  r.moving_horizon = -1;
  EXPECT_EQ(Answer<PathQuery>(r, context).status, QueryStatus::kInvalidRequest);
}

}  // namespace
}  // namespace cairn::services
