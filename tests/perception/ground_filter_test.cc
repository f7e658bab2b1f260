#include "cairn/perception/ground_filter.h"

#include <gtest/gtest.h>

#include <cmath>
#include <random>

namespace cairn::perception {
namespace {

// A square of points in the plane z = height + slope * x, with +-noise in z (seeded).
std::vector<Eigen::Vector3d> Patch(double x0, double y0, double size, double height, int n, std::mt19937* rng,
                                   double noise = 0.01, double slope = 0) {
  std::uniform_real_distribution<double> u(0, size), e(-noise, noise);
  std::vector<Eigen::Vector3d> p;
  for (int i = 0; i < n; ++i) {
    const double x = x0 + u(*rng), y = y0 + u(*rng);
    p.emplace_back(x, y, height + slope * x + e(*rng));
  }
  return p;
}

// A wall: points in the plane x = x0 from z0 up to z1.
std::vector<Eigen::Vector3d> Wall(double x0, double z0, double z1, int n, std::mt19937* rng) {
  std::uniform_real_distribution<double> y(-1, 1), z(z0, z1);
  std::vector<Eigen::Vector3d> p;
  for (int i = 0; i < n; ++i) p.emplace_back(x0, y(*rng), z(*rng));
  return p;
}

std::vector<Eigen::Vector3d> Join(std::vector<Eigen::Vector3d> a, const std::vector<Eigen::Vector3d>& b) {
  a.insert(a.end(), b.begin(), b.end());
  return a;
}

int Count(const std::vector<bool>& v, size_t from, size_t to) {
  int n = 0;
  for (size_t i = from; i < to; ++i) n += v[i] ? 1 : 0;
  return n;
}

// Splits `a` then `b` (one cloud) and expects `ground_a` of a's and `ground_b` of b's points ground.
void ExpectGround(const std::vector<Eigen::Vector3d>& a, const std::vector<Eigen::Vector3d>& b, int ground_a,
                  int ground_b) {
  const auto ground = GroundPoints(Join(a, b), {});
  ASSERT_TRUE(ground.ok()) << ground.message();
  EXPECT_EQ(Count(*ground, 0, a.size()), ground_a);
  EXPECT_EQ(Count(*ground, a.size(), a.size() + b.size()), ground_b);
}

// The floor is the ground; a wall standing on it is not, though its lowest points touch it.
TEST(GroundFilterTest, TheFloorIsGroundAndAWallOnItIsNot) {
  std::mt19937 rng(3);
  const auto floor = Patch(0.5, -1, 2, 0.0, 600, &rng);
  ExpectGround(floor, Wall(2.0, 0.2, 1.5, 300, &rng), 600, 0);
}

// A table top is a horizontal plane too, and may hold more points than the floor; it lies
// 0.7 m above the base frame (beyond plane_distance), so it is an obstacle and the search goes on
// to the floor.
TEST(GroundFilterTest, AHorizontalPlaneAboveTheGroundIsAnObstacle) {
  std::mt19937 rng(4);
  const auto table = Patch(1, -0.5, 1, 0.7, 900, &rng, 0.005);
  ExpectGround(table, Patch(0, -2, 4, 0.02, 400, &rng), 0, 400);
}

// A floor tilted past ground_filter.angle is not a plane perpendicular to z: no plane is found, and
// octomap_server's fallback takes the points within plane_distance of z = 0 as the ground.
TEST(GroundFilterTest, WithoutAGroundPlaneThePointsNearZeroHeightAreGround) {
  std::mt19937 rng(5);
  const double slope = std::tan(0.5);  // 0.5 rad, past the default 0.15
  const auto ramp = Patch(-1, -1, 2, 0.0, 800, &rng, 0.002, slope);
  GroundFilterOptions options;
  const auto ground = GroundPoints(ramp, options);
  ASSERT_TRUE(ground.ok()) << ground.message();
  for (size_t i = 0; i < ramp.size(); ++i)
    EXPECT_EQ((*ground)[i], std::abs(ramp[i].z()) <= options.plane_distance) << "point " << i << " z " << ramp[i].z();
}

// octomap_server skips the segmentation of a cloud under 50 points: nothing is ground.
TEST(GroundFilterTest, ACloudOfFewerThanFiftyPointsHasNoGround) {
  std::mt19937 rng(6);
  const auto floor = Patch(0, 0, 1, 0.0, 49, &rng);
  const auto ground = GroundPoints(floor, {});
  ASSERT_TRUE(ground.ok());
  EXPECT_EQ(Count(*ground, 0, floor.size()), 0);
  const auto more = GroundPoints(Join(floor, Patch(0, 0, 1, 0.0, 1, &rng)), {});
  ASSERT_TRUE(more.ok());
  EXPECT_EQ(Count(*more, 0, 50), 50);
}

// The same cloud splits the same way every time (PCL's RANSAC is seeded), however noisy.
TEST(GroundFilterTest, TheSplitIsTheSameEveryTime) {
  std::mt19937 rng(7);
  const auto cloud = Join(Patch(-3, -3, 6, 0.0, 2000, &rng, 0.05), Wall(1.0, 0.0, 2.0, 1000, &rng));
  const auto a = GroundPoints(cloud, {}), b = GroundPoints(cloud, {});
  ASSERT_TRUE(a.ok() && b.ok());
  EXPECT_EQ(*a, *b);
}

TEST(GroundFilterTest, BadOptionsAndPointsAreRefusedByName) {
  GroundFilterOptions bad;
  bad.distance = 0;
  EXPECT_NE(GroundPoints({}, bad).message().find("ground_filter.distance"), std::string::npos);
  bad = {};
  bad.angle = 2;
  EXPECT_NE(GroundPoints({}, bad).message().find("ground_filter.angle"), std::string::npos);
  bad = {};
  bad.plane_distance = NAN;
  EXPECT_NE(GroundPoints({}, bad).message().find("ground_filter.plane_distance"), std::string::npos);
  std::vector<Eigen::Vector3d> p(60, Eigen::Vector3d::Zero());
  p[17].z() = INFINITY;
  EXPECT_NE(GroundPoints(p, {}).message().find("point 17"), std::string::npos);
  EXPECT_NE(GroundPoints(std::vector<Eigen::Vector3d>(2000001, Eigen::Vector3d::Zero()), {}).message().find(
                "more than 2000000 points"),
            std::string::npos);
}

}  // namespace
}  // namespace cairn::perception
