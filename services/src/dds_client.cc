#include "cairn/services/dds_client.h"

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
#include <map>
#include <mutex>
#include <random>
#include <thread>
#include <unistd.h>

#include "detail/dds_common.h"

namespace cairn::services {

namespace dds = eprosima::fastdds::dds;
using Clock = std::chrono::steady_clock;

struct DdsClient::Impl : public dds::DataReaderListener {
  ~Impl() override {
    if (participant) {
      participant->delete_contained_entities();
      dds::DomainParticipantFactory::get_instance()->delete_participant(participant);
    }
  }

  bool Init(const DdsConfig& config, std::string* error) {
    participant = dds::DomainParticipantFactory::get_instance()->create_participant(
        config.domain_id, detail::MakeParticipantQos(config));
    if (!participant) {
      *error = "cannot create DDS participant on domain " + std::to_string(config.domain_id);
      return false;
    }
    request_type.register_type(participant);
    reply_type.register_type(participant);
    craters_type.register_type(participant);
    auto* req_topic = participant->create_topic(kPathRequestTopic, request_type.get_type_name(),
                                                dds::TOPIC_QOS_DEFAULT);
    auto* rep_topic = participant->create_topic(kPathReplyTopic, reply_type.get_type_name(),
                                                dds::TOPIC_QOS_DEFAULT);
    craters_topic = participant->create_topic(kCratersTopic, craters_type.get_type_name(),
                                              dds::TOPIC_QOS_DEFAULT);
    publisher = participant->create_publisher(dds::PUBLISHER_QOS_DEFAULT);
    subscriber = participant->create_subscriber(dds::SUBSCRIBER_QOS_DEFAULT);
    if (!req_topic || !rep_topic || !craters_topic || !publisher || !subscriber) {
      *error = "cannot create DDS topics";
      return false;
    }
    request_writer = publisher->create_datawriter(req_topic, detail::RequestReplyWriterQos());
    reply_reader = subscriber->create_datareader(rep_topic, detail::RequestReplyReaderQos(), this);
    if (!request_writer || !reply_reader) {
      *error = "cannot create DDS endpoints";
      return false;
    }
    std::random_device rd;
    id_prefix = "c" + std::to_string(getpid()) + "-" + std::to_string(rd() % 1000000) + "-";
    return true;
  }

  void on_data_available(dds::DataReader* reader) override {
    dds::SampleInfo info;
    if (reader == reply_reader) {
      proto::PathReply sample;
      while (reader->take_next_sample(&sample, &info) == ReturnCode_t::RETCODE_OK) {
        if (!info.valid_data) continue;
        std::lock_guard<std::mutex> lock(mutex);
        if (pending.count(sample.id())) replies[sample.id()] = detail::FromIdl(sample);
        cv.notify_all();
      }
    } else if (reader == craters_reader) {
      proto::CraterSet sample;
      while (reader->take_next_sample(&sample, &info) == ReturnCode_t::RETCODE_OK) {
        if (!info.valid_data) continue;
        std::lock_guard<std::mutex> lock(mutex);
        if (!latest_craters || sample.version() >= latest_version) {
          latest_version = sample.version();
          latest_craters = detail::FromIdl(sample.craters());
        }
        cv.notify_all();
      }
    }
  }

  dds::DomainParticipant* participant = nullptr;
  dds::TypeSupport request_type{new proto::PathRequestPubSubType()};
  dds::TypeSupport reply_type{new proto::PathReplyPubSubType()};
  dds::TypeSupport craters_type{new proto::CraterSetPubSubType()};
  dds::Topic* craters_topic = nullptr;
  dds::Publisher* publisher = nullptr;
  dds::Subscriber* subscriber = nullptr;
  dds::DataWriter* request_writer = nullptr;
  dds::DataWriter* craters_writer = nullptr;
  dds::DataReader* reply_reader = nullptr;
  dds::DataReader* craters_reader = nullptr;
  std::string id_prefix;
  std::atomic<uint64_t> counter{0};

  std::mutex mutex;
  std::condition_variable cv;
  std::map<std::string, int> pending;  // ids we wait for (count of waiters)
  std::map<std::string, PathReplyMsg> replies;
  std::optional<std::vector<geometry::Ring>> latest_craters;
  uint64_t latest_version = 0;
};

DdsClient::DdsClient(std::unique_ptr<Impl> impl) : impl_(std::move(impl)) {}
DdsClient::~DdsClient() = default;

std::unique_ptr<DdsClient> DdsClient::Create(const DdsConfig& config, std::string* error) {
  auto impl = std::make_unique<Impl>();
  if (!impl->Init(config, error)) return nullptr;
  return std::unique_ptr<DdsClient>(new DdsClient(std::move(impl)));
}

bool DdsClient::WaitForServer(std::chrono::milliseconds timeout) {
  const auto deadline = Clock::now() + timeout;
  while (Clock::now() < deadline) {
    dds::PublicationMatchedStatus pub;
    dds::SubscriptionMatchedStatus sub;
    impl_->request_writer->get_publication_matched_status(pub);
    impl_->reply_reader->get_subscription_matched_status(sub);
    if (pub.current_count > 0 && sub.current_count > 0) return true;
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
  return false;
}

std::optional<PathReplyMsg> DdsClient::Path(PathRequestMsg request,
                                            std::chrono::milliseconds timeout,
                                            std::string* error) {
  const auto deadline = Clock::now() + timeout;
  if (request.id.empty()) request.id = impl_->id_prefix + std::to_string(impl_->counter++);
  if (!WaitForServer(timeout)) {
    *error = "no cairnd answered on the request/reply topics within " +
             std::to_string(timeout.count()) + " ms";
    return std::nullopt;
  }
  proto::PathRequest idl = detail::ToIdl(request);
  std::unique_lock<std::mutex> lock(impl_->mutex);
  ++impl_->pending[request.id];
  auto resend_interval = std::chrono::milliseconds(1000);
  std::optional<PathReplyMsg> result;
  while (!result) {
    lock.unlock();
    const bool written = impl_->request_writer->write(&idl);
    lock.lock();
    if (!written) {
      *error = "DDS write of the request failed";
      break;
    }
    // The first write can race the server's discovery of our reply reader; resend (same id)
    // if nothing came back after a while. Path queries are idempotent.
    const auto wake = std::min(deadline, Clock::now() + resend_interval);
    impl_->cv.wait_until(lock, wake, [&] { return impl_->replies.count(request.id) > 0; });
    if (auto it = impl_->replies.find(request.id); it != impl_->replies.end()) {
      result = it->second;
    } else if (Clock::now() >= deadline) {
      *error = "no reply for request id '" + request.id + "' within " +
               std::to_string(timeout.count()) + " ms";
      break;
    }
    resend_interval *= 2;
  }
  if (--impl_->pending[request.id] == 0) {
    impl_->pending.erase(request.id);
    impl_->replies.erase(request.id);
  }
  return result;
}

bool DdsClient::PublishCraters(const std::string& world_id, uint64_t version,
                               const std::vector<geometry::Ring>& craters, std::string* error) {
  if (!impl_->craters_writer) {
    impl_->craters_writer =
        impl_->publisher->create_datawriter(impl_->craters_topic, detail::WorldStateWriterQos());
    if (!impl_->craters_writer) {
      *error = "cannot create crater writer";
      return false;
    }
  }
  proto::CraterSet set;
  set.world_id(world_id);
  set.version(version);
  set.craters(detail::ToIdl(craters));
  if (!impl_->craters_writer->write(&set)) {
    *error = "DDS write of the crater set failed";
    return false;
  }
  return true;
}

std::optional<std::vector<geometry::Ring>> DdsClient::WaitCraters(uint64_t min_version,
                                                                  std::chrono::milliseconds timeout) {
  if (!impl_->craters_reader) {
    impl_->craters_reader = impl_->subscriber->create_datareader(
        impl_->craters_topic, detail::WorldStateReaderQos(), impl_.get());
    if (!impl_->craters_reader) return std::nullopt;
  }
  std::unique_lock<std::mutex> lock(impl_->mutex);
  const bool ok = impl_->cv.wait_for(lock, timeout, [&] {
    return impl_->latest_craters && impl_->latest_version >= min_version;
  });
  if (!ok) return std::nullopt;
  return impl_->latest_craters;
}

}  // namespace cairn::services
