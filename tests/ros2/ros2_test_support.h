#pragma once
// What the ROS 2 bridge tests share: a real cairnd --ros2 on a ROS 2 domain of their own, the test
// bags written by ROS's own python3-rosbag (tests/bags/write_ros1_bags.py), and `cairn build-map`
// of them to compare with.
#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>
#include <utility>
#include <vector>

#include "bags/bag_test_support.h"
#include "cairn/testing/cairnd_process.h"
#include "cairn/testing/server.h"

namespace cairn::ros2_testing {

namespace fs = std::filesystem;
using namespace std::chrono_literals;
using cairn::bags::testing::Slurp;

struct ShellRun {
  int code;
  std::string out;
};
inline ShellRun Shell(const std::string& cmd) {
  FILE* p = popen((cmd + " 2>&1").c_str(), "r");
  std::string out;
  char buf[4096];
  size_t n;
  while ((n = fread(buf, 1, sizeof buf, p)) > 0) out.append(buf, n);
  const int status = pclose(p);
  return {WIFEXITED(status) ? WEXITSTATUS(status) : 128, out};
}

// A ROS 2 domain (0-232) above the range Cairn's own tests draw from (100-225) and within the
// domains Cairn's DDS Security grants (0-230), reserved for this
// process as FreeDomain reserves its domains.
inline int FreeRosDomain() {
  static const int domain = [] {
    for (int d = 226; d <= 229; ++d)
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

inline std::string Transform(const char* kind, const nlohmann::json& t) {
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
inline std::string ClientInput(const nlohmann::json& scenario, std::pair<int, unsigned>* last_cloud) {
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
inline std::string BtData(const std::string& bt) {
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
    ASSERT_GE(ros_domain_, 0) << "no free ROS 2 domain in 226-229";
  }
  // The Cairn domain of this process's cairnds (their own topics), reserved once.
  static int CairnDomain() {
    static const int domain = cairn::testing::FreeDomain();
    return domain;
  }

 public:
  static int CairnDomainForTests() { return CairnDomain(); }

 protected:
  void StartCairnd(std::vector<std::string> extra = {}) {
    std::vector<std::string> args = {"--domain", std::to_string(CairnDomain()), "--empty", "--ros2",
                                     "--ros2-domain", std::to_string(ros_domain_), "--ros2-map-period", "0.2"};
    args.insert(args.end(), extra.begin(), extra.end());
    ASSERT_TRUE(cairnd_.Start(args, 15s)) << cairnd_.output();
  }
  ShellRun Client(const std::string& args) { return Shell(std::string(CYCLONE_CLIENT) + " " + args); }
  // `cairn build-map BAG [ARGS]`'s .bt.
  static std::string BuildMap(const std::string& bag, const std::string& args = "") {
    const ShellRun run =
        Shell(std::string(CAIRN_PATH) + " build-map " + Path(bag) + " --out " + Path(bag + ".bt") + " --quiet " + args);
    EXPECT_EQ(run.code, 0) << run.out;
    return Slurp(Path(bag + ".bt"));
  }
  static std::string Path(const std::string& name) { return *dir_ + "/" + name; }

  static std::string* dir_;
  static bool written_;
  int ros_domain_ = -1;
  cairn::testing::CairndProcess cairnd_{CAIRND_PATH};
};
inline std::string* Ros2Bridge::dir_ = nullptr;
inline bool Ros2Bridge::written_ = false;

}  // namespace cairn::ros2_testing
