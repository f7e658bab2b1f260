#include "detail/reply_routes.h"

#include <fastdds/rtps/common/InstanceHandle.h>
#include <spdlog/spdlog.h>

#include <fastdds/dds/publisher/DataWriterListener.hpp>
#include <sstream>

#include "detail/participant.h"

namespace cairn::services::detail {

namespace dds = eprosima::fastdds::dds;
using Clock = std::chrono::steady_clock;

namespace {
// A client topic whose reader never appeared (a client that writes requests and reads nothing,
// or one that left before its reader was matched) is retired after this long.
constexpr auto kNeverMatched = std::chrono::seconds(60);
// Departed clients are looked for at least this often (and at once when a reader goes).
constexpr auto kSweepEvery = std::chrono::seconds(10);
}  // namespace

// Fast DDS 2.9's get_matched_subscriptions is unsupported, so which clients a writer reaches is
// kept from its matched events. `owner` is the client whose topic the writer is ("" for the
// shared one).
class ReplyRoutes::Watch : public dds::DataWriterListener {
 public:
  Watch(ReplyRoutes* routes, std::string owner) : routes_(routes), owner_(std::move(owner)) {}
  void on_publication_matched(dds::DataWriter*,
                              const dds::PublicationMatchedStatus& status) override {
    // The instance handle of a matched reader is its GUID.
    const auto reader =
        eprosima::fastrtps::rtps::iHandle2GUID(status.last_subscription_handle).guidPrefix;
    routes_->Matched(owner_, ClientOf(reader), status.current_count_change);
  }

 private:
  ReplyRoutes* routes_;
  const std::string owner_;
};

ReplyRoutes::Route::Route(Route&& other) noexcept
    : owner_(other.owner_),
      client_(std::move(other.client_)),
      writer_(other.writer_),
      topic_(std::move(other.topic_)),
      matched_(other.matched_) {
  other.owner_ = nullptr;
}

ReplyRoutes::Route::~Route() {
  if (owner_) owner_->Release(client_);
}

ReplyRoutes::ReplyRoutes(dds::DomainParticipant* participant, dds::Publisher* publisher,
                         std::string shared_topic, std::string type_name, bool client_topics,
                         const dds::DataWriterQos& qos)
    : participant_(participant),
      publisher_(publisher),
      shared_name_(std::move(shared_topic)),
      type_name_(std::move(type_name)),
      qos_(qos),
      client_topics_(client_topics) {}

// The writers go with the participant (delete_contained_entities); only listeners are ours.
ReplyRoutes::~ReplyRoutes() = default;

// Fast DDS's spelling ("01.0f.a5.96.…"), without a stream: this runs twice per request.
std::string ReplyRoutes::ClientOf(const eprosima::fastrtps::rtps::GuidPrefix_t& prefix) {
  return PrefixDigits(prefix, '.');
}

bool ReplyRoutes::Init(dds::Topic* shared_topic) {
  shared_watch_ = std::make_unique<Watch>(this, "");
  shared_ = publisher_->create_datawriter(shared_topic, qos_, shared_watch_.get(),
                                          dds::StatusMask::publication_matched());
  return shared_ != nullptr;
}

void ReplyRoutes::Matched(const std::string& owner, const std::string& reader_client, int change) {
  std::lock_guard<std::mutex> lock(mutex_);
  if (owner.empty()) {
    if (change > 0) {
      shared_readers_.insert(reader_client);
    } else if (auto it = shared_readers_.find(reader_client);
               change < 0 && it != shared_readers_.end()) {
      shared_readers_.erase(it);
    }
  } else if (reader_client ==
             owner) {  // another participant reading this client's topic is no reason to keep it
    Readers& r = readers_[owner];
    r.now += change;
    r.ever = r.ever || change > 0;
    if (r.now > 0) shared_only_.erase(owner);
    if (r.now <= 0 && change < 0) gone_ = true;
  }
  changed_.notify_all();
}

void ReplyRoutes::Release(const std::string& client) {
  std::lock_guard<std::mutex> lock(mutex_);
  if (auto it = clients_.find(client); it != clients_.end()) --it->second.in_use;
}

ReplyRoutes::ClientTopic* ReplyRoutes::ClientTopicOf(
    const std::string& client, const eprosima::fastrtps::rtps::GuidPrefix_t& prefix) {
  std::lock_guard<std::mutex> make(make_mutex_);
  {
    std::lock_guard<std::mutex> lock(mutex_);
    if (auto it = clients_.find(client); it != clients_.end()) return &it->second;
    if (clients_.size() >= kMaxClientTopics) {
      spdlog::warn(
          "{}: {} clients have reply topics of their own; replies to {} go to the shared topic",
          shared_name_, clients_.size(), client);
      return nullptr;
    }
  }
  // Made without mutex_ held: the new writer's matched event may fire before create_datawriter
  // returns, and its listener takes mutex_.
  ClientTopic made;
  made.made = Clock::now();
  made.watch = std::make_unique<Watch>(this, client);
  const std::string name = ClientTopicName(shared_name_, prefix, IdentityOf(prefix));
  made.topic = participant_->create_topic(name, type_name_, dds::TOPIC_QOS_DEFAULT);
  made.writer = made.topic ? publisher_->create_datawriter(made.topic, qos_, made.watch.get(),
                                                           dds::StatusMask::publication_matched())
                           : nullptr;
  if (!made.writer) {
    spdlog::warn("{}: cannot create the writer of {}; replies to {} go to the shared topic",
                 shared_name_, name, client);
    if (made.topic) participant_->delete_topic(made.topic);
    return nullptr;
  }
  spdlog::debug("{}: reply topic {} made for {}", shared_name_, name, client);
  std::lock_guard<std::mutex> lock(mutex_);
  return &(clients_[client] = std::move(made));
}

void ReplyRoutes::SweepIfGone() {
  bool sweep;
  {
    std::lock_guard<std::mutex> lock(mutex_);
    sweep = gone_;
  }
  if (sweep) Sweep();
}

void ReplyRoutes::Sweep() {
  std::lock_guard<std::mutex> make(make_mutex_);
  retired_
      .clear();  // listeners of writers deleted a sweep ago: no event of theirs is still running
  std::vector<std::pair<std::string, ClientTopic>> gone;
  {
    std::lock_guard<std::mutex> lock(mutex_);
    const auto now = Clock::now();
    last_sweep_ = now;
    gone_ = false;
    for (auto it = shared_only_.begin(); it != shared_only_.end();)
      it = shared_readers_.count(*it) ? std::next(it) : shared_only_.erase(it);
    for (auto it = clients_.begin(); it != clients_.end();) {
      const Readers r = readers_.count(it->first) ? readers_[it->first] : Readers{};
      if (it->second.in_use == 0 && r.now <= 0 &&
          (r.ever || now - it->second.made > kNeverMatched)) {
        gone.emplace_back(it->first, std::move(it->second));
        readers_.erase(it->first);
        it = clients_.erase(it);
      } else {
        // Its reader has gone, but a reply to it is being written right now (the client left as
        // its answer went out): the next sweep retires it. Without this the topic stayed until a
        // new client's topic was made (CairndTest.AClientsReplyTopicIsRetiredWhenItLeaves, once).
        if (it->second.in_use > 0 && r.ever && r.now <= 0) gone_ = true;
        ++it;
      }
    }
  }
  for (auto& [client, t] : gone) {
    t.writer->set_listener(nullptr);
    publisher_->delete_datawriter(t.writer);
    participant_->delete_topic(t.topic);
    retired_.push_back(std::move(t.watch));
    spdlog::debug("{}: reply topic of {} retired (its reader has gone)", shared_name_, client);
  }
}

// A client's own topic is preferred. Its first reply waits (up to `match_wait`) for cairnd's new
// writer there to match the client's reader; if it does not, and the client reads the shared
// topic (an older client, or discovery that fails for new endpoints), the reply goes there, and
// so do the next ones without waiting, until the client's reader on its own topic is matched.
ReplyRoutes::Route ReplyRoutes::For(const eprosima::fastrtps::rtps::GuidPrefix_t& prefix,
                                    std::chrono::milliseconds match_wait) {
  const std::string client = ClientOf(prefix);
  std::unique_lock<std::mutex> lock(mutex_);
  if (!client_topics_) {  // the shared topic only; the client may not have matched it yet either
    changed_.wait_for(lock, match_wait, [&] { return shared_readers_.count(client) > 0; });
    return SharedRoute(client);
  }
  // Looked up again after every unlock: a sweep may have retired the topic meanwhile.
  auto own_matched = [&] {
    auto it = readers_.find(client);
    return it != readers_.end() && it->second.now > 0 && clients_.count(client) > 0;
  };
  auto own = [&] { return OwnRoute(client, own_matched()); };
  auto shared = [&] { return SharedRoute(client); };
  if (own_matched()) return own();
  if (shared_only_.count(client) && shared_readers_.count(client)) return shared();
  lock.unlock();
  const bool made = Make(client, prefix);
  lock.lock();
  if (made) changed_.wait_for(lock, match_wait, own_matched);
  if (own_matched()) return own();
  if (shared_readers_.count(client)) {
    if (made) {
      shared_only_.insert(client);
      spdlog::debug(
          "{}: {}'s reader of its own reply topic not matched after {} ms; answering it on {}",
          shared_name_, client, match_wait.count(), shared_name_);
    }
    return shared();
  }
  return clients_.count(client)
             ? own()
             : shared();  // nobody matched: written anyway, repaired if a reader comes
}

ReplyRoutes::Route ReplyRoutes::TryFor(const eprosima::fastrtps::rtps::GuidPrefix_t& prefix, bool* ready) {
  const std::string client = ClientOf(prefix);
  std::lock_guard<std::mutex> lock(mutex_);
  if (!client_topics_) {
    *ready = shared_readers_.count(client) > 0;
    return SharedRoute(client);
  }
  auto r = readers_.find(client);
  if (clients_.count(client) && r != readers_.end() && r->second.now > 0) {
    *ready = true;
    return OwnRoute(client, true);
  }
  *ready = shared_only_.count(client) > 0 && shared_readers_.count(client) > 0;
  return SharedRoute(client);
}

ReplyRoutes::Route ReplyRoutes::Now(const eprosima::fastrtps::rtps::GuidPrefix_t& prefix,
                                    bool* own_made) {
  const std::string client = ClientOf(prefix);
  std::lock_guard<std::mutex> lock(mutex_);
  const bool own = clients_.count(client) > 0;
  *own_made = !client_topics_ || own || clients_.size() >= kMaxClientTopics;
  auto r = readers_.find(client);
  if (own && r != readers_.end() && r->second.now > 0) return OwnRoute(client, true);
  return SharedRoute(client);
}

void ReplyRoutes::Make(const eprosima::fastrtps::rtps::GuidPrefix_t& prefix) {
  Make(ClientOf(prefix), prefix);
}

bool ReplyRoutes::Make(const std::string& client,
                       const eprosima::fastrtps::rtps::GuidPrefix_t& prefix) {
  bool sweep = false;
  {
    std::lock_guard<std::mutex> lock(mutex_);
    sweep = gone_ || Clock::now() - last_sweep_ > kSweepEvery;
  }
  if (sweep) Sweep();
  return ClientTopicOf(client, prefix) != nullptr;
}

ReplyRoutes::Route ReplyRoutes::OwnRoute(const std::string& client, bool matched) {
  auto& t = clients_.at(client);
  ++t.in_use;
  return Route(this, client, t.writer, &t.topic->get_name(), matched);
}

ReplyRoutes::Route ReplyRoutes::SharedRoute(const std::string& client) {
  return Route(nullptr, "", shared_, &shared_name_, shared_readers_.count(client) > 0);
}

}  // namespace cairn::services::detail
