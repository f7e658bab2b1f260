#include "cairn/perception/map_footprints.h"

#include <gtest/gtest.h>

namespace cairn::perception {
namespace {

std::vector<Eigen::Vector3d> Wall(double x, double y0, double y1, double z0, double z1) {
  std::vector<Eigen::Vector3d> pts;
  for (double y = y0; y <= y1; y += 0.05)
    for (double z = z0; z <= z1; z += 0.05) pts.emplace_back(x, y, z);
  return pts;
}

// Every occupied voxel in the band lies inside a footprint; ground echoes and overhead voxels do
// not make footprints; separate walls make separate footprints.
TEST(MapFootprintsTest, OccupiedVoxelsInTheBandBecomeCoveringHulls) {
  WorldModel map(0.1);
  auto a = Wall(5.02, 1.0, 3.0, 0.3, 1.2), b = Wall(8.02, 5.0, 6.0, 0.3, 1.0);
  a.insert(a.end(), b.begin(), b.end());
  a.emplace_back(3.05, 3.05, 0.05);  // a ground echo
  a.emplace_back(6.55, -4.05, 2.55);  // something overhead
  ASSERT_TRUE(map.InsertPointCloud(a, Eigen::Vector3d(0, 0, 0.5), -1).ok());
  std::vector<geometry::Ring> fp;
  FootprintOptions whole;
  whole.tile = 100;  // one tile ([0, 100 m)^2): one hull per wall
  ASSERT_TRUE(MapFootprints(map, whole, &fp).ok());
  ASSERT_EQ(fp.size(), 2u);
  for (const auto& ring : fp) EXPECT_GT(geometry::SignedArea(ring), 0);  // counter-clockwise
  int in_band = 0;
  for (const auto& [c, size] : map.OccupiedLeaves()) {
    const bool inside = geometry::RingContains(fp[0], {c.x(), c.y()}) || geometry::RingContains(fp[1], {c.x(), c.y()});
    if (c.z() > 0.15 && c.z() < 2.0) {
      EXPECT_TRUE(inside) << c.transpose();
      ++in_band;
    } else {
      EXPECT_FALSE(inside) << c.transpose();
    }
  }
  EXPECT_GT(in_band, 100);
  // The hulls are tight: a wall 1 voxel thick gives a footprint 0.1 m wide.
  for (const auto& ring : fp) {
    double x0 = INFINITY, x1 = -INFINITY;
    for (const auto& v : ring) x0 = std::min(x0, v.x), x1 = std::max(x1, v.x);
    EXPECT_NEAR(x1 - x0, 0.1, 1e-9);
  }
  // A lower band takes the ground echo in as a third footprint.
  ASSERT_TRUE(MapFootprints(map, {-0.5, 2.0, 100, 100}, &fp).ok());
  EXPECT_EQ(fp.size(), 3u);
}

// 1 m tiles: an L of cells keeps its inside corner free (a whole-component hull would cover it),
// and every wall voxel is still inside some tile's hull.
TEST(MapFootprintsTest, TilesKeepTheInsideOfConcaveObstaclesFree) {
  WorldModel map(0.1);
  auto a = Wall(5.02, 1.0, 5.0, 0.3, 1.0);  // the L's long side along y at x = 5
  for (double x = 2.0; x <= 5.0; x += 0.05)  // and its foot along x at y = 1
    for (double z = 0.3; z <= 1.0; z += 0.05) a.emplace_back(x, 1.02, z);
  ASSERT_TRUE(map.InsertPointCloud(a, Eigen::Vector3d(0, 0, 0.5), -1).ok());
  std::vector<geometry::Ring> tiled, whole;
  ASSERT_TRUE(MapFootprints(map, {}, &tiled).ok());
  ASSERT_TRUE(MapFootprints(map, {0.15, 2.0, 100, 10000}, &whole).ok());
  ASSERT_EQ(whole.size(), 1u);
  EXPECT_GT(tiled.size(), 5u);
  const geometry::Vec2 corner{4.0, 2.0};  // inside the L's bend
  EXPECT_TRUE(geometry::RingContains(whole[0], corner));
  for (const auto& ring : tiled) EXPECT_FALSE(geometry::RingContains(ring, corner));
  for (const auto& [c, size] : map.OccupiedLeaves()) {
    if (c.z() < 0.15 || c.z() > 2.0) continue;
    bool inside = false;
    for (const auto& ring : tiled) inside = inside || geometry::RingContains(ring, {c.x(), c.y()});
    EXPECT_TRUE(inside) << c.transpose();
  }
}

TEST(MapFootprintsTest, BadOptionsAndTooManyComponentsAreErrors) {
  WorldModel map(0.1);
  auto a = Wall(5.02, 1.0, 3.0, 0.3, 1.2), b = Wall(8.02, 5.0, 6.0, 0.3, 1.0);
  a.insert(a.end(), b.begin(), b.end());
  ASSERT_TRUE(map.InsertPointCloud(a, Eigen::Vector3d(0, 0, 0.5), -1).ok());
  std::vector<geometry::Ring> fp;
  auto e = MapFootprints(map, {1.0, 0.5, 1.0, 10}, &fp);
  ASSERT_FALSE(e.ok());
  EXPECT_NE(e.message().find("map_z_min"), std::string::npos) << e.message();
  EXPECT_FALSE(MapFootprints(map, {NAN, 1.0, 1.0, 10}, &fp).ok());
  EXPECT_FALSE(MapFootprints(map, {0.15, 2.0, 0.0, 10}, &fp).ok());
  e = MapFootprints(map, {0.15, 2.0, 100, 1}, &fp);
  ASSERT_FALSE(e.ok());
  EXPECT_NE(e.message().find("more than 1 obstacle"), std::string::npos) << e.message();
  WorldModel empty(0.1);
  ASSERT_TRUE(MapFootprints(empty, {}, &fp).ok());
  EXPECT_TRUE(fp.empty());
}

}  // namespace
}  // namespace cairn::perception
