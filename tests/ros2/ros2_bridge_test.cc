// cairnd --ros2 (issue "ROS 2 on the wire"): a ROS 2 node written with another DDS vendor (Cyclone
// DDS, tests/ros2/cyclone_ros2_client.c, types by Cyclone's idlc from proto/ros2.idl) publishes
// /tf_static, /tf and PointCloud2 with ROS 2's names and QoS into a real cairnd, then joins late
// and reads /octomap_binary. The map it receives is `cairn build-map` of a ROS 1 bag (written by
// ROS's own python3-rosbag) holding the same messages, byte for byte, and OctoMap decodes it.
#include <gtest/gtest.h>
#include <octomap/OcTree.h>
#include <sys/wait.h>

#include <cmath>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>

#include "bags/bag_test_support.h"
#include "cairn/testing/cairnd_process.h"
#include "cairn/testing/server.h"

namespace {

namespace fs = std::filesystem;
using namespace std::chrono_literals;

using cairn::bags::testing::Slurp;

struct ShellRun {
  int code;
  std::string out;
};
ShellRun Shell(const std::string& cmd) {
  FILE* p = popen((cmd + " 2>&1").c_str(), "r");
  std::string out;
  char buf[4096];
  size_t n;
  while ((n = fread(buf, 1, sizeof buf, p)) > 0) out.append(buf, n);
  const int status = pclose(p);
  return {WIFEXITED(status) ? WEXITSTATUS(status) : 128, out};
}

// A ROS 2 domain (0-232) above the range Cairn's own tests draw from (100-228), reserved for this
// process as FreeDomain reserves its domains.
int FreeRosDomain() {
  static const int domain = [] {
    for (int d = 229; d <= 232; ++d)
      if (cairn::testing::ReserveDomain(d)) return d;
    return -1;
  }();
  return domain;
}

// Cyclone on loopback only, discovering by unicast to 127.0.0.1 (cairnd's loopback profile
// announces there too): nothing leaves this machine.
constexpr const char* kCycloneLoopback =
    "<CycloneDDS><Domain Id=\"any\"><General><Interfaces><NetworkInterface address=\"127.0.0.1\"/></Interfaces>"
    "<AllowMulticast>false</AllowMulticast></General><Discovery><ParticipantIndex>auto</ParticipantIndex>"
    "<MaxAutoParticipantIndex>40</MaxAutoParticipantIndex><Peers><Peer address=\"127.0.0.1\"/></Peers>"
    "</Discovery></Domain></CycloneDDS>";

std::string Transform(const char* kind, const nlohmann::json& t) {
  std::ostringstream line;
  line.precision(17);
  line << kind << " " << t["header"]["frame_id"].get<std::string>() << " " << t["child_frame_id"].get<std::string>()
       << " " << t["header"]["stamp"]["sec"] << " " << t["header"]["stamp"]["nanosec"];
  for (const auto& v : t["translation"]) line << " " << v.get<double>();
  for (const auto& v : t["rotation"]) line << " " << v.get<double>();
  return line.str() + "\n";
}

// write_ros1_bags.py's scans.json (every message of scans.bag as values) as the client's input:
// the same messages in the same order, clouds on /cloud_in.
std::string ClientInput(const nlohmann::json& scenario, std::pair<int, unsigned>* last_cloud) {
  std::ostringstream out;
  out.precision(9);
  for (const auto& m : scenario) {
    const std::string topic = m["topic"];
    if (topic == "/tf_static" || topic == "/tf") {
      for (const auto& t : m["message"]["transforms"]) out << Transform(topic == "/tf" ? "tf" : "static", t);
      continue;
    }
    const auto& c = m["message"];
    const std::vector<uint8_t> data = c["data"].get<std::vector<uint8_t>>();
    const size_t n = data.size() / 12;  // x, y, z float32, point_step 12 (the writer's layout)
    *last_cloud = {c["header"]["stamp"]["sec"].get<int>(), c["header"]["stamp"]["nanosec"].get<unsigned>()};
    out << "cloud /cloud_in " << c["header"]["frame_id"].get<std::string>() << " " << last_cloud->first << " "
        << last_cloud->second << " " << n << "\n";
    for (size_t i = 0; i < n; ++i) {
      float p[3];
      std::memcpy(p, data.data() + 12 * i, 12);
      out << p[0] << " " << p[1] << " " << p[2] << "\n";  // 9 digits: the same float back
    }
  }
  return out.str();
}

// The .bt stream's data part: what octomap_msgs carries in Octomap.data.
std::string BtData(const std::string& bt) {
  const size_t at = bt.find("\ndata\n");
  return at == std::string::npos ? std::string() : bt.substr(at + 6);
}

class Ros2Bridge : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    dir_ = new std::string(::testing::TempDir() + "/ros2_bridge_" + std::to_string(getpid()));
    fs::create_directories(*dir_);
    written_ = Shell("/usr/bin/python3 " + std::string(CAIRN_SOURCE_DIR) + "/tests/bags/write_ros1_bags.py " + *dir_)
                   .code == 0;
    setenv("CYCLONEDDS_URI", kCycloneLoopback, 1);
  }
  static void TearDownTestSuite() {
    fs::remove_all(*dir_);
    delete dir_;
  }
  void SetUp() override {
    ASSERT_TRUE(written_) << "python3-rosbag could not write the test bags";
    ros_domain_ = FreeRosDomain();
    ASSERT_GE(ros_domain_, 0) << "no free ROS 2 domain in 229-232";
  }
  void StartCairnd(std::vector<std::string> extra = {}) {
    static const int cairn_domain = cairn::testing::FreeDomain();
    std::vector<std::string> args = {"--domain", std::to_string(cairn_domain), "--empty", "--ros2",
                                     "--ros2-domain", std::to_string(ros_domain_), "--ros2-map-period", "0.2"};
    args.insert(args.end(), extra.begin(), extra.end());
    ASSERT_TRUE(cairnd_.Start(args, 15s)) << cairnd_.output();
  }
  ShellRun Client(const std::string& args) { return Shell(std::string(CYCLONE_CLIENT) + " " + args); }
  // `cairn build-map BAG`'s .bt.
  static std::string BuildMap(const std::string& bag) {
    const ShellRun run = Shell(std::string(CAIRN_PATH) + " build-map " + Path(bag) + " --out " + Path(bag + ".bt") + " --quiet");
    EXPECT_EQ(run.code, 0) << run.out;
    return Slurp(Path(bag + ".bt"));
  }
  static std::string Path(const std::string& name) { return *dir_ + "/" + name; }

  static std::string* dir_;
  static bool written_;
  int ros_domain_ = -1;
  cairn::testing::CairndProcess cairnd_{CAIRND_PATH};
};
std::string* Ros2Bridge::dir_ = nullptr;
bool Ros2Bridge::written_ = false;

TEST_F(Ros2Bridge, ACycloneNodesCloudsGiveTheMapOfBuildMap) {
  std::pair<int, unsigned> last{0, 0};
  std::ofstream(Path("scans.txt2")) << ClientInput(nlohmann::json::parse(Slurp(Path("scans.json"))), &last);
  StartCairnd();
  const std::string domain = std::to_string(ros_domain_);
  const ShellRun published = Client("publish " + domain + " " + Path("scans.txt2") + " reliable");
  ASSERT_EQ(published.code, 0) << published.out << cairnd_.output();
  EXPECT_NE(published.out.find("published 1 static, 81 tf, 21 clouds"), std::string::npos) << published.out;
  const ShellRun received = Client("receive " + domain + " " + Path("received.bin") + " " + std::to_string(last.first) +
                              " " + std::to_string(last.second) + " 20");
  ASSERT_EQ(received.code, 0) << received.out << cairnd_.output();
  EXPECT_EQ(received.out.rfind("1 OcTree 0.10000000000000001 map ", 0), 0u) << received.out;
  const std::string expected = BtData(BuildMap("scans.bag"));
  ASSERT_GT(expected.size(), 1000u);
  const std::string got = Slurp(Path("received.bin"));
  EXPECT_EQ(got.size(), expected.size());
  EXPECT_TRUE(got == expected) << "the map over ROS 2 differs from build-map of the bag";
  // OctoMap's own decoding of the message data (octomap_msgs' binaryMsgToMap reads it so).
  octomap::OcTree tree(0.1), offline(0.1);
  std::istringstream data(got);
  ASSERT_TRUE(tree.readBinaryData(data));
  ASSERT_TRUE(offline.readBinary(Path("scans.bag.bt")));
  EXPECT_EQ(tree.getNumLeafNodes(), offline.getNumLeafNodes());
  EXPECT_GT(tree.getNumLeafNodes(), 1000u);
}

// A cloud that arrives before the transforms that bracket its stamp waits for them and is placed
// between them (interpolated, as the bag reader places it); one past the newest transform that
// ever comes is dropped after --ros2-tf-wait, and said so. Best-effort clouds (ROS 2's sensor-data
// QoS) are read. The map equals build-map of interp.bag, which holds the same messages.
TEST_F(Ros2Bridge, ACloudWaitsForItsTransformOrIsDroppedAndCounted) {
  std::ostringstream in;
  in.precision(17);
  in << "static base_link lidar 0 0 0 0 1 0 0 0 1\n"
     << "cloud /cloud_in lidar 1 500000000 1\n1 0 0\n"
     << "tf map base_link 1 0 0 0 0 0 0 0 1\n"
     << "cloud /cloud_in lidar 2 500000000 1\n1 0 0\n"
     << "tf map base_link 2 0 1 0 0 0 0 " << std::sin(M_PI / 4) << " " << std::cos(M_PI / 4) << "\n";
  std::ofstream(Path("interp.txt2")) << in.str();
  StartCairnd({"--ros2-tf-wait", "0.5"});
  const std::string domain = std::to_string(ros_domain_);
  const ShellRun published = Client("publish " + domain + " " + Path("interp.txt2") + " best-effort");
  ASSERT_EQ(published.code, 0) << published.out << cairnd_.output();
  const ShellRun received = Client("receive " + domain + " " + Path("interp.bin") + " 1 500000000 20");
  ASSERT_EQ(received.code, 0) << received.out << cairnd_.output();
  EXPECT_TRUE(Slurp(Path("interp.bin")) == BtData(BuildMap("interp.bag")))
      << "the waiting cloud was not placed as the bag places it";
  EXPECT_TRUE(cairnd_.WaitForOutput("dropped: stamp outside the transforms map <- lidar", 5s)) << cairnd_.output();
}

}  // namespace
