#include "cairn/services/dds_client.h"

#include <fastdds/dds/core/condition/StatusCondition.hpp>
#include <fastdds/dds/core/condition/WaitSet.hpp>
#include <fastdds/dds/core/condition/StatusCondition.hpp>
#include <fastdds/dds/core/condition/WaitSet.hpp>
#include <fastdds/dds/domain/DomainParticipantFactory.hpp>
#include <fastdds/dds/publisher/DataWriter.hpp>
#include <fastdds/dds/publisher/DataWriterListener.hpp>
#include <fastdds/dds/publisher/Publisher.hpp>
#include <fastdds/dds/subscriber/DataReader.hpp>
#include <fastdds/dds/subscriber/DataReaderListener.hpp>
#include <fastdds/dds/subscriber/SampleInfo.hpp>
#include <fastdds/dds/subscriber/Subscriber.hpp>
#include <fastdds/dds/topic/Topic.hpp>
#include <fastdds/dds/topic/TypeSupport.hpp>

#include <algorithm>
#include <atomic>
#include <cmath>
#include <condition_variable>
#include <map>
#include <sstream>
#include <set>
#include <mutex>
#include <optional>
#include <random>
#include <spdlog/spdlog.h>
#include <thread>
#include <unistd.h>

#include "cairn/services/detail/query_idl.h"
#include "cairn/services/sensor_log.h"
#include "detail/participant.h"

namespace cairn::services {

namespace dds = eprosima::fastdds::dds;
using Clock = std::chrono::steady_clock;

namespace {

// Waits until `done()` holds, woken by the match status of `entities` (a DDS WaitSet on their
// status conditions, enabled for publication / subscription matched only: nothing else can keep
// it triggered), and at most until `deadline`. `done` reads the statuses, which resets them.
bool AwaitMatch(std::initializer_list<dds::Entity*> entities, const std::function<bool()>& done,
                Clock::time_point deadline) {
  dds::WaitSet waitset;
  for (dds::Entity* e : entities) {
    dds::StatusCondition& condition = e->get_statuscondition();
    condition.set_enabled_statuses(dds::StatusMask::publication_matched() << dds::StatusMask::subscription_matched());
    waitset.attach_condition(condition);
  }
  dds::ConditionSeq active;
  while (!done()) {
    const auto left = std::chrono::duration_cast<std::chrono::nanoseconds>(deadline - Clock::now()).count();
    if (left <= 0) return false;
    waitset.wait(active, eprosima::fastrtps::Duration_t(static_cast<int32_t>(left / 1000000000),
                                                         static_cast<uint32_t>(left % 1000000000)));
  }
  return true;
}

// The writer has matched at least `readers` readers; the reader at least one writer.
bool Matched(dds::DataWriter* w, int readers = 1) {
  dds::PublicationMatchedStatus st;
  w->get_publication_matched_status(st);
  return st.current_count >= readers;
}
bool Matched(dds::DataReader* r) {
  dds::SubscriptionMatchedStatus st;
  r->get_subscription_matched_status(st);
  return st.current_count > 0;
}

// After our side matched, the other side may not have matched us yet (DDS matches each side on
// its own, and no status tells us when it has): a volatile reader ignores what a writer sent
// before it matched it. The first samples of a new writer wait this long after the match.
constexpr auto kPeerMatchGrace = std::chrono::milliseconds(100);

// Client side of one request/reply topic pair: replies are kept by id until their caller takes
// them; replies nobody waits for are dropped (they belong to other clients).
template <typename ReqIdl, typename RepIdl, typename ReqPubSub, typename RepPubSub>
class Endpoint : public dds::DataReaderListener {
 public:
  /// With DDS Security on, access control may refuse this query's endpoints (a sensor may not
  /// query): the client is still made, and a call of this query says why it cannot be sent.
  bool Init(dds::DomainParticipant* participant, dds::Publisher* pub, dds::Subscriber* sub,
            const std::string& query, bool secured, bool private_replies, const std::string& identity) {
    std::call_once(init_once_,
                   [&] { ok_ = Create(participant, pub, sub, query, secured, private_replies, identity); });
    return ok_;
  }

 private:
  bool Create(dds::DomainParticipant* participant, dds::Publisher* pub, dds::Subscriber* sub,
              const std::string& query, bool secured, bool private_replies, const std::string& identity) {
    req_type_.reset(new ReqPubSub());
    rep_type_.reset(new RepPubSub());
    const auto topics = detail::CreateQueryTopics(participant, query, req_type_, rep_type_);
    if (!topics.request || !topics.reply) return false;
    shared_topic_ = topics.reply->get_name();  // before the readers: their matched events read it
    writer_ = pub->create_datawriter(topics.request, detail::RequestReplyWriterQos(), &request_watch_,
                                     dds::StatusMask::publication_matched());
    // Our own reply topic (docs/design.md, "Reply topics"), where cairnd answers once it has
    // matched our reader there, and the shared one, where it answers until then, or for good if
    // that never happens (seen after a Fast DDS 2.9 Discovery Server restart: endpoints cairnd
    // made after it were never matched, Hosts.DiscoveryServer) — or a DDS permissions document
    // grants only the shared one. Nothing else is written on the shared topic, so reading it
    // costs nothing while the own topic works.
    if (private_replies) {
      const std::string name = detail::PrivateReplyTopic(query, participant->guid().guidPrefix, identity);
      reader_ = detail::CreateReaderOfNewTopic(participant, sub, name, rep_type_.get_type_name(),
                                               detail::RequestReplyReaderQos(), this);
      if (!reader_) spdlog::debug("cannot read {}; replies of {} on the shared topic only", name, query);
    }
    // Under DDS Security a client that reads a topic of its own reads nothing else: the shared
    // topic is where other participants' replies may go, and its permissions do not grant it
    // (docs/security.md, "Operators kept apart"). cairnd then answers it on its own topic only.
    reads_shared_ = !(secured && reader_);
    auto* shared_reader =
        reads_shared_ ? sub->create_datareader(topics.reply, detail::RequestReplyReaderQos(), this) : nullptr;
    if (!reader_) reader_ = shared_reader;
    if (writer_ && reader_) return true;
    refused_ = "DDS access control refused this participant cairn/" + query +
               "/request or /reply (its permissions document does not allow the query)";
    return secured;
  }

 public:
  void on_data_available(dds::DataReader* reader) override {
    detail::TakeEach<RepIdl>(reader, [&](const RepIdl& sample, const dds::SampleInfo& info) {
      // Replies are correlated by the request's sample identity, which cairnd echoes as the
      // reply's related sample identity: another client's reply with the same id is not ours.
      if (info.related_sample_identity.writer_guid() != writer_->guid()) return;
      std::lock_guard<std::mutex> lock(mutex_);
      // ... and by the write it answers: a late second reply to an earlier call that used the
      // same id (a resend answered twice) is not this call's answer.
      const int64_t seq = info.related_sample_identity.sequence_number().to64long();
      auto sent = written_.find(sample.id());
      const bool ours = sent != written_.end() && sent->second.count(seq) > 0;
      if (pending_.count(sample.id()) && !replies_.count(sample.id())) {
        // A reply can arrive before its Call has recorded the write's number (a fast cairnd on
        // loopback): kept aside until it has, then taken or dropped.
        if (ours)
          replies_[sample.id()] = sample;
        else
          early_[sample.id()][seq] = sample;
      } else {
        ++unexpected_;  // a second reply to one request, or one that came after its call gave up
      }
      cv_.notify_all();
    });
  }

  // How many cairnd request readers our writer reaches and reply writers our readers hear, kept
  // from the endpoints' matched events, so that a call reads no DDS status and a waiting call
  // learns of a new match at once.
  void on_subscription_matched(dds::DataReader* reader, const dds::SubscriptionMatchedStatus& status) override {
    const bool shared = reader->get_topicdescription()->get_name() == shared_topic_;
    {
      std::lock_guard<std::mutex> lock(mutex_);
      (shared ? shared_writers_ : own_writers_) = status.current_count;
      // Our own topic's writer is made by cairnd when our first request arrives: its match is no
      // news of a new cairnd, and no reason to resend.
      if (shared && status.current_count_change > 0) ++news_;
    }
    cv_.notify_all();
  }
  void RequestReadersMatched(const dds::PublicationMatchedStatus& status) {
    {
      std::lock_guard<std::mutex> lock(mutex_);
      request_readers_ = status.current_count;
      if (status.current_count_change > 0) {
        ++news_;
        readers_matched_at_ = Clock::now();
      }
    }
    cv_.notify_all();
  }

  /// A cairnd hears our requests, and we hear its replies (on the shared topic until our first
  /// request has made cairnd a writer of our own). Under mutex_.
  bool Ready() const {
    return request_readers_ > 0 && (!reads_shared_ || shared_writers_ > 0 || own_writers_ > 0);
  }

  bool WaitMatched(Clock::time_point deadline) {
    if (!writer_ || !reader_) return false;
    std::unique_lock<std::mutex> lock(mutex_);
    return cv_.wait_until(lock, deadline, [&] { return Ready(); });
  }

  Result<RepIdl> Call(ReqIdl request, std::chrono::milliseconds timeout) {
    const auto deadline = Clock::now() + timeout;
    const std::string id = request.id();
    if (!refused_.empty()) {
      return Error{refused_};
    }
    if (!WaitMatched(deadline)) {
      return Error{"no cairnd answered on the request/reply topics within " +
               std::to_string(timeout.count()) + " ms"};
    }
    std::unique_lock<std::mutex> lock(mutex_);
    ++pending_[id];
    // Queries are idempotent, so an unanswered request is written again (same id). The first
    // write can race the server's discovery of our reply reader, and after cairnd restarts the
    // volatile request may have gone only to the dead server's reader, still matched until its
    // lease runs out. So: resend at once when a new cairnd endpoint is matched, and otherwise
    // on a backoff capped at kMaxResend, so a server found late in a long timeout still hears.
    //
    // In the first seconds after we matched a cairnd request reader, cairnd may not have matched
    // our writer yet (discovery runs both ways; measured up to 1.2 s after a 50-client SIGKILL
    // storm beside RRT* planning, HostileService): its volatile reader then drops the sample and
    // never asks for it again, and Fast DDS tells the writer nothing. So in that window the first
    // resend comes after 100 ms. cairnd counts a resend as the same request until its reply is
    // written, so an early resend is never computed twice.
    constexpr auto kMaxResend = std::chrono::milliseconds(4000);
    constexpr auto kSettling = std::chrono::seconds(2);
    auto resend = Clock::now() - readers_matched_at_ < kSettling ? std::chrono::milliseconds(100)
                                                                 : std::chrono::milliseconds(1000);
    std::optional<RepIdl> result;
    std::string error;
    // A resend names the call's first write as its related sample identity, so that cairnd, which
    // remembers the calls it has answered, does not answer a resend that crossed the reply.
    eprosima::fastrtps::rtps::SampleIdentity first_write = eprosima::fastrtps::rtps::SampleIdentity::unknown();
    while (!result) {
      lock.unlock();
      eprosima::fastrtps::rtps::WriteParams params;  // Fast DDS fills in the written sample's identity
      if (first_write != eprosima::fastrtps::rtps::SampleIdentity::unknown()) params.related_sample_identity(first_write);
      const bool written = writer_->write(&request, params);
      lock.lock();
      if (written) {
        if (first_write == eprosima::fastrtps::rtps::SampleIdentity::unknown()) first_write = params.sample_identity();
        const int64_t seq = params.sample_identity().sequence_number().to64long();
        written_[id].insert(seq);
        if (auto e = early_.find(id); e != early_.end()) {
          if (auto r = e->second.find(seq); r != e->second.end()) {
            if (!replies_.count(id)) replies_[id] = std::move(r->second);
            e->second.erase(r);
          }
        }
      }
      const long news_at_write = news_;
      spdlog::debug("request '{}' written to {} cairnd readers; replies from {} shared and {} own writers", id,
                    request_readers_, shared_writers_, own_writers_);
      if (!written) {
        error = "DDS write of the request failed";
        break;
      }
      const auto next_write = std::min(deadline, Clock::now() + resend);
      cv_.wait_until(lock, next_write, [&] { return replies_.count(id) > 0 || news_ != news_at_write; });
      const bool rematched = news_ != news_at_write;
      if (auto it = replies_.find(id); it != replies_.end()) {
        result = it->second;
      } else if (Clock::now() >= deadline) {
        error = "no reply for request id '" + id + "' within " + std::to_string(timeout.count()) +
                 " ms";
        break;
      }
      if (!rematched) resend = std::min(resend * 2, kMaxResend);
    }
    if (--pending_[id] == 0) {
      pending_.erase(id);
      replies_.erase(id);
      written_.erase(id);
      if (auto e = early_.find(id); e != early_.end()) {
        unexpected_ += e->second.size();  // answers to no write of this call
        early_.erase(e);
      }
    }
    if (!result) return Error{error};
    return *std::move(result);
  }

 private:
  dds::TypeSupport req_type_, rep_type_;
  dds::DataWriter* writer_ = nullptr;
  dds::DataReader* reader_ = nullptr;
  std::string refused_;  // why this query cannot be sent (access control), or empty

 public:
  const std::string& refusal() const { return refused_; }

 private:
  std::string shared_topic_;  // the shared reply topic's name (we read it beside our own)
  bool reads_shared_ = true;  // false: our own reply topic only (DDS Security)
  struct RequestWatch : public dds::DataWriterListener {
    explicit RequestWatch(Endpoint* e) : endpoint(e) {}
    void on_publication_matched(dds::DataWriter*, const dds::PublicationMatchedStatus& status) override {
      endpoint->RequestReadersMatched(status);
    }
    Endpoint* endpoint;
  } request_watch_{this};
  // Under mutex_: current matched counts, and how often a cairnd endpoint has been matched.
  int request_readers_ = 0, shared_writers_ = 0, own_writers_ = 0;
  long news_ = 0;
  Clock::time_point readers_matched_at_{};  // the last new match of a cairnd request reader
  std::once_flag init_once_;
  bool ok_ = false;  // set once, under init_once_
  std::mutex mutex_;
  std::condition_variable cv_;
  std::map<std::string, int> pending_;
  std::map<std::string, RepIdl> replies_;
  std::map<std::string, std::set<int64_t>> written_;  // id -> sequence numbers of its calls' writes
  std::map<std::string, std::map<int64_t, RepIdl>> early_;  // replies not (yet) matched to a write

 public:
  uint64_t unexpected() {
    std::lock_guard<std::mutex> lock(mutex_);
    return unexpected_;
  }

 private:
  uint64_t unexpected_ = 0;
};

template <typename Q>
using QueryEndpoint = Endpoint<typename detail::QueryIdl<Q>::Request, typename detail::QueryIdl<Q>::Reply,
                               typename detail::QueryIdl<Q>::RequestPubSub, typename detail::QueryIdl<Q>::ReplyPubSub>;

}  // namespace

struct DdsClient::Impl : public dds::DataReaderListener, detail::ParticipantParts {
  ~Impl() override {
    if (participant) {
      participant->delete_contained_entities();
      dds::DomainParticipantFactory::get_instance()->delete_participant(participant);
    }
  }

  Status Init(const DdsConfig& config) {
    // Filled even on failure, so that the destructor deletes what was made.
    CAIRN_RETURN_IF_ERROR(detail::CreateParticipant(config, craters_type, this));
    secured = !config.security.empty();
    identity = detail::OwnIdentity(config);
    // Not through a Discovery Server: Fast DDS 2.9's, restarted while cairnd runs, no longer
    // matched the endpoints made for reply topics of their own (Hosts.DiscoveryServer failed three
    // runs of three; with the shared topics, it passes), cf. eProsima/Fast-DDS#5872.
    private_replies = config.private_reply_topics && config.discovery_servers.empty();
    // Set before any reader exists: the listener threads read it.
    if (private_replies)
      own_ack_topic = detail::ClientTopicName(kSensorAckTopic, participant->guid().guidPrefix, identity);
    // A query's request writer and reply reader are made on its first use (Endpoint<Q>()), as a
    // ROS 2 node creates only the clients it uses: a reply reader receives every reply cairnd
    // writes on its topic, so one for every query would make each client receive (and drop)
    // every other client's replies of every kind — 8 MB workspace maps included.
    std::random_device rd;
    id_prefix = "c" + std::to_string(getpid()) + "-" + std::to_string(rd() % 1000000) + "-";
    return Status();
  }

  std::string NextId() { return id_prefix + std::to_string(counter++); }

  /// Endpoint `e` of topic pair cairn/`name`, created on first use; null when DDS cannot create it.
  template <typename E>
  E* Ready(E& e, const std::string& name) {
    return e.Init(participant, publisher, subscriber, name, secured, private_replies, identity) ? &e : nullptr;
  }
  template <typename Q>
  QueryEndpoint<Q>* EndpointOf() {
    return Ready(Get(Q{}), Q::kName);
  }

  // Dispatch by topic, not by comparing with the reader pointers: a reader of a transient-local
  // topic (tracks, craters) can fire before create_datareader has returned its pointer, and taking
  // a Track sample into a CraterSet would corrupt memory.
  void on_data_available(dds::DataReader* reader) override {
    const std::string topic = reader->get_topicdescription()->get_name();
    auto keep = [&](auto&& store) {
      std::lock_guard<std::mutex> lock(mutex);
      store();
      cv.notify_all();
    };
    if (topic == kSensorAckTopic || (!own_ack_topic.empty() && topic == own_ack_topic)) {
      detail::TakeEach<proto::SensorAck>(reader, [&](const proto::SensorAck& a) {
        keep([&] {
          // Another client's answer (the same sample id from another writer) is not ours.
          if (!a.writer_guid().empty() && !own_sensor_writers.count(a.writer_guid())) return;
          acks[a.sample_id()] = {a.accepted(), a.seq(), a.message()};
        });
      });
      return;
    }
    if (topic == kCratersAckTopic) {
      detail::TakeEach<proto::CraterSetAck>(reader, [&](const proto::CraterSetAck& a) {
        keep([&] { crater_acks[{a.world_id(), a.version()}] = {a.accepted(), a.message()}; });
      });
      return;
    }
    if (topic == kTracksTopic) {
      detail::TakeEach<proto::Track>(reader, [&](const proto::Track& t) {
        TrackMsg m;
        m.object_id = t.object_id();
        m.t = t.t();
        m.position = detail::FromIdl(t.position());
        m.velocity = detail::FromIdl(t.velocity());
        m.curvature = t.curvature();
        m.s0 = t.s0();
        m.sigma = t.sigma();
        m.samples = t.samples();
        keep([&] { tracks[m.object_id] = m; });
      });
      return;
    }
    if (topic != kCratersTopic) return;
    detail::TakeEach<proto::CraterSet>(reader, [&](const proto::CraterSet& sample, const dds::SampleInfo& info) {
      // Our own set echoed back is not cairnd's state (WaitCraters is how a publisher learns that
      // cairnd installed its set).
      if (auto* w = craters_writer.load(); w && info.publication_handle == w->get_instance_handle()) return;
      keep([&] {
        if (!latest_craters || sample.version() >= latest_version) {
          latest_version = sample.version();
          latest_craters = detail::FromIdl(sample.craters());
        }
      });
    });
  }

  bool secured = false;  // DDS Security on: access control may refuse endpoints
  std::string identity;   // our certificate's common name under DDS Security (names our own topics), or ""
  bool private_replies = true;  // DdsConfig::private_reply_topics
  dds::TypeSupport craters_type{new proto::CraterSetPubSubType()};
  std::atomic<dds::DataWriter*> craters_writer{nullptr};  // read by the listener thread
  dds::TypeSupport craters_ack_type{new proto::CraterSetAckPubSubType()};
  dds::DataReader* craters_ack_reader = nullptr;
  std::map<std::pair<std::string, uint64_t>, DdsClient::CraterAck> crater_acks;
  std::optional<proto::CraterSet> last_crater_set;  // the last set published, for WaitCraterAck's resends
  dds::DataReader* craters_reader = nullptr;
  // One endpoint per registered query (CAIRN_QUERIES), reached through Get(Trait{}).
#define CAIRN_CLIENT_ENDPOINT(Trait, name, Stem)                                      \
  QueryEndpoint<Trait> Stem##_endpoint;                                             \
  QueryEndpoint<Trait>& Get(Trait) { return Stem##_endpoint; }
  CAIRN_QUERIES(CAIRN_CLIENT_ENDPOINT)
#undef CAIRN_CLIENT_ENDPOINT
  // Sensor writers and the acknowledgement reader, created on first use.
  dds::TypeSupport cloud_type{new proto::PointCloudSamplePubSubType()};
  dds::TypeSupport range_type{new proto::RangeSamplePubSubType()};
  dds::TypeSupport skin_type{new proto::SkinSamplePubSubType()};
  dds::TypeSupport ack_type{new proto::SensorAckPubSubType()};
  dds::TypeSupport stereo_type{new proto::StereoSamplePubSubType()};
  std::map<std::string, dds::DataWriter*> sensor_writers;
  dds::DataReader* ack_reader = nullptr;  // of the shared topic
  std::string own_ack_topic;              // cairn/sensors/ack/<our GUID prefix>; fixed at Init
  std::map<std::string, DdsClient::Ack> acks;
  std::set<std::string> own_sensor_writers;  // GUIDs (guarded by mutex)

  Result<dds::DataWriter*> SensorWriter(const std::string& topic_name, dds::TypeSupport& type,
                                        std::chrono::milliseconds match_wait = std::chrono::seconds(10)) {
    auto it = sensor_writers.find(topic_name);
    if (it != sensor_writers.end()) return it->second;
    if (!ack_reader) {
      ack_type.register_type(participant);
      auto* t = participant->create_topic(kSensorAckTopic, ack_type.get_type_name(), dds::TOPIC_QOS_DEFAULT);
      dds::DataReaderQos q = detail::RequestReplyReaderQos();
      q.history().depth = detail::kSensorStreamDepth;
      ack_reader = t ? subscriber->create_datareader(t, q, this) : nullptr;
      if (!ack_reader) {
        return Error{"cannot create the acknowledgement reader"};
      }
      // cairnd acknowledges on our own topic once it has made and matched it, and on the shared
      // one until then (docs/design.md, "Reply topics").
      if (private_replies) {
        detail::CreateReaderOfNewTopic(participant, subscriber, own_ack_topic, ack_type.get_type_name(), q, this);
      }
    }
    type.register_type(participant);
    auto* topic = participant->create_topic(topic_name, type.get_type_name(), dds::TOPIC_QOS_DEFAULT);
    dds::DataWriterQos qos = detail::RequestReplyWriterQos();
    qos.history().depth = detail::kSensorStreamDepth;
    dds::DataWriter* w = topic ? publisher->create_datawriter(topic, qos) : nullptr;
    if (!w) {
      return Error{"cannot create the writer for " + topic_name +
                   (secured ? " (DDS access control: this participant's permissions do not allow publishing it)" : "")};
    }
    // Volatile topic: wait until cairnd's reader and our ack reader are matched.
    if (AwaitMatch({w, ack_reader}, [&] { return Matched(w) && Matched(ack_reader); }, Clock::now() + match_wait))
      std::this_thread::sleep_for(kPeerMatchGrace);
    sensor_writers[topic_name] = w;
    {
      std::ostringstream guid;
      guid << w->guid();
      std::lock_guard<std::mutex> lock(mutex);
      own_sensor_writers.insert(guid.str());
    }
    return w;
  }
  std::string id_prefix;
  std::atomic<uint64_t> counter{0};
  std::mutex mutex;
  std::condition_variable cv;
  std::optional<std::vector<geometry::Ring>> latest_craters;
  uint64_t latest_version = 0;
  dds::TypeSupport points_type{new proto::TrackPointPubSubType()};
  dds::TypeSupport tracks_type{new proto::TrackPubSubType()};
  dds::DataWriter* points_writer = nullptr;
  dds::DataReader* tracks_reader = nullptr;
  std::map<std::string, TrackMsg> tracks;
};

DdsClient::DdsClient(std::unique_ptr<Impl> impl) : impl_(std::move(impl)) {}
DdsClient::~DdsClient() = default;

Result<std::unique_ptr<DdsClient>> DdsClient::Create(const DdsConfig& config) {
  auto impl = std::make_unique<Impl>();
  CAIRN_RETURN_IF_ERROR(impl->Init(config));
  return std::unique_ptr<DdsClient>(new DdsClient(std::move(impl)));
}

Status DdsClient::WaitForServer(std::chrono::milliseconds timeout) { return WaitForQuery<PathQuery>(timeout); }

template <typename Q>
Status DdsClient::WaitForQuery(std::chrono::milliseconds timeout) {
  auto* e = impl_->EndpointOf<Q>();
  if (!e) return Error{std::string("cannot create the DDS endpoints of cairn/") + Q::kName};
  if (!e->refusal().empty()) return Error{e->refusal()};
  if (!e->WaitMatched(Clock::now() + timeout))
    return Error{std::string("no cairnd matched cairn/") + Q::kName + "/request and its reply topic within " +
                 std::to_string(timeout.count()) + " ms (timed out)"};
  return Status();
}

uint64_t DdsClient::UnexpectedReplies() {
  uint64_t n = 0;
  ForEachQuery([&](auto q) { n += impl_->Get(q).unexpected(); });
  return n;
}

template <typename Q>
Result<typename Q::Reply> DdsClient::Call(typename Q::Request request, std::chrono::milliseconds timeout) {
  if (request.id.empty()) request.id = impl_->NextId();
  auto* endpoint = impl_->EndpointOf<Q>();
  if (!endpoint) return Error{std::string("cannot create the DDS endpoints of cairn/") + Q::kName};
  if (Status sized = detail::CheckSequenceSizes(request); !sized.ok())
    return Error{std::string(Q::kName) + " request not sent: " + sized.message()};
  auto reply = endpoint->Call(detail::ToIdl(request), timeout);
  if (!reply) return reply.error();
  typename Q::Reply out = detail::FromIdl(*reply);
  if (Status sized = detail::CheckSequenceSizes(out); !sized.ok())
    return Error{std::string(Q::kName) + " reply '" + out.id + "' refused: " + sized.message()};
  return out;
}

#define CAIRN_INSTANTIATE_CALL(Trait, name, Stem) \
  template Result<Trait::Reply> DdsClient::Call<Trait>(Trait::Request, std::chrono::milliseconds); \
  template Status DdsClient::WaitForQuery<Trait>(std::chrono::milliseconds);
CAIRN_QUERIES(CAIRN_INSTANTIATE_CALL)
#undef CAIRN_INSTANTIATE_CALL

namespace {
// Writes one sensor sample on its topic (writer created on first use).
template <typename Idl>
Status WriteSensor(dds::DataWriter* w, Idl sample, const char* what) {
  if (!w->write(&sample)) {
    return Error{std::string("DDS write of the ") + what + " failed"};
  }
  return Status();
}
}  // namespace

Status DdsClient::PublishCloud(const std::string& id, double stamp, const CloudSample& cloud) {
  auto w = impl_->SensorWriter("cairn/sensors/pointcloud", impl_->cloud_type);
  if (!w) return w.error();
  return WriteSensor(*w,
                     detail::ToIdl(cloud, id, stamp), "point cloud");
}

Status DdsClient::PublishSonar(const std::string& id, double stamp, const SonarSample& sonar) {
  auto w = impl_->SensorWriter("cairn/sensors/ultrasonic", impl_->range_type);
  if (!w) return w.error();
  return WriteSensor(*w,
                     detail::ToIdl(sonar, id, stamp), "range sample");
}

Status DdsClient::PublishSkin(const std::string& id, double stamp, const SkinRaySample& skin) {
  auto w = impl_->SensorWriter("cairn/sensors/skin", impl_->skin_type);
  if (!w) return w.error();
  return WriteSensor(*w,
                     detail::ToIdl(skin, id, stamp), "skin sample");
}

namespace {

// Listener of the recorder's readers: converts, validates and appends under one lock.
// Samples a recorder's reader holds before they are logged (each is taken and logged on arrival).
constexpr int32_t kRecorderQueue = 100000;

struct RecorderListener : public dds::DataReaderListener {
  std::mutex mutex;
  std::condition_variable recorded;  // a sample or a crater set was written
  SensorLogWriter* log = nullptr;
  uint64_t seq = 0;
  DdsClient::RecordStats stats;
  int crater_sets = 0;
  uint64_t last_crater_version = 0;
  std::string write_error;
  std::map<dds::DataReader*, int> kind;  // 0 cloud, 1 sonar, 2 skin, 3 stereo

  void Append(std::optional<SensorSample> s) {
    std::lock_guard<std::mutex> lock(mutex);
    if (!s || !ValidateSample(*s).ok()) {
      ++stats.invalid;
      return;
    }
    s->seq = ++seq;
    // Not synced per record (Record syncs at the end): an fdatasync per sample made the recorder
    // the slowest reader, and a player sending at full rate then outran it.
    if (Status appended = log->Append(*s, false); appended.ok()) ++stats.written, recorded.notify_all();
    else if (write_error.empty()) write_error = appended.message();
  }
  void on_sample_lost(dds::DataReader*, const dds::SampleLostStatus& status) override {
    std::lock_guard<std::mutex> lock(mutex);
    stats.lost += status.total_count_change;
  }
  void on_sample_rejected(dds::DataReader*, const dds::SampleRejectedStatus& status) override {
    std::lock_guard<std::mutex> lock(mutex);
    stats.rejected += status.total_count_change;
  }
  void on_data_available(dds::DataReader* reader) override {
    auto append = [this](const auto& m) { Append(detail::FromIdl(m)); };
    switch (kind[reader]) {
      case 0: detail::TakeEach<proto::PointCloudSample>(reader, append); break;
      case 1: detail::TakeEach<proto::RangeSample>(reader, append); break;
      case 2: detail::TakeEach<proto::SkinSample>(reader, append); break;
      case 4:  // cairn/world/craters: each set cairnd serves, as a crater record with its version
        detail::TakeEach<proto::CraterSet>(reader, [this](const proto::CraterSet& m) {
          SensorSample s;
          s.kind = SampleKind::kCraters;
          s.t = std::chrono::duration<double>(std::chrono::system_clock::now().time_since_epoch()).count();
          s.craters.craters = detail::FromIdl(m.craters());
          s.craters.version = m.version();
          std::lock_guard<std::mutex> lock(mutex);
          if (m.version() <= last_crater_version && crater_sets > 0) return;  // the same set again
          if (!ValidateSample(s).ok()) {
            ++stats.invalid;
            return;
          }
          s.seq = ++seq;
          last_crater_version = m.version();
          if (Status appended = log->Append(s, false); appended.ok()) ++crater_sets, recorded.notify_all();
          else if (write_error.empty()) write_error = appended.message();
        });
        break;
      default:
        detail::TakeEach<proto::StereoSample>(reader, [this](const proto::StereoSample& m) {
          auto sample = detail::FromIdl(m);
          Append(sample ? std::optional<SensorSample>(std::move(*sample)) : std::nullopt);
        });
    }
  }
};

}  // namespace

Result<DdsClient::RecordStats> DdsClient::Record(const std::string& path, std::chrono::milliseconds duration,
                                                 int max_samples) {
  auto log = SensorLogWriter::Open(path);
  if (!log) return log.error();
  RecorderListener listener;
  listener.log = &**log;
  listener.seq = log->last_seq();
  std::vector<dds::DataReader*> readers;
  const std::pair<const char*, dds::TypeSupport*> topics[] = {{"cairn/sensors/pointcloud", &impl_->cloud_type},
                                                             {"cairn/sensors/ultrasonic", &impl_->range_type},
                                                             {"cairn/sensors/skin", &impl_->skin_type},
                                                             {"cairn/sensors/stereo", &impl_->stereo_type}};
  int k = 0;
  for (const auto& [name, type] : topics) {
    type->register_type(impl_->participant);
    dds::Topic* topic = dynamic_cast<dds::Topic*>(impl_->participant->lookup_topicdescription(name));
    if (!topic) topic = impl_->participant->create_topic(name, type->get_type_name(), dds::TOPIC_QOS_DEFAULT);
    dds::DataReaderQos q = detail::RequestReplyReaderQos();
    q.history().kind = dds::KEEP_ALL_HISTORY_QOS;  // never overwrite a sample not yet logged
    q.resource_limits().max_samples = q.resource_limits().max_samples_per_instance = kRecorderQueue;
    q.resource_limits().allocated_samples = 256;
    q.endpoint().history_memory_policy = eprosima::fastrtps::rtps::DYNAMIC_RESERVE_MEMORY_MODE;
    auto* r = topic ? impl_->subscriber->create_datareader(topic, q, nullptr) : nullptr;
    if (!r) {
      return Error{std::string("cannot subscribe to ") + name};
    }
    listener.kind[r] = k++;
    readers.push_back(r);
  }
  // The world's crater sets too (transient local: the one served when recording starts comes
  // first), so that the recording rebuilds the map the sensors and the craters made together.
  {
    dds::DataReaderQos q = detail::WorldStateReaderQos();
    q.history().depth = 16;
    auto* r = impl_->subscriber->create_datareader(impl_->craters_topic, q, nullptr);
    if (!r) return Error{std::string("cannot subscribe to ") + kCratersTopic};
    listener.kind[r] = 4;
    readers.push_back(r);
  }
  for (auto* r : readers) r->set_listener(&listener);
  std::unique_lock<std::mutex> waiting(listener.mutex);
  const bool enough = listener.recorded.wait_until(waiting, Clock::now() + duration, [&] {
    return max_samples > 0 && listener.stats.written >= max_samples;
  });
  // A transient-local crater set comes from its writer's history some time after the match, and
  // under load both came later than a short recording's last sensor sample: `--max-samples` stopped
  // the recording without the set cairnd served (test RecordedLogRebuildsTheServedMap failed twice
  // on 2026-12-24, once with the crater reader not even matched yet). Every cairnd serves a set, so
  // a recording stopped by max_samples with no set yet waits for one, at most kCraterSetWait (the
  // whole wait when no cairnd is there).
  if (enough) {
    constexpr auto kCraterSetWait = std::chrono::seconds(5);
    listener.recorded.wait_until(waiting, Clock::now() + kCraterSetWait, [&] { return listener.crater_sets > 0; });
  }
  waiting.unlock();
  for (auto* r : readers) {
    r->set_listener(nullptr);
    impl_->subscriber->delete_datareader(r);
  }
  std::lock_guard<std::mutex> lock(listener.mutex);
  if (!listener.write_error.empty()) return Error{path + ": " + listener.write_error};
  CAIRN_RETURN_IF_ERROR(log->Sync());
  listener.stats.crater_sets = listener.crater_sets;
  return listener.stats;
}

Status DdsClient::PublishStereo(const std::string& id, double stamp, const StereoPairMsg& p) {
  auto w = impl_->SensorWriter("cairn/sensors/stereo", impl_->stereo_type);
  if (!w) return w.error();
  proto::StereoSample m;
  m.sample_id(id);
  m.stamp(stamp);
  m.width(static_cast<uint32_t>(p.left.width));
  m.height(static_cast<uint32_t>(p.left.height));
  auto bytes = [](const perception::GrayImage& g) {
    std::vector<uint8_t> out(g.data.size());
    for (size_t i = 0; i < out.size(); ++i) out[i] = static_cast<uint8_t>(std::clamp(std::lround(g.data[i]), 0L, 255L));
    return out;
  };
  m.left(bytes(p.left));
  m.right(bytes(p.right));
  m.focal_px(p.camera.focal_px);
  m.baseline(p.camera.baseline_m);
  m.cx(p.camera.cx);
  m.cy(p.camera.cy);
  m.camera_position(detail::ToIdl(p.position));
  m.camera_rpy(detail::ToIdl(p.rpy));
  m.max_disparity(p.max_disparity);
  m.window(p.window);
  m.sigma(p.sigma);
  m.max_range(p.max_range);
  return WriteSensor(*w, std::move(m), "stereo pair");
}

Status DdsClient::WaitForSensorReaders(const std::string& kind, int readers, std::chrono::milliseconds timeout) {
  dds::TypeSupport* type = kind == "pointcloud"   ? &impl_->cloud_type
                           : kind == "ultrasonic" ? &impl_->range_type
                           : kind == "skin"       ? &impl_->skin_type
                           : kind == "stereo"     ? &impl_->stereo_type
                                                  : nullptr;
  if (!type) return Error{"unknown sensor kind \"" + kind + "\" (pointcloud, ultrasonic, skin, stereo)"};
  auto writer = impl_->SensorWriter("cairn/sensors/" + kind, *type, timeout);
  if (!writer) return writer.error();
  dds::DataWriter* w = *writer;
  if (AwaitMatch({w}, [&] { return Matched(w, readers); }, Clock::now() + timeout)) return Status();
  dds::PublicationMatchedStatus st;
  w->get_publication_matched_status(st);
  return Error{std::to_string(st.current_count) + " of " + std::to_string(readers) + " readers of cairn/sensors/" +
               kind + " matched within " + std::to_string(timeout.count()) + " ms (timed out)"};
}

std::optional<DdsClient::Ack> DdsClient::WaitAck(const std::string& id, std::chrono::milliseconds timeout) {
  std::unique_lock<std::mutex> lock(impl_->mutex);
  if (!impl_->cv.wait_for(lock, timeout, [&] { return impl_->acks.count(id) > 0; })) return std::nullopt;
  return impl_->acks[id];
}

Result<DdsClient::MapSnapshotMsg> DdsClient::Map(std::chrono::milliseconds timeout) {
  auto reply = Call<MapSnapshotQuery>(MapRequestMsg{}, timeout);
  if (!reply) return reply.error();
  if (reply->status != QueryStatus::kOk) return Error{"map: " + reply->message};
  MapSnapshotMsg m;
  m.bytes = std::move(reply->data.bytes);
  m.resolution = reply->resolution;
  m.seq = reply->seq;
  return m;
}

Status DdsClient::PublishTrackPoint(const std::string& object_id, double t, const Eigen::Vector3d& p) {
  if (!impl_->points_writer) {
    impl_->points_type.register_type(impl_->participant);
    auto* topic = impl_->participant->create_topic(
        kTrackPointsTopic, impl_->points_type.get_type_name(), dds::TOPIC_QOS_DEFAULT);
    if (topic) {
      dds::DataWriterQos qos = detail::RequestReplyWriterQos();
      qos.history().depth = detail::kSensorStreamDepth;  // a burst of points must not overwrite unsent ones
      impl_->points_writer = impl_->publisher->create_datawriter(topic, qos);
    }
    if (!impl_->points_writer) {
      return Error{"cannot create the track point writer"};
    }
    // Matched before the first point, so it reaches cairnd (volatile topic).
    dds::DataWriter* w = impl_->points_writer;
    if (AwaitMatch({w}, [&] { return Matched(w); }, Clock::now() + std::chrono::seconds(10)))
      std::this_thread::sleep_for(kPeerMatchGrace);
  }
  proto::TrackPoint point;
  point.object_id(object_id);
  point.t(t);
  point.position(detail::ToIdl(p));
  if (!impl_->points_writer->write(&point)) {
    return Error{"DDS write of the track point failed"};
  }
  return Status();
}

std::optional<TrackMsg> DdsClient::WaitTrack(const std::string& object_id, int min_samples,
                                             std::chrono::milliseconds timeout) {
  if (!impl_->tracks_reader) {
    impl_->tracks_type.register_type(impl_->participant);
    auto* topic = impl_->participant->create_topic(kTracksTopic, impl_->tracks_type.get_type_name(),
                                                   dds::TOPIC_QOS_DEFAULT);
    if (!topic) return std::nullopt;
    impl_->tracks_reader =
        impl_->subscriber->create_datareader(topic, detail::WorldStateReaderQos(), impl_.get());
    if (!impl_->tracks_reader) return std::nullopt;
  }
  std::unique_lock<std::mutex> lock(impl_->mutex);
  const bool ok = impl_->cv.wait_for(lock, timeout, [&] {
    auto it = impl_->tracks.find(object_id);
    return it != impl_->tracks.end() && it->second.samples >= min_samples;
  });
  if (!ok) return std::nullopt;
  return impl_->tracks[object_id];
}

Status DdsClient::PublishCraters(const std::string& world_id, uint64_t version,
                               const std::vector<geometry::Ring>& craters,
                               std::chrono::milliseconds match_wait) {
  if (!impl_->craters_ack_reader) {
    impl_->craters_ack_type.register_type(impl_->participant);
    auto* t = impl_->participant->create_topic(kCratersAckTopic, impl_->craters_ack_type.get_type_name(),
                                               dds::TOPIC_QOS_DEFAULT);
    impl_->craters_ack_reader =
        t ? impl_->subscriber->create_datareader(t, detail::RequestReplyReaderQos(), impl_.get()) : nullptr;
    if (!impl_->craters_ack_reader) {
      return Error{"cannot create the crater acknowledgement reader"};
    }
    // Volatile answers: be matched before the (transient-local) set can reach cairnd, and give
    // cairnd's acknowledgement writer its grace to match us too (else the first answer is lost and
    // the resend's, "version N is installed", is the one read: WaitCraterAck).
    if (AwaitMatch({impl_->craters_ack_reader}, [&] { return CraterServerPresent(); }, Clock::now() + match_wait))
      std::this_thread::sleep_for(kPeerMatchGrace);
  }
  if (!impl_->craters_writer) {
    impl_->craters_writer =
        impl_->publisher->create_datawriter(impl_->craters_topic, detail::WorldStateWriterQos());
    if (!impl_->craters_writer) {
      return Error{impl_->secured ? "cannot create the crater writer: DDS access control refused cairn/world/craters "
                         "(this participant's permissions do not allow publishing crater sets)"
                       : "cannot create crater writer"};
    }
  }
  proto::CraterSet set;
  set.world_id(world_id);
  set.version(version);
  set.craters(detail::ToIdl(craters));
  if (!impl_->craters_writer.load()->write(&set)) {
    return Error{"DDS write of the crater set failed"};
  }
  std::lock_guard<std::mutex> lock(impl_->mutex);
  impl_->last_crater_set = std::move(set);
  return Status();
}

bool DdsClient::CraterServerPresent() { return impl_->craters_ack_reader && Matched(impl_->craters_ack_reader); }

std::optional<DdsClient::CraterAck> DdsClient::WaitCraterAck(const std::string& world_id, uint64_t version,
                                                             std::chrono::milliseconds timeout) {
  std::unique_lock<std::mutex> lock(impl_->mutex);
  const auto key = std::make_pair(world_id, version);
  const auto deadline = Clock::now() + timeout;
  // The acknowledgement is volatile: written before cairnd has matched our reader (discovery runs
  // both ways; seen under load, CairndTest.ACraterVersionFarAheadIsRefused), it reaches no one.
  // So the set is published again, same version, on a backoff: cairnd acknowledges a repeat of an
  // installed set again, and refuses a refused one again, without installing anything twice.
  auto resend = std::chrono::milliseconds(500);
  while (!impl_->cv.wait_until(lock, std::min(deadline, Clock::now() + resend),
                               [&] { return impl_->crater_acks.count(key) > 0; })) {
    if (Clock::now() >= deadline) return std::nullopt;
    const auto& last = impl_->last_crater_set;
    if (last && last->world_id() == world_id && last->version() == version && impl_->craters_writer) {
      proto::CraterSet again = *last;
      lock.unlock();
      impl_->craters_writer.load()->write(&again);
      lock.lock();
    }
    resend = std::min(resend * 2, std::chrono::milliseconds(4000));
  }
  return impl_->crater_acks[key];
}

std::optional<uint64_t> DdsClient::ServedCraterVersion(std::chrono::milliseconds timeout) {
  if (!WaitCraters(0, timeout)) return std::nullopt;
  std::lock_guard<std::mutex> lock(impl_->mutex);
  return impl_->latest_version;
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
