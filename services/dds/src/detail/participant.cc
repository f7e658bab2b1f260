#include "detail/participant.h"

#include <fastdds/rtps/transport/UDPv4TransportDescriptor.h>
#include <fastdds/rtps/transport/shared_mem/SharedMemTransportDescriptor.h>
#include <fastrtps/utils/IPLocator.h>
#include <fastdds/dds/domain/DomainParticipantFactory.hpp>
#include <fastdds/dds/publisher/Publisher.hpp>
#include <fastdds/dds/subscriber/Subscriber.hpp>
#include <fastdds/dds/topic/Topic.hpp>

namespace cairn::services::detail {

namespace dds = eprosima::fastdds::dds;
using eprosima::fastrtps::rtps::IPLocator;
using eprosima::fastrtps::rtps::Locator_t;

namespace {
Locator_t Udp4(const std::string& address, uint32_t port = 0) {
  Locator_t locator;
  locator.kind = LOCATOR_KIND_UDPv4;
  IPLocator::setIPv4(locator, address);
  locator.port = port;
  return locator;
}
}  // namespace

dds::DomainParticipantQos MakeParticipantQos(const DdsConfig& config) {
  dds::DomainParticipantQos qos = dds::PARTICIPANT_QOS_DEFAULT;
  qos.name(config.participant_name);
  if (config.profile == TransportProfile::kDeployment) {
    for (const auto& peer : config.initial_peers)
      qos.wire_protocol().builtin.initialPeersList.push_back(Udp4(peer));
    return qos;  // Fast DDS defaults: all interfaces, multicast SPDP.
  }
  // Loopback profile: nothing may leave this machine.
  qos.transport().use_builtin_transports = false;
  auto udp = std::make_shared<eprosima::fastdds::rtps::UDPv4TransportDescriptor>();
  udp->interfaceWhiteList.emplace_back("127.0.0.1");
  udp->maxInitialPeersRange = static_cast<uint32_t>(config.max_initial_peers_range);
  qos.transport().user_transports.push_back(udp);
  if (config.shared_memory)
    qos.transport().user_transports.push_back(
        std::make_shared<eprosima::fastdds::rtps::SharedMemTransportDescriptor>());
  auto& builtin = qos.wire_protocol().builtin;
  builtin.metatrafficMulticastLocatorList.clear();
  builtin.metatrafficUnicastLocatorList.clear();
  builtin.metatrafficUnicastLocatorList.push_back(Udp4("127.0.0.1"));
  builtin.initialPeersList.clear();
  builtin.initialPeersList.push_back(Udp4("127.0.0.1"));
  qos.wire_protocol().default_multicast_locator_list.clear();
  // Faster settling for short-lived CLI clients.
  builtin.discovery_config.initial_announcements.count = 5;
  builtin.discovery_config.initial_announcements.period = {0, 100000000};
  return qos;
}

dds::DataWriterQos RequestReplyWriterQos() {
  dds::DataWriterQos qos = dds::DATAWRITER_QOS_DEFAULT;
  qos.reliability().kind = dds::RELIABLE_RELIABILITY_QOS;
  qos.durability().kind = dds::VOLATILE_DURABILITY_QOS;
  qos.history().kind = dds::KEEP_LAST_HISTORY_QOS;
  qos.history().depth = 64;
  qos.publish_mode().kind = dds::SYNCHRONOUS_PUBLISH_MODE;  // lowest latency; 2.x fragments too
  return qos;
}

dds::DataReaderQos RequestReplyReaderQos() {
  dds::DataReaderQos qos = dds::DATAREADER_QOS_DEFAULT;
  qos.reliability().kind = dds::RELIABLE_RELIABILITY_QOS;
  qos.durability().kind = dds::VOLATILE_DURABILITY_QOS;
  qos.history().kind = dds::KEEP_LAST_HISTORY_QOS;
  qos.history().depth = 256;
  return qos;
}

dds::DataWriterQos WorldStateWriterQos() {
  dds::DataWriterQos qos = dds::DATAWRITER_QOS_DEFAULT;
  qos.reliability().kind = dds::RELIABLE_RELIABILITY_QOS;
  qos.durability().kind = dds::TRANSIENT_LOCAL_DURABILITY_QOS;
  qos.history().kind = dds::KEEP_LAST_HISTORY_QOS;
  qos.history().depth = 1;
  qos.publish_mode().kind = dds::ASYNCHRONOUS_PUBLISH_MODE;
  return qos;
}

dds::DataReaderQos WorldStateReaderQos() {
  dds::DataReaderQos qos = dds::DATAREADER_QOS_DEFAULT;
  qos.reliability().kind = dds::RELIABLE_RELIABILITY_QOS;
  qos.durability().kind = dds::TRANSIENT_LOCAL_DURABILITY_QOS;
  qos.history().kind = dds::KEEP_LAST_HISTORY_QOS;
  qos.history().depth = 1;
  return qos;
}

bool CreateParticipant(const DdsConfig& config, dds::TypeSupport& craters_type, ParticipantParts* out,
                       std::string* error) {
  out->participant =
      dds::DomainParticipantFactory::get_instance()->create_participant(config.domain_id, MakeParticipantQos(config));
  if (!out->participant) {
    *error = "cannot create DDS participant on domain " + std::to_string(config.domain_id);
    return false;
  }
  out->publisher = out->participant->create_publisher(dds::PUBLISHER_QOS_DEFAULT);
  out->subscriber = out->participant->create_subscriber(dds::SUBSCRIBER_QOS_DEFAULT);
  craters_type.register_type(out->participant);
  out->craters_topic =
      out->participant->create_topic(kCratersTopic, craters_type.get_type_name(), dds::TOPIC_QOS_DEFAULT);
  if (!out->publisher || !out->subscriber || !out->craters_topic) {
    *error = "cannot create DDS publisher/subscriber/topics";
    return false;
  }
  return true;
}

QueryTopics CreateQueryTopics(dds::DomainParticipant* participant, const std::string& query,
                              dds::TypeSupport& request_type, dds::TypeSupport& reply_type) {
  request_type.register_type(participant);
  reply_type.register_type(participant);
  return {participant->create_topic("cairn/" + query + "/request", request_type.get_type_name(), dds::TOPIC_QOS_DEFAULT),
          participant->create_topic("cairn/" + query + "/reply", reply_type.get_type_name(), dds::TOPIC_QOS_DEFAULT)};
}

}  // namespace cairn::services::detail
