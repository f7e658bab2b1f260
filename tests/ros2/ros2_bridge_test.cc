// cairnd --ros2 (issue "ROS 2 on the wire"): a ROS 2 node written with another DDS vendor (Cyclone
// DDS, tests/ros2/cyclone_ros2_client.c, types by Cyclone's idlc from proto/ros2.idl) publishes
// /tf_static, /tf and PointCloud2 with ROS 2's names and QoS into a real cairnd, then joins late
// and reads /octomap_binary. The map it receives is `cairn build-map` of a ROS 1 bag (written by
// ROS's own python3-rosbag) holding the same messages, byte for byte, and OctoMap decodes it.
#include <gtest/gtest.h>
#include <octomap/OcTree.h>

#include <cmath>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>

#include "ros2/ros2_test_support.h"

namespace {

using namespace cairn::ros2_testing;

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
