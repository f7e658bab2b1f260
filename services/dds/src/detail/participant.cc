#include "detail/participant.h"

#include <algorithm>
#include <map>
#include <mutex>
#include <filesystem>
#include <sstream>

#include <spdlog/spdlog.h>

#include "cairn/services/dds_security.h"

#include <fastdds/rtps/attributes/ServerAttributes.h>
#include <fastdds/rtps/common/Token.h>
#include <fastdds/dds/log/Log.hpp>
#include <fastdds/dds/log/StdoutErrConsumer.hpp>
#include <fastdds/rtps/transport/UDPv4TransportDescriptor.h>
#include <fastdds/rtps/transport/shared_mem/SharedMemTransportDescriptor.h>
#include <fastrtps/utils/IPLocator.h>
#include <fastrtps/xmlparser/XMLProfileManager.h>
#include <fastdds/dds/domain/DomainParticipantFactory.hpp>
#include <fastdds/dds/publisher/qos/PublisherQos.hpp>
#include <fastdds/dds/subscriber/qos/SubscriberQos.hpp>
#include <fastdds/dds/domain/DomainParticipantListener.hpp>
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

namespace {
// Fast DDS's builtin security plugins, configured through participant properties.
void AddSecurity(const std::string& dir, dds::DomainParticipantQos* qos) {
  const SecurityFiles f = SecurityFilesIn(std::filesystem::absolute(dir).string());
  auto& p = qos->properties().properties();
  const auto file = [](const std::string& path) { return "file://" + path; };  // Fast DDS: "file://" + path
  p.emplace_back("dds.sec.auth.plugin", "builtin.PKI-DH");
  p.emplace_back("dds.sec.auth.builtin.PKI-DH.identity_ca", file(f.identity_ca));
  p.emplace_back("dds.sec.auth.builtin.PKI-DH.identity_certificate", file(f.certificate));
  p.emplace_back("dds.sec.auth.builtin.PKI-DH.private_key", file(f.private_key));
  p.emplace_back("dds.sec.access.plugin", "builtin.Access-Permissions");
  p.emplace_back("dds.sec.access.builtin.Access-Permissions.permissions_ca", file(f.permissions_ca));
  p.emplace_back("dds.sec.access.builtin.Access-Permissions.governance", file(f.governance));
  p.emplace_back("dds.sec.access.builtin.Access-Permissions.permissions", file(f.permissions));
  p.emplace_back("dds.sec.crypto.plugin", "builtin.AES-GCM-GMAC");
}
// The common names remote participants' certificates carry (DDS Security), by GUID prefix: the
// identity token PKI-DH announces (property dds.cert.sn, the certificate's subject), kept while the
// participant is known. The token itself is not proof; the handshake that follows proves the
// certificate. A participant that announced another's name gains nothing: replies named for it go
// to topics only that name's readers may read (docs/security.md, "Operators kept apart").
std::mutex identities_mutex;
std::map<eprosima::fastrtps::rtps::GuidPrefix_t, std::string> identities;

void RecordIdentity(const eprosima::fastrtps::rtps::ParticipantDiscoveryInfo& info) {
  using Status = eprosima::fastrtps::rtps::ParticipantDiscoveryInfo::DISCOVERY_STATUS;
  const auto& prefix = info.info.m_guid.guidPrefix;
  std::lock_guard<std::mutex> lock(identities_mutex);
  if (info.status == Status::REMOVED_PARTICIPANT || info.status == Status::DROPPED_PARTICIPANT) {
    identities.erase(prefix);
    return;
  }
  const std::string* subject =
      eprosima::fastrtps::rtps::DataHolderHelper::find_property_value(info.info.identity_token_, "dds.cert.sn");
  const std::string name = subject ? CommonNameIn(*subject) : std::string();
  if (!name.empty()) identities[prefix] = name;
}

// A client's reader of its own topic names it too: cairn/.../<name>/<its GUID prefix in hex>.
// That is how a participant whose identity token carries no subject is named (Cyclone DDS 0.10's
// carries none). It can be believed: the client's own access control let it make that reader, and
// cairnd's matches it only if the client's permissions, which the handshake proved, grant it.
void RecordIdentity(const eprosima::fastrtps::rtps::ReaderDiscoveryInfo& info) {
  if (info.status != eprosima::fastrtps::rtps::ReaderDiscoveryInfo::DISCOVERED_READER) return;
  const std::string topic = info.info.topicName().to_string();
  const auto& prefix = info.info.guid().guidPrefix;
  const std::string own = "/" + PrefixDigits(prefix, 0);
  if (topic.rfind("cairn/", 0) != 0 || topic.size() <= own.size() ||
      topic.compare(topic.size() - own.size(), own.size(), own) != 0)
    return;
  const std::string rest = topic.substr(0, topic.size() - own.size());  // cairn/path/reply/NAME
  const size_t slash = rest.rfind('/');
  const std::string name = rest.substr(slash + 1), kind = rest.substr(0, slash);
  const bool reply = kind.size() > 6 && kind.compare(kind.size() - 6, 6, "/reply") == 0;
  if (!IsParticipantName(name) || (!reply && kind != "cairn/sensors/ack")) return;
  std::lock_guard<std::mutex> lock(identities_mutex);
  identities.emplace(prefix, name);
}

// With DDS Security on, every remote participant's authentication is logged: a failed one is the
// trace an intruder leaves (the builtin plugins log it only below Fast DDS's default verbosity).
// At debug level, also which participants come and go.
class ParticipantLog : public dds::DomainParticipantListener {
 public:
  void onParticipantAuthentication(dds::DomainParticipant*,
                                   eprosima::fastrtps::rtps::ParticipantAuthenticationInfo&& info) override {
    std::ostringstream guid;
    guid << info.guid;
    if (info.status == eprosima::fastrtps::rtps::ParticipantAuthenticationInfo::AUTHORIZED_PARTICIPANT)
      spdlog::info("DDS security: participant {} authenticated", guid.str());
    else
      spdlog::warn("DDS security: participant {} failed authentication (no valid certificate of this CA)", guid.str());
  }
  // cairnd --log-level debug, CAIRN_LOG_LEVEL=debug: the first thing to know when a client and
  // cairnd do not find each other.
  void on_subscriber_discovery(dds::DomainParticipant*, eprosima::fastrtps::rtps::ReaderDiscoveryInfo&& info) override {
    RecordIdentity(info);
  }
  void on_participant_discovery(dds::DomainParticipant*,
                                eprosima::fastrtps::rtps::ParticipantDiscoveryInfo&& info) override {
    using Status = eprosima::fastrtps::rtps::ParticipantDiscoveryInfo::DISCOVERY_STATUS;
    RecordIdentity(info);
    if (!spdlog::should_log(spdlog::level::debug) || info.status == Status::CHANGED_QOS_PARTICIPANT) return;
    const char* what = info.status == Status::DISCOVERED_PARTICIPANT ? "discovered"
                       : info.status == Status::REMOVED_PARTICIPANT ? "removed"
                       : info.status == Status::DROPPED_PARTICIPANT ? "dropped (lease expired)"
                                                                    : "ignored";
    std::ostringstream guid;
    guid << info.info.m_guid.guidPrefix;
    spdlog::debug("DDS participant {} {}", guid.str(), what);
  }
};
ParticipantLog participant_log;

}  // namespace

dds::DomainParticipantQos MakeParticipantQos(const DdsConfig& config) {
  dds::DomainParticipantQos qos = dds::PARTICIPANT_QOS_DEFAULT;
  qos.name(config.participant_name);
  if (!config.security.empty()) AddSecurity(config.security, &qos);
  if (config.profile == TransportProfile::kDeployment) {
    if (!config.initial_peers.empty()) {
      // Unicast discovery only: announcements go to the peers' well-known ports, this
      // participant listens on its interfaces' unicast ports, no multicast locator at all.
      auto& builtin = qos.wire_protocol().builtin;
      for (const auto& peer : config.initial_peers) builtin.initialPeersList.push_back(Udp4(peer));
      builtin.metatrafficMulticastLocatorList.clear();
      builtin.metatrafficUnicastLocatorList.clear();
      if (config.interfaces.empty()) builtin.metatrafficUnicastLocatorList.push_back(Udp4("0.0.0.0"));
      for (const auto& address : config.interfaces) builtin.metatrafficUnicastLocatorList.push_back(Udp4(address));
      qos.wire_protocol().default_multicast_locator_list.clear();
    }
    if (!config.interfaces.empty() || config.udp_max_message_size > 0) {
      // Only the named interfaces (or all), over UDP (shared memory would join processes of this
      // host whatever their network, e.g. the test hosts' namespaces).
      qos.transport().use_builtin_transports = false;
      auto udp = std::make_shared<eprosima::fastdds::rtps::UDPv4TransportDescriptor>();
      for (const auto& address : config.interfaces) udp->interfaceWhiteList.emplace_back(address);
      if (config.udp_max_message_size > 0) udp->maxMessageSize = static_cast<uint32_t>(config.udp_max_message_size);
      qos.transport().user_transports.push_back(udp);
    }
    if (!config.discovery_servers.empty()) {
      // Client of the discovery servers: no multicast discovery; server i has Fast DDS's default
      // prefix of id i (what `fastdds discovery -i i` uses).
      auto& discovery = qos.wire_protocol().builtin.discovery_config;
      discovery.discoveryProtocol = eprosima::fastrtps::rtps::DiscoveryProtocol_t::CLIENT;
      for (size_t i = 0; i < config.discovery_servers.size(); ++i) {
        const std::string& entry = config.discovery_servers[i];
        const auto at = entry.find('@');
        const std::string address = at == std::string::npos ? entry : entry.substr(at + 1);
        const auto colon = address.rfind(':');
        eprosima::fastrtps::rtps::RemoteServerAttributes server;
        if (at == std::string::npos) {
          eprosima::fastrtps::rtps::get_server_client_default_guidPrefix(static_cast<int>(i), server.guidPrefix);
        } else if (const auto prefix = ParseGuidPrefix(entry.substr(0, at))) {  // checked by CheckDiscoveryServer
          std::copy(prefix->begin(), prefix->end(), server.guidPrefix.value);
        }
        server.metatrafficUnicastLocatorList.push_back(
            Udp4(address.substr(0, colon), static_cast<uint32_t>(std::stoul(address.substr(colon + 1)))));
        discovery.m_DiscoveryServers.push_back(server);
      }
    }
    return qos;  // Fast DDS defaults otherwise: all interfaces, multicast SPDP.
  }
  // Loopback profile: nothing may leave this machine.
  qos.transport().use_builtin_transports = false;
  auto udp = std::make_shared<eprosima::fastdds::rtps::UDPv4TransportDescriptor>();
  udp->interfaceWhiteList.emplace_back("127.0.0.1");
  udp->maxInitialPeersRange = static_cast<uint32_t>(config.max_initial_peers_range);
  if (config.udp_max_message_size > 0) udp->maxMessageSize = static_cast<uint32_t>(config.udp_max_message_size);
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

namespace {
// Reliable, keep-last `depth`, with the given durability: what every Cairn endpoint shares.
template <typename Qos>
Qos Reliable(Qos qos, dds::DurabilityQosPolicyKind durability, int32_t depth) {
  qos.reliability().kind = dds::RELIABLE_RELIABILITY_QOS;
  qos.durability().kind = durability;
  qos.history().kind = dds::KEEP_LAST_HISTORY_QOS;
  qos.history().depth = depth;
  return qos;
}
}  // namespace

dds::DataWriterQos RequestReplyWriterQos() {
  dds::DataWriterQos qos = Reliable(dds::DATAWRITER_QOS_DEFAULT, dds::VOLATILE_DURABILITY_QOS, 64);
  qos.publish_mode().kind = dds::SYNCHRONOUS_PUBLISH_MODE;  // lowest latency; 2.x fragments too
  // A lost sample is repaired after the next heartbeat: Fast DDS's default period (3 s) stalls an
  // acknowledged stream for seconds per loss on a lossy link; 100 ms costs a few small packets.
  qos.reliable_writer_qos().times.heartbeatPeriod = {0, 100000000};
  return qos;
}

dds::DataReaderQos RequestReplyReaderQos() {
  return Reliable(dds::DATAREADER_QOS_DEFAULT, dds::VOLATILE_DURABILITY_QOS, 256);
}

dds::DataWriterQos WorldStateWriterQos() {
  dds::DataWriterQos qos = Reliable(dds::DATAWRITER_QOS_DEFAULT, dds::TRANSIENT_LOCAL_DURABILITY_QOS, 1);
  qos.publish_mode().kind = dds::ASYNCHRONOUS_PUBLISH_MODE;
  qos.reliable_writer_qos().times.heartbeatPeriod = {0, 100000000};  // as RequestReplyWriterQos: lossy links
  return qos;
}

dds::DataReaderQos WorldStateReaderQos() {
  return Reliable(dds::DATAREADER_QOS_DEFAULT, dds::TRANSIENT_LOCAL_DURABILITY_QOS, 1);
}

// Fast DDS's own log (access-control refusals, handshake errors, ...) goes to standard error, all of
// it: its default consumer printed errors on standard output, into the JSON that every `cairn
// --json` command prints there (seen as a JSONDecodeError in Security.cyclone under load).
void SendFastDdsLogToStderr() {
  static std::once_flag once;
  std::call_once(once, [] {
    auto to_stderr = std::make_unique<eprosima::fastdds::dds::StdoutErrConsumer>();
    to_stderr->stderr_threshold(eprosima::fastdds::dds::Log::Kind::Info);
    eprosima::fastdds::dds::Log::ClearConsumers();
    eprosima::fastdds::dds::Log::RegisterConsumer(std::move(to_stderr));
  });
}

Status CreateParticipant(const DdsConfig& config, dds::TypeSupport& craters_type, ParticipantParts* out) {
  SendFastDdsLogToStderr();
  if (!config.security.empty())
    if (Status e = CheckSecurityFiles(SecurityFilesIn(config.security), config.domain_id); !e.ok()) {
      return Error{"DDS security (" + config.security + "): " + e.message()};
    }
  // Endpoints of two participants in one process talk through SHM and UDP like any others, not
  // Fast DDS's intra-process shortcut: in 2.9 a participant deleting a reader can call into a
  // reader another participant of the process has just deleted (StatefulWriter::intraprocess_gap
  // through a null pointer, seen as a SIGSEGV in a test process that runs two clients; fixed
  // upstream in eProsima/Fast-DDS#5034, backported to 2.10 and later only). cairnd has one
  // participant, so this changes nothing for it.
  {
    eprosima::fastrtps::LibrarySettingsAttributes library;
    library.intraprocess_delivery = eprosima::fastrtps::INTRAPROCESS_OFF;
    eprosima::fastrtps::xmlparser::XMLProfileManager::library_settings(library);
  }
  out->participant = dds::DomainParticipantFactory::get_instance()->create_participant(
      config.domain_id, MakeParticipantQos(config), &participant_log,
      dds::StatusMask::none());
  if (!out->participant) {
    return Error{"cannot create DDS participant on domain " + std::to_string(config.domain_id) +
             (config.security.empty() ? "" : " (DDS security refused " + config.security + ": see the log above)")};
  }
  // Partitions (a shard of a sharded world, docs/scale.md): every endpoint of this participant
  // matches only endpoints that share one of them, so one client can address one shard.
  dds::PublisherQos publisher_qos = dds::PUBLISHER_QOS_DEFAULT;
  dds::SubscriberQos subscriber_qos = dds::SUBSCRIBER_QOS_DEFAULT;
  for (const auto& partition : config.partitions) {
    publisher_qos.partition().push_back(partition.c_str());
    subscriber_qos.partition().push_back(partition.c_str());
  }
  out->publisher = out->participant->create_publisher(publisher_qos);
  out->subscriber = out->participant->create_subscriber(subscriber_qos);
  craters_type.register_type(out->participant);
  out->craters_topic =
      out->participant->create_topic(kCratersTopic, craters_type.get_type_name(), dds::TOPIC_QOS_DEFAULT);
  if (!out->publisher || !out->subscriber || !out->craters_topic) {
    return Error{"cannot create DDS publisher/subscriber/topics"};
  }
  return Status();
}

QueryTopics CreateQueryTopics(dds::DomainParticipant* participant, const std::string& query,
                              dds::TypeSupport& request_type, dds::TypeSupport& reply_type) {
  request_type.register_type(participant);
  reply_type.register_type(participant);
  return {participant->create_topic("cairn/" + query + "/request", request_type.get_type_name(), dds::TOPIC_QOS_DEFAULT),
          participant->create_topic("cairn/" + query + "/reply", reply_type.get_type_name(), dds::TOPIC_QOS_DEFAULT)};
}

dds::DataReader* CreateReaderOfNewTopic(dds::DomainParticipant* participant, dds::Subscriber* subscriber,
                                        const std::string& name, const std::string& type_name,
                                        const dds::DataReaderQos& qos, dds::DataReaderListener* listener) {
  auto* topic = participant->create_topic(name, type_name, dds::TOPIC_QOS_DEFAULT);
  if (!topic) return nullptr;
  auto* reader = subscriber->create_datareader(topic, qos, listener);
  if (!reader) participant->delete_topic(topic);
  return reader;
}

std::string PrefixDigits(const eprosima::fastrtps::rtps::GuidPrefix_t& prefix, char separator) {
  static constexpr char kHex[] = "0123456789abcdef";
  std::string out;
  out.reserve(3 * eprosima::fastrtps::rtps::GuidPrefix_t::size);
  for (size_t i = 0; i < eprosima::fastrtps::rtps::GuidPrefix_t::size; ++i) {
    if (i > 0 && separator) out += separator;
    out += kHex[prefix.value[i] >> 4];
    out += kHex[prefix.value[i] & 15];
  }
  return out;
}

std::string ClientTopicName(const std::string& shared_topic, const eprosima::fastrtps::rtps::GuidPrefix_t& client,
                            const std::string& identity) {
  return shared_topic + "/" + (identity.empty() ? "" : identity + "/") + PrefixDigits(client, 0);
}

std::string PrivateReplyTopic(const std::string& query, const eprosima::fastrtps::rtps::GuidPrefix_t& client,
                              const std::string& identity) {
  return ClientTopicName("cairn/" + query + "/reply", client, identity);
}

std::string CommonNameIn(const std::string& subject) {
  // "/O=Cairn/CN=operator" (OpenSSL's one-line form, Fast DDS), "CN=operator,O=Cairn" (RFC 2253).
  for (size_t at = subject.find("CN="); at != std::string::npos; at = subject.find("CN=", at + 1)) {
    if (at > 0 && subject[at - 1] != '/' && subject[at - 1] != ',' && subject[at - 1] != ' ') continue;
    const size_t from = at + 3, end = subject.find_first_of("/,+", from);
    const std::string cn = subject.substr(from, end == std::string::npos ? std::string::npos : end - from);
    return IsParticipantName(cn) ? cn : std::string();
  }
  return "";
}

std::string IdentityOf(const eprosima::fastrtps::rtps::GuidPrefix_t& prefix) {
  std::lock_guard<std::mutex> lock(identities_mutex);
  auto it = identities.find(prefix);
  return it == identities.end() ? std::string() : it->second;
}

std::string OwnIdentity(const DdsConfig& config) {
  if (config.security.empty()) return "";
  auto subject = CertificateSubject(SecurityFilesIn(config.security).certificate);
  return subject ? CommonNameIn(*subject) : std::string();
}

}  // namespace cairn::services::detail
