// Cairn's ray casting against OctoMap's own: the DDA key for key, and the insertion's key sets
// (bitmap and hash-set variants) against OcTree::computeUpdate.
#include "detail/ray_keys.h"

#include <gtest/gtest.h>

#include <random>
#include <sstream>
#include <vector>

#include "cairn/perception/point_cloud_io.h"

namespace cairn::perception::detail {
namespace {

const std::string kData = std::string(CAIRN_SOURCE_DIR) + "/data/external/octomap/";

std::vector<octomap::OcTreeKey> OctomapRay(const octomap::OcTree& tree, const octomap::point3d& a,
                                           const octomap::point3d& b, bool* ok) {
  octomap::KeyRay ray;
  *ok = tree.computeRayKeys(a, b, ray);
  return std::vector<octomap::OcTreeKey>(ray.begin(), ray.end());
}

std::vector<octomap::OcTreeKey> CairnRay(const octomap::OcTree& tree, const octomap::point3d& a,
                                         const octomap::point3d& b, bool* ok) {
  std::vector<octomap::OcTreeKey> keys;
  octomap::OcTreeKey key_a;
  *ok = tree.coordToKeyChecked(a, key_a) &&
        CastRayKeys(tree, key_a, a, b, [&](uint64_t k) { keys.push_back(UnpackKey(k)); });
  return keys;
}

std::string Describe(const octomap::point3d& a, const octomap::point3d& b, double res) {
  std::ostringstream s;
  s.precision(9);
  s << "ray (" << a.x() << ", " << a.y() << ", " << a.z() << ") -> (" << b.x() << ", " << b.y() << ", " << b.z()
    << ") at " << res << " m";
  return s.str();
}

// The rays that stress a DDA: axis-aligned, diagonal, from and to voxel borders, within one voxel,
// long, and random (seeded); the key sequences must be the same, element for element.
TEST(CastRayKeys, EveryKeyOfOctomapsComputeRayKeys) {
  std::mt19937 rng(20261220);
  std::uniform_real_distribution<float> coord(-20.f, 20.f), small(-0.3f, 0.3f);
  for (double res : {0.1, 0.05, 0.013, 0.2}) {
    octomap::OcTree tree(res);
    const float r = static_cast<float>(res);
    std::vector<std::pair<octomap::point3d, octomap::point3d>> rays = {
        {{0, 0, 0}, {5, 0, 0}},         {{0, 0, 0}, {0, -5, 0}},       {{0, 0, 0}, {0, 0, 3.3f}},
        {{0, 0, 0}, {4, 4, 4}},         {{r, r, r}, {-4 * r, 7 * r, 0}}, {{0.5f * r, 0, 0}, {0.7f * r, 0.1f * r, 0}},
        {{0, 0, 0}, {0, 0, 0}},         {{1, 2, 3}, {1, 2, 3.0001f}},  {{-3, 1, 0.25f}, {30, -12, 6}},
        {{0, 0, 0}, {3276.7f, 0, 0}},  // beyond the tree (2^15 voxels a side at 10 cm): refused
    };
    for (int i = 0; i < 3000; ++i) rays.push_back({{coord(rng), coord(rng), coord(rng)}, {coord(rng), coord(rng), coord(rng)}});
    for (int i = 0; i < 1000; ++i) {  // short rays and rays from exact voxel borders
      const octomap::point3d a(std::round(coord(rng) / r) * r, std::round(coord(rng) / r) * r, small(rng));
      rays.push_back({a, a + octomap::point3d(small(rng), small(rng), i % 2 ? 0.f : small(rng))});
    }
    for (const auto& [a, b] : rays) {
      bool ok_octomap = false, ok_cairn = false;
      const auto expected = OctomapRay(tree, a, b, &ok_octomap);
      const auto got = CairnRay(tree, a, b, &ok_cairn);
      ASSERT_EQ(ok_cairn, ok_octomap) << Describe(a, b, res);
      ASSERT_EQ(got.size(), expected.size()) << Describe(a, b, res);
      for (size_t k = 0; k < got.size(); ++k) ASSERT_TRUE(got[k] == expected[k]) << Describe(a, b, res) << ", key " << k;
    }
  }
}

std::vector<uint64_t> SortedCodes(const octomap::KeySet& keys) {
  std::vector<uint64_t> out;
  for (const auto& k : keys) out.push_back(Code(k));
  std::sort(out.begin(), out.end());
  return out;
}

// OctoMap's computeUpdate (occupied wins) against both of Cairn's free-voxel sets, with and
// without a max range, on OctoMap's scans and on a seeded cloud around an off-grid origin.
TEST(ComputeUpdateSorted, BitmapAndHashSetsGiveOctomapsKeySets) {
  auto scan = ReadPointCloud(kData + "scan.dat.bz2");
  ASSERT_TRUE(scan) << scan.message();
  std::vector<Eigen::Vector3d> cloud;
  std::mt19937 rng(7);
  std::normal_distribution<double> n(0.0, 3.0);
  for (int i = 0; i < 5000; ++i) cloud.push_back({n(rng) + 0.37, n(rng) - 1.21, 0.3 * n(rng) + 0.05});
  struct Case {
    const std::vector<Eigen::Vector3d>* points;
    Eigen::Vector3d origin;
    double res, max_range;
  };
  // scan.dat thinned to every 4th point: the test is about key sets, not volume.
  std::vector<Eigen::Vector3d> thin;
  for (size_t i = 0; i < scan->size(); i += 4) thin.push_back((*scan)[i]);
  const std::vector<Case> cases = {{&thin, {0, 0, 0}, 0.1, -1},   {&thin, {0, 0, 0}, 0.05, 8.0},
                                   {&cloud, {0.37, -1.21, 0.05}, 0.1, -1}, {&cloud, {0.37, -1.21, 0.05}, 0.05, 2.5},
                                   {&cloud, {0.37, -1.21, 0.05}, 0.2, 0.9}};
  for (const Case& c : cases) {
    octomap::OcTree tree(c.res);
    const octomap::point3d origin = P(c.origin);
    octomap::Pointcloud pc;
    for (const auto& p : *c.points) pc.push_back(P(p));
    octomap::KeySet free_cells, occupied_cells;
    tree.computeUpdate(pc, origin, free_cells, occupied_cells, c.max_range);
    for (const auto& k : occupied_cells) free_cells.erase(k);  // insertPointCloud: occupied wins
    const auto want_free = SortedCodes(free_cells), want_occupied = SortedCodes(occupied_cells);
    ASSERT_GT(want_free.size(), 100u);
    for (FreeKeySet kind : {FreeKeySet::kAuto, FreeKeySet::kDense, FreeKeySet::kHashed, FreeKeySet::kDenseClipped}) {
      std::vector<uint64_t> got_free, got_occupied;
      ComputeUpdateSorted(tree, *c.points, origin, c.max_range, &got_free, &got_occupied, kind);
      EXPECT_EQ(got_free, want_free) << "res " << c.res << " max_range " << c.max_range << " kind " << int(kind);
      EXPECT_EQ(got_occupied, want_occupied) << "res " << c.res << " max_range " << c.max_range << " kind " << int(kind);
    }
  }
}

// octomap_server's insertScan with filter_ground_plane, written with OctoMap's computeRayKeys:
// every ray (cut at max_range) is free, only the obstacles' endpoints within range are occupied,
// occupied wins. The ground points are the cloud's last third.
TEST(ComputeUpdateSorted, GroundPointsClearTheirRaysAndAreNotOccupied) {
  std::vector<Eigen::Vector3d> cloud;
  std::mt19937 rng(11);
  std::normal_distribution<double> n(0.0, 3.0);
  for (int i = 0; i < 3000; ++i) cloud.push_back({n(rng), n(rng), 0.3 * n(rng)});
  const size_t ground = 1000, ends = cloud.size() - ground;
  for (double max_range : {-1.0, 4.0}) {
    octomap::OcTree tree(0.1);
    const octomap::point3d origin(0.02f, -0.03f, 0.4f);
    octomap::KeySet free_cells, occupied_cells;
    octomap::KeyRay ray;
    for (size_t i = 0; i < cloud.size(); ++i) {
      const octomap::point3d p = P(cloud[i]);
      const bool within = max_range < 0 || (p - origin).norm() <= max_range;
      const octomap::point3d end = within ? p : origin + (p - origin).normalized() * float(max_range);
      if (tree.computeRayKeys(origin, end, ray)) free_cells.insert(ray.begin(), ray.end());
      octomap::OcTreeKey k;
      if (i < ends && within && tree.coordToKeyChecked(p, k)) occupied_cells.insert(k);
    }
    for (const auto& k : occupied_cells) free_cells.erase(k);
    for (FreeKeySet kind : {FreeKeySet::kDense, FreeKeySet::kHashed}) {
      std::vector<uint64_t> got_free, got_occupied;
      ComputeUpdateSorted(tree, cloud, origin, max_range, &got_free, &got_occupied, kind, ground);
      EXPECT_EQ(got_free, SortedCodes(free_cells)) << "max_range " << max_range << " kind " << int(kind);
      EXPECT_EQ(got_occupied, SortedCodes(occupied_cells)) << "max_range " << max_range << " kind " << int(kind);
    }
  }
}

}  // namespace
}  // namespace cairn::perception::detail
