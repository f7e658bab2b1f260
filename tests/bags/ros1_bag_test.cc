// ROS 1 bags written by ROS's own writer (Debian's python3-rosbag, write_ros1_bags.py), read by
// Cairn: the map equals OctoMap's graph2tree of the same scans; every PointCloud2 layout decodes
// to the same points; samples are placed by interpolated /tf chained through /tf_static; LaserScan
// beams follow OctoMap's max-range semantics; Range readings are the ultrasonic model's cones;
// bags with nothing to read, and damaged bags, are refused clearly.
#include <gtest/gtest.h>
#include <octomap/OcTree.h>
#include <octomap/ScanGraph.h>

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <nlohmann/json.hpp>
#include <random>
#include <sstream>

#include "bags/bag_test_support.h"
#include "cairn/bags/ros1_bag.h"
#include "cairn/services/sensor_log.h"
#include "common/sanitizers.h"

namespace cairn::bags {
namespace {

namespace fs = std::filesystem;
using testing::CliRun;
using testing::Slurp;

class Ros1Bag : public testing::WrittenBags<Ros1Bag> {
 public:
  static constexpr const char* kFolder = "ros1_bags";
  // python3-rosbag, ROS's own writer.
  static std::string WriteCommand(const std::string& dir) {
    return "/usr/bin/python3 " + std::string(CAIRN_SOURCE_DIR) + "/tests/bags/write_ros1_bags.py " + dir;
  }

 protected:
  // Every placed sample of `bag`, by topic.
  static Result<BagReport> Read(const std::string& bag, std::map<std::string, std::vector<PlacedScan>>* placed,
                                BagOptions options = {}) {
    return ReadRos1Bags({Path(bag)}, options, [&](const PlacedScan& s) {
      (*placed)[s.topic].push_back(s);
      return Status();
    });
  }
};

// The scans of scans.txt as OctoMap's own ScanGraph (sensor-frame points, the lidar's pose).
void WriteScanGraph(const std::string& txt, const std::string& graph_path) {
  std::ifstream in(txt);
  octomap::ScanGraph graph;
  std::string word;
  while (in >> word) {
    ASSERT_EQ(word, "scan");
    double x, y, z, qx, qy, qz, qw;
    size_t n;
    in >> x >> y >> z >> qx >> qy >> qz >> qw >> n;
    auto* cloud = new octomap::Pointcloud();
    for (size_t i = 0; i < n; ++i) {
      float px, py, pz;
      in >> px >> py >> pz;
      cloud->push_back(px, py, pz);
    }
    graph.addNode(cloud, octomap::pose6d(octomath::Vector3(x, y, z), octomath::Quaternion(qw, qx, qy, qz)));
  }
  ASSERT_GT(graph.size(), 0u);
  ASSERT_TRUE(graph.writeBinary(graph_path));
}

// Voxel -> occupied, at full depth.
std::map<octomap::OcTreeKey, bool, bool (*)(const octomap::OcTreeKey&, const octomap::OcTreeKey&)> Classes(
    const std::string& bt) {
  octomap::OcTree tree(0.1);
  EXPECT_TRUE(tree.readBinary(bt)) << bt;
  tree.expand();
  std::map<octomap::OcTreeKey, bool, bool (*)(const octomap::OcTreeKey&, const octomap::OcTreeKey&)> out(
      [](const octomap::OcTreeKey& a, const octomap::OcTreeKey& b) {
        return std::tie(a[0], a[1], a[2]) < std::tie(b[0], b[1], b[2]);
      });
  for (auto it = tree.begin_leafs(), end = tree.end_leafs(); it != end; ++it) out[it.getKey()] = tree.isNodeOccupied(*it);
  return out;
}

TEST_F(Ros1Bag, AMapFromTheBagMatchesGraph2treeOfTheSameScans) {
  WriteScanGraph(Path("scans.txt"), Path("scans.graph"));
  ASSERT_EQ(std::system(("graph2tree -i " + Path("scans.graph") + " -o " + Path("ref.bt") + " -res 0.1 > /dev/null 2>&1").c_str()), 0)
      << "graph2tree (Debian octomap-tools)";
  const CliRun run = Cairn("build-map " + Path("scans.bag") + " --out " + Path("bag.bt") + " --res 0.1 --quiet");
  ASSERT_EQ(run.code, 0) << run.err;
  const auto report = nlohmann::json::parse(run.out);
  EXPECT_EQ(report["fixed_frame"], "map");
  EXPECT_EQ(report["topics"]["/points"]["used"], 21);
  EXPECT_EQ(report["topics"]["/points"]["points"], 21 * 1500);
  const auto ref = Classes(Path("ref.bt")), ours = Classes(Path("bag.bt"));
  ASSERT_GT(ref.size(), 10000u);
  size_t same = 0, total = ref.size();
  for (const auto& [key, occupied] : ours) {
    auto it = ref.find(key);
    if (it == ref.end()) ++total;
    else if (it->second == occupied) ++same;
  }
  // graph2tree transforms each scan with OctoMap's float pose; Cairn places it with tf2's double
  // transform, so a ray passing within float rounding of a voxel corner may step the other way.
  // The bound: 99.8 % (measured 2026-12-24: 436,724 of 436,726). With the walls on voxel faces,
  // rounding alone picked the side: 98.1 %.
  const double agreement = static_cast<double>(same) / static_cast<double>(total);
  std::printf("bag map vs graph2tree: %zu of %zu voxels in the same class (%.4f %%)\n", same, total, 100 * agreement);
  EXPECT_GE(agreement, 0.998);
}

TEST_F(Ros1Bag, EveryPointCloud2LayoutDecodesToTheSamePoints) {
  std::map<std::string, std::vector<PlacedScan>> placed;
  auto report = Read("layouts.bag", &placed);
  ASSERT_TRUE(report) << report.message();
  const auto expected = nlohmann::json::parse(Slurp(Path("layouts.json")));
  ASSERT_EQ(report->topics.size(), expected.size());
  for (const auto& [topic, want] : expected.items()) {
    ASSERT_EQ(placed[topic].size(), 1u) << topic;
    const auto& got = placed[topic][0].p_W;
    ASSERT_EQ(got.size(), want["points"].size()) << topic;
    for (size_t i = 0; i < got.size(); ++i)
      for (int c = 0; c < 3; ++c) EXPECT_EQ(got[i][c], want["points"][i][c].get<double>()) << topic << " point " << i;
    EXPECT_EQ(report->topics.at(topic).nonfinite_points, want["nonfinite"].get<int64_t>()) << topic;
  }
}

TEST_F(Ros1Bag, SamplesArePlacedByInterpolatedTfChainedThroughTfStatic) {
  std::map<std::string, std::vector<PlacedScan>> placed;
  auto report = Read("interp.bag", &placed);
  ASSERT_TRUE(report) << report.message();
  ASSERT_EQ(placed["/points"].size(), 1u);
  const PlacedScan& s = placed["/points"][0];
  // Halfway between x = 0, yaw 0 (t = 1) and x = 1, yaw 90 deg (t = 2): x = 0.5, yaw 45 deg; the
  // lidar 1 m up (/tf_static). The nearest sample would give x = 0 or 1; without the static
  // transform the lidar frame is unknown.
  EXPECT_NEAR(s.p_WS_W.x(), 0.5, 1e-9);
  EXPECT_NEAR(s.p_WS_W.y(), 0.0, 1e-9);
  EXPECT_NEAR(s.p_WS_W.z(), 1.0, 1e-9);
  ASSERT_EQ(s.p_W.size(), 1u);
  EXPECT_NEAR(s.p_W[0].x(), 0.5 + std::sqrt(0.5), 1e-6);
  EXPECT_NEAR(s.p_W[0].y(), std::sqrt(0.5), 1e-6);
  // The sample at t = 2.5 lies past the newest transform: skipped and counted, not extrapolated.
  const auto& r = report->topics.at("/points");
  EXPECT_EQ(r.used, 1);
  ASSERT_EQ(r.skipped.size(), 1u);
  EXPECT_NE(r.skipped.begin()->first.find("stamp outside the transforms map <- lidar"), std::string::npos);
  // Within --tf-tolerance it takes the newest transform (x = 1), never an extrapolated one.
  placed.clear();
  BagOptions tolerant;
  tolerant.tf_tolerance = 0.6;
  report = Read("interp.bag", &placed, tolerant);
  ASSERT_TRUE(report) << report.message();
  ASSERT_EQ(placed["/points"].size(), 2u);
  EXPECT_NEAR(placed["/points"][1].p_WS_W.x(), 1.0, 1e-9);
}

TEST_F(Ros1Bag, LaserScanBeamsFollowOctoMapMaxRangeSemantics) {
  std::map<std::string, std::vector<PlacedScan>> placed;
  auto report = Read("scan.bag", &placed);
  ASSERT_TRUE(report) << report.message();
  ASSERT_EQ(placed["/scan"].size(), 1u);
  const PlacedScan& s = placed["/scan"][0];
  EXPECT_EQ(s.max_range, 4.0);
  // ranges [1, inf, nan, 0.01, 5] over 0.05..4 m: one endpoint, two no-return beams (inf, 5),
  // two that tell nothing (nan, below range_min).
  ASSERT_EQ(s.p_W.size(), 3u);
  EXPECT_NEAR((s.p_W[0] - Eigen::Vector3d(1, 0, 0.2)).norm(), 0, 1e-6);
  EXPECT_NEAR((s.p_W[1] - s.p_WS_W).norm(), 8.0, 1e-6);
  EXPECT_EQ(report->topics.at("/scan").no_return_beams, 2);
  EXPECT_EQ(report->topics.at("/scan").invalid_beams, 2);
  // In the map: the endpoint occupied; the no-return beam free up to range_max, unknown past it.
  const CliRun run = Cairn("build-map " + Path("scan.bag") + " --out " + Path("scan.bt") + " --res 0.05 --quiet");
  ASSERT_EQ(run.code, 0) << run.err;
  octomap::OcTree tree(0.05);
  ASSERT_TRUE(tree.readBinary(Path("scan.bt")));
  const auto at = [&](double range, double angle) {
    return tree.search(range * std::cos(angle), range * std::sin(angle), 0.2);
  };
  ASSERT_NE(at(1.0, 0), nullptr);
  EXPECT_TRUE(tree.isNodeOccupied(at(1.0, 0)));
  const double beam = M_PI / 8;  // the inf reading
  ASSERT_NE(at(3.0, beam), nullptr);
  EXPECT_FALSE(tree.isNodeOccupied(at(3.0, beam)));
  EXPECT_EQ(at(4.5, beam), nullptr);
}

// sensor_msgs/Range: each reading is a cone of the ultrasonic model (2A/1) along the +x axis of
// its frame, placed by interpolated /tf through /tf_static; +inf clears the cone up to max_range;
// -inf, NaN and readings past max_range are skipped with their reasons. The map equals the two
// cones applied by hand at the poses worked out here.
TEST_F(Ros1Bag, RangeReadingsAreUltrasonicConesAtTheirInterpolatedPoses) {
  std::map<std::string, std::vector<PlacedScan>> placed;
  auto report = Read("ranges.bag", &placed);
  ASSERT_TRUE(report) << report.message();
  const TopicReport& r = report->topics.at("/sonar");
  EXPECT_EQ(r.type, "sensor_msgs/Range");
  EXPECT_EQ(r.messages, 6);
  EXPECT_EQ(r.used, 2);
  EXPECT_EQ(r.no_return_beams, 1);
  EXPECT_EQ(r.skipped.size(), 4u);
  for (const char* why : {"Range reading -inf", "Range reading NaN", "Range reading outside [min_range, max_range]",
                          "stamp outside the transforms map <- sonar"}) {
    const bool found = std::any_of(r.skipped.begin(), r.skipped.end(),
                                   [&](const auto& kv) { return kv.first.find(why) != std::string::npos && kv.second == 1; });
    EXPECT_TRUE(found) << why;
  }
  // Between the two /tf samples base_link is at x = 2 (t - 1), yaw 90 deg x (t - 1) (linear and
  // slerp about one axis); the sonar 0.2 m ahead of base_link and 0.3 m up.
  const auto pose = [](double t) {
    const double x = 2 * (t - 1), yaw = M_PI / 2 * (t - 1);
    return std::make_pair(Eigen::Vector3d(x + 0.2 * std::cos(yaw), 0.2 * std::sin(yaw), 0.3),
                          Eigen::Vector3d(std::cos(yaw), std::sin(yaw), 0));
  };
  ASSERT_EQ(placed["/sonar"].size(), 2u);
  const double fov = static_cast<float>(0.4);
  for (size_t i = 0; i < 2; ++i) {
    const PlacedScan& s = placed["/sonar"][i];
    ASSERT_TRUE(s.cone.has_value());
    const auto [origin, axis] = pose(s.stamp);
    EXPECT_NEAR((s.p_WS_W - origin).norm(), 0, 1e-9) << s.stamp;
    EXPECT_NEAR((s.cone->axis_W - axis).norm(), 0, 1e-9) << s.stamp;
    EXPECT_EQ(s.cone->half_angle, fov / 2);
    EXPECT_EQ(s.max_range, 4.0);
    EXPECT_TRUE(s.p_W.empty());
  }
  EXPECT_EQ(placed["/sonar"][0].stamp, 1.25);
  EXPECT_TRUE(placed["/sonar"][0].cone->no_detection);
  EXPECT_EQ(placed["/sonar"][0].cone->range, 4.0);
  EXPECT_EQ(placed["/sonar"][1].cone->range, 2.0);

  // The map: the same two cones, applied as cairnd applies a sonar sample.
  perception::WorldModel expected(0.1);
  for (const double t : {1.25, 1.5}) {
    services::SensorSample sonar;
    sonar.kind = services::SampleKind::kSonar;
    sonar.t = t;
    const auto [origin, axis] = pose(t);
    sonar.sonar.reading = {origin, axis, t == 1.25 ? 4.0 : 2.0};
    sonar.sonar.model.max_range = 4.0;
    sonar.sonar.model.half_angle = fov / 2;
    ASSERT_TRUE(services::ValidateSample(sonar).ok());
    services::ApplySample(sonar, &expected);
  }
  const CliRun run = Cairn("build-map " + Path("ranges.bag") + " --out " + Path("ranges.bt") + " --quiet");
  ASSERT_EQ(run.code, 0) << run.err;
  EXPECT_EQ(nlohmann::json::parse(run.out)["topics"]["/sonar"]["used"], 2);
  octomap::OcTree tree(0.1);
  ASSERT_TRUE(tree.readBinary(Path("ranges.bt")));
  const auto classes = Classes(Path("ranges.bt"));
  EXPECT_GT(std::count_if(classes.begin(), classes.end(), [](const auto& kv) { return kv.second; }), 10);
  EXPECT_TRUE(Slurp(Path("ranges.bt")) == expected.BinaryBytes()) << "the map differs from the cones applied by hand";
  // The report in text too (stderr; stdout keeps the JSON document).
  const CliRun text = Cairn("build-map " + Path("ranges.bag") + " --out " + Path("ranges_text.bt"));
  ASSERT_EQ(text.code, 0) << text.err;
  EXPECT_NE(text.err.find("cairn: /sonar (sensor_msgs/Range): 2 of 6 messages used, 0 points, stamps 1.250-1.500 s; "
                          "0 non-finite points, 1 no-return"),
            std::string::npos)
      << text.err;
  EXPECT_NE(text.err.find("cairn: /sonar: 1 message(s) skipped: Range reading NaN"), std::string::npos) << text.err;
  // The echo at 2 m is occupied; the no-detection cone is free out to 4 m.
  const auto [o2, a2] = pose(1.5);
  const Eigen::Vector3d echo = o2 + 2.0 * a2, far = pose(1.25).first + 3.5 * pose(1.25).second;
  ASSERT_NE(tree.search(echo.x(), echo.y(), echo.z()), nullptr);
  EXPECT_TRUE(tree.isNodeOccupied(tree.search(echo.x(), echo.y(), echo.z())));
  ASSERT_NE(tree.search(far.x(), far.y(), far.z()), nullptr);
  EXPECT_FALSE(tree.isNodeOccupied(tree.search(far.x(), far.y(), far.z())));
}

// octomap_server's pointcloud_min_z / pointcloud_max_z: points outside the band, in the fixed
// frame, are dropped before insertion and counted; the map holds nothing outside the band (every
// ray runs from the lidar at z = 0.5 to a point inside it).
TEST_F(Ros1Bag, PointsOutsideTheZBandAreDroppedAndCounted) {
  std::map<std::string, std::vector<PlacedScan>> all, band;
  ASSERT_TRUE(Read("scans.bag", &all));
  BagOptions z;
  z.min_z = 0.2, z.max_z = 1.0;
  auto report = Read("scans.bag", &band, z);
  ASSERT_TRUE(report) << report.message();
  ASSERT_EQ(all["/points"].size(), band["/points"].size());
  int64_t dropped = 0;
  for (size_t i = 0; i < all["/points"].size(); ++i) {
    std::vector<Eigen::Vector3d> kept;
    for (const auto& p : all["/points"][i].p_W) (p.z() >= 0.2 && p.z() <= 1.0 ? kept.push_back(p) : void(++dropped));
    EXPECT_EQ(band["/points"][i].p_W, kept) << "sample " << i;
  }
  EXPECT_GT(dropped, 1000);
  EXPECT_EQ(report->topics.at("/points").z_filtered_points, dropped);
  const CliRun run = Cairn("build-map " + Path("scans.bag") + " --pointcloud-min-z 0.2 --pointcloud-max-z 1.0 --out " +
                           Path("band.bt") + " --quiet");
  ASSERT_EQ(run.code, 0) << run.err;
  EXPECT_EQ(nlohmann::json::parse(run.out)["topics"]["/points"]["z_filtered_points"], dropped);
  octomap::OcTree tree(0.1);
  ASSERT_TRUE(tree.readBinary(Path("band.bt")));
  ASSERT_GT(tree.getNumLeafNodes(), 100u);
  for (auto it = tree.begin_leafs(), end = tree.end_leafs(); it != end; ++it) {
    const double half = it.getSize() / 2;
    ASSERT_GE(it.getZ() + half, 0.2 - 0.1 - 1e-9) << "a voxel below the band";
    ASSERT_LE(it.getZ() - half, 1.0 + 0.1 + 1e-9) << "a voxel above the band";
  }
  // An empty band, or the band asked of something that is no bag: refused.
  EXPECT_EQ(Cairn("build-map " + Path("scans.bag") + " --pointcloud-min-z 2 --pointcloud-max-z 1 --out " + Path("x.bt")).code, 1);
  const CliRun not_bag = Cairn("build-map " + Path("scans.txt") + " --pointcloud-max-z 1 --out " + Path("x.bt"));
  EXPECT_EQ(not_bag.code, 1);
  EXPECT_NE(not_bag.err.find("apply to bags"), std::string::npos) << not_bag.err;
}

TEST_F(Ros1Bag, ABagWithoutSensorTopicsExitsTwoNamingWhatItHolds) {
  fs::remove(Path("chatter.bt"));
  const CliRun run = Cairn("build-map " + Path("chatter.bag") + " --out " + Path("chatter.bt"));
  EXPECT_EQ(run.code, 2) << run.err;
  EXPECT_NE(run.err.find("/chatter (std_msgs/String)"), std::string::npos) << run.err;
  EXPECT_FALSE(fs::exists(Path("chatter.bt"))) << "nothing is written";
  // A topic asked for by name that the bag lacks, or of another type: refused by name.
  const CliRun missing = Cairn("build-map " + Path("scans.bag") + " --topics /nope --out " + Path("x.bt"));
  EXPECT_EQ(missing.code, 1);
  EXPECT_NE(missing.err.find("no topic /nope"), std::string::npos) << missing.err;
  const CliRun wrong = Cairn("build-map " + Path("scans.bag") + " --topics /tf --out " + Path("x.bt"));
  EXPECT_EQ(wrong.code, 1);
  EXPECT_NE(wrong.err.find("/tf is a tf2_msgs/TFMessage"), std::string::npos) << wrong.err;
}

// bag-info shows what the writer wrote: topics, types, counts, the record-time range, the TF tree.
TEST_F(Ros1Bag, BagInfoListsTopicsCountsTimesAndTheTfTree) {
  auto info = Ros1BagInfo(Path("scans.bag"));
  ASSERT_TRUE(info) << info.message();
  EXPECT_EQ(info->messages, 21 + 81 + 1);
  ASSERT_EQ(info->topics.size(), 3u);
  EXPECT_EQ(info->topics.at("/points").type, "sensor_msgs/PointCloud2");
  EXPECT_EQ(info->topics.at("/points").messages, 21);
  EXPECT_EQ(info->topics.at("/tf").messages, 81);
  EXPECT_EQ(info->topics.at("/tf_static").messages, 1);
  EXPECT_NEAR(info->start, 0.001, 1e-9);  // the /tf_static record
  EXPECT_NEAR(info->end, 5.004, 1e-9);    // the last cloud's
  ASSERT_EQ(info->tf_tree.size(), 2u);
  for (const auto& e : info->tf_tree) {
    if (e.child == "lidar") {
      EXPECT_EQ(e.parent, "base_link");
      EXPECT_TRUE(e.is_static);
    } else {
      EXPECT_EQ(e.parent, "map");
      EXPECT_EQ(e.child, "base_link");
      EXPECT_EQ(e.samples, 81);
    }
  }
  const CliRun run = Cairn("bag-info " + Path("scans.bag") + " --json");
  ASSERT_EQ(run.code, 0) << run.err;
  EXPECT_EQ(nlohmann::json::parse(run.out)["topics"]["/points"]["messages"], 21);
  const CliRun missing = Cairn("bag-info " + Path("missing.bag"));
  EXPECT_EQ(missing.code, 1);
  EXPECT_NE(missing.err.find("missing.bag"), std::string::npos) << missing.err;
}

TEST_F(Ros1Bag, ATruncatedOrGarbageBagIsAClearErrorNotACrash) {
  const std::string whole = Slurp(Path("scans.bag"));
  for (const size_t keep : {size_t{0}, size_t{12}, size_t{100}, size_t{5000}, whole.size() / 2, whole.size() - 10}) {
    const std::string cut = Path("cut_" + std::to_string(keep) + ".bag");
    std::ofstream(cut, std::ios::binary) << whole.substr(0, keep);
    const CliRun run = Cairn("build-map " + cut + " --out " + Path("cut.bt") + " --quiet");
    EXPECT_EQ(run.code, 1) << keep << " bytes: " << run.err;
    EXPECT_NE(run.err.find(cut), std::string::npos) << keep << " bytes: the error names the file: " << run.err;
  }
  std::string flipped = whole;
  for (size_t i = 4096; i < flipped.size(); i += 997) flipped[i] = static_cast<char>(flipped[i] ^ 0x5a);
  std::ofstream(Path("flipped.bag"), std::ios::binary) << flipped;
  const CliRun run = Cairn("build-map " + Path("flipped.bag") + " --out " + Path("flipped.bt") + " --quiet");
  EXPECT_TRUE(run.code == 0 || run.code == 1) << "exit " << run.code << ": " << run.err;
}

// rosbag_storage reads index offsets unchecked: this one byte of room.bag's index (found by
// random damage, 2026-12-24) makes it read past its buffer and die of SIGSEGV. Read in a child
// process, it is an error naming the bag; this process goes on.
TEST_F(Ros1Bag, ABagThatCrashesRosbagStorageIsAnErrorHereNotACrash) {
  std::string bytes = Slurp(std::string(CAIRN_SOURCE_DIR) + "/data/bags/room.bag");
  constexpr size_t kByte = 404248;
  ASSERT_GT(bytes.size(), kByte);
  ASSERT_EQ(bytes[kByte], 5) << "data/bags/room.bag changed: find a byte that crashes rosbag_storage again";
  bytes[kByte] = 8;
  std::ofstream(Path("crashes_rosbag.bag"), std::ios::binary) << bytes;
  int samples = 0;
  auto read = ReadRos1Bags({Path("crashes_rosbag.bag")}, {}, [&](const PlacedScan&) {
    ++samples;
    return Status();
  });
  // Where the read past rosbag_storage's buffer lands depends on the heap the child inherits
  // from this process (fork): after the other tests here it may be mapped memory, and
  // rosbag_storage throws instead of faulting. An error naming the bag either way.
  ASSERT_FALSE(read);
  EXPECT_NE(read.message().find("crashes_rosbag.bag"), std::string::npos) << read.message();
  // A fresh `cairn build-map` process has the same heap every run: there the reader faults
  // (SIGSEGV), and the CLI reports the death. Under AddressSanitizer the read lands elsewhere
  // (rosbag_storage throws, or the sanitizer aborts the child).
  const CliRun run = Cairn("build-map " + Path("crashes_rosbag.bag") + " --out " + Path("c.bt") + " --quiet");
  EXPECT_EQ(run.code, 1) << run.err;
  if (!cairn::testing::kUnderSanitizers) {
    EXPECT_NE(run.err.find("crashes_rosbag.bag: the bag reader (rosbag_storage) died of signal 11"), std::string::npos)
        << run.err;
  }
  auto info = Ros1BagInfo(Path("crashes_rosbag.bag"));  // reads the index and /tf only
  EXPECT_TRUE(info || info.message().find("crashes_rosbag.bag") != std::string::npos) << info.message();
  // Randomly damaged copies (seeded): each read ends in a report or an error, never in this
  // process's death.
  std::mt19937 rng(79);
  const std::string whole = Slurp(std::string(CAIRN_SOURCE_DIR) + "/data/bags/room.bag");
  int errors = 0;
  for (int k = 0; k < 60; ++k) {
    std::string damaged = whole;
    for (int i = 0; i < 16; ++i) damaged[rng() % damaged.size()] = static_cast<char>(rng() % 256);
    std::ofstream(Path("damaged.bag"), std::ios::binary) << damaged;
    auto r = ReadRos1Bags({Path("damaged.bag")}, {}, [](const PlacedScan&) { return Status(); });
    errors += r ? 0 : 1;
  }
  std::printf("60 damaged copies of room.bag: %d errors, %d read\n", errors, 60 - errors);
}

}  // namespace
}  // namespace cairn::bags
