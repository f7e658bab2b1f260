#pragma once
// Internal: Fast DDS participant and QoS set-up (docs/design.md, "DDS profiles").
#include <fastdds/dds/domain/DomainParticipant.hpp>
#include <fastdds/dds/domain/qos/DomainParticipantQos.hpp>
#include <fastdds/dds/publisher/qos/DataWriterQos.hpp>
#include <fastdds/dds/subscriber/DataReader.hpp>
#include <fastdds/dds/subscriber/DataReaderListener.hpp>
#include <fastdds/dds/subscriber/Subscriber.hpp>
#include <fastdds/dds/subscriber/SampleInfo.hpp>
#include <fastdds/dds/subscriber/qos/DataReaderQos.hpp>
#include <fastdds/dds/topic/TypeSupport.hpp>
#include <fastdds/rtps/common/GuidPrefix_t.hpp>

#include <string>
#include <type_traits>

#include "cairn/common/result.h"
#include "cairn/services/dds_config.h"

namespace cairn::services::detail {

eprosima::fastdds::dds::DomainParticipantQos MakeParticipantQos(const DdsConfig& config);

/// What the server and every client start with: a participant under `config`'s profile, one
/// publisher, one subscriber and the crater-set topic. False (with the reason) if any is missing.
/// Takes every sample waiting on `reader`, in order, calling f(sample) — or f(sample, info) when
/// f wants the sample's identity or publisher — for each valid one.
template <typename Idl, typename F>
void TakeEach(eprosima::fastdds::dds::DataReader* reader, F&& f) {
  Idl sample;
  eprosima::fastdds::dds::SampleInfo info;
  while (reader->take_next_sample(&sample, &info) == ReturnCode_t::RETCODE_OK) {
    if (!info.valid_data) continue;
    if constexpr (std::is_invocable_v<F&, const Idl&, const eprosima::fastdds::dds::SampleInfo&>) f(sample, info);
    else f(sample);
  }
}

// What every Cairn participant has (cairnd's and the client's Impl derive from it).
struct ParticipantParts {
  eprosima::fastdds::dds::DomainParticipant* participant = nullptr;
  eprosima::fastdds::dds::Publisher* publisher = nullptr;
  eprosima::fastdds::dds::Subscriber* subscriber = nullptr;
  eprosima::fastdds::dds::Topic* craters_topic = nullptr;
};
Status CreateParticipant(const DdsConfig& config, eprosima::fastdds::dds::TypeSupport& craters_type,
                       ParticipantParts* out);

/// A query's topic pair cairn/<query>/{request,reply}, both types registered first; nulls when
/// the participant refuses either.
struct QueryTopics {
  eprosima::fastdds::dds::Topic* request = nullptr;
  eprosima::fastdds::dds::Topic* reply = nullptr;
};
QueryTopics CreateQueryTopics(eprosima::fastdds::dds::DomainParticipant* participant, const std::string& query,
                              eprosima::fastdds::dds::TypeSupport& request_type,
                              eprosima::fastdds::dds::TypeSupport& reply_type);

/// A client's own reply topic of `query`: cairn/<query>/reply/[<identity>/]<the client
/// participant's GUID prefix as 24 hex digits>. cairnd writes a client's replies there, so each
/// reply reaches only the client that asked (docs/design.md, "Reply topics"). Under DDS Security
/// `identity` is the common name of the client's certificate, and each participant's permissions
/// grant it only cairn/*/reply/<its name>/* (docs/security.md, "Operators kept apart").
std::string PrivateReplyTopic(const std::string& query, const eprosima::fastrtps::rtps::GuidPrefix_t& client,
                              const std::string& identity);
/// A GUID prefix as hex digit pairs, `separator` between them (Fast DDS prints them with '.';
/// 0: none).
std::string PrefixDigits(const eprosima::fastrtps::rtps::GuidPrefix_t& prefix, char separator);
/// `shared_topic`/[<identity>/]<the client's GUID prefix as 24 hex digits>: a client's own topic
/// beside a shared one (replies: PrivateReplyTopic; sensor acknowledgements:
/// cairn/sensors/ack/[<identity>/]<prefix>).
std::string ClientTopicName(const std::string& shared_topic, const eprosima::fastrtps::rtps::GuidPrefix_t& client,
                            const std::string& identity);
/// The common name (CN) in a certificate subject ("/O=Cairn/CN=operator" or "CN=operator,O=Cairn"),
/// if it is 1-64 of [A-Za-z0-9_-] (the names `cairn security add` issues); else "".
std::string CommonNameIn(const std::string& subject);
/// The common name of the certificate a remote participant announced (DDS Security's identity
/// token), or "" (no security, another kind of name, a participant not discovered).
std::string IdentityOf(const eprosima::fastrtps::rtps::GuidPrefix_t& prefix);
/// This participant's own: the common name of config.security's cert.pem, or "".
std::string OwnIdentity(const DdsConfig& config);

/// A reader of topic `name` (type `type_name`, registered), made with the topic; null, and no
/// topic left behind, when the participant refuses either (DDS access control).
eprosima::fastdds::dds::DataReader* CreateReaderOfNewTopic(eprosima::fastdds::dds::DomainParticipant* participant,
                                                           eprosima::fastdds::dds::Subscriber* subscriber,
                                                           const std::string& name, const std::string& type_name,
                                                           const eprosima::fastdds::dds::DataReaderQos& qos,
                                                           eprosima::fastdds::dds::DataReaderListener* listener);

/// How many samples a sensor stream's endpoints keep (sensor samples, their acknowledgements,
/// track points): a writer may run this far ahead of cairnd before it overwrites an unsent one.
constexpr int32_t kSensorStreamDepth = 1000;

/// Reliable, volatile request/reply endpoints.
eprosima::fastdds::dds::DataWriterQos RequestReplyWriterQos();
eprosima::fastdds::dds::DataReaderQos RequestReplyReaderQos();
/// Reliable, transient-local, one sample per key.
eprosima::fastdds::dds::DataWriterQos WorldStateWriterQos();
eprosima::fastdds::dds::DataReaderQos WorldStateReaderQos();

}  // namespace cairn::services::detail
