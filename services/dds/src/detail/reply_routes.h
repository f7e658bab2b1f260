#pragma once
// Internal to cairnd: the topic each reply of one query is written on (docs/design.md,
// "Reply topics").
#include <chrono>
#include <condition_variable>
#include <fastdds/dds/domain/DomainParticipant.hpp>
#include <fastdds/dds/publisher/DataWriter.hpp>
#include <fastdds/dds/publisher/Publisher.hpp>
#include <fastdds/dds/topic/Topic.hpp>
#include <fastdds/rtps/common/GuidPrefix_t.hpp>
#include <map>
#include <memory>
#include <mutex>
#include <set>
#include <string>
#include <vector>

namespace cairn::services::detail {

/// A client reads a query's replies on a topic of its own, cairn/<query>/reply/<its GUID prefix>
/// (PrivateReplyTopic), so that a reply reaches only the client that asked: on one shared reply
/// topic every client's reader receives, deserialises and drops every other client's replies —
/// sixteen deliveries per reply at sixteen clients (README, "The service under load"). cairnd
/// makes the writer of a client's topic at the client's first request and retires it once the
/// client's reader has gone. A client that reads the shared cairn/<query>/reply instead (a client
/// built before this, one configured with private_reply_topics off, one whose DDS permissions do
/// not grant it a topic of its own) is answered there.
class ReplyRoutes {
 public:
  /// Where one reply goes. Holds a client's writer until destroyed, so it is not retired while
  /// the reply is written.
  class Route {
   public:
    Route(Route&& other) noexcept;
    Route& operator=(Route&&) = delete;
    ~Route();
    eprosima::fastdds::dds::DataWriter* writer() const { return writer_; }
    const std::string& topic() const { return *topic_; }
    /// False if no reader of the requesting client was matched within the wait.
    bool matched() const { return matched_; }

   private:
    friend class ReplyRoutes;
    Route(ReplyRoutes* owner, std::string client, eprosima::fastdds::dds::DataWriter* writer,
          const std::string* topic, bool matched)
        : owner_(owner),
          client_(std::move(client)),
          writer_(writer),
          topic_(topic),
          matched_(matched) {}
    ReplyRoutes* owner_;  // null for the shared writer, which is never retired
    std::string client_;
    eprosima::fastdds::dds::DataWriter* writer_;
    const std::string* topic_;  // the topic's own name: lives while the Route holds the writer
    bool matched_;
  };

  /// Most client topics one query keeps at once; past it, replies go to the shared topic.
  static constexpr size_t kMaxClientTopics = 4096;

  /// Routes on shared topic `shared_topic` (cairn/<query>/reply, cairn/sensors/ack) and the
  /// clients' own topics beside it (ClientTopicName), all written with `qos`. With
  /// `client_topics` false, everything goes to the shared topic (discovery through a Fast DDS
  /// 2.9 Discovery Server, which once restarted no longer matches endpoints made for clients'
  /// own topics).
  ReplyRoutes(eprosima::fastdds::dds::DomainParticipant* participant,
              eprosima::fastdds::dds::Publisher* publisher, std::string shared_topic,
              std::string type_name, bool client_topics,
              const eprosima::fastdds::dds::DataWriterQos& qos);
  ~ReplyRoutes();
  ReplyRoutes(const ReplyRoutes&) = delete;
  ReplyRoutes& operator=(const ReplyRoutes&) = delete;

  /// Creates the writer of the shared topic `shared_topic`; false if DDS refuses it.
  bool Init(eprosima::fastdds::dds::Topic* shared_topic);

  /// The writer for a reply to participant `client`: its own topic's (made on first use) once the
  /// client's reader there is matched — waiting up to `match_wait` for that the first time, since
  /// they discover each other only now — else the shared topic's if the client reads that.
  Route For(const eprosima::fastrtps::rtps::GuidPrefix_t& client,
            std::chrono::milliseconds match_wait);

  /// Without waiting or making anything (for the listener thread): the client's own topic if its
  /// reader there is matched, else the shared one. `*own_made` says whether the own topic exists;
  /// if not, call Make(client) off that thread.
  Route Now(const eprosima::fastrtps::rtps::GuidPrefix_t& client, bool* own_made);
  /// Makes the client's own topic and its writer, if missing.
  void Make(const eprosima::fastrtps::rtps::GuidPrefix_t& client);

  /// A participant as cairnd names its clients: its GUID prefix as Fast DDS prints it.
  static std::string ClientOf(const eprosima::fastrtps::rtps::GuidPrefix_t& prefix);

 private:
  class Watch;
  struct ClientTopic {
    eprosima::fastdds::dds::Topic* topic = nullptr;
    eprosima::fastdds::dds::DataWriter* writer = nullptr;
    std::unique_ptr<Watch> watch;
    int in_use = 0;  // Routes holding the writer
    std::chrono::steady_clock::time_point made;
  };
  struct Readers {
    int now = 0;
    bool ever = false;
  };

  /// Make(prefix) for a client already named; false if its topic cannot be made.
  bool Make(const std::string& client, const eprosima::fastrtps::rtps::GuidPrefix_t& prefix);
  /// Under mutex_: the client's own writer (held by the Route), or the shared one.
  Route OwnRoute(const std::string& client, bool matched);
  Route SharedRoute(const std::string& client);
  void Matched(const std::string& owner, const std::string& reader_client, int change);
  void Release(const std::string& client);
  /// The client's topic, made if missing; null past kMaxClientTopics or if DDS refuses it.
  ClientTopic* ClientTopicOf(const std::string& client,
                             const eprosima::fastrtps::rtps::GuidPrefix_t& prefix);
  /// Retires the topics whose client's reader has gone (or never came within kNeverMatched).
  void Sweep();

  eprosima::fastdds::dds::DomainParticipant* participant_;
  eprosima::fastdds::dds::Publisher* publisher_;
  const std::string shared_name_, type_name_;
  const eprosima::fastdds::dds::DataWriterQos qos_;
  const bool client_topics_;
  eprosima::fastdds::dds::DataWriter* shared_ = nullptr;
  std::unique_ptr<Watch> shared_watch_;

  std::mutex make_mutex_;  // held while writers are made or deleted; taken before mutex_
  std::vector<std::unique_ptr<Watch>>
      retired_;  // listeners of deleted writers, freed a sweep later
  std::chrono::steady_clock::time_point last_sweep_ = std::chrono::steady_clock::now();

  std::mutex mutex_;  // guards what follows; the writers' listeners take only this one
  std::condition_variable changed_;
  std::multiset<std::string> shared_readers_;  // clients with a reader of the shared topic
  std::map<std::string, Readers> readers_;     // a client's readers of its own topic
  std::map<std::string, ClientTopic> clients_;
  std::set<std::string>
      shared_only_;    // clients answered on the shared topic: their own was not matched
  bool gone_ = false;  // a client's reader has gone since the last sweep
};

}  // namespace cairn::services::detail
