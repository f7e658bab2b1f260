// cairnd --ros2 against a ROS 2 node written directly on Fast DDS (tests/ros2/fastdds_ros2_node.h):
// best-effort clouds, a cloud published before its transform, one whose transform never comes,
// LaserScan and Range topics, and every map topic octomap_server publishes read as a late joiner.
// Each output is checked against something independent of the bridge: /octomap_binary against
// `cairn build-map` of the same messages in a ROS 1 bag (written by python3-rosbag),
// /octomap_full against OctoMap's decoding of the binary map, /projected_map cell by cell against
// the `slice` map queries of the same cairnd, the markers against the full map's leaves, and the
// `stats` query's counts against what was sent.
#include <gtest/gtest.h>
#include <octomap/OcTree.h>
#include <yaml-cpp/yaml.h>

#include <cmath>
#include <fstream>
#include <cstring>
#include <limits>
#include <random>
#include <nlohmann/json.hpp>
#include <sstream>

#include "cairn/services/dds_client.h"
#include "cairn/services/query_registry.h"
#include "cairn/services/ros2_bridge.h"
#include "common/sanitizers.h"
#include "ros2/fastdds_ros2_node.h"
#include "ros2/ros2_json_messages.h"
#include "ros2/ros2_test_support.h"

namespace {

using namespace cairn::ros2_testing;
using namespace cairn::services;
using nlohmann::json;
namespace geo = ::geometry_msgs::msg::dds_;
namespace sm = ::sensor_msgs::msg::dds_;
using Tf = ::tf2_msgs::msg::dds_::TFMessage_;
using Octomap = ::octomap_msgs::msg::dds_::Octomap_;
using Grid = ::nav_msgs::msg::dds_::OccupancyGrid_;
using Markers = ::visualization_msgs::msg::dds_::MarkerArray_;

float Special(const json& v) {
  if (v.is_number()) return v.get<float>();
  const std::string s = v;
  return s == "nan" ? std::numeric_limits<float>::quiet_NaN()
                    : (s == "inf" ? 1.f : -1.f) * std::numeric_limits<float>::infinity();
}

sm::Range_ RangeFrom(const json& r) {
  sm::Range_ out;
  StampFrom(r["header"], &out.header());
  out.radiation_type(r["radiation_type"]), out.field_of_view(r["field_of_view"]);
  out.min_range(r["min_range"]), out.max_range(r["max_range"]), out.range(Special(r["range"]));
  return out;
}

sm::LaserScan_ ScanFrom(const json& l) {
  sm::LaserScan_ out;
  StampFrom(l["header"], &out.header());
  out.angle_min(l["angle_min"]), out.angle_max(l["angle_max"]), out.angle_increment(l["angle_increment"]);
  out.range_min(l["range_min"]), out.range_max(l["range_max"]);
  for (const auto& r : l["ranges"]) out.ranges().push_back(Special(r));
  return out;
}

// The late joiner's view of the four map topics, all stamped `sec.nanosec` (the last sample applied).
struct MapTopics {
  Octomap binary, full;
  Grid projected;
  Markers markers;
};

class Ros2FastDds : public cairn::ros2_testing::Ros2Bridge {
 protected:
  // Publishes `scenario` (write_ros1_bags.py's json: every message of a bag, in its order) as a
  // ROS 2 robot does: /tf_static reliable + transient local, /tf reliable, sensors best effort
  // (ROS 2's sensor-data QoS) or reliable; sensor topic names as in the bag, or `rename`.
  void Publish(const json& scenario, bool best_effort, const std::map<std::string, std::string>& rename = {}) {
    Node node(ros_domain_);
    ASSERT_TRUE(node.ok());
    auto* statics = node.Writer<::tf2_msgs::msg::dds_::TFMessage_PubSubType>("rt/tf_static", WriterQos(true, true, 1));
    auto* tf = node.Writer<::tf2_msgs::msg::dds_::TFMessage_PubSubType>("rt/tf", WriterQos(true, false, 100));
    ASSERT_TRUE(statics && tf);
    ASSERT_TRUE(AwaitReader(statics, 20s) && AwaitReader(tf, 20s)) << cairnd_.output();
    // Every sensor writer first, each probed until cairnd has received from it: a best-effort
    // writer matched from its own side may still be unknown to the reader for a moment, and what
    // it sends then is lost (DDS matches each side on its own). A probe is a message cairnd
    // refuses (counted as rejected, never applied): a cloud with no fields, a NaN range.
    std::map<std::string, eprosima::fastdds::dds::DataWriter*> sensors;
    auto client = CairnClient();
    ASSERT_TRUE(client);
    for (const auto& m : scenario) {
      const std::string topic = m["topic"];
      if (topic == "/tf_static" || topic == "/tf") continue;
      const std::string name = rename.count(topic) ? rename.at(topic) : topic;
      if (sensors.count(name)) continue;
      const bool cloud = m["message"].contains("fields"), scan = m["message"].contains("angle_increment");
      const auto qos = WriterQos(!best_effort, false, 5);
      auto* w = cloud  ? node.Writer<sm::PointCloud2_PubSubType>("rt/" + name.substr(1), qos)
                : scan ? node.Writer<sm::LaserScan_PubSubType>("rt/" + name.substr(1), qos)
                       : node.Writer<sm::Range_PubSubType>("rt/" + name.substr(1), qos);
      ASSERT_TRUE(w && AwaitReader(w, 20s)) << name << "\n" << cairnd_.output();
      sensors[name] = w;
      const int64_t before = Counts(*client).received;
      bool through = false;
      for (int i = 0; i < 100 && !through; ++i) {
        sm::PointCloud2_ bad_cloud;
        sm::LaserScan_ bad_scan;  // range_max 0
        sm::Range_ bad_range;
        bad_range.range(std::numeric_limits<float>::quiet_NaN());
        ASSERT_TRUE(cloud ? w->write(&bad_cloud) : scan ? w->write(&bad_scan) : w->write(&bad_range));
        std::this_thread::sleep_for(100ms);
        through = Counts(*client).received > before;
      }
      ASSERT_TRUE(through) << "cairnd never received from " << name;
    }
    probes_ = Counts(*client);
    const auto sensor = [&](const std::string& topic) {
      return sensors.at(rename.count(topic) ? rename.at(topic) : topic);
    };
    for (const auto& m : scenario) {
      const std::string topic = m["topic"];
      if (topic == "/tf_static" || topic == "/tf") {
        Tf t = TfFrom(m["message"]);
        ASSERT_TRUE((topic == "/tf" ? tf : statics)->write(&t));
      } else if (m["message"].contains("fields")) {
        auto c = CloudFrom(m["message"]);
        std::this_thread::sleep_for(20ms);  // best effort has no repair: never fill loopback's buffers
        ASSERT_TRUE(sensor(topic)->write(&c));
      } else if (m["message"].contains("angle_increment")) {
        auto l = ScanFrom(m["message"]);
        ASSERT_TRUE(sensor(topic)->write(&l));
      } else {
        auto r = RangeFrom(m["message"]);
        std::this_thread::sleep_for(20ms);  // the same pacing as clouds
        ASSERT_TRUE(sensor(topic)->write(&r));
      }
    }
    for (auto* w : {statics, tf}) w->wait_for_acknowledgments(eprosima::fastrtps::Duration_t(10, 0));
    if (!best_effort)
      for (auto& [name, w] : sensors) w->wait_for_acknowledgments(eprosima::fastrtps::Duration_t(10, 0));
  }

  // Joins late (a node of its own) and reads each map topic until its message is stamped `stamp`.
  MapTopics Receive(std::pair<int32_t, uint32_t> stamp) {
    MapTopics out;
    Node node(ros_domain_);
    EXPECT_TRUE(node.ok());
    const auto stamped = [&](const auto& m) {
      return m.header().stamp().sec() == stamp.first && m.header().stamp().nanosec() == stamp.second;
    };
    auto* binary = node.Reader<::octomap_msgs::msg::dds_::Octomap_PubSubType>("rt/octomap_binary", true, true, 1);
    auto* full = node.Reader<::octomap_msgs::msg::dds_::Octomap_PubSubType>("rt/octomap_full", true, true, 1);
    auto* projected = node.Reader<::nav_msgs::msg::dds_::OccupancyGrid_PubSubType>("rt/projected_map", true, true, 1);
    auto* markers =
        node.Reader<::visualization_msgs::msg::dds_::MarkerArray_PubSubType>("rt/occupied_cells_vis_array", true, true, 1);
    EXPECT_TRUE(TakeUntil<Octomap>(binary, 20s, stamped, &out.binary)) << "rt/octomap_binary\n" << cairnd_.output();
    EXPECT_TRUE(TakeUntil<Octomap>(full, 5s, stamped, &out.full)) << "rt/octomap_full";
    EXPECT_TRUE(TakeUntil<Grid>(projected, 5s, stamped, &out.projected)) << "rt/projected_map";
    EXPECT_TRUE(TakeUntil<Markers>(markers, 5s, [&](const Markers& m) { return !m.markers().empty() && stamped(m.markers()[0]); },
                                   &out.markers))
        << "rt/occupied_cells_vis_array";
    return out;
  }

  std::unique_ptr<DdsClient> CairnClient() {
    DdsConfig config;
    config.domain_id = CairnDomain();
    auto client = DdsClient::Create(config);
    EXPECT_TRUE(client) << client.message();
    return client ? std::move(*client) : nullptr;
  }

  IngestCountsMsg Counts(DdsClient& client) {
    MapQueryRequestMsg q;
    q.kind = "stats";
    auto reply = client.Call<MapQueryQuery>(q, 15s);
    EXPECT_TRUE(reply && reply->status == QueryStatus::kOk) << (reply ? reply->message : reply.message());
    if (!reply || reply->ingest.size() != 1) {
      ADD_FAILURE() << "the stats reply lists no ros2 source";
      return {};
    }
    EXPECT_EQ(reply->ingest[0].source, "ros2");
    return reply->ingest[0];
  }
  // The counts after the probes of Publish; CountsSincePublished subtracts them.
  IngestCountsMsg CountsSincePublished(DdsClient& client) {
    IngestCountsMsg c = Counts(client);
    c.received -= probes_.received, c.rejected -= probes_.rejected;
    return c;
  }
  // What a fresh client's stats query counts since Publish.
  IngestCountsMsg ServedCountsSincePublished() {
    auto client = CairnClient();
    return client ? CountsSincePublished(*client) : IngestCountsMsg{};
  }
  IngestCountsMsg probes_;
};

std::string Bytes(const std::vector<char>& v) { return std::string(v.begin(), v.end()); }

// The binary map topic equals `expected` (build-map's tree of the same bag), more than `min_bytes`.
void ExpectTheMapOfBuildMap(const MapTopics& got, const std::string& expected, size_t min_bytes, const std::string& what) {
  ASSERT_GT(expected.size(), min_bytes);
  EXPECT_TRUE(Bytes(got.binary.data()) == expected) << "the " << what << " over ROS 2 differs from build-map of the bag";
}

// scans.bag's messages over ROS 2 with best-effort clouds on /cloud_in; the first cloud is
// published before the transform it needs, and one more cloud, stamped a second past the last
// transform, is dropped after --ros2-tf-wait. Every map topic describes the map of build-map.
TEST_F(Ros2FastDds, EveryMapTopicDescribesTheMapOfBuildMap) {
  json scenario = json::parse(Slurp(Path("scans.json")));
  ASSERT_EQ(scenario[1]["topic"], "/tf");
  ASSERT_EQ(scenario[2]["topic"], "/points");
  std::swap(scenario[1], scenario[2]);  // the first cloud before its transform
  std::pair<int32_t, uint32_t> last{0, 0};
  int clouds = 0;
  for (const auto& m : scenario)
    if (m["topic"] == "/points") last = {m["message"]["header"]["stamp"]["sec"], m["message"]["header"]["stamp"]["nanosec"]}, ++clouds;
  json late = scenario[1];  // a cloud whose transform never comes
  ASSERT_EQ(late["topic"], "/points");
  late["message"]["header"]["stamp"]["sec"] = last.first + 60;
  scenario.push_back(late);

  // The band through octomap_server's own parameter file (cairnd --ros2-params).
  const double min_z = 0.45, max_z = 1.55;
  std::ofstream(Path("octomap_server.yaml")) << "octomap_server:\n  ros__parameters:\n    resolution: 0.1\n"
                                                "    frame_id: map\n    sensor_model:\n      min: 0.12\n      max: 0.97\n"
                                                "    occupancy_min_z: 0.45\n    occupancy_max_z: 1.55\n"
                                                "    filter_ground_plane: false\n    latch: true\n";
  StartCairnd({"--ros2-tf-wait", "0.5", "--ros2-params", Path("octomap_server.yaml")});
  Publish(scenario, /*best_effort=*/true, {{"/points", "/cloud_in"}});
  const MapTopics got = Receive(last);
  // The file's clamping, octomap_server's defaults, as given (not OctoMap's 0.1192 / 0.971).
  ExpectTheMapOfBuildMap(got, BtData(BuildMap("scans.bag", "--clamp-min 0.12 --clamp-max 0.97")), 1000, "map");
  EXPECT_EQ(got.binary.header().frame_id(), "map");

  // /octomap_full: octomap_msgs' fullMsgToMap reads it (createTree(id, resolution), readData),
  // and each of its leaves has the occupancy the binary map gives its centre.
  ASSERT_EQ(got.full.id(), "OcTree");
  ASSERT_FALSE(got.full.binary());
  octomap::OcTree full(got.full.resolution()), binary(got.binary.resolution());
  std::istringstream full_data(Bytes(got.full.data())), binary_data(Bytes(got.binary.data()));
  ASSERT_TRUE(full.readData(full_data));
  ASSERT_TRUE(binary.readBinaryData(binary_data));
  size_t full_leaves = 0, occupied_in_band = 0;
  for (auto it = full.begin_leafs(); it != full.end_leafs(); ++it, ++full_leaves) {
    const auto* b = binary.search(it.getCoordinate());
    ASSERT_TRUE(b) << it.getCoordinate();
    ASSERT_EQ(full.isNodeOccupied(*it), binary.isNodeOccupied(b)) << it.getCoordinate();
    const double half = it.getSize() / 2;
    if (full.isNodeOccupied(*it) && it.getZ() + half > min_z && it.getZ() - half < max_z) ++occupied_in_band;
  }
  EXPECT_GT(full_leaves, 1000u);

  // /occupied_cells_vis_array: one CUBE_LIST per depth holding the full map's occupied leaves in
  // the band, each once, cube edge = its depth's node size, one colour per cube.
  ASSERT_EQ(got.markers.markers().size(), 17u);
  size_t cubes = 0;
  for (int depth = 0; depth <= 16; ++depth) {
    const auto& m = got.markers.markers()[depth];
    EXPECT_EQ(m.ns(), "map");
    EXPECT_EQ(m.id(), depth);
    EXPECT_EQ(m.type(), 6);
    EXPECT_EQ(m.action(), m.points().empty() ? 2 : 0);
    EXPECT_DOUBLE_EQ(m.scale().x(), full.getNodeSize(depth));
    ASSERT_EQ(m.colors().size(), m.points().size());
    for (const auto& p : m.points()) {
      const auto* n = full.search(p.x(), p.y(), p.z());
      ASSERT_TRUE(n && full.isNodeOccupied(n)) << p.x() << " " << p.y() << " " << p.z();
      EXPECT_GT(p.z() + m.scale().z() / 2, min_z);
      EXPECT_LT(p.z() - m.scale().z() / 2, max_z);
    }
    cubes += m.points().size();
  }
  EXPECT_EQ(cubes, occupied_in_band);
  EXPECT_GT(cubes, 100u);

  // /projected_map, cell by cell, against `slice` queries of the same cairnd at every voxel layer
  // that meets the band: occupied where a layer is (> 50), free where none is and one is known.
  auto client = CairnClient();
  ASSERT_TRUE(client);
  const auto& info = got.projected.info();
  const double r = info.resolution();
  ASSERT_NEAR(r, 0.1, 1e-6);
  ASSERT_EQ(got.projected.data().size(), size_t(info.width()) * info.height());
  const double x0 = info.origin().position().x(), y0 = info.origin().position().y();
  std::vector<MapQueryReplyMsg> layers;
  for (double z = std::floor(min_z / r) * r + r / 2; z - r / 2 < max_z; z += r) {
    if (!(z + r / 2 > min_z)) continue;
    MapQueryRequestMsg q;
    q.kind = "slice", q.z = z;
    q.min = {x0, y0, 0}, q.max = {x0 + info.width() * r, y0 + info.height() * r, 0};
    auto reply = client->Call<MapQueryQuery>(q, 15s);
    ASSERT_TRUE(reply && reply->status == QueryStatus::kOk) << (reply ? reply->message : reply.message());
    layers.push_back(*reply);
  }
  ASSERT_EQ(layers.size(), 12u);  // voxels [0.4, 0.5] .. [1.5, 1.6]
  int cells[3] = {0, 0, 0}, undecided = 0;
  for (uint32_t j = 0; j < info.height(); ++j)
    for (uint32_t i = 0; i < info.width(); ++i) {
      const double x = x0 + (i + 0.5) * r, y = y0 + (j + 0.5) * r;
      bool occupied = false, known = false, borderline = false;
      for (const auto& layer : layers) {
        const auto& g = layer.grid;
        const int gi = static_cast<int>(std::floor((x - g.x0) / g.resolution)), gj = static_cast<int>(std::floor((y - g.y0) / g.resolution));
        ASSERT_TRUE(gi >= 0 && gj >= 0 && gi < g.width && gj < g.height);
        const int v = g.data[static_cast<size_t>(gj) * g.width + gi];
        occupied |= v > 50, known |= v >= 0, borderline |= v == 50;  // 50: p within 0.005 of 0.5
      }
      const int got_cell = got.projected.data()[size_t(j) * info.width() + i];
      if (borderline && !occupied) {
        ++undecided;
        continue;
      }
      ASSERT_EQ(got_cell, occupied ? 100 : known ? 0 : -1) << "cell " << i << ", " << j;
      ++cells[occupied ? 2 : known ? 1 : 0];
    }
  EXPECT_GT(cells[2], 100);
  EXPECT_GT(cells[1], 1000);
  EXPECT_LT(undecided, 10);

  // The stats query's counts: every cloud received; all but the late one applied.
  const IngestCountsMsg counts = CountsSincePublished(*client);
  EXPECT_EQ(counts.received, clouds + 1);
  EXPECT_EQ(counts.applied, clouds);
  EXPECT_EQ(counts.no_transform, 1);
  EXPECT_EQ(counts.rejected, 0);
  EXPECT_GE(counts.maps_published, 1);
}

// octomap_server's ground filter and another sensor model through its parameter file: the robot's
// floor is found in base_link by PCL's plane segmentation and only cleared. The map equals
// `cairn build-map --filter-ground` of the bag with the same model, and so does the rebuild of
// cairnd's own log (each cloud's ground and model are logged with it); without the filter the
// floor is occupied.
TEST_F(Ros2FastDds, TheGroundFilterAndSensorModelGiveTheMapOfBuildMap) {
  const json scenario = json::parse(Slurp(Path("scans.json")));
  std::pair<int32_t, uint32_t> last{0, 0};
  for (const auto& m : scenario)
    if (m["topic"] == "/points") last = {m["message"]["header"]["stamp"]["sec"], m["message"]["header"]["stamp"]["nanosec"]};
  std::ofstream(Path("ground.yaml")) << "octomap_server:\n  ros__parameters:\n    resolution: 0.1\n"
                                        "    base_frame_id: base_link\n    filter_ground_plane: true\n"
                                        "    ground_filter:\n      distance: 0.04\n      angle: 0.15\n"
                                        "      plane_distance: 0.07\n"
                                        "    sensor_model: {hit: 0.8, miss: 0.35, min: 0.15, max: 0.95}\n";
  const std::string data = Path("ground_data");
  fs::remove_all(data);
  StartCairnd({"--ros2-params", Path("ground.yaml"), "--data-dir", data});
  Publish(scenario, /*best_effort=*/false, {{"/points", "/cloud_in"}});
  const MapTopics got = Receive(last);
  const std::string flags = "--filter-ground --base-frame base_link --prob-hit 0.8 --prob-miss 0.35 --clamp-min 0.15 --clamp-max 0.95";
  const std::string expected = BtData(BuildMap("scans.bag", flags));
  ExpectTheMapOfBuildMap(got, expected, 1000, "ground-filtered map");

  // The build's report counts the ground; the floor (z = -0.04 in map, the room's lowest voxel
  // layer) is occupied without the filter and not with it.
  const ShellRun report = Shell(std::string(CAIRN_PATH) + " build-map " + Path("scans.bag") + " --out " +
                                Path("ground.bt") + " --quiet " + flags);
  ASSERT_EQ(report.code, 0) << report.out;
  const json r = json::parse(report.out.substr(report.out.find('{')));
  const int64_t ground = r["topics"]["/points"]["ground_points"];
  EXPECT_GT(ground, 10000) << "of " << r["topics"]["/points"]["points"];
  auto floor_occupied = [](const std::string& bt_data) {
    octomap::OcTree tree(0.1);
    std::istringstream in(bt_data);
    EXPECT_TRUE(tree.readBinaryData(in));
    int n = 0;
    for (auto it = tree.begin_leafs(); it != tree.end_leafs(); ++it)
      if (tree.isNodeOccupied(*it) && it.getZ() < 0.0) ++n;
    return n;
  };
  EXPECT_GT(floor_occupied(BtData(BuildMap("scans.bag"))), 1000);
  EXPECT_LT(floor_occupied(expected), 50);

  // cairnd's log rebuilt offline: the same map (no flag: the records carry ground and model).
  ASSERT_EQ(cairnd_.Stop(SIGTERM, 20s), 0) << cairnd_.output();
  const ShellRun rebuild = Shell(std::string(CAIRN_PATH) + " build-map " + data + "/sensors.cairnlog --out " +
                                 Path("ground_log.bt") + " --quiet");
  ASSERT_EQ(rebuild.code, 0) << rebuild.out;
  EXPECT_TRUE(BtData(Slurp(Path("ground_log.bt"))) == expected) << "the log's rebuild differs";
}

// ranges.bag's sonar readings on a Range topic (reliable writers): +inf clears the cone, 2.0 m is
// an echo, -inf, NaN and 5.0 m (past max_range) are refused and counted, the last one (past the
// newest transform) is dropped. The map equals build-map of the bag.
TEST_F(Ros2FastDds, RangeReadingsGiveTheMapOfBuildMap) {
  const json scenario = json::parse(Slurp(Path("ranges.json")));
  StartCairnd({"--ros2-tf-wait", "0.5", "--ros2-ranges", "/sonar"});
  Publish(scenario, /*best_effort=*/false);
  const MapTopics got = Receive({1, 500000000});  // the 2.0 m echo is the last reading applied
  ExpectTheMapOfBuildMap(got, BtData(BuildMap("ranges.bag")), 10, "sonar map");
  const IngestCountsMsg counts = ServedCountsSincePublished();
  EXPECT_EQ(counts.received, 6);
  EXPECT_EQ(counts.applied, 2);
  EXPECT_EQ(counts.rejected, 3);
  EXPECT_EQ(counts.no_transform, 1);
}

// scan.bag's LaserScan (write_ros1_bags.py: ranges [1, inf, nan, 0.01, 5], range 0.05..4 m, laser
// 0.2 m above map) on a LaserScan topic: the beam past range_max clears without an endpoint, NaN
// and 0.01 m tell nothing, as the bag reader has it. The map equals build-map of the bag.
TEST_F(Ros2FastDds, ALaserScanGivesTheMapOfBuildMap) {
  const json scenario = json::parse(R"([
    {"topic": "/tf_static", "message": {"transforms": [{"header": {"stamp": {"sec": 0, "nanosec": 0},
      "frame_id": "map"}, "child_frame_id": "laser", "translation": [0, 0, 0.2], "rotation": [0, 0, 0, 1]}]}},
    {"topic": "/scan", "message": {"header": {"stamp": {"sec": 1, "nanosec": 0}, "frame_id": "laser"},
      "angle_min": 0.0, "angle_max": 0.0, "angle_increment": 0.39269908169872414, "range_min": 0.05,
      "range_max": 4.0, "ranges": [1.0, "inf", "nan", 0.01, 5.0]}}])");
  StartCairnd({"--ros2-scans", "/scan"});
  Publish(scenario, /*best_effort=*/true);
  const MapTopics got = Receive({1, 0});
  ExpectTheMapOfBuildMap(got, BtData(BuildMap("scan.bag")), 10, "scan map");
  const IngestCountsMsg counts = ServedCountsSincePublished();
  EXPECT_EQ(counts.received, 1);
  EXPECT_EQ(counts.applied, 1);
}

// DDS Security on the ROS 2 topics (the permissions `cairn security init` writes, rt/ names as
// SROS2 writes them): a sensor may write rt/cloud_in and rt/tf* and not the map; a viewer reads
// the map and may not write clouds; the refusals are Fast DDS's access control (no writer is
// created), and a participant without credentials gets no map.
TEST_F(Ros2FastDds, SecuredTopicsFollowTheRolesPermissions) {
  const std::string dir = Path("security");
  const ShellRun init = Shell(std::string(CAIRN_PATH) + " security init " + dir);
  ASSERT_EQ(init.code, 0) << init.out;
  StartCairnd({"--security", dir + "/server"});
  Node sensor(ros_domain_, "sensor", dir + "/sensor"), viewer(ros_domain_, "viewer", dir + "/viewer");
  ASSERT_TRUE(sensor.ok() && viewer.ok());
  EXPECT_FALSE(sensor.Writer<::octomap_msgs::msg::dds_::Octomap_PubSubType>("rt/octomap_binary", WriterQos(true, true, 1)))
      << "a sensor may not write the map";
  EXPECT_FALSE(viewer.Writer<sm::PointCloud2_PubSubType>("rt/cloud_in", WriterQos(true, false, 5)))
      << "a viewer may not write clouds";
  auto* statics = sensor.Writer<::tf2_msgs::msg::dds_::TFMessage_PubSubType>("rt/tf_static", WriterQos(true, true, 1));
  auto* clouds = sensor.Writer<sm::PointCloud2_PubSubType>("rt/cloud_in", WriterQos(true, false, 5));
  ASSERT_TRUE(statics && clouds) << "a sensor may write rt/tf_static and rt/cloud_in";
  ASSERT_TRUE(AwaitReader(statics, 30s) && AwaitReader(clouds, 30s)) << cairnd_.output();
  Tf t = TfFrom(json::parse(R"({"transforms": [{"header": {"stamp": {"sec": 0, "nanosec": 0}, "frame_id": "map"},
      "child_frame_id": "lidar", "translation": [0, 0, 1], "rotation": [0, 0, 0, 1]}]})"));
  ASSERT_TRUE(statics->write(&t));
  json cloud = json::parse(Slurp(Path("scans.json")))[2]["message"];
  cloud["header"]["stamp"] = {{"sec", 5}, {"nanosec", 0}};
  auto c = CloudFrom(cloud);
  ASSERT_TRUE(clouds->write(&c));
  auto* map = viewer.Reader<::octomap_msgs::msg::dds_::Octomap_PubSubType>("rt/octomap_binary", true, true, 1);
  ASSERT_TRUE(map) << "a viewer may read the map";
  Octomap got;
  EXPECT_TRUE(TakeUntil<Octomap>(map, 30s, [](const Octomap& m) { return m.header().stamp().sec() == 5; }, &got))
      << cairnd_.output();
  EXPECT_GT(got.data().size(), 100u);
  Node stranger(ros_domain_, "stranger");
  auto* peek = stranger.Reader<::octomap_msgs::msg::dds_::Octomap_PubSubType>("rt/octomap_binary", true, true, 1);
  ASSERT_TRUE(peek);
  Octomap none;
  EXPECT_FALSE(TakeUntil<Octomap>(peek, 3s, [](const Octomap&) { return true; }, &none))
      << "a participant without credentials read the map";
}

// A reliable publisher faster than the map: 300 clouds of 5,000 points (1,000 under the sanitizers) as fast as DDS takes them,
// more than cairnd's queue holds (256). DDS's flow control holds the publisher back (cairnd takes
// from its reliable reader only while its queue has room), so every cloud is applied: none lost,
// none dropped as overflow. (With one best-effort reader, as before, 31 of 201 such clouds came.)
TEST_F(Ros2FastDds, AReliablePublisherFasterThanTheMapLosesNothing) {
  StartCairnd();
  Node node(ros_domain_);
  ASSERT_TRUE(node.ok());
  auto* statics = node.Writer<::tf2_msgs::msg::dds_::TFMessage_PubSubType>("rt/tf_static", WriterQos(true, true, 1));
  auto qos = WriterQos(true, false, 1);
  qos.history().kind = eprosima::fastdds::dds::KEEP_ALL_HISTORY_QOS;
  qos.resource_limits().max_samples = 32;
  qos.reliability().max_blocking_time = eprosima::fastrtps::Duration_t(60, 0);
  auto* clouds = node.Writer<sm::PointCloud2_PubSubType>("rt/cloud_in", qos);
  // No wait past the writer's match: a reliable keep-all writer repairs what cairnd's reader
  // dropped before it had matched the writer from its own side.
  ASSERT_TRUE(statics && clouds && AwaitReader(statics, 20s) && AwaitReader(clouds, 20s)) << cairnd_.output();
  Tf t = TfFrom(json::parse(R"({"transforms": [{"header": {"stamp": {"sec": 0, "nanosec": 0}, "frame_id": "map"},
      "child_frame_id": "lidar", "translation": [0, 0, 1], "rotation": [0, 0, 0, 1]}]})"));
  ASSERT_TRUE(statics->write(&t));
  std::mt19937 random(7);
  std::uniform_real_distribution<float> u(-8, 8);
  // Under the sanitizers, smaller clouds: inserting 300 of 5,000 points took over 120 s there
  // beside Soak.service (282 applied at the deadline, all 300 received, none lost). The property
  // needs more clouds than cairnd's queue, not big ones.
  constexpr int kClouds = 300, kPointsPerCloud = cairn::testing::kUnderSanitizers ? 1000 : 5000;
  for (int i = 0; i < kClouds; ++i) {
    sm::PointCloud2_ c;
    c.header().stamp().sec(1 + i), c.header().frame_id("lidar");
    c.height(1), c.width(kPointsPerCloud), c.point_step(12), c.row_step(12 * kPointsPerCloud), c.is_dense(true);
    for (const char* axis : {"x", "y", "z"}) {
      sm::PointField_ f;
      f.name(axis), f.offset(static_cast<uint32_t>(4 * c.fields().size())), f.datatype(7), f.count(1);
      c.fields().push_back(f);
    }
    c.data().resize(12 * kPointsPerCloud);
    for (int p = 0; p < kPointsPerCloud; ++p) {
      const float xyz[3] = {u(random), u(random), u(random) / 4};
      std::memcpy(c.data().data() + 12 * p, xyz, 12);
    }
    ASSERT_TRUE(clouds->write(&c)) << "cloud " << i;
  }
  auto client = CairnClient();
  ASSERT_TRUE(client);
  IngestCountsMsg counts;
  const auto deadline = std::chrono::steady_clock::now() + 240s;
  do {
    std::this_thread::sleep_for(500ms);
    counts = Counts(*client);
  } while (counts.applied < kClouds && std::chrono::steady_clock::now() < deadline);
  EXPECT_EQ(counts.applied, kClouds);
  EXPECT_EQ(counts.received, kClouds);
  EXPECT_EQ(counts.overflow, 0);
  EXPECT_EQ(counts.lost, 0);
}

// docs/examples/cairn.rviz, the rviz2 recipe of docs/ros.md: each display's topic is one cairnd
// --ros2 writes, with the durability and reliability the display asks for, and its fixed frame is
// the frame the maps carry. (rviz2 is not in Debian 12: this is as far as the suite can go.)
TEST_F(Ros2FastDds, TheRvizConfigMatchesTheMapTopics) {
  const YAML::Node rviz = YAML::LoadFile(std::string(CAIRN_SOURCE_DIR) + "/docs/examples/cairn.rviz");
  const auto manager = rviz["Visualization Manager"];
  ASSERT_TRUE(manager && manager["Displays"].IsSequence());
  StartCairnd();
  Node node(ros_domain_, "rviz_stand_in");
  ASSERT_TRUE(node.ok());
  int topics = 0;
  for (const auto& display : manager["Displays"]) {
    if (!display["Topic"]) continue;
    const std::string topic = "rt" + display["Topic"]["Value"].as<std::string>();
    const auto deadline = std::chrono::steady_clock::now() + 20s;
    while (std::chrono::steady_clock::now() < deadline && !node.discovery().Writers().count({"cairnd_ros2", topic}))
      std::this_thread::sleep_for(100ms);
    ASSERT_TRUE(node.discovery().Writers().count({"cairnd_ros2", topic})) << topic << " has no cairnd writer";
    const auto [reliable, transient_local] = node.discovery().WriterQosOf(topic);
    EXPECT_EQ(reliable, display["Topic"]["Reliability Policy"].as<std::string>() == "Reliable") << topic;
    EXPECT_EQ(transient_local, display["Topic"]["Durability Policy"].as<std::string>() == "Transient Local") << topic;
    ++topics;
  }
  EXPECT_EQ(topics, 2);
  auto* grid = node.Reader<::nav_msgs::msg::dds_::OccupancyGrid_PubSubType>("rt/projected_map", true, true, 1);
  Grid first;
  ASSERT_TRUE(TakeUntil<Grid>(grid, 20s, [](const Grid&) { return true; }, &first));
  EXPECT_EQ(first.header().frame_id(), manager["Global Options"]["Fixed Frame"].as<std::string>());
}

// Two cairnds on one DDS domain, --ros2 on one only: every rt/ writer on the domain is the ROS 2
// participant's, and the other cairnd (whose own topics are on that domain) writes none.
TEST_F(Ros2FastDds, OnlyTheRos2CairndWritesRosTopics) {
  StartCairnd();
  cairn::testing::CairndProcess plain{CAIRND_PATH};
  ASSERT_TRUE(plain.Start({"--domain", std::to_string(ros_domain_), "--empty"}, 15s)) << plain.output();
  Node node(ros_domain_, "observer");
  ASSERT_TRUE(node.ok());
  std::set<std::pair<std::string, std::string>> writers;
  const auto deadline = std::chrono::steady_clock::now() + 20s;
  const auto has = [&](const std::string& participant, const std::string& topic) {
    return writers.count({participant, topic}) > 0;
  };
  while (std::chrono::steady_clock::now() < deadline &&
         !(has("cairnd_ros2", "rt/occupied_cells_vis_array") && has("cairnd", "cairn/world/craters"))) {
    std::this_thread::sleep_for(100ms);
    writers = node.discovery().Writers();
  }
  ASSERT_TRUE(has("cairnd_ros2", "rt/octomap_binary") && has("cairnd_ros2", "rt/octomap_full") &&
              has("cairnd_ros2", "rt/projected_map") && has("cairnd_ros2", "rt/occupied_cells_vis_array"))
      << "the ROS 2 participant's map writers were not discovered";
  ASSERT_TRUE(has("cairnd", "cairn/world/craters")) << "the plain cairnd's writers were not discovered";
  for (const auto& [participant, topic] : writers) {
    if (topic.rfind("rt/", 0) == 0) {
      EXPECT_EQ(participant, "cairnd_ros2") << topic;
    }
    if (participant == "cairnd_ros2") {
      EXPECT_EQ(topic.rfind("rt/", 0), 0u) << topic;
    }
  }
}

}  // namespace

namespace {

// ROS 2's discovery environment, as rmw reads it: ROS_AUTOMATIC_DISCOVERY_RANGE (Iron and later)
// wins over ROS_LOCALHOST_ONLY (Humble); a value ROS would not take is refused, never guessed.
TEST(Ros2Environment, DiscoveryRangeAndLocalhostOnly) {
  using cairn::services::Ros2LocalhostOnly;
  EXPECT_FALSE(*Ros2LocalhostOnly(nullptr, nullptr));
  EXPECT_FALSE(*Ros2LocalhostOnly("0", nullptr));
  EXPECT_TRUE(*Ros2LocalhostOnly("1", nullptr));
  EXPECT_TRUE(*Ros2LocalhostOnly(nullptr, "LOCALHOST"));
  EXPECT_FALSE(*Ros2LocalhostOnly("1", "SUBNET"));
  EXPECT_FALSE(*Ros2LocalhostOnly(nullptr, "SYSTEM_DEFAULT"));
  EXPECT_FALSE(Ros2LocalhostOnly("yes", nullptr));
  EXPECT_FALSE(Ros2LocalhostOnly(nullptr, "localhost"));
  const auto off = Ros2LocalhostOnly(nullptr, "OFF");
  ASSERT_FALSE(off);
  EXPECT_NE(off.message().find("not supported"), std::string::npos) << off.message();
}

// cairnd refuses to start on a ROS environment it cannot honour, saying which variable is wrong.
TEST(Ros2Environment, CairndRefusesABadRosEnvironment) {
  for (const std::string env : {"ROS_DOMAIN_ID=zero", "ROS_DOMAIN_ID=300", "ROS_LOCALHOST_ONLY=2",
                                "ROS_AUTOMATIC_DISCOVERY_RANGE=OFF"}) {
    const ShellRun run = Shell("env " + env + " " + std::string(CAIRND_PATH) + " --ros2 --empty --domain " +
                               std::to_string(cairn::ros2_testing::Ros2Bridge::CairnDomainForTests()));
    EXPECT_EQ(run.code, 1) << env << ": " << run.out;
    EXPECT_NE(run.out.find(env.substr(0, env.find('='))), std::string::npos) << env << ": " << run.out;
  }
}

}  // namespace
