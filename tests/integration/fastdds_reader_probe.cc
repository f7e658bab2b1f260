// Tries to read a topic as a DDS Security participant would, with Fast DDS directly (its builtin
// plugins and nothing of Cairn's but the generated PathReply type): whether access control lets
// this participant make a reader of the topic, and if it does, how many samples it reads.
//
//   fastdds_reader_probe DOMAIN PARTICIPANT_DIR TOPIC SECONDS
//     PARTICIPANT_DIR: a folder `cairn security add` made (DIR/NAME). Reads until the first
//     samples have come (and half a second more) or SECONDS have passed; prints one line, exit 0:
//       reader of TOPIC made; N samples in S s
//     or exit 3: "refused: ..." when the participant's permissions do not allow the reader (Fast DDS's
//     access control: create_topic or create_datareader returns null).
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <string>
#include <thread>

#include <fastdds/dds/domain/DomainParticipant.hpp>
#include <fastdds/dds/domain/DomainParticipantFactory.hpp>
#include <fastdds/dds/subscriber/DataReader.hpp>
#include <fastdds/dds/subscriber/SampleInfo.hpp>
#include <fastdds/dds/subscriber/Subscriber.hpp>
#include <fastdds/dds/subscriber/qos/DataReaderQos.hpp>
#include <fastdds/dds/topic/Topic.hpp>

#include "cairn/proto/cairnPubSubTypes.h"
#include "integration/fastdds_security.h"

namespace fdds = eprosima::fastdds::dds;

int main(int argc, char** argv) {
  if (argc != 5) {
    std::fprintf(stderr, "usage: fastdds_reader_probe DOMAIN PARTICIPANT_DIR TOPIC SECONDS\n");
    return 1;
  }
  const int domain = std::atoi(argv[1]);
  const std::string topic_name = argv[3];
  const int seconds = std::atoi(argv[4]);
  fdds::DomainParticipantQos qos = fdds::PARTICIPANT_QOS_DEFAULT;
  cairn::testing::UseBuiltinSecurity(argv[2], &qos);
  auto* factory = fdds::DomainParticipantFactory::get_instance();
  fdds::DomainParticipant* participant = factory->create_participant(domain, qos);
  if (!participant) {
    std::fprintf(stderr, "fastdds_reader_probe: cannot create a participant with %s\n", argv[2]);
    return 1;
  }
  fdds::TypeSupport type(new cairn::proto::PathReplyPubSubType());
  type.register_type(participant);
  fdds::Subscriber* subscriber = participant->create_subscriber(fdds::SUBSCRIBER_QOS_DEFAULT);
  fdds::Topic* topic = participant->create_topic(topic_name, type.get_type_name(), fdds::TOPIC_QOS_DEFAULT);
  fdds::DataReaderQos reader_qos = fdds::DATAREADER_QOS_DEFAULT;
  reader_qos.reliability().kind = fdds::RELIABLE_RELIABILITY_QOS;
  fdds::DataReader* reader = topic ? subscriber->create_datareader(topic, reader_qos) : nullptr;
  int code = 0;
  if (!reader) {
    std::printf("refused: no reader of %s (%s)\n", topic_name.c_str(),
                topic ? "create_datareader refused" : "create_topic refused");
    code = 3;
  } else {
    int samples = 0;
    const auto start = std::chrono::steady_clock::now();
    auto end = start + std::chrono::seconds(seconds);
    while (std::chrono::steady_clock::now() < end) {
      cairn::proto::PathReply reply;
      fdds::SampleInfo info;
      const int before = samples;
      while (reader->take_next_sample(&reply, &info) == eprosima::fastrtps::types::ReturnCode_t::RETCODE_OK)
        samples += info.valid_data ? 1 : 0;
      if (before == 0 && samples > 0) end = std::min(end, std::chrono::steady_clock::now() + std::chrono::milliseconds(500));
      std::this_thread::sleep_for(std::chrono::milliseconds(20));
    }
    std::printf("reader of %s made; %d samples in %.1f s\n", topic_name.c_str(), samples,
                std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count());
  }
  participant->delete_contained_entities();
  factory->delete_participant(participant);
  return code;
}
