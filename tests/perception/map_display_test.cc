#include "cairn/perception/map_display.h"

#include <gtest/gtest.h>

#include <cmath>

namespace cairn::perception {
namespace {

// A room seen from its middle: walls, a table top (columns with free air above and below an
// occupied voxel), and a crater in the floor.
WorldModel Room() {
  WorldModel map(0.1);
  std::vector<Eigen::Vector3d> p;
  for (double a = 0; a < 2 * M_PI; a += 0.01)
    for (double z = -0.3; z <= 2.0; z += 0.05) p.emplace_back(3 * std::cos(a) + 0.01, 2 * std::sin(a) + 0.01, z);
  for (double x = 1.0; x <= 1.5; x += 0.05)
    for (double y = -0.3; y <= 0.3; y += 0.05) p.emplace_back(x + 0.01, y + 0.01, 0.81);
  EXPECT_TRUE(map.InsertPointCloud(p, Eigen::Vector3d(0.01, 0.01, 1.0), -1).ok());
  EXPECT_TRUE(map.SetCraters({{{-1.0, -1.0}, {-0.5, -1.0}, {-0.5, -0.5}, {-1.0, -0.5}}}, 0.5).ok());
  return map;
}

// Each projected cell says what the voxels of its column inside the band say: occupied if any is
// (crater columns too), else free if any is known, else unknown — checked voxel by voxel with At.
TEST(MapDisplayTest, TheProjectionIsWhatTheColumnsVoxelsSay) {
  const WorldModel map = Room();
  const double r = 0.1, min_z = 0.45, max_z = 1.55;
  const MapDisplay d = DisplayOf(map, min_z, max_z);
  const OccupancyGrid& g = d.projected;
  ASSERT_GT(g.width, 50);
  ASSERT_GT(g.height, 30);
  ASSERT_EQ(g.data.size(), static_cast<size_t>(g.width) * g.height);
  int counts[3] = {0, 0, 0};
  for (int j = 0; j < g.height; ++j)
    for (int i = 0; i < g.width; ++i) {
      bool occupied = false, known = false;
      // Voxel layers whose extent meets the band: centres from 0.45 to 1.55.
      for (double z = std::floor(min_z / r) * r + r / 2; z - r / 2 < max_z; z += r) {
        if (!(z + r / 2 > min_z)) continue;
        const Occupancy o = map.At({g.x0 + (i + 0.5) * r, g.y0 + (j + 0.5) * r, z});
        occupied |= o == Occupancy::kOccupied;
        known |= o != Occupancy::kUnknown;
      }
      const int8_t want = occupied ? 100 : known ? 0 : -1;
      ASSERT_EQ(g.data[static_cast<size_t>(j) * g.width + i], want) << "cell " << i << ", " << j;
      ++counts[want == 100 ? 2 : want == 0 ? 1 : 0];
    }
  EXPECT_GT(counts[0], 0);
  EXPECT_GT(counts[1], 500);
  EXPECT_GT(counts[2], 100);
}

// The crater's columns (z from -0.5 to 0) are occupied in a band that reaches below 0, and absent
// from one above them; the grid keeps the map's extent whatever the band.
TEST(MapDisplayTest, CratersProjectInTheirOwnHeights) {
  const WorldModel map = Room();
  const MapDisplay low = DisplayOf(map, -0.4, -0.05), high = DisplayOf(map, 0.45, 1.55);
  const auto at = [](const OccupancyGrid& g, double x, double y) {
    const int i = static_cast<int>(std::floor((x - g.x0) / g.resolution)), j = static_cast<int>(std::floor((y - g.y0) / g.resolution));
    return g.data[static_cast<size_t>(j) * g.width + i];
  };
  EXPECT_EQ(at(low.projected, -0.75, -0.75), 100);
  EXPECT_EQ(at(high.projected, -0.75, -0.75), 0);  // the free air above the crater
  EXPECT_EQ(low.projected.width, high.projected.width);
  EXPECT_DOUBLE_EQ(low.projected.x0, high.projected.x0);
}

// The cube lists hold every occupied leaf overlapping the band once, at its depth; with an
// unbounded band, all of them (OccupiedLeaves).
TEST(MapDisplayTest, CubeListsHoldTheOccupiedLeavesByDepth) {
  const WorldModel map = Room();
  const MapDisplay all = DisplayOf(map, -INFINITY, INFINITY);
  size_t n = 0;
  for (int depth = 0; depth <= 16; ++depth) {
    n += all.occupied_by_depth[depth].size();
    if (depth < 12) {
      EXPECT_TRUE(all.occupied_by_depth[depth].empty()) << depth;
    }
  }
  EXPECT_EQ(n, map.OccupiedLeaves().size());
  EXPECT_GT(all.occupied_by_depth[16].size(), 1000u);
  const MapDisplay band = DisplayOf(map, 0.45, 1.55);
  size_t m = 0;
  for (const auto& depth : band.occupied_by_depth)
    for (const auto& c : depth) {
      EXPECT_GT(c.z(), 0.3);
      EXPECT_LT(c.z(), 1.7);
      ++m;
    }
  EXPECT_GT(m, 500u);
  EXPECT_LT(m, n);
  EXPECT_LT(all.min_z, -0.3);
  EXPECT_GT(all.max_z, 1.95);
}

// filter_speckles: a lone occupied voxel (no occupied one among its 26 neighbours) is left out of
// the projection and the cube lists; a voxel beside another stays; the tree keeps both.
TEST(MapDisplayTest, SpecklesAreLeftOutOfTheDisplayOnly) {
  WorldModel map(0.1);
  const Eigen::Vector3d lone(5.05, 5.05, 1.05), pair_a(-5.05, 5.05, 1.05), pair_b(-5.15, 5.05, 1.05);
  ASSERT_TRUE(map.InsertPointCloud({lone, pair_a, pair_b}, Eigen::Vector3d(0.05, 0.05, 1.05), -1).ok());
  const auto cell = [](const OccupancyGrid& g, const Eigen::Vector3d& p) {
    return g.data[static_cast<size_t>(std::floor((p.y() - g.y0) / g.resolution)) * g.width +
                  static_cast<size_t>(std::floor((p.x() - g.x0) / g.resolution))];
  };
  const MapDisplay kept = DisplayOf(map, -INFINITY, INFINITY, false), filtered = DisplayOf(map, -INFINITY, INFINITY, true);
  EXPECT_EQ(kept.occupied_by_depth[16].size(), 3u);
  EXPECT_EQ(filtered.occupied_by_depth[16].size(), 2u);
  for (const auto& c : filtered.occupied_by_depth[16]) EXPECT_GT((c - lone).norm(), 1.0);
  EXPECT_EQ(cell(kept.projected, lone), 100);
  EXPECT_EQ(cell(filtered.projected, lone), -1);  // the voxel is the column's only known one
  EXPECT_EQ(cell(filtered.projected, pair_a), 100);
  EXPECT_EQ(map.At(lone), Occupancy::kOccupied);
}

}  // namespace
}  // namespace cairn::perception
