#pragma once
// Internal to cairnd: the topic each reply of one query is written on (docs/design.md,
// "Reply topics").
#include <chrono>
#include <condition_variable>
#include <deque>
#include <functional>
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
#include <thread>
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

  /// Without waiting or making anything: the route For would return at once — the client's own
  /// topic once its reader there is matched, the shared one for a client answered there (or with
  /// client topics off, once its shared reader is matched) — with *ready true; else *ready false
  /// (the shared route, not to be written yet).
  Route TryFor(const eprosima::fastrtps::rtps::GuidPrefix_t& client, bool* ready);

  /// Without waiting or making anything (for the listener thread): the client's own topic if its
  /// reader there is matched, else the shared one. `*own_made` says whether the own topic exists;
  /// if not, call Make(client) off that thread.
  Route Now(const eprosima::fastrtps::rtps::GuidPrefix_t& client, bool* own_made);
  /// Makes the client's own topic and its writer, if missing.
  void Make(const eprosima::fastrtps::rtps::GuidPrefix_t& client);

  /// Retires the topics of clients whose readers have gone, if any has gone since the last sweep
  /// (cheap otherwise). Not on a listener thread: it deletes writers.
  void SweepIfGone();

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

/// The calls cairnd has answered lately, each named by the identity of the call's first request
/// write (a DdsClient resend carries it as its related sample identity). A resend written just
/// before its call's reply arrived reaches cairnd after the reply was written: without this it
/// was computed again, and the client got a second reply it had stopped waiting for (seen in CI
/// under load, CairndTest.AReplyGoesOnlyToTheClientThatAsked). Only a reply written to a matched
/// reader is remembered: reliable delivery brings it, so the resend needs no answer. Remembered
/// for kMemory, at most kMaxCalls calls (the oldest forgotten first): long enough for a resend
/// that crossed its reply to arrive, short enough that if a reply was lost after all (its reader
/// unmatched and matched again), the client's next resend is computed and answered. Not
/// thread-safe.
class AnsweredCalls {
 public:
  using Clock = std::chrono::steady_clock;
  static constexpr std::chrono::seconds kMemory{5};
  static constexpr size_t kMaxCalls = 1 << 16;

  void Remember(const std::string& call, Clock::time_point now) {
    if (at_.emplace(call, now).second) order_.push_back({now, call});
    Forget(now);
  }
  bool Contains(const std::string& call, Clock::time_point now) {
    Forget(now);
    return at_.count(call) > 0;
  }
  size_t size() const { return at_.size(); }

 private:
  void Forget(Clock::time_point now) {
    while (!order_.empty() && (now - order_.front().first >= kMemory || order_.size() > kMaxCalls)) {
      at_.erase(order_.front().second);
      order_.pop_front();
    }
  }
  std::map<std::string, Clock::time_point> at_;
  std::deque<std::pair<Clock::time_point, std::string>> order_;
};

/// Replies whose client's reader is not matched yet: a client's first reply of a query (its
/// reader is discovering cairnd's new writer), or the reply to a client that died before it was
/// answered. The courier writes each as soon as its route is ready, or after its deadline on
/// For's fallback (the shared topic), on a thread of its own: a worker used to wait up to 500 ms
/// per such reply, and 150 clients killed before their first reply held both workers for 37 s, so
/// a new client went unanswered (issue "Hostile input, second round", item 2).
class ReplyCourier {
 public:
  using Write = std::function<void(const ReplyRoutes::Route&)>;
  ReplyCourier() : thread_([this] { Loop(); }) {}
  ~ReplyCourier() { Stop(); }
  ReplyCourier(const ReplyCourier&) = delete;
  ReplyCourier& operator=(const ReplyCourier&) = delete;

  void Add(ReplyRoutes* routes, const eprosima::fastrtps::rtps::GuidPrefix_t& client,
           std::chrono::steady_clock::time_point deadline, Write write) {
    std::lock_guard<std::mutex> lock(mutex_);
    if (stop_) return;
    pending_.push_back({routes, client, deadline, std::move(write)});
    wake_.notify_one();
  }
  /// Ends the thread; replies still pending are dropped (cairnd is stopping).
  void Stop() {
    {
      std::lock_guard<std::mutex> lock(mutex_);
      stop_ = true;
    }
    wake_.notify_one();
    if (thread_.joinable()) thread_.join();
  }
  size_t pending() {
    std::lock_guard<std::mutex> lock(mutex_);
    return pending_.size();
  }

 private:
  struct Pending {
    ReplyRoutes* routes;
    eprosima::fastrtps::rtps::GuidPrefix_t client;
    std::chrono::steady_clock::time_point deadline;
    Write write;
  };
  // A match is seen within kPoll of its event (the routes' own condition variable is theirs).
  static constexpr std::chrono::milliseconds kPoll{2};
  void Loop() {
    std::vector<Pending> work;
    for (;;) {
      {
        std::unique_lock<std::mutex> lock(mutex_);
        if (pending_.empty()) wake_.wait(lock, [&] { return stop_ || !pending_.empty(); });
        else wake_.wait_for(lock, kPoll, [&] { return stop_; });
        if (stop_) return;
        work.swap(pending_);
      }
      std::vector<Pending> later;
      const auto now = std::chrono::steady_clock::now();
      for (auto& p : work) {
        bool ready = false;
        {
          auto route = p.routes->TryFor(p.client, &ready);
          if (ready) {
            p.write(route);
            continue;
          }
        }
        if (now >= p.deadline) {
          p.write(p.routes->For(p.client, std::chrono::milliseconds(0)));
          continue;
        }
        later.push_back(std::move(p));
      }
      work.clear();
      std::lock_guard<std::mutex> lock(mutex_);
      pending_.insert(pending_.end(), std::make_move_iterator(later.begin()), std::make_move_iterator(later.end()));
    }
  }
  std::mutex mutex_;
  std::condition_variable wake_;
  std::vector<Pending> pending_;
  bool stop_ = false;
  std::thread thread_;  // last: starts after the members it uses
};

}  // namespace cairn::services::detail
