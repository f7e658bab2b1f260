// The loopback profile's promise (brief, non-negotiable 6): built-in transports off, UDPv4 bound to
// 127.0.0.1 with unicast discovery only, plus shared memory unless the config turns it off.
#include "cairn/services/dds_config.h"

#include <gtest/gtest.h>

#include <fastdds/rtps/transport/UDPv4TransportDescriptor.h>
#include <fastdds/rtps/transport/shared_mem/SharedMemTransportDescriptor.h>
#include <fstream>
#include <unistd.h>

#include "detail/participant.h"

namespace cairn::services {
namespace {

std::string WriteConfig(const std::string& name, const std::string& text) {
  const std::string path = ::testing::TempDir() + "/" + name + "_" + std::to_string(getpid()) + ".json";
  std::ofstream(path) << text;
  return path;
}

int CountShm(const eprosima::fastdds::dds::DomainParticipantQos& qos) {
  int n = 0;
  for (const auto& t : qos.transport().user_transports)
    if (std::dynamic_pointer_cast<eprosima::fastdds::rtps::SharedMemTransportDescriptor>(t)) ++n;
  return n;
}

TEST(DdsConfig, LoopbackIsUnicastOn127001WithOrWithoutSharedMemory) {
  std::string error;
  auto config = LoadDdsConfig(WriteConfig("shm_off", R"({"domain_id": 7, "shared_memory": false})"));
  ASSERT_TRUE(config) << config.message();
  EXPECT_EQ(config->domain_id, 7);
  EXPECT_FALSE(config->shared_memory);
  for (const bool shm : {true, false}) {
    DdsConfig c;
    c.shared_memory = shm;
    const auto qos = detail::MakeParticipantQos(c);
    EXPECT_FALSE(qos.transport().use_builtin_transports);
    EXPECT_EQ(CountShm(qos), shm ? 1 : 0);
    int udp = 0;
    for (const auto& t : qos.transport().user_transports) {
      auto u = std::dynamic_pointer_cast<eprosima::fastdds::rtps::UDPv4TransportDescriptor>(t);
      if (!u) continue;
      ++udp;
      ASSERT_EQ(u->interfaceWhiteList.size(), 1u);
      EXPECT_EQ(u->interfaceWhiteList[0], "127.0.0.1");
    }
    EXPECT_EQ(udp, 1);
    const auto& builtin = qos.wire_protocol().builtin;
    EXPECT_TRUE(builtin.metatrafficMulticastLocatorList.empty());
    EXPECT_TRUE(qos.wire_protocol().default_multicast_locator_list.empty());
    ASSERT_EQ(builtin.initialPeersList.size(), 1u);
  }
  // A wrong type is a clear error naming the file.
  const std::string bad = WriteConfig("shm_bad", R"({"shared_memory": "no"})");
  const auto refused = LoadDdsConfig(bad);
  EXPECT_FALSE(refused);
  EXPECT_NE(refused.message().find(bad), std::string::npos) << refused.message();
}

// udp_max_message_size (slow links with short queues, Faults.tbf_short) reaches the UDP transport
// in both profiles; 0 keeps Fast DDS's default and, on the deployment profile without interfaces,
// its builtin transports.
TEST(DdsConfig, UdpMaxMessageSizeReachesTheTransport) {
  auto config = LoadDdsConfig(WriteConfig("udp_max", R"({"udp_max_message_size": 8192})"));
  ASSERT_TRUE(config) << config.message();
  EXPECT_EQ(config->udp_max_message_size, 8192);
  for (const auto profile : {TransportProfile::kLoopback, TransportProfile::kDeployment}) {
    DdsConfig c = *config;
    c.profile = profile;
    const auto qos = detail::MakeParticipantQos(c);
    EXPECT_FALSE(qos.transport().use_builtin_transports);
    int udp = 0;
    for (const auto& t : qos.transport().user_transports)
      if (auto u = std::dynamic_pointer_cast<eprosima::fastdds::rtps::UDPv4TransportDescriptor>(t)) {
        ++udp;
        EXPECT_EQ(u->maxMessageSize, 8192u);
      }
    EXPECT_EQ(udp, 1);
  }
  DdsConfig deployment;
  deployment.profile = TransportProfile::kDeployment;
  EXPECT_TRUE(detail::MakeParticipantQos(deployment).transport().use_builtin_transports);
}

}  // namespace
}  // namespace cairn::services
