#include "common/files.h"
#include "common/status_testing.h"
#include "common/sanitizers.h"
#include "cairn/perception/world_model.h"

#include <gtest/gtest.h>

#include <cstdio>
#include <algorithm>
#include <fstream>
#include <map>
#include <random>
#include <sstream>

#include "cairn/geometry/arm_presets.h"
#include "cairn/perception/point_cloud_io.h"
#include "cairn/perception/range_sensor_models.h"

namespace cairn::perception {
namespace {

const std::string kData = std::string(CAIRN_SOURCE_DIR) + "/data/external/octomap/";

const std::vector<Eigen::Vector3d>& ScanDat() {
  static const std::vector<Eigen::Vector3d> pts = [] {
    auto p = ReadPointCloud(kData + "scan.dat.bz2");
    EXPECT_TRUE(p) << p.message();
    return p ? std::move(*p) : std::vector<Eigen::Vector3d>{};
  }();
  return pts;
}

// Cairn's insertion gives OctoMap's insertPointCloud occupancy, voxel for voxel, at 10 and 5 cm.
TEST(WorldModel, FastInsertionEqualsOctomapOnScanDat) {
  ASSERT_GT(ScanDat().size(), 80000u);
  // 10 cm only under the sanitizers (OctoMap's own insertion of 5 cm takes most of a minute there);
  // the Release pass checks both.
  const std::vector<double> resolutions =
      cairn::testing::kUnderSanitizers ? std::vector<double>{0.1} : std::vector<double>{0.1, 0.05};
  for (double res : resolutions) {
    WorldModel fast(res), plain(res);
    ASSERT_TRUE(fast.InsertPointCloud(ScanDat(), Eigen::Vector3d::Zero(), -1, true).ok());
    ASSERT_TRUE(plain.InsertPointCloud(ScanDat(), Eigen::Vector3d::Zero(), -1, false).ok());
    std::string diff;
    EXPECT_TRUE(fast.SameOccupancy(plain, 1e-6, &diff)) << res << ": " << diff;
    EXPECT_EQ(fast.BinaryBytes(), plain.BinaryBytes()) << res;
    // Log-odds and tree shape too (.ot): both fully pruned.
    EXPECT_TRUE(fast.FullBytes() == plain.FullBytes()) << res;
    EXPECT_GT(fast.Stats().occupied_leaves, 1000u);
  }
}

// Several scans in a row (pruned nodes re-expanded, clamping reached): still voxel for voxel.
TEST(WorldModel, RepeatedScansFromMovingOriginsEqualOctomap) {
  WorldModel fast(0.1), plain(0.1);
  std::vector<Eigen::Vector3d> part(ScanDat().begin(), ScanDat().begin() + 30000);
  for (int k = 0; k < 6; ++k) {
    const Eigen::Vector3d origin(0.3 * k, -0.2 * k, 0.05 * k);
    ASSERT_TRUE(fast.InsertPointCloud(part, origin, 8.0, true).ok());
    ASSERT_TRUE(plain.InsertPointCloud(part, origin, 8.0, false).ok());
  }
  std::string diff;
  EXPECT_TRUE(fast.SameOccupancy(plain, 1e-6, &diff)) << diff;
  EXPECT_EQ(fast.BinaryBytes(), plain.BinaryBytes());
  EXPECT_EQ(fast.Stats().nodes, plain.Stats().nodes);
  EXPECT_TRUE(fast.FullBytes() == plain.FullBytes());
}

TEST(WorldModel, MaxRangeClipsRaysLikeOctomap) {
  WorldModel fast(0.1), plain(0.1);
  ASSERT_TRUE(fast.InsertPointCloud(ScanDat(), Eigen::Vector3d::Zero(), 3.0, true).ok());
  ASSERT_TRUE(plain.InsertPointCloud(ScanDat(), Eigen::Vector3d::Zero(), 3.0, false).ok());
  std::string diff;
  EXPECT_TRUE(fast.SameOccupancy(plain, 1e-6, &diff)) << diff;
}

TEST(WorldModel, BinaryRoundTripIsBitIdentical) {
  WorldModel w(0.1);
  ASSERT_TRUE(w.InsertPointCloud(ScanDat(), Eigen::Vector3d::Zero()).ok());
  const std::string path = ::testing::TempDir() + "/round.bt";
  {
    const auto st = w.WriteBinary(path);
    ASSERT_TRUE(st.ok()) << st.message();
  }
  auto back = WorldModel::Read(path);
  ASSERT_TRUE(back) << back.message();
  EXPECT_EQ(back->BinaryBytes(), cairn::testing::ReadFileBytes(path));
  const std::string again = ::testing::TempDir() + "/round2.bt";
  ASSERT_TRUE(back->WriteBinary(again).ok());
  EXPECT_EQ(cairn::testing::ReadFileBytes(again), cairn::testing::ReadFileBytes(path));
  // .ot keeps the log-odds.
  const std::string ot = ::testing::TempDir() + "/round.ot";
  {
    const auto st = w.WriteFull(ot);
    ASSERT_TRUE(st.ok()) << st.message();
  }
  auto full = WorldModel::Read(ot);
  ASSERT_TRUE(full) << full.message();
  std::string diff;
  EXPECT_TRUE(full->SameOccupancy(w, 1e-6, &diff)) << diff;
}

// The .graph build matches OctoMap's own graph2tree (octomap-tools) byte for byte.
TEST(WorldModel, ScanGraphBuildMatchesGraph2tree) {
  const std::string out = ::testing::TempDir() + "/g2t.bt";
  const std::string cmd = "graph2tree -i " + kData + "spherical_scan.graph -o " + out + " > /dev/null 2>&1";
  ASSERT_EQ(std::system(cmd.c_str()), 0) << "graph2tree (Debian octomap-tools) must be installed";
  WorldModel w(0.1);
  int calls = 0;
  auto n = w.InsertScanGraph(kData + "spherical_scan.graph", -1, true, [&](int, int) { ++calls; });
  ASSERT_TRUE(n) << n.message();
  EXPECT_EQ(calls, *n);
  EXPECT_GE(*n, 1);
  EXPECT_EQ(w.BinaryBytes(), cairn::testing::ReadFileBytes(out));
  EXPECT_FALSE(w.InsertScanGraph("/nonexistent.graph", -1, true, nullptr).ok());
}

// InsertPointCloud is ComputePointCloudUpdate then ApplyUpdate; the update is sorted, the free
// and occupied sets disjoint (occupied wins), and computing it leaves the map alone.
TEST(WorldModel, AnUpdateComputedApartIsTheInsertion) {
  WorldModel inserted(0.1), applied(0.1);
  VoxelUpdate u;
  ASSERT_TRUE(applied.ComputePointCloudUpdate(ScanDat(), Eigen::Vector3d::Zero(), -1, &u).ok());
  EXPECT_EQ(applied.Stats().nodes, 0u);
  EXPECT_TRUE(std::is_sorted(u.free.begin(), u.free.end()));
  EXPECT_TRUE(std::is_sorted(u.occupied.begin(), u.occupied.end()));
  std::vector<uint64_t> both;
  std::set_intersection(u.free.begin(), u.free.end(), u.occupied.begin(), u.occupied.end(), std::back_inserter(both));
  EXPECT_TRUE(both.empty());
  EXPECT_GT(u.free.size(), 10 * u.occupied.size());
  applied.ApplyUpdate(u);
  ASSERT_TRUE(inserted.InsertPointCloud(ScanDat(), Eigen::Vector3d::Zero()).ok());
  EXPECT_TRUE(applied.FullBytes() == inserted.FullBytes());
  // The same refusals as InsertPointCloud, and nothing computed.
  std::vector<Eigen::Vector3d> bad = {Eigen::Vector3d(1, 2, NAN)};
  VoxelUpdate none;
  EXPECT_FALSE(applied.ComputePointCloudUpdate(bad, Eigen::Vector3d::Zero(), -1, &none).ok());
  EXPECT_FALSE(applied.ValidatePointCloud(bad, Eigen::Vector3d::Zero(), -1).ok());
  EXPECT_TRUE(applied.ValidatePointCloud(ScanDat(), Eigen::Vector3d::Zero(), -1).ok());
}

// The property build-map --mpi rests on: updates split by tile (a subtree at a fixed key depth),
// each tile's share applied to its own map in reading order, the maps' leaves hung in one tree in
// any order — equal to the map built in one piece, node for node (.ot) and bit for bit (.bt).
TEST(WorldModel, TilesBuiltApartAndMergedAreTheWholeMap) {
  std::vector<Eigen::Vector3d> part(ScanDat().begin(), ScanDat().begin() + 20000);
  const std::vector<Eigen::Vector3d> origins = {{0, 0, 0}, {0.35, -0.2, 0.05}, {0.7, 0.1, 0.1}};
  for (int tile_depth : {10, 12, 14}) {
    WorldModel whole(0.1);
    std::map<uint64_t, WorldModel> tiles;
    for (const auto& origin : origins) {
      VoxelUpdate u;
      ASSERT_TRUE(whole.ComputePointCloudUpdate(part, origin, 6.0, &u).ok());
      std::map<uint64_t, VoxelUpdate> by_tile;
      for (uint64_t c : u.free) by_tile[SubtreeOf(c, tile_depth)].free.push_back(c);
      for (uint64_t c : u.occupied) by_tile[SubtreeOf(c, tile_depth)].occupied.push_back(c);
      for (auto& [tile, share] : by_tile) {
        share.model = u.model;
        tiles.try_emplace(tile, 0.1).first->second.ApplyUpdate(share);
      }
      whole.ApplyUpdate(u);
    }
    ASSERT_GT(tiles.size(), 4u) << tile_depth;
    // Merge in a shuffled order.
    std::vector<const WorldModel*> order;
    for (const auto& [tile, m] : tiles) order.push_back(&m);
    std::shuffle(order.begin(), order.end(), std::mt19937(7));
    WorldModel merged(0.1);
    for (const auto* m : order) ASSERT_TRUE(merged.AddLeaves(m->Leaves()).ok());
    EXPECT_TRUE(merged.FullBytes() == whole.FullBytes()) << "tile depth " << tile_depth;
    EXPECT_TRUE(merged.BinaryBytes() == whole.BinaryBytes()) << "tile depth " << tile_depth;
    EXPECT_EQ(merged.Stats().nodes, whole.Stats().nodes);
  }
}

TEST(WorldModel, OverlappingLeavesAreRefused) {
  WorldModel a(0.1);
  ASSERT_TRUE(a.InsertPointCloud({Eigen::Vector3d(1, 1, 1)}, Eigen::Vector3d::Zero()).ok());
  const auto leaves = a.Leaves();
  ASSERT_FALSE(leaves.empty());
  WorldModel b(0.1);
  ASSERT_TRUE(b.AddLeaves(leaves).ok());
  EXPECT_TRUE(b.FullBytes() == a.FullBytes());
  auto again = b.AddLeaves({leaves.front()});
  ASSERT_FALSE(again.ok());
  EXPECT_NE(again.message().find("overlaps"), std::string::npos) << again.message();
  // A voxel inside a bigger leaf is an overlap too.
  OctreeLeaf big = leaves.front();
  big.depth = 4;
  WorldModel c(0.1);
  ASSERT_TRUE(c.AddLeaves({big}).ok());
  EXPECT_FALSE(c.AddLeaves({leaves.front()}).ok());
  EXPECT_FALSE(c.AddLeaves({OctreeLeaf{0, 17, 0.f}}).ok());  // no such depth
}

// Found by the sensor-sample fuzzer: a max range of 2.3e-10 m cut the rays to a few float ulps,
// OctoMap's DDA had no direction and asserted. Refused with a reason now; the map is unchanged.
TEST(WorldModel, AMaxRangeBelowAMillimetreIsRefused) {
  WorldModel w(0.1);
  const std::vector<Eigen::Vector3d> pts = {{3, 0, 0.8}, {3, -107479040, -107607648}, {0.5, 0, -1.88}};
  auto e = w.InsertPointCloud(pts, Eigen::Vector3d(1.2e-319, 0, 0.5), 2.3283064365386963e-10);
  ASSERT_FALSE(e.ok());
  EXPECT_NE(e.message().find("below 1 mm"), std::string::npos) << e.message();
  EXPECT_NE(e.message().find("2.3283064365386963e-10"), std::string::npos) << e.message();  // full precision (FCL habit)
  EXPECT_EQ(w.Stats().nodes, 0u);
  // A millimetre works.
  EXPECT_TRUE(w.InsertPointCloud(pts, Eigen::Vector3d(0, 0, 0.5), 1e-3).ok());
}

TEST(WorldModel, BadInputLeavesTheMapUnchanged) {
  WorldModel w(0.1);
  ASSERT_TRUE(w.InsertPointCloud({{1, 0, 0}, {0, 1, 0}}, Eigen::Vector3d::Zero()).ok());
  const std::string before = w.BinaryBytes();
  EXPECT_FALSE(w.InsertPointCloud({{1, 0, 0}, {NAN, 1, 0}}, Eigen::Vector3d::Zero()).ok());
  EXPECT_FALSE(w.InsertPointCloud({{1, 0, 0}}, Eigen::Vector3d(INFINITY, 0, 0)).ok());
  SensorModel bad;
  bad.prob_hit = 0.3;
  EXPECT_FALSE(w.InsertPointCloud({{1, 0, 0}}, Eigen::Vector3d::Zero(), -1, true, &bad).ok());
  EXPECT_FALSE(w.SetCraters({{{0, 0}, {1, 1}, {1, 0}, {0, 1}}}).ok());  // self-intersecting
  EXPECT_EQ(w.BinaryBytes(), before);
}

TEST(WorldModel, CratersAreColumnsAndALayer) {
  WorldModel w(0.1);
  const geometry::Ring l_shape = {{0, 0}, {2, 0}, {2, 1}, {1, 1}, {1, 2}, {0, 2}};
  ASSERT_TRUE(w.SetCraters({l_shape}, 0.5).ok());
  EXPECT_TRUE(w.InCrater({0.5, 1.5}));
  EXPECT_FALSE(w.InCrater({1.5, 1.5}));  // the notch
  EXPECT_EQ(w.At({0.55, 1.55, -0.25}), Occupancy::kOccupied);
  EXPECT_EQ(w.At({1.55, 1.55, -0.25}), Occupancy::kUnknown);
  EXPECT_EQ(w.At({0.55, 1.55, 0.25}), Occupancy::kUnknown);
  // Replacing the craters removes the old columns.
  ASSERT_TRUE(w.SetCraters({{{5, 5}, {6, 5}, {6, 6}}}, 0.5).ok());
  EXPECT_EQ(w.At({0.55, 1.55, -0.25}), Occupancy::kUnknown);
  EXPECT_EQ(w.Stats().craters, 1);
}

TEST(WorldModel, QueriesSliceRayBoxStats) {
  WorldModel w(0.1);
  w.EnableChangeTracking(true);
  std::vector<Eigen::Vector3d> wall;
  for (double y = -1; y <= 1; y += 0.05)
    for (double z = 0; z <= 1; z += 0.05) wall.emplace_back(3.0, y, z);
  ASSERT_TRUE(w.InsertPointCloud(wall, Eigen::Vector3d(0, 0, 0.5)).ok());
  EXPECT_EQ(w.At({3.0, 0, 0.5}), Occupancy::kOccupied);
  EXPECT_EQ(w.At({1.5, 0, 0.5}), Occupancy::kFree);
  EXPECT_EQ(w.At({4.5, 0, 0.5}), Occupancy::kUnknown);
  const auto hit = w.CastRay({0, 0, 0.5}, {1, 0, 0}, 10);
  ASSERT_TRUE(hit);
  EXPECT_NEAR(hit->x(), 3.05, 0.051);
  EXPECT_FALSE(w.CastRay({0, 0, 0.5}, {-1, 0, 0}, 10));
  EXPECT_GT(w.OccupiedInBox({2.9, -1.1, -0.1}, {3.1, 1.1, 1.1}).size(), 100u);
  EXPECT_TRUE(w.OccupiedInBox({0, -1, 0}, {2, 1, 1}).empty());
  const auto g = w.Slice(0.55, -0.5, -1.5, 4.5, 1.5);
  int unknown = 0, occupied = 0, free = 0;
  for (int8_t v : g.data) (v < 0 ? unknown : v > 50 ? occupied : free)++;
  EXPECT_GT(unknown, 0);
  EXPECT_GT(occupied, 10);
  EXPECT_GT(free, 100);
  const auto s = w.Stats();
  EXPECT_EQ(s.resolution, 0.1);
  EXPECT_GT(s.memory_bytes, 0u);
  EXPECT_GT(w.TakeChanges().size(), 100u);
  EXPECT_TRUE(w.TakeChanges().empty());
}

// A sonar cone clears what is in front of the echo, marks the arc, and leaves what is behind it.
TEST(Ultrasonic, ConeClearsMarksAndStopsAtTheEcho) {
  WorldModel w(0.1);
  ConeReading r{{0, 0, 0.5}, {1, 0, 0}, 3.0};
  UltrasonicModel m;
  std::vector<Eigen::Vector3d> f, o;
  ConeUpdate(r, m, 0.1, &f, &o);
  w.UpdateVoxels(f, o, SensorModel{0.7, 0.4, 0.12, 0.97});
  EXPECT_EQ(w.At({1.55, 0.05, 0.55}), Occupancy::kFree);
  EXPECT_EQ(w.At({3.05, 0.05, 0.55}), Occupancy::kOccupied);
  EXPECT_EQ(w.At({3.55, 0.05, 0.55}), Occupancy::kUnknown);        // behind the hit
  EXPECT_EQ(w.At({1.55, 1.55, 0.55}), Occupancy::kUnknown);        // outside the cone
  // The object goes away: max-range readings clear the arc within a bounded number of scans
  // (log-odds from the clamp max down past 0 at log(0.4/0.6) per scan: 9 scans).
  int scans = 0;
  while (w.At({3.05, 0.05, 0.55}) != Occupancy::kFree && scans < 50) {
    std::vector<Eigen::Vector3d> f2, o2;
    ConeUpdate({{0, 0, 0.5}, {1, 0, 0}, 7.5}, m, 0.1, &f2, &o2);
    EXPECT_TRUE(o2.empty());
    w.UpdateVoxels(f2, o2, SensorModel{0.7, 0.4, 0.12, 0.97});
    ++scans;
  }
  EXPECT_LE(scans, 9);
  EXPECT_GE(scans, 2);
  EXPECT_FALSE(ValidateCone({{0, 0, 0}, {0, 0, 0}, 1}, m).ok());
  EXPECT_FALSE(ValidateCone({{0, 0, 0}, {1, 0, 0}, NAN}, m).ok());
}

Result<SensorSkin> TwoCellSkin() {
  SkinCellSpec a{5, 1, {{2, {-0.2, 0.05, 0}, {0, 1, 0}}, {2, {-0.1, 0.05, 0}, {0, 1, 0}}}};
  SkinCellSpec b{37, 2, {{3, {-0.05, 0.03, 0}, {0, 1, 0}}}};
  return SensorSkin::Create({a, b}, SkinCalibration{});
}

TEST(SensorSkin, ReadingsBecomeWorldPointsThroughTheArm) {
  auto skin = TwoCellSkin();
  ASSERT_TRUE(skin) << skin.message();
  EXPECT_EQ(skin->elements(), 3);
  ASSERT_TRUE(skin->Range(0.2));
  EXPECT_NEAR(*skin->Range(0.2), 0.12, 1e-12);
  EXPECT_NEAR(*skin->Range(0.35), 0.085, 1e-12);
  EXPECT_FALSE(skin->Range(0.01));
  const auto arm = geometry::Puma600Planar();
  const Eigen::Vector3d q(0.3, 0.5, -0.4);
  Eigen::Isometry3d X_WB = Eigen::Isometry3d::Identity();
  X_WB.translation() = Eigen::Vector3d(1, 2, 0.8);
  auto hits = skin->Evaluate(arm, q, X_WB, {{5, 0, 0.2}, {5, 1, 0.01}, {37, 0, 0.5}});
  ASSERT_TRUE(hits) << hits.message();
  ASSERT_EQ(hits->size(), 3u);
  const Eigen::Isometry3d X_WL = X_WB * geometry::FramePoses(arm, q)[2];
  EXPECT_LT(((*hits)[0].p_W - X_WL * Eigen::Vector3d(-0.2, 0.05, 0)).norm(), 1e-12);
  EXPECT_TRUE((*hits)[0].seen);
  EXPECT_FALSE((*hits)[1].seen);
  WorldModel w(0.02);
  std::vector<Eigen::Vector3d> f, o;
  SkinUpdate(*hits, 0.02, &f, &o);
  w.UpdateVoxels(f, o, SensorModel{0.9, 0.3, 0.12, 0.97});
  const Eigen::Vector3d obstacle = (*hits)[0].p_W + 0.12 * (*hits)[0].n_W;
  EXPECT_EQ(w.At(obstacle), Occupancy::kOccupied);
  EXPECT_EQ(w.At((*hits)[0].p_W + 0.06 * (*hits)[0].n_W), Occupancy::kFree);
  // A disabled set is skipped; bad readings are errors.
  skin->EnableSet(2, false);
  EXPECT_EQ(skin->Evaluate(arm, q, X_WB, {{37, 0, 0.5}})->size(), 0u);
  EXPECT_FALSE(skin->Evaluate(arm, q, X_WB, {{99, 0, 0.5}}).ok());
  EXPECT_FALSE(skin->Evaluate(arm, q, X_WB, {{5, 7, 0.5}}).ok());
  EXPECT_FALSE(skin->Evaluate(arm, q, X_WB, {{5, 0, NAN}}).ok());
}

TEST(SensorSkin, CreationValidatesAddressesSetsAndElements) {
  EXPECT_FALSE(SensorSkin::Create({{1023, 0, {{1, {0, 0, 0}, {0, 0, 1}}}}}, {}).ok());
  EXPECT_FALSE(SensorSkin::Create({{3, 256, {{1, {0, 0, 0}, {0, 0, 1}}}}}, {}).ok());
  EXPECT_FALSE(SensorSkin::Create({{3, 0, std::vector<SkinElementSpec>(17)}}, {}).ok());
  EXPECT_FALSE(SensorSkin::Create({{3, 0, {{1, {0, 0, 0}, {0, 0, 1}}}}, {3, 0, {{1, {0, 0, 0}, {0, 0, 1}}}}}, {}).ok());
  std::vector<SkinCellSpec> full;
  for (int a = 0; a < 1023; ++a) full.push_back({a, a % 256, std::vector<SkinElementSpec>(16, {1, {0, 0, 0}, {0, 0, 1}})});
  auto skin = SensorSkin::Create(full, {});
  ASSERT_TRUE(skin) << skin.message();
  EXPECT_EQ(skin->elements(), 1023 * 16);
}

TEST(PointCloudIo, PcdAndPlyRoundTripAndErrors) {
  std::mt19937 rng(2);
  std::uniform_real_distribution<double> u(-5, 5);
  std::vector<Eigen::Vector3d> pts;
  for (int i = 0; i < 1000; ++i) pts.emplace_back(u(rng), u(rng), u(rng));
  std::string error;
  for (const char* ext : {".pcd", ".ply"}) {
    const std::string path = ::testing::TempDir() + "/cloud" + ext;
    ASSERT_TRUE(cairn::testing::IsOk(std::string(ext) == ".pcd" ? WritePcd(pts, path) : WritePly(pts, path)));
    auto back = ReadPointCloud(path);
    ASSERT_TRUE(back) << back.message();
    ASSERT_EQ(back->size(), pts.size());
    for (size_t i = 0; i < pts.size(); ++i) EXPECT_LT(((*back)[i] - pts[i]).norm(), 1e-5);
  }
  const std::string bad = ::testing::TempDir() + "/bad.xyz";
  std::ofstream(bad) << "1 2 3\n4 five 6\n";
  error = ReadPointCloud(bad).message();
  EXPECT_FALSE(error.empty());
  EXPECT_NE(error.find("line 2"), std::string::npos) << error;
  EXPECT_FALSE(ReadPointCloud("/nonexistent.pcd").ok());
  // ASCII bodies shorter than their headers declare are truncated files, for PLY as for PCD
  // (PLY's 1000 declared vertices with 3 present used to give 3 points and exit 0).
  const std::string ply = ::testing::TempDir() + "/short.ply";
  std::ofstream(ply) << "ply\nformat ascii 1.0\nelement vertex 1000\nproperty float x\nproperty float y\n"
                        "property float z\nend_header\n1 2 3\n4 5 6\n7 8 9\n";
  error = ReadPointCloud(ply).message();
  EXPECT_NE(error.find("the header declares 1000, the file holds 3"), std::string::npos) << error;
  const std::string pcd = ::testing::TempDir() + "/short.pcd";
  std::ofstream(pcd) << "VERSION .7\nFIELDS x y z\nSIZE 4 4 4\nTYPE F F F\nCOUNT 1 1 1\nWIDTH 5\nHEIGHT 1\n"
                        "POINTS 5\nDATA ascii\n1 2 3\n";
  error = ReadPointCloud(pcd).message();
  EXPECT_NE(error.find("the header declares 5, the file holds 1"), std::string::npos) << error;
  // A bzip2 bomb (100 MB of zeros in a few hundred bytes) stops at its expansion budget.
  const std::string bomb = ::testing::TempDir() + "/bomb.xyz.bz2";
  ASSERT_EQ(std::system(("head -c 100000000 /dev/zero | bzip2 -1 > " + bomb).c_str()), 0);
  error = ReadPointCloud(bomb).message();
  EXPECT_NE(error.find("decompresses to more than 67108864 bytes"), std::string::npos) << error;
}

}  // namespace
}  // namespace cairn::perception
