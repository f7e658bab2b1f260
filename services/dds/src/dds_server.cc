#include "cairn/services/dds_server.h"

#include <chrono>
#include <fastdds/dds/domain/DomainParticipantFactory.hpp>
#include <fastdds/dds/publisher/DataWriter.hpp>
#include <fastdds/dds/publisher/Publisher.hpp>
#include <fastdds/dds/subscriber/DataReader.hpp>
#include <fastdds/dds/subscriber/DataReaderListener.hpp>
#include <fastdds/dds/subscriber/SampleInfo.hpp>
#include <fastdds/dds/subscriber/Subscriber.hpp>
#include <fastdds/dds/topic/Topic.hpp>
#include <fastdds/dds/topic/TypeSupport.hpp>
#include <fastdds/rtps/common/WriteParams.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <condition_variable>
#include <deque>
#include <functional>
#include <map>
#include <memory>
#include <optional>
#include <unordered_map>
#include <set>
#include <sstream>
#include <stdexcept>
#include <mutex>
#include <spdlog/spdlog.h>
#include <thread>
#include <type_traits>

#include "cairn/planning/path_planners.h"
#include "cairn/services/handlers.h"
#include "cairn/services/detail/query_idl.h"
#include "cairn/services/map_service.h"
#include "cairn/services/tracker.h"
#include "detail/participant.h"
#include "detail/reply_routes.h"

namespace cairn::services {

namespace dds = eprosima::fastdds::dds;

// Requests whose work is set by the client in seconds or grid cells rather than by the map:
// sampling planners (their time_limit), arm plans, workspace sweeps. See Impl::HeavyBudget.
template <typename ReqIdl>
bool HeavyRequest(const ReqIdl&) {
  return false;
}
bool HeavyRequest(const proto::PathRequest& r) {  // an empty name is the default, the visibility graph
  const planning::PathPlanner* planner = planning::PathPlanners().Find(r.planner());
  return planner && planner->spends_budget();
}

// The deadline a request runs under [ms]: its own deadline_ms where its IDL has one and sets it,
// else cairnd's --deadline-ms (0: none).
template <typename ReqIdl, typename = void>
struct HasDeadlineMs : std::false_type {};
template <typename ReqIdl>
struct HasDeadlineMs<ReqIdl, std::void_t<decltype(std::declval<const ReqIdl&>().deadline_ms())>> : std::true_type {};
template <typename ReqIdl>
int RequestDeadlineMs(const ReqIdl& r, int server_default) {
  if constexpr (HasDeadlineMs<ReqIdl>::value) {
    if (r.deadline_ms() > 0) return static_cast<int>(std::min<int64_t>(r.deadline_ms(), kMaxDeadlineMs));
  }
  return server_default;
}
bool HeavyRequest(const proto::ArmPlanRequest&) { return true; }
bool HeavyRequest(const proto::WorkspaceMapRequest&) { return true; }
bool HeavyRequest(const proto::StewartWorkspaceRequest&) { return true; }

struct DdsServer::Impl : public dds::DataReaderListener, detail::ParticipantParts {
  Impl(const ServerOptions& o, World& w) : options(o), world(w) {}
  ~Impl() override { Shutdown(); }

  struct Job {
    std::string key;
    std::function<void()> run;
    bool heavy = false;  // HeavyRequest: counted against the heavy-work budget
    // Past this while running, the job is abandoned: `abandon` answers TIMEOUT and a fresh
    // worker takes the stuck one's place (max(): never).
    std::chrono::steady_clock::time_point give_up_at = std::chrono::steady_clock::time_point::max();
    std::function<void()> abandon;
  };
  // What each worker runs now, for the supervisor (under `mutex`).
  struct Slot {
    bool busy = false;
    bool abandoned = false;  // its job was answered TIMEOUT and the slot replaced; the thread ends
    std::string key, client;
    bool heavy = false;
    std::chrono::steady_clock::time_point give_up_at;
    std::function<void()> abandon;
  };
  std::vector<std::shared_ptr<Slot>> slots;
  std::thread supervisor;
  int abandoned_jobs = 0;

  // One request/reply topic pair: samples taken on the listener thread become jobs for the
  // workers, which run the shared handler and write the reply.
  template <typename ReqIdl, typename RepIdl, typename ReqPubSub, typename RepPubSub,
            typename Handler, typename Reject>
  bool AddEndpoint(const std::string& query, Handler handler, Reject reject) {
    dds::TypeSupport req_type(new ReqPubSub()), rep_type(new RepPubSub());
    const auto topics = detail::CreateQueryTopics(participant, query, req_type, rep_type);
    if (!topics.request || !topics.reply) return false;
    reply_routes.push_back(std::make_unique<detail::ReplyRoutes>(
        participant, publisher, topics.reply->get_name(), rep_type.get_type_name(),
        options.dds.discovery_servers.empty(), detail::RequestReplyWriterQos()));
    detail::ReplyRoutes* routes = reply_routes.back().get();
    if (!routes->Init(topics.reply)) return false;
    auto drain = [this, routes, handler, reject, query](dds::DataReader* reader) {
      detail::TakeEach<ReqIdl>(reader, [&](const ReqIdl& sample, const dds::SampleInfo& info) {
        const eprosima::fastrtps::rtps::SampleIdentity request_identity = info.sample_identity;
        const std::string client = detail::ReplyRoutes::ClientOf(request_identity.writer_guid().guidPrefix);
        // The call this request belongs to: a DdsClient resend names its call's first write as
        // its related sample identity (other clients' writes name nothing, or something else).
        const auto& related = info.related_sample_identity;
        const bool marked_resend = related != eprosima::fastrtps::rtps::SampleIdentity::unknown() &&
                                   related.writer_guid() == request_identity.writer_guid();
        const std::string call = CallKey(marked_resend ? related : request_identity);
        // The client matches its replies by this identity, not by the id alone.
        auto write = [this, query, request_identity, client, call](const detail::ReplyRoutes::Route& route,
                                                                    const RepIdl& reply) {
          if (!route.matched()) {
            spdlog::debug("{}: no reply reader of {} matched after {} ms; reply '{}' written anyway", query,
                          client, kReplyMatchWait.count(), reply.id());
          }
          eprosima::fastrtps::rtps::WriteParams params;
          params.related_sample_identity(request_identity);
          if (!route.writer()->write(const_cast<RepIdl*>(&reply), params)) {
            spdlog::warn("{}: failed to write reply '{}' on {}", query, reply.id(), route.topic());
            return;
          }
          if (route.matched()) {
            std::lock_guard<std::mutex> lock(mutex);
            answered.Remember(call, std::chrono::steady_clock::now());
          }
          if (spdlog::should_log(spdlog::level::debug)) {
            dds::PublicationMatchedStatus matched;
            route.writer()->get_publication_matched_status(matched);
            spdlog::debug("{}: reply '{}' written on {} ({} readers matched)", query, reply.id(), route.topic(),
                          matched.current_count);
          }
          served.fetch_add(1);
        };
        // A resend is the same request writer (participant and entity) with the same id.
        std::string key = client + '/';
        for (const auto byte : request_identity.writer_guid().entityId.value) key += std::to_string(byte) + '.';
        key += query + '/' + sample.id();
        // A client whose reader is matched is answered at once; one whose reader is not yet (its
        // first reply of this query) or never will be (it died) is left to the courier, which
        // waits for the match, or kReplyMatchWait, without holding this worker.
        auto send = [this, routes, request_identity, write, key](RepIdl& reply) {
          const auto& prefix = request_identity.writer_guid().guidPrefix;
          bool ready = false;
          {
            const auto route = routes->TryFor(prefix, &ready);
            if (ready) return write(route, reply);
          }
          routes->Make(prefix);  // the client's own topic and writer (tens of ms), once
          {
            const auto route = routes->TryFor(prefix, &ready);
            if (ready) return write(route, reply);
          }
          // Until the courier has written it, a resend of this request is still one in flight: the
          // client's early resends (its first seconds, DdsClient) must not compute it again.
          {
            std::lock_guard<std::mutex> lock(mutex);
            delivering.insert(key);
          }
          courier.Add(routes, prefix, std::chrono::steady_clock::now() + kReplyMatchWait,
                      [this, key, write, owned = std::make_shared<RepIdl>(std::move(reply))](
                          const detail::ReplyRoutes::Route& route) {
                        write(route, *owned);
                        std::lock_guard<std::mutex> lock(mutex);
                        delivering.erase(key);
                      });
        };
        const auto received = std::chrono::steady_clock::now();  // deadlines count queueing too
        // One answer per request: the handler's, or TIMEOUT from the supervisor if the handler
        // overran its deadline by kAbandonMargin (then the worker is replaced; AbandonOverdue).
        auto answered = std::make_shared<std::atomic<bool>>(false);
        const int deadline_ms = RequestDeadlineMs(sample, options.default_deadline_ms);
        Job job;
        job.run = [handler, send, sample, received, answered, routes]() mutable {
          RepIdl reply = handler(sample, received);
          routes->SweepIfGone();  // on a worker: a listener thread must not delete writers
          if (!answered->exchange(true)) send(reply);
        };
        job.heavy = HeavyRequest(sample);
        if (deadline_ms > 0)
          job.give_up_at = received + std::chrono::milliseconds(deadline_ms) + AbandonMargin(deadline_ms);
        job.abandon = [reject, send, sample, answered, deadline_ms]() mutable {
          if (answered->exchange(true)) return;
          RepIdl reply = reject(sample, QueryStatus::kTimeout,
                                "the request overran its deadline of " + std::to_string(deadline_ms) +
                                    " ms inside a computation that does not check it; its worker was replaced");
          send(reply);
        };
        const auto admitted = Enqueue(client, key, marked_resend ? call : std::string(), std::move(job));
        spdlog::debug("{}: request '{}' from {}: {}", query, sample.id(), client,
                      admitted == Admission::kQueued      ? "queued"
                      : admitted == Admission::kDuplicate ? "a resend of one in flight"
                      : admitted == Admission::kAnswered  ? "a resend of one answered"
                                                          : "refused, the client is busy");
        if (admitted == Admission::kClientBusy) {
          RepIdl reply = reject(sample, QueryStatus::kInvalidRequest,
                                "more than " + std::to_string(kMaxQueuedPerClient) +
                                    " requests of this client are waiting; retry when some are answered");
          send(reply);
        }
      });
    };
    // The reader is created last, with the drain registered first, so no sample is missed.
    std::lock_guard<std::mutex> lock(drain_mutex);
    dds::DataReader* reader =
        subscriber->create_datareader(topics.request, detail::RequestReplyReaderQos(), nullptr);
    if (!reader) return false;
    drains_[reader] = drain;
    readers_.push_back(reader);
    reader->set_listener(this);
    return true;
  }

  // A registered query (CAIRN_QUERIES): IDL in, the shared handler, IDL out. A handler that
  // throws (a bug, a library's exception) still answers, at once, with INTERNAL_ERROR.
  template <typename Q>
  bool AddQuery() {
    using Idl = detail::QueryIdl<Q>;
    return AddEndpoint<typename Idl::Request, typename Idl::Reply, typename Idl::RequestPubSub,
                       typename Idl::ReplyPubSub>(Q::kName, [this](const typename Idl::Request& r,
                                                                   std::chrono::steady_clock::time_point received) {
      try {
        if (options.fault_queries.count(Q::kName)) throw std::runtime_error("fault injected by --inject-fault");
        if (options.stall_queries.count(Q::kName)) std::this_thread::sleep_for(std::chrono::seconds(60));
        QueryContext request_context = context;
        request_context.received = received;
        const typename Q::Request request = detail::FromIdl(r);
        typename Q::Reply reply = Answer<Q>(request, request_context);
        if (Status sized = detail::CheckSequenceSizes(reply); !sized.ok()) {
          // Never a cut-down reply with status OK: the client learns the answer did not fit.
          spdlog::warn("{} '{}': reply not sent: {}", Q::kName, r.id(), sized.message());
          return detail::ToIdl(StatusReply<Q>(r.id(), QueryStatus::kInvalidRequest,
                                              "the answer does not fit one reply: " + sized.message() +
                                                  "; ask for less (a smaller box or slice)"));
        }
        return detail::ToIdl(reply);
      } catch (const std::exception& e) {
        spdlog::error("{} '{}': internal error: {}", Q::kName, r.id(), e.what());
        return detail::ToIdl(StatusReply<Q>(r.id(), QueryStatus::kInternalError, std::string("internal error: ") + e.what()));
      } catch (...) {
        spdlog::error("{} '{}': internal error (unknown exception)", Q::kName, r.id());
        return detail::ToIdl(StatusReply<Q>(r.id(), QueryStatus::kInternalError, "internal error: unknown exception"));
      }
    },
    [](const typename Idl::Request& r, QueryStatus status, const std::string& why) {
      return detail::ToIdl(StatusReply<Q>(r.id(), status, why));
    });
  }

  // A sensor topic of the world map: each sample is converted, accepted by the MapService
  // (validated, logged with fdatasync, applied) and acknowledged on cairn/sensors/ack; the voxels
  // it changed go out on cairn/world/map_updates. Runs on the listener thread, so samples are
  // applied in arrival order.
  template <typename Idl, typename PubSub>
  bool AddSensorTopic(const std::string& name) {
    dds::TypeSupport type(new PubSub());
    type.register_type(participant);
    auto* topic = participant->create_topic(name, type.get_type_name(), dds::TOPIC_QOS_DEFAULT);
    if (!topic) return false;
    auto drain = [this, name](dds::DataReader* reader) {
      detail::TakeEach<Idl>(reader, [&](const Idl& sample, const dds::SampleInfo& info) {
        // A resend of a sample already answered (its writer did not see the acknowledgement on a
        // lossy link) gets the same acknowledgement again; it is not logged or applied twice.
        const std::string key = sample.sample_id().empty() ? std::string() : AckKey(info, sample.sample_id());
        if (auto cached = RecentAck(key)) {
          WriteAck(info, *cached);
          return;
        }
        Result<uint64_t> seq = Error{};
        if constexpr (std::is_same_v<Idl, proto::StereoSample>) {
          auto s = detail::FromIdl(sample);
          seq = s ? options.map->Accept(std::move(*s)) : Result<uint64_t>(s.error());
        } else {
          seq = options.map->Accept(detail::FromIdl(sample));
        }
        proto::SensorAck ack;
        ack.sample_id(sample.sample_id());
        std::ostringstream writer;
        writer << info.sample_identity.writer_guid();
        ack.writer_guid(writer.str());
        ack.accepted(seq.ok());
        ack.seq(seq ? *seq : 0);
        ack.message(seq ? "accepted" : seq.message());
        if (!seq) spdlog::warn("{}: sample '{}' rejected: {}", name, sample.sample_id(), seq.message());
        RememberAck(key, ack);
        WriteAck(info, ack);
        if (seq) PublishMapUpdate(*seq);
      });
    };
    dds::DataReaderQos qos = detail::RequestReplyReaderQos();
    qos.history().depth = detail::kSensorStreamDepth;
    std::lock_guard<std::mutex> lock(drain_mutex);
    dds::DataReader* reader = subscriber->create_datareader(topic, qos, nullptr);
    if (!reader) return false;
    drains_[reader] = drain;
    readers_.push_back(reader);
    reader->set_listener(this);
    return true;
  }

  // Acknowledgements of the last kRecentAcks samples, by writer GUID and sample id.
  static constexpr size_t kRecentAcks = 4096;
  std::mutex recent_mutex;
  std::unordered_map<std::string, proto::SensorAck> recent_acks;
  std::deque<std::string> recent_order;

  // A call's name: the writer (16 bytes of GUID) and sequence number of its first request write.
  static std::string CallKey(const eprosima::fastrtps::rtps::SampleIdentity& first_write) {
    std::string key(16, '\0');
    const auto& guid = first_write.writer_guid();
    std::copy(guid.guidPrefix.value, guid.guidPrefix.value + 12, key.begin());
    std::copy(guid.entityId.value, guid.entityId.value + 4, key.begin() + 12);
    return key + std::to_string(first_write.sequence_number().to64long());
  }
  static std::string AckKey(const dds::SampleInfo& info, const std::string& sample_id) {
    std::string key(16, '\0');
    for (size_t i = 0; i < 16; ++i) key[i] = static_cast<char>(info.publication_handle.value[i]);
    return key + sample_id;
  }
  std::optional<proto::SensorAck> RecentAck(const std::string& key) {
    if (key.empty()) return std::nullopt;
    std::lock_guard<std::mutex> lock(recent_mutex);
    auto it = recent_acks.find(key);
    if (it == recent_acks.end()) return std::nullopt;
    return it->second;
  }
  void RememberAck(const std::string& key, const proto::SensorAck& ack) {
    if (key.empty()) return;
    std::lock_guard<std::mutex> lock(recent_mutex);
    if (!recent_acks.emplace(key, ack).second) return;
    recent_order.push_back(key);
    if (recent_order.size() > kRecentAcks) {
      recent_acks.erase(recent_order.front());
      recent_order.pop_front();
    }
  }

  void PublishMapUpdate(uint64_t seq) {
    proto::MapUpdate u;
    u.seq(seq);
    options.map->Read([&](const perception::WorldModel& m) {
      u.resolution(m.resolution());
      return 0;
    });
    // Changes are collected under the writer's exclusive section of the map (TakeChanges mutates).
    for (const auto& c : options.map->TakeChanges()) {
      proto::VoxelUpdate v;
      v.center(detail::ToIdl(c.center));
      v.log_odds(c.log_odds);
      u.voxels().push_back(v);
    }
    if (map_updates_writer) map_updates_writer->write(&u);
  }

  bool InitMap() {
    if (!options.map) return true;
    ack_type.register_type(participant);
    updates_type.register_type(participant);
    auto* ack_topic = participant->create_topic(kSensorAckTopic, ack_type.get_type_name(), dds::TOPIC_QOS_DEFAULT);
    auto* upd_topic =
        participant->create_topic("cairn/world/map_updates", updates_type.get_type_name(), dds::TOPIC_QOS_DEFAULT);
    if (!ack_topic || !upd_topic) return false;
    dds::DataWriterQos ack_qos = detail::RequestReplyWriterQos();
    ack_qos.history().depth = detail::kSensorStreamDepth;
    // Acknowledgements go on the sensor client's own topic, as replies do (docs/design.md,
    // "Reply topics"), but they are written on the listener thread, which must not wait for
    // discovery: an ack goes on the shared topic until the client's own is made (by the
    // ack-topic thread) and matched.
    ack_routes = std::make_unique<detail::ReplyRoutes>(participant, publisher, kSensorAckTopic,
                                                       ack_type.get_type_name(),
                                                       options.dds.discovery_servers.empty(), ack_qos);
    map_updates_writer = publisher->create_datawriter(upd_topic, ack_qos);
    if (!ack_routes->Init(ack_topic) || !map_updates_writer) return false;
    ack_topic_maker = std::thread([this] { MakeAckTopics(); });
    return AddSensorTopic<proto::PointCloudSample, proto::PointCloudSamplePubSubType>("cairn/sensors/pointcloud") &&
           AddSensorTopic<proto::RangeSample, proto::RangeSamplePubSubType>("cairn/sensors/ultrasonic") &&
           AddSensorTopic<proto::SkinSample, proto::SkinSamplePubSubType>("cairn/sensors/skin") &&
           AddSensorTopic<proto::StereoSample, proto::StereoSamplePubSubType>("cairn/sensors/stereo");
  }

  Status Init() {
    DdsConfig config = options.dds;
    config.participant_name = "cairnd";
    // Filled even on failure, so that the destructor deletes what was made.
    CAIRN_RETURN_IF_ERROR(detail::CreateParticipant(config, craters_type, this));
    craters_writer = publisher->create_datawriter(craters_topic, detail::WorldStateWriterQos());
    {
      std::lock_guard<std::mutex> lock(mutex);
      for (int i = 0; i < std::max(1, options.worker_threads); ++i) StartWorker();
    }
    supervisor = std::thread([this] { SuperviseLoop(); });
    preparer = std::thread([this] { PrepareLoop(); });
    context.world = &world;
    context.map = options.map;
    context.open_client_files = false;
    context.maps_dir = options.maps_dir;
    context.default_deadline_ms = options.default_deadline_ms;
    bool ok = true;
    ForEachQuery([&](auto q) { ok = ok && AddQuery<decltype(q)>(); });
    craters_ack_type.register_type(participant);
    if (auto* t = participant->create_topic(kCratersAckTopic, craters_ack_type.get_type_name(), dds::TOPIC_QOS_DEFAULT))
      craters_ack_writer = publisher->create_datawriter(t, detail::RequestReplyWriterQos());
    // Crater sets of one world are one instance written by two writers (the client's and
    // cairnd's own republication): with one sample per instance, cairnd's own could replace a
    // client's set in the reader before the listener takes it, and that set would go unanswered.
    dds::DataReaderQos craters_qos = detail::WorldStateReaderQos();
    craters_qos.history().depth = 16;
    craters_reader = subscriber->create_datareader(craters_topic, craters_qos, this);
    // Moving objects: raw points in, filtered tracks out.
    points_type.register_type(participant);
    tracks_type.register_type(participant);
    auto* points_topic = participant->create_topic(kTrackPointsTopic,
                                                   points_type.get_type_name(), dds::TOPIC_QOS_DEFAULT);
    auto* tracks_topic =
        participant->create_topic(kTracksTopic, tracks_type.get_type_name(), dds::TOPIC_QOS_DEFAULT);
    if (points_topic && tracks_topic) {
      dds::DataWriterQos track_qos = detail::WorldStateWriterQos();
      tracks_writer = publisher->create_datawriter(tracks_topic, track_qos);
      dds::DataReaderQos points_qos = detail::RequestReplyReaderQos();
      points_reader = subscriber->create_datareader(points_topic, points_qos, this);
    }
    if (!ok || !craters_writer || !craters_ack_writer || !craters_reader || !tracks_writer || !points_reader) {
      return Error{"cannot create DDS readers/writers"};
    }
    if (!InitMap()) {
      return Error{"cannot create the world-map DDS topics"};
    }
    return Status();
  }

  // Work is queued per client (the requesting participant) and taken round-robin, so one client
  // flooding cairnd with slow requests delays only itself: every other client's next request is
  // at most one job per busy client behind. A resend of a request still in flight (same writer,
  // same id) is not computed twice; the one reply answers both. Nor is a resend of a call already
  // answered (`resent_call`, the call it names; empty for a request that is no marked resend).
  enum class Admission { kQueued, kDuplicate, kAnswered, kClientBusy };
  static constexpr size_t kMaxQueuedPerClient = 64;

  Admission Enqueue(const std::string& client, const std::string& key, const std::string& resent_call, Job job) {
    std::lock_guard<std::mutex> lock(mutex);
    if (in_flight.count(key) || delivering.count(key)) return Admission::kDuplicate;
    if (!resent_call.empty() && answered.Contains(resent_call, std::chrono::steady_clock::now()))
      return Admission::kAnswered;
    auto& q = queues[client];
    if (q.size() >= kMaxQueuedPerClient) return Admission::kClientBusy;
    if (q.empty()) order.push_back(client);
    in_flight.insert(key);
    job.key = key;
    q.push_back(std::move(job));
    cv.notify_all();  // a woken worker may be held back by a client's share; wake them all
    return Admission::kQueued;
  }

  // Dispatch by topic: a reader of a transient-local topic (craters) can fire before
  // create_datareader has returned its pointer.
  void on_data_available(dds::DataReader* reader) override {
    const std::string topic = reader->get_topicdescription()->get_name();
    if (topic == kCratersTopic) {
      OnCraters(reader);
      return;
    }
    if (topic == kTrackPointsTopic) {
      OnTrackPoints(reader);
      return;
    }
    std::function<void(dds::DataReader*)> drain;
    {
      std::lock_guard<std::mutex> lock(drain_mutex);
      auto it = drains_.find(reader);
      if (it == drains_.end()) return;
      drain = it->second;
    }
    drain(reader);
  }

  void OnCraters(dds::DataReader* reader) {
    detail::TakeEach<proto::CraterSet>(reader, [&](const proto::CraterSet& sample, const dds::SampleInfo& info) {
      const bool own = info.publication_handle == craters_writer->get_instance_handle();
      if (own || sample.world_id() != options.world_id) return;
      if (sample.version() == world.version()) {
        // A set we installed, sent again (a resend, a late joiner's copy): acknowledged. Another
        // set under the installed version is refused: it used to be acknowledged as "installed"
        // while the old set stayed.
        const bool same = detail::FromIdl(sample.craters()) == world.craters();
        if (!same) {
          const std::string why = "version " + std::to_string(sample.version()) +
                                  " is installed with another crater set; send this one as a newer version";
          spdlog::error("rejected crater set version {} for world '{}': {}", sample.version(), sample.world_id(), why);
          AckCraters(sample, false, why);
          return;
        }
        AckCraters(sample, true, "version " + std::to_string(sample.version()) + " is installed");
        return;
      }
      if (sample.version() < world.version() || sample.version() - world.version() > kMaxCraterVersionStep) {
        const std::string why =
            sample.version() < world.version()
                ? "versions must increase (current " + std::to_string(world.version()) + ")"
                : "version " + std::to_string(sample.version()) + " jumps more than " +
                      std::to_string(kMaxCraterVersionStep) + " past the current " + std::to_string(world.version()) +
                      " (a version near the top would lock out every later set)";
        spdlog::error("rejected crater set version {} for world '{}': {}", sample.version(), sample.world_id(), why);
        AckCraters(sample, false, why);
        return;
      }
      const Status installed = world.SetCraters(detail::FromIdl(sample.craters()), sample.version());
      if (!installed.ok()) {
        spdlog::error("rejected crater set version {} for world '{}': {}", sample.version(),
                      sample.world_id(), installed.message());
        AckCraters(sample, false, installed.message());
        return;
      }
      spdlog::info("crater set version {} installed ({} craters)", sample.version(),
                   sample.craters().size());
      {
        // Fused into the map and acknowledged by the preparer thread: the map's log sync and the
        // writes must not run on the listener thread, which also serves discovery.
        std::lock_guard<std::mutex> lock(prepare_mutex);
        prepare_wanted = true;
        fuse_pending.push_back({sample, world.craters()});
      }
      prepare_cv.notify_one();
      PublishWorldCraters();  // keep the state alive for late joiners after the sender leaves
    });
  }

  void AckCraters(const proto::CraterSet& set, bool accepted, const std::string& message) {
    if (!craters_ack_writer) return;
    proto::CraterSetAck ack;
    ack.world_id(set.world_id());
    ack.version(set.version());
    ack.accepted(accepted);
    ack.message(message);
    craters_ack_writer->write(&ack);
  }

  // Known craters are part of the world model (brief: "fused from ... known crater polygons"): an
  // installed set also becomes the map's crater layer, through the log like any sensor sample, so
  // it survives a restart and `cairn build-map` of the log sees it too. The layer keeps the map's
  // crater depth (CraterSet carries none).
  // Returns what to add to the acknowledgement ("" when fused or there is no map).
  std::string FuseCratersIntoMap(const std::vector<geometry::Ring>& craters, uint64_t version) {
    if (!options.map) return "";
    SensorSample s;
    s.kind = SampleKind::kCraters;
    s.t = std::chrono::duration<double>(std::chrono::system_clock::now().time_since_epoch()).count();
    s.craters.craters = craters;
    s.craters.version = version;
    s.craters.depth = options.map->Read([](const perception::WorldModel& m) { return m.crater_depth(); });
    auto seq = options.map->Accept(std::move(s));
    if (seq) {
      PublishMapUpdate(*seq);
      return "";
    }
    spdlog::warn("crater set installed for planning but not in the world map: {}", seq.message());
    return "; not in the world map: " + seq.message();
  }

  // Taken on the listener thread so that each object's points stay in time order.
  void OnTrackPoints(dds::DataReader* reader) {
    detail::TakeEach<proto::TrackPoint>(reader, [&](const proto::TrackPoint& sample) {
      auto added = tracker.Add(sample.object_id(), sample.t(), detail::FromIdl(sample.position()));
      if (!added) {
        spdlog::warn("track point rejected: {}", added.message());
        return;
      }
      if (!added->has_value()) return;  // not enough points for a track yet
      const TrackMsg* track = &**added;
      proto::Track out;
      out.object_id(track->object_id);
      out.t(track->t);
      out.position(detail::ToIdl(track->position));
      out.velocity(detail::ToIdl(track->velocity));
      out.curvature(track->curvature);
      out.s0(track->s0);
      out.sigma(track->sigma);
      out.samples(track->samples);
      tracks_writer->write(&out);
      // The track is a moving obstacle of the world model from now on.
      MovingObstacleMsg moving;
      moving.id = track->object_id;
      moving.t = track->t;
      moving.position = track->position;
      moving.velocity = track->velocity;
      moving.curvature = track->curvature;
      world.UpdateMovingObstacle(moving);
    });
  }

  // Heavy work (sampling planners, arm plans, workspace sweeps: seconds each, by the client's own
  // time_limit or grid) may hold all workers but one, across all clients: the last worker stays
  // for light queries, so a path on the prepared graph is answered while two clients plan for 9 s.
  int HeavyBudget() const { return std::max(1, std::max(1, options.worker_threads) - 1); }

  // A worker takes the next client in round-robin order that is below its share of the workers
  // (all but one of them, at least one) and whose next job fits the heavy-work budget: one
  // client's slow requests can never occupy every worker, and neither can several clients' heavy
  // ones, so another client's light query starts at once instead of waiting for them.
  void WorkLoop(std::shared_ptr<Slot> slot) {
    const int share = std::max(1, std::max(1, options.worker_threads) - 1);
    for (;;) {
      Job job;
      std::string client;
      {
        std::unique_lock<std::mutex> lock(mutex);
        std::deque<std::string>::iterator pick;
        cv.wait(lock, [&] {
          if (stopping) return true;
          pick = std::find_if(order.begin(), order.end(), [&](const std::string& c) {
            auto r = running.find(c);
            if (r != running.end() && r->second >= share) return false;
            return !queues[c].front().heavy || heavy_running < HeavyBudget();
          });
          return pick != order.end();
        });
        if (stopping) return;
        client = std::move(*pick);
        order.erase(pick);
        auto& q = queues[client];
        job = std::move(q.front());
        q.pop_front();
        if (q.empty()) queues.erase(client);
        else order.push_back(client);  // its next job waits for every other client's turn
        ++running[client];
        if (job.heavy) ++heavy_running;
        slot->busy = true;
        slot->key = job.key, slot->client = client, slot->heavy = job.heavy;
        slot->give_up_at = job.give_up_at;
        slot->abandon = job.abandon;
      }
      try {
        job.run();
      } catch (const std::exception& e) {
        spdlog::error("query failed with an internal error: {}", e.what());
      }
      {
        std::lock_guard<std::mutex> lock(mutex);
        slot->busy = false;
        slot->abandon = nullptr;
        if (slot->abandoned) return;  // the supervisor settled its accounts and replaced it
        Settle(job.key, client, job.heavy);
      }
      cv.notify_all();  // a worker held back by this client's share may take its next job now
    }
  }

  // Under `mutex`: a job no longer runs (done, or abandoned).
  void Settle(const std::string& key, const std::string& client, bool heavy) {
    in_flight.erase(key);
    if (--running[client] <= 0) running.erase(client);
    if (heavy) --heavy_running;
  }

  // Under `mutex`: one more worker, with its own slot.
  void StartWorker() {
    auto slot = std::make_shared<Slot>();
    slots.push_back(slot);
    workers.emplace_back([this, slot] { WorkLoop(slot); });
  }

  // Handlers check their deadlines (OMPL's termination condition, the graph builder, CGAL's
  // growth); one that does not — a library loop a request's parameters make endless — would hold
  // its worker for ever and the pool would shrink by one per such request. The supervisor answers
  // such a job TIMEOUT once it is AbandonMargin past its deadline, and starts a fresh worker in
  // its place; the stuck thread ends when (if) its computation does, its answer dropped.
  static std::chrono::milliseconds AbandonMargin(int deadline_ms) {
    return std::chrono::milliseconds(1000 + deadline_ms / 2);
  }
  void SuperviseLoop() {
    for (;;) {
      std::vector<std::function<void()>> answer;
      {
        std::unique_lock<std::mutex> lock(mutex);
        cv.wait_for(lock, std::chrono::milliseconds(100), [this] { return stopping; });
        if (stopping) return;
        const auto now = std::chrono::steady_clock::now();
        const size_t n = slots.size();
        for (size_t i = 0; i < n; ++i) {
          auto slot = slots[i];
          if (!slot->busy || slot->abandoned || now < slot->give_up_at) continue;
          slot->abandoned = true;
          ++abandoned_jobs;
          spdlog::error("request {} overran its deadline by {} ms in a computation that does not check it; answered "
                        "TIMEOUT, its worker replaced ({} abandoned so far)",
                        slot->key,
                        std::chrono::duration_cast<std::chrono::milliseconds>(now - slot->give_up_at).count(),
                        abandoned_jobs);
          answer.push_back(slot->abandon);
          Settle(slot->key, slot->client, slot->heavy);
          StartWorker();
        }
      }
      for (auto& a : answer)
        if (a) a();
      if (!answer.empty()) cv.notify_all();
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
    courier.Stop();  // before the routes' writers go
    cancel_builds = true;  // a background graph build stops at its next check
    prepare_cv.notify_all();
    if (preparer.joinable()) preparer.join();
    {
      std::lock_guard<std::mutex> lock(ack_topic_mutex);  // no lost wake-up of the maker
    }
    ack_topic_cv.notify_all();
    if (ack_topic_maker.joinable()) ack_topic_maker.join();
    if (participant) {
      // Readers first, so no listener callback runs while the rest goes away.
      for (auto* r : readers_) subscriber->delete_datareader(r);
      readers_.clear();
      if (craters_reader) subscriber->delete_datareader(craters_reader);
      if (points_reader) subscriber->delete_datareader(points_reader);
      craters_reader = points_reader = nullptr;
    }
    if (supervisor.joinable()) supervisor.join();
    // workers[i] runs slots[i]. An abandoned worker still inside its computation is detached:
    // it ends with the process (cairnd's stop has its own 2 s bound); the others are joined.
    std::vector<std::thread> all;
    std::vector<bool> stuck;
    {
      std::lock_guard<std::mutex> lock(mutex);
      all.swap(workers);
      for (const auto& s : slots) stuck.push_back(s->abandoned && s->busy);
    }
    for (size_t i = 0; i < all.size(); ++i) {
      if (!all[i].joinable()) continue;
      if (i < stuck.size() && stuck[i]) all[i].detach();
      else all[i].join();
    }
    if (participant) {
      participant->delete_contained_entities();
      dds::DomainParticipantFactory::get_instance()->delete_participant(participant);
      participant = nullptr;
    }
  }

  ServerOptions options;
  World& world;
  QueryContext context;
  dds::TypeSupport craters_type{new proto::CraterSetPubSubType()};
  dds::DataWriter* craters_writer = nullptr;
  dds::DataReader* craters_reader = nullptr;
  dds::TypeSupport points_type{new proto::TrackPointPubSubType()};
  dds::TypeSupport tracks_type{new proto::TrackPubSubType()};
  dds::DataReader* points_reader = nullptr;
  dds::DataWriter* tracks_writer = nullptr;
  Tracker tracker;
  dds::TypeSupport ack_type{new proto::SensorAckPubSubType()};
  dds::TypeSupport craters_ack_type{new proto::CraterSetAckPubSubType()};
  dds::DataWriter* craters_ack_writer = nullptr;
  dds::TypeSupport updates_type{new proto::MapUpdatePubSubType()};
  std::unique_ptr<detail::ReplyRoutes> ack_routes;  // outlives the participant
  // Makes sensor clients' own acknowledgement topics off the listener thread.
  std::thread ack_topic_maker;
  std::mutex ack_topic_mutex;
  std::condition_variable ack_topic_cv;
  std::deque<eprosima::fastrtps::rtps::GuidPrefix_t> ack_topics_wanted;

  void WriteAck(const dds::SampleInfo& info, proto::SensorAck& ack) {
    const auto& client = info.sample_identity.writer_guid().guidPrefix;
    bool made = true;
    const auto route = ack_routes->Now(client, &made);
    route.writer()->write(&ack);
    spdlog::debug("ack of '{}' written on {}", ack.sample_id(), route.topic());
    if (!made) {
      {
        std::lock_guard<std::mutex> lock(ack_topic_mutex);
        if (std::find(ack_topics_wanted.begin(), ack_topics_wanted.end(), client) == ack_topics_wanted.end())
          ack_topics_wanted.push_back(client);
      }
      ack_topic_cv.notify_one();
    }
  }

  void MakeAckTopics() {
    for (;;) {
      eprosima::fastrtps::rtps::GuidPrefix_t client;
      {
        std::unique_lock<std::mutex> lock(ack_topic_mutex);
        ack_topic_cv.wait(lock, [this] { return cancel_builds.load() || !ack_topics_wanted.empty(); });
        if (cancel_builds) return;
        client = ack_topics_wanted.front();
        ack_topics_wanted.pop_front();
      }
      ack_routes->Make(client);
    }
  }
  dds::DataWriter* map_updates_writer = nullptr;
  std::vector<dds::DataReader*> readers_;
  std::vector<std::unique_ptr<detail::ReplyRoutes>> reply_routes;  // one per query; outlive the participant
  detail::ReplyCourier courier;  // replies whose client's reader is not matched yet
  static constexpr std::chrono::milliseconds kReplyMatchWait{500};
  std::mutex drain_mutex;
  std::map<dds::DataReader*, std::function<void(dds::DataReader*)>> drains_;

  std::mutex mutex, publish_mutex;
  std::condition_variable cv;
  int heavy_running = 0;  // heavy jobs running now (at most HeavyBudget())
  std::map<std::string, std::deque<Job>> queues;  // per client
  std::deque<std::string> order;                   // clients with queued work, round-robin
  std::set<std::string> in_flight;                 // writer/query/id of queued or running jobs
  std::set<std::string> delivering;                // ... and of replies the courier still holds
  detail::AnsweredCalls answered;                  // calls whose reply reached a matched reader
  std::map<std::string, int> running;              // client -> jobs its workers run now
  bool stopping = false, stopped = false;
  std::vector<std::thread> workers;
  // Builds the graphs of a newly installed crater set off the query path (World::PrepareRecent).
  std::thread preparer;
  std::mutex prepare_mutex;
  std::condition_variable prepare_cv;
  bool prepare_wanted = false;
  std::atomic<bool> cancel_builds{false};

  void PrepareLoop() {
    std::vector<std::pair<proto::CraterSet, std::vector<geometry::Ring>>> fuse;
    for (;;) {
      {
        std::unique_lock<std::mutex> lock(prepare_mutex);
        prepare_cv.wait(lock, [this] { return prepare_wanted || cancel_builds.load(); });
        if (cancel_builds) return;
        prepare_wanted = false;
        fuse.swap(fuse_pending);
      }
      for (auto& [set, craters] : fuse) {
        const std::string fused = FuseCratersIntoMap(craters, set.version());
        AckCraters(set, true,
                   "installed " + std::to_string(set.craters().size()) + " craters as version " +
                       std::to_string(set.version()) + fused);
      }
      fuse.clear();
      world.PrepareRecent(&cancel_builds);
    }
  }
  std::atomic<uint64_t> served{0};
  // Installed crater sets waiting for the preparer: fused into the map, then acknowledged.
  std::vector<std::pair<proto::CraterSet, std::vector<geometry::Ring>>> fuse_pending;
};

DdsServer::DdsServer(std::unique_ptr<Impl> impl) : impl_(std::move(impl)) {}
DdsServer::~DdsServer() { Stop(); }

Result<std::unique_ptr<DdsServer>> DdsServer::Start(const ServerOptions& options, World& world) {
  auto impl = std::make_unique<Impl>(options, world);
  CAIRN_RETURN_IF_ERROR(impl->Init());
  return std::unique_ptr<DdsServer>(new DdsServer(std::move(impl)));
}

bool DdsServer::PublishWorldCraters() { return impl_->PublishWorldCraters(); }
void DdsServer::Stop() {
  if (impl_) impl_->Shutdown();
}
uint64_t DdsServer::requests_served() const { return impl_->served.load(); }

}  // namespace cairn::services
