// WorldModel::BinaryBytes writes OctoMap's .bt stream without touching or copying the tree
// (perception/src/bt_writer.cc). Checked against OctoMap's own writeBinary on the same tree.
#include <gtest/gtest.h>
#include <octomap/OcTree.h>

#include <memory>
#include <random>
#include <sstream>

#include "cairn/perception/world_model.h"

namespace cairn::perception {
namespace {

// OctoMap's writer (toMaxLikelihood, prune, writeBinaryConst) on a copy of the map's tree, read
// back from the exact .ot stream.
std::string OctomapBinary(const WorldModel& w) {
  std::istringstream in(w.FullBytes());
  std::unique_ptr<octomap::AbstractOcTree> tree(octomap::AbstractOcTree::read(in));
  auto* t = dynamic_cast<octomap::OcTree*>(tree.get());
  EXPECT_NE(t, nullptr);
  if (!t) return {};
  std::ostringstream out;
  t->writeBinary(out);
  return out.str();
}

// Aligned cubes of 2^k voxels updated several times (free or occupied: uniform subtrees whose
// log-odds differ, which only the maximum-likelihood step makes equal), holes punched into some,
// scattered voxels and a point cloud: subtrees that collapse at different depths, and trees whose
// pruning stops early (OctoMap's prune ends at the first depth where nothing collapses).
WorldModel RandomMap(unsigned seed) {
  std::mt19937 rng(seed);
  const double res = 0.1;
  WorldModel w(res);
  std::uniform_int_distribution<int> cell(-40, 40), level(0, 4), repeat(1, 3), coin(0, 1);
  const int cubes = std::uniform_int_distribution<int>(1, 12)(rng);
  for (int c = 0; c < cubes; ++c) {
    const int side = 1 << level(rng);
    const int x0 = cell(rng) / side * side, y0 = cell(rng) / side * side, z0 = cell(rng) / side * side;
    std::vector<Eigen::Vector3d> cube;
    for (int i = 0; i < side; ++i)
      for (int j = 0; j < side; ++j)
        for (int k = 0; k < side; ++k) cube.emplace_back((x0 + i + 0.5) * res, (y0 + j + 0.5) * res, (z0 + k + 0.5) * res);
    const bool occupied = coin(rng);
    for (int r = repeat(rng); r > 0; --r)
      w.UpdateVoxels(occupied ? std::vector<Eigen::Vector3d>{} : cube, occupied ? cube : std::vector<Eigen::Vector3d>{},
                     SensorModel{});
    if (coin(rng) && cube.size() > 1)  // a hole of the other class
      w.UpdateVoxels(occupied ? std::vector<Eigen::Vector3d>{cube[0], cube[0], cube[0]} : std::vector<Eigen::Vector3d>{},
                     occupied ? std::vector<Eigen::Vector3d>{} : std::vector<Eigen::Vector3d>{cube[0]}, SensorModel{});
  }
  // Graded cubes: octants of one class updated different numbers of times. Each octant is one
  // pruned leaf; the cube collapses only after the maximum-likelihood step, and only if OctoMap's
  // pruning loop gets to its depth.
  for (int c = std::uniform_int_distribution<int>(0, 3)(rng); c > 0; --c) {
    const int half = 1 << std::uniform_int_distribution<int>(1, 3)(rng), side = 2 * half;
    const int x0 = cell(rng) / side * side, y0 = cell(rng) / side * side, z0 = cell(rng) / side * side;
    const bool occupied = coin(rng);
    for (int o = 0; o < 8; ++o) {
      std::vector<Eigen::Vector3d> octant;
      for (int i = 0; i < half; ++i)
        for (int j = 0; j < half; ++j)
          for (int k = 0; k < half; ++k)
            octant.emplace_back((x0 + (o & 1) * half + i + 0.5) * res, (y0 + ((o >> 1) & 1) * half + j + 0.5) * res,
                                (z0 + ((o >> 2) & 1) * half + k + 0.5) * res);
      for (int r = 1 + o % 3; r > 0; --r)
        w.UpdateVoxels(occupied ? std::vector<Eigen::Vector3d>{} : octant, occupied ? octant : std::vector<Eigen::Vector3d>{},
                       SensorModel{});
    }
  }
  std::vector<Eigen::Vector3d> scattered;
  for (int i = std::uniform_int_distribution<int>(0, 200)(rng); i > 0; --i)
    scattered.emplace_back((cell(rng) + 0.5) * res, (cell(rng) + 0.5) * res, (cell(rng) + 0.5) * res);
  w.UpdateVoxels({}, scattered, SensorModel{});
  if (coin(rng)) {
    std::vector<Eigen::Vector3d> cloud;
    std::normal_distribution<double> g(0, 2);
    for (int i = 0; i < 500; ++i) cloud.emplace_back(g(rng), g(rng), 0.3 * g(rng));
    EXPECT_TRUE(w.InsertPointCloud(cloud, Eigen::Vector3d(0.05, 0.05, 0.05), -1, true).ok());
  }
  return w;
}

TEST(BtWriter, EqualsOctomapsWriterOnRandomMaps) {
  for (unsigned seed = 0; seed < 200; ++seed) {
    const WorldModel w = RandomMap(seed);
    const std::string before = w.FullBytes();
    EXPECT_EQ(w.BinaryBytes(), OctomapBinary(w)) << "seed " << seed;
    EXPECT_EQ(w.FullBytes(), before) << "seed " << seed << ": writing changed the tree";
  }
}

// One 4-voxel cube of free octants updated 1..3 times and nothing else: no node at depth 15 can
// collapse, so OctoMap's prune stops there and the cube stays an inner node of eight leaves (a
// writer that pruned fully would write one leaf).
TEST(BtWriter, PruningStopsWhereOctomapsStops) {
  const double res = 0.1;
  WorldModel w(res);
  for (int o = 0; o < 8; ++o) {
    std::vector<Eigen::Vector3d> octant;
    for (int i = 0; i < 2; ++i)
      for (int j = 0; j < 2; ++j)
        for (int k = 0; k < 2; ++k)
          octant.emplace_back(((o & 1) * 2 + i + 0.5) * res, (((o >> 1) & 1) * 2 + j + 0.5) * res,
                              (((o >> 2) & 1) * 2 + k + 0.5) * res);
    for (int r = 1 + o % 3; r > 0; --r) w.UpdateVoxels(octant, {}, SensorModel{});
  }
  const std::string bytes = w.BinaryBytes();
  EXPECT_EQ(bytes, OctomapBinary(w));
  EXPECT_NE(bytes.find("size 23\n"), std::string::npos) << bytes.substr(0, 120);  // depths 0..14 inner + 8 leaves
}

TEST(BtWriter, EmptyAndSingleVoxelMaps) {
  WorldModel empty(0.1);
  EXPECT_EQ(empty.BinaryBytes(), OctomapBinary(empty));
  WorldModel one(0.05);
  one.UpdateVoxels({}, {Eigen::Vector3d(1, 2, 3)}, SensorModel{});
  EXPECT_EQ(one.BinaryBytes(), OctomapBinary(one));
}

}  // namespace
}  // namespace cairn::perception
