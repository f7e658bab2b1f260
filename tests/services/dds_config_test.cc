// The loopback profile's promise (brief, non-negotiable 6): built-in transports off, UDPv4 bound to
// 127.0.0.1 with unicast discovery only, plus shared memory unless the config turns it off.
#include "cairn/services/dds_config.h"

#include <gtest/gtest.h>

#include <fastdds/rtps/attributes/ServerAttributes.h>
#include <fastdds/rtps/transport/UDPv4TransportDescriptor.h>
#include <fastrtps/utils/IPLocator.h>
#include <fastdds/rtps/transport/shared_mem/SharedMemTransportDescriptor.h>
#include <fstream>
#include <random>
#include <sstream>
#include <unistd.h>

#include "detail/participant.h"
#include "detail/reply_routes.h"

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

// Unicast-only discovery (initial_peers, `--peer`): the multicast-free way that works with DDS
// Security on Fast DDS 2.9 (Security.peers checks the wire); no multicast locator survives.
TEST(DdsConfig, InitialPeersMeanUnicastDiscoveryOnly) {
  auto config = LoadDdsConfig(WriteConfig(
      "peers", R"({"profile": "deployment", "initial_peers": ["10.0.0.5"], "interfaces": ["10.0.0.7"]})"));
  ASSERT_TRUE(config) << config.message();
  const auto qos = detail::MakeParticipantQos(*config);
  const auto& builtin = qos.wire_protocol().builtin;
  ASSERT_EQ(builtin.initialPeersList.size(), 1u);
  EXPECT_EQ(eprosima::fastrtps::rtps::IPLocator::ip_to_string(*builtin.initialPeersList.begin()), "10.0.0.5");
  EXPECT_TRUE(builtin.metatrafficMulticastLocatorList.empty());
  ASSERT_EQ(builtin.metatrafficUnicastLocatorList.size(), 1u);
  EXPECT_EQ(eprosima::fastrtps::rtps::IPLocator::ip_to_string(*builtin.metatrafficUnicastLocatorList.begin()),
            "10.0.0.7");
  EXPECT_TRUE(qos.wire_protocol().default_multicast_locator_list.empty());
  const auto bad = LoadDdsConfig(WriteConfig("peers_bad", R"({"profile": "deployment", "initial_peers": ["10.0.5"]})"));
  ASSERT_FALSE(bad);
  EXPECT_NE(bad.message().find("\"10.0.5\" is not an IPv4 address"), std::string::npos) << bad.message();
}

// A discovery server named with its GUID prefix ("PREFIX@IP:PORT") is reached under that prefix;
// without one, server i has Fast DDS's default prefix of id i.
TEST(DdsConfig, DiscoveryServersTakeAnOptionalGuidPrefix) {
  EXPECT_TRUE(CheckDiscoveryServer("10.0.0.5:11811").ok());
  EXPECT_TRUE(CheckDiscoveryServer("b7.fe.e3.11.b1.4b.25.ff.38.7f.fc.76@10.0.0.5:11811").ok());
  for (const char* bad : {"10.0.0.5", "10.0.0.5:0", "b7.fe@10.0.0.5:11811", "b7.fe.e3.11.b1.4b.25.ff.38.7f.fc.7g@1.2.3.4:5",
                          "b7.fe.e3.11.b1.4b.25.ff.38.7f.fc.76.00@1.2.3.4:5", "@1.2.3.4:5"})
    EXPECT_FALSE(CheckDiscoveryServer(bad).ok()) << bad;
  const auto prefix = ParseGuidPrefix("b7.fe.e3.11.b1.4b.25.ff.38.7f.fc.76");
  ASSERT_TRUE(prefix);
  EXPECT_EQ((*prefix)[0], 0xb7);
  EXPECT_EQ((*prefix)[11], 0x76);
  DdsConfig c;
  c.profile = TransportProfile::kDeployment;
  c.discovery_servers = {"10.0.0.5:11811", "b7.fe.e3.11.b1.4b.25.ff.38.7f.fc.76@10.0.0.6:11812"};
  const auto qos = detail::MakeParticipantQos(c);
  const auto& servers = qos.wire_protocol().builtin.discovery_config.m_DiscoveryServers;
  ASSERT_EQ(servers.size(), 2u);
  eprosima::fastrtps::rtps::GuidPrefix_t default0;
  eprosima::fastrtps::rtps::get_server_client_default_guidPrefix(0, default0);
  EXPECT_EQ(servers.front().guidPrefix, default0);
  EXPECT_EQ(servers.back().guidPrefix.value[0], 0xb7);
  EXPECT_EQ(servers.back().guidPrefix.value[11], 0x76);
  EXPECT_EQ(servers.back().metatrafficUnicastLocatorList.begin()->port, 11812u);
}

// cairnd names clients (queues, logs) and their reply topics from the GUID prefix of the request:
// the name is Fast DDS's own spelling, written without a stream, and the topic the client reads is
// the one cairnd writes (both sides derive it from the same prefix).
// Strict configs: a misspelt key used to be ignored ({"domain": 201} ran on the default domain
// and ended in "no cairnd answered").
TEST(DdsConfig, UnknownKeysAreErrorsNamingTheNearestKnownOne) {
  auto config = LoadDdsConfig(WriteConfig("misspelt", R"({"domain": 201})"));
  ASSERT_FALSE(config);
  EXPECT_NE(config.message().find("unknown field domain; did you mean domain_id?"), std::string::npos) << config.message();
  auto array = LoadDdsConfig(WriteConfig("array", R"([1, 2])"));
  ASSERT_FALSE(array);
  EXPECT_NE(array.message().find("a DDS config is a JSON object"), std::string::npos) << array.message();
}

TEST(DdsConfig, PortsPast65535AreRefusedBeforeFastDdsSeesThem) {
  DdsConfig c;
  c.domain_id = 232;
  c.max_initial_peers_range = 32;
  EXPECT_TRUE(CheckDdsPorts(c).ok()) << CheckDdsPorts(c).message();
  c.max_initial_peers_range = 120;  // 7400 + 250 * 232 + 11 + 2 * 119 = 65649
  const Status s = CheckDdsPorts(c);
  ASSERT_FALSE(s.ok());
  EXPECT_NE(s.message().find("65649"), std::string::npos) << s.message();
  auto file = LoadDdsConfig(WriteConfig("ports", R"({"domain_id": 232, "max_initial_peers_range": 120})"));
  EXPECT_FALSE(file);
}

// An interface address the host lacks: Fast DDS only warns ("All whitelist interfaces were
// filtered out") and runs with no transport; Cairn refuses it, listing the host's addresses.
TEST(DdsConfig, AnInterfaceTheHostLacksIsRefusedByName) {
  EXPECT_TRUE(CheckLocalInterface("127.0.0.1").ok()) << CheckLocalInterface("127.0.0.1").message();
  const Status missing = CheckLocalInterface("192.0.2.1");  // RFC 5737 documentation address
  ASSERT_FALSE(missing.ok());
  EXPECT_NE(missing.message().find("interface 192.0.2.1 is not an address of this host"), std::string::npos)
      << missing.message();
  EXPECT_NE(missing.message().find("127.0.0.1 (lo)"), std::string::npos) << missing.message();
  const Status not_ip = CheckLocalInterface("not-an-ip");
  ASSERT_FALSE(not_ip.ok());
  EXPECT_NE(not_ip.message().find("not-an-ip"), std::string::npos) << not_ip.message();
}

TEST(ReplyTopics, ClientNamesAreFastDdsSpellingAndTopicsTheSameDigits) {
  std::mt19937 random(7);
  for (int n = 0; n < 200; ++n) {
    eprosima::fastrtps::rtps::GuidPrefix_t prefix;
    for (auto& byte : prefix.value) byte = static_cast<eprosima::fastrtps::rtps::octet>(random() % 256);
    std::ostringstream fast_dds;
    fast_dds << prefix;
    const std::string name = detail::ReplyRoutes::ClientOf(prefix);
    ASSERT_EQ(name, fast_dds.str());
    std::string digits;
    for (char c : name)
      if (c != '.') digits += c;
    EXPECT_EQ(detail::PrivateReplyTopic("path", prefix, ""), "cairn/path/reply/" + digits);
    EXPECT_EQ(detail::PrivateReplyTopic("path", prefix, "alice"), "cairn/path/reply/alice/" + digits);
  }
  EXPECT_EQ(detail::PrivateReplyTopic("stewart_check", eprosima::fastrtps::rtps::GuidPrefix_t(), ""),
            "cairn/stewart_check/reply/000000000000000000000000");
}

// Under DDS Security a client's topics carry its certificate's common name, read from the subject
// as Fast DDS's identity token spells it ("/O=Cairn/CN=alice"), as RFC 2253 does
// ("CN=alice,O=Cairn") and as Cyclone DDS may; anything but a plain name gives none.
TEST(ReplyTopics, TheCommonNameOfACertificateSubject) {
  EXPECT_EQ(detail::CommonNameIn("/O=Cairn/CN=alice"), "alice");
  EXPECT_EQ(detail::CommonNameIn("CN=alice,O=Cairn"), "alice");
  EXPECT_EQ(detail::CommonNameIn("O=Cairn, CN=vehicle-7"), "vehicle-7");
  EXPECT_EQ(detail::CommonNameIn("/O=Cairn/CN=a_b+SN=x"), "a_b");
  EXPECT_EQ(detail::CommonNameIn("/O=Cairn"), "");
  EXPECT_EQ(detail::CommonNameIn("/O=XCN=alice"), "");  // not an attribute of its own
  EXPECT_EQ(detail::CommonNameIn("/CN=\\/m2_peer"), "");  // a ROS 2 enclave name: not plain
  EXPECT_EQ(detail::CommonNameIn("/CN=a*b"), "");           // would be a pattern in a grant
  EXPECT_EQ(detail::CommonNameIn("/CN=" + std::string(65, 'a')), "");
}

}  // namespace
}  // namespace cairn::services
