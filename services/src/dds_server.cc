#include "cairn/services/dds_server.h"

#include <fastdds/dds/domain/DomainParticipantFactory.hpp>
#include <fastdds/dds/publisher/DataWriter.hpp>
#include <fastdds/dds/publisher/Publisher.hpp>
#include <fastdds/dds/subscriber/DataReader.hpp>
#include <fastdds/dds/subscriber/DataReaderListener.hpp>
#include <fastdds/dds/subscriber/SampleInfo.hpp>
#include <fastdds/dds/subscriber/Subscriber.hpp>
#include <fastdds/dds/topic/Topic.hpp>
#include <fastdds/dds/topic/TypeSupport.hpp>

#include <atomic>
#include <condition_variable>
#include <deque>
#include <mutex>
#include <spdlog/spdlog.h>
#include <thread>

#include "cairn/services/path_handler.h"
#include "detail/dds_common.h"

namespace cairn::services {

namespace dds = eprosima::fastdds::dds;

struct DdsServer::Impl : public dds::DataReaderListener {
  Impl(const ServerOptions& o, World& w) : options(o), world(w) {}
  ~Impl() override { Shutdown(); }

  bool Init(std::string* error) {
    auto* factory = dds::DomainParticipantFactory::get_instance();
    DdsConfig config = options.dds;
    config.participant_name = "cairnd";
    participant = factory->create_participant(config.domain_id, detail::MakeParticipantQos(config));
    if (!participant) {
      *error = "cannot create DDS participant on domain " + std::to_string(config.domain_id);
      return false;
    }
    request_type.register_type(participant);
    reply_type.register_type(participant);
    craters_type.register_type(participant);
    request_topic = participant->create_topic(kPathRequestTopic, request_type.get_type_name(),
                                              dds::TOPIC_QOS_DEFAULT);
    reply_topic = participant->create_topic(kPathReplyTopic, reply_type.get_type_name(),
                                            dds::TOPIC_QOS_DEFAULT);
    craters_topic = participant->create_topic(kCratersTopic, craters_type.get_type_name(),
                                              dds::TOPIC_QOS_DEFAULT);
    publisher = participant->create_publisher(dds::PUBLISHER_QOS_DEFAULT);
    subscriber = participant->create_subscriber(dds::SUBSCRIBER_QOS_DEFAULT);
    if (!request_topic || !reply_topic || !craters_topic || !publisher || !subscriber) {
      *error = "cannot create DDS topics";
      return false;
    }
    reply_writer = publisher->create_datawriter(reply_topic, detail::RequestReplyWriterQos());
    craters_writer = publisher->create_datawriter(craters_topic, detail::WorldStateWriterQos());
    for (int i = 0; i < std::max(1, options.worker_threads); ++i)
      workers.emplace_back([this] { WorkLoop(); });
    request_reader =
        subscriber->create_datareader(request_topic, detail::RequestReplyReaderQos(), this);
    craters_reader =
        subscriber->create_datareader(craters_topic, detail::WorldStateReaderQos(), this);
    if (!reply_writer || !craters_writer || !request_reader || !craters_reader) {
      *error = "cannot create DDS readers/writers";
      return false;
    }
    return true;
  }

  void on_data_available(dds::DataReader* reader) override {
    dds::SampleInfo info;
    if (reader == request_reader) {
      proto::PathRequest sample;
      while (reader->take_next_sample(&sample, &info) == ReturnCode_t::RETCODE_OK) {
        if (!info.valid_data) continue;
        std::lock_guard<std::mutex> lock(mutex);
        queue.push_back(std::move(sample));
        cv.notify_one();
      }
    } else if (reader == craters_reader) {
      proto::CraterSet sample;
      while (reader->take_next_sample(&sample, &info) == ReturnCode_t::RETCODE_OK) {
        if (!info.valid_data) continue;
        const bool own = info.publication_handle == craters_writer->get_instance_handle();
        if (own || sample.world_id() != options.world_id) continue;
        if (sample.version() == world.version()) continue;
        auto error = world.SetCraters(detail::FromIdl(sample.craters()), sample.version());
        if (error) {
          spdlog::error("rejected crater set version {} for world '{}': {}", sample.version(),
                        sample.world_id(), *error);
          continue;
        }
        spdlog::info("crater set version {} installed ({} craters)", sample.version(),
                     sample.craters().size());
        PublishWorldCraters();  // keep the state alive for late joiners after the sender leaves
      }
    }
  }

  void WorkLoop() {
    for (;;) {
      proto::PathRequest sample;
      {
        std::unique_lock<std::mutex> lock(mutex);
        cv.wait(lock, [this] { return stopping || !queue.empty(); });
        if (stopping) return;
        sample = std::move(queue.front());
        queue.pop_front();
      }
      const PathReplyMsg reply = HandlePath(detail::FromIdl(sample), world);
      proto::PathReply idl = detail::ToIdl(reply);
      if (!reply_writer->write(&idl)) spdlog::warn("failed to write reply for id '{}'", reply.id);
      served.fetch_add(1);
      spdlog::debug("path '{}' -> {}", reply.id, planning::ToString(reply.status));
    }
  }

  bool PublishWorldCraters() {
    std::lock_guard<std::mutex> lock(publish_mutex);
    proto::CraterSet set;
    set.world_id(options.world_id);
    set.version(world.version());
    set.craters(detail::ToIdl(world.craters()));
    return craters_writer && craters_writer->write(&set);
  }

  void Shutdown() {
    {
      std::lock_guard<std::mutex> lock(mutex);
      if (stopped) return;
      stopping = true;
      stopped = true;
    }
    cv.notify_all();
    if (participant) {
      // Readers first, so no listener callback runs while the rest goes away.
      if (request_reader) subscriber->delete_datareader(request_reader);
      if (craters_reader) subscriber->delete_datareader(craters_reader);
      request_reader = craters_reader = nullptr;
    }
    for (auto& t : workers) t.join();
    workers.clear();
    if (participant) {
      participant->delete_contained_entities();
      dds::DomainParticipantFactory::get_instance()->delete_participant(participant);
      participant = nullptr;
    }
  }

  ServerOptions options;
  World& world;
  dds::DomainParticipant* participant = nullptr;
  dds::TypeSupport request_type{new proto::PathRequestPubSubType()};
  dds::TypeSupport reply_type{new proto::PathReplyPubSubType()};
  dds::TypeSupport craters_type{new proto::CraterSetPubSubType()};
  dds::Topic* request_topic = nullptr;
  dds::Topic* reply_topic = nullptr;
  dds::Topic* craters_topic = nullptr;
  dds::Publisher* publisher = nullptr;
  dds::Subscriber* subscriber = nullptr;
  dds::DataWriter* reply_writer = nullptr;
  dds::DataWriter* craters_writer = nullptr;
  dds::DataReader* request_reader = nullptr;
  dds::DataReader* craters_reader = nullptr;

  std::mutex mutex, publish_mutex;
  std::condition_variable cv;
  std::deque<proto::PathRequest> queue;
  bool stopping = false, stopped = false;
  std::vector<std::thread> workers;
  std::atomic<uint64_t> served{0};
};

DdsServer::DdsServer(std::unique_ptr<Impl> impl) : impl_(std::move(impl)) {}
DdsServer::~DdsServer() { Stop(); }

std::unique_ptr<DdsServer> DdsServer::Start(const ServerOptions& options, World& world,
                                            std::string* error) {
  auto impl = std::make_unique<Impl>(options, world);
  if (!impl->Init(error)) return nullptr;
  return std::unique_ptr<DdsServer>(new DdsServer(std::move(impl)));
}

bool DdsServer::PublishWorldCraters() { return impl_->PublishWorldCraters(); }
void DdsServer::Stop() {
  if (impl_) impl_->Shutdown();
}
uint64_t DdsServer::requests_served() const { return impl_->served.load(); }

}  // namespace cairn::services
