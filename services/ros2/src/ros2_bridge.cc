#include "cairn/services/ros2_bridge.h"

#include <fastdds/dds/domain/DomainParticipantFactory.hpp>
#include <fastdds/dds/publisher/DataWriter.hpp>
#include <fastdds/dds/publisher/Publisher.hpp>
#include <fastdds/dds/topic/Topic.hpp>
#include <spdlog/spdlog.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <condition_variable>
#include <deque>
#include <mutex>
#include <optional>
#include <set>
#include <thread>

#include "cairn/bags/laser_scan.h"
#include "cairn/bags/point_cloud2.h"
#include "cairn/bags/range.h"
#include "cairn/bags/tf_buffer.h"
#include "cairn/geometry/polygon.h"  // FullPrecision
#include "cairn/proto/ros2PubSubTypes.h"
#include "detail/participant.h"
#include "ros2_map_messages.h"

namespace cairn::services {
namespace dds = eprosima::fastdds::dds;
namespace msg = ::sensor_msgs::msg::dds_;
using Clock = std::chrono::steady_clock;

std::string Ros2TopicName(const std::string& name) { return "rt/" + (name.rfind('/', 0) == 0 ? name.substr(1) : name); }

std::string CheckRos2BridgeOptions(const Ros2BridgeOptions& o) {
  if (!(o.domain_id >= 0 && o.domain_id <= 232)) return "ROS_DOMAIN_ID must be in [0, 232], got " + std::to_string(o.domain_id);
  if (o.clouds.empty() && o.scans.empty() && o.ranges.empty()) return "--ros2-clouds names no topic";
  for (const auto* topics : {&o.clouds, &o.scans, &o.ranges})
    for (const auto& c : *topics)
      if (c.empty() || c == "/" || c.find_first_of(" \t\n") != std::string::npos)
        return "--ros2-clouds / --ros2-scans / --ros2-ranges: '" + c + "' is not a ROS 2 topic name";
  if (o.frame_id.empty()) return "--ros2-frame-id is empty";
  if (!(o.tf_wait >= 0 && o.tf_wait <= 60)) return "--ros2-tf-wait must be in [0, 60] s";
  if (!(o.map_period >= 0.01 && o.map_period <= 3600)) return "--ros2-map-period must be in [0.01, 3600] s";
  if (std::isnan(o.min_z) || std::isnan(o.max_z) || !(o.min_z < o.max_z))
    return "pointcloud_min_z must be below pointcloud_max_z, got " + geometry::FullPrecision(o.min_z) + " and " +
           geometry::FullPrecision(o.max_z);
  if (std::isnan(o.occupancy_min_z) || std::isnan(o.occupancy_max_z) || !(o.occupancy_min_z < o.occupancy_max_z))
    return "occupancy_min_z must be below occupancy_max_z, got " + geometry::FullPrecision(o.occupancy_min_z) +
           " and " + geometry::FullPrecision(o.occupancy_max_z);
  if (Status m = perception::ValidateSensorModel(o.sensor_model); !m.ok()) return "sensor_model: " + m.message();
  return bags::CheckGroundFilter(o.filter_ground, o.base_frame, o.ground);
}

Result<bool> Ros2LocalhostOnly(const char* localhost_only, const char* discovery_range) {
  const std::string range = discovery_range ? discovery_range : "";
  if (!range.empty()) {
    if (range == "LOCALHOST") return true;
    if (range == "SUBNET" || range == "SYSTEM_DEFAULT") return false;
    if (range == "OFF")
      return Error{"ROS_AUTOMATIC_DISCOVERY_RANGE=OFF (static peers only) is not supported by cairnd --ros2; use "
                   "LOCALHOST or SUBNET"};
    return Error{"ROS_AUTOMATIC_DISCOVERY_RANGE must be SYSTEM_DEFAULT, LOCALHOST, SUBNET or OFF, got '" + range + "'"};
  }
  const std::string only = localhost_only ? localhost_only : "";
  if (only.empty() || only == "0") return false;
  if (only == "1") return true;
  return Error{"ROS_LOCALHOST_ONLY must be 0 or 1, got '" + only + "'"};
}

namespace {

// A cloud, scan or range reading decoded in its own frame, waiting for (or given) its transform.
struct PendingSample {
  std::string topic, frame;
  int32_t sec = 0;
  uint32_t nanosec = 0;
  std::vector<Eigen::Vector3d> p_S;
  double max_range = -1;                 // a LaserScan's range_max (bags::DecodeLaserScan)
  std::optional<bags::DecodedRange> cone;  // a Range reading
  Clock::time_point arrived;
};

// ROS 2's tf2_ros listener QoS: /tf reliable volatile (a lost transform would change where a cloud
// lands; a best-effort reader would never have it repaired), /tf_static reliable transient local
// (its history is what a late listener needs).
dds::DataReaderQos ReaderQos(dds::ReliabilityQosPolicyKind reliability, dds::DurabilityQosPolicyKind durability,
                             int32_t depth) {
  dds::DataReaderQos q = dds::DATAREADER_QOS_DEFAULT;
  q.reliability().kind = reliability;
  q.durability().kind = durability;
  q.history().kind = dds::KEEP_LAST_HISTORY_QOS;
  q.history().depth = depth;
  q.endpoint().history_memory_policy = eprosima::fastrtps::rtps::DYNAMIC_RESERVE_MEMORY_MODE;
  return q;
}
const dds::DataReaderQos kTfReader = ReaderQos(dds::RELIABLE_RELIABILITY_QOS, dds::VOLATILE_DURABILITY_QOS, 100);
const dds::DataReaderQos kStaticTfReader =
    ReaderQos(dds::RELIABLE_RELIABILITY_QOS, dds::TRANSIENT_LOCAL_DURABILITY_QOS, 100);

// Sensor topics get two readers. A reliable one, keep all of at most kReliableSamples: it matches
// reliable publishers only, and since samples are taken from it only while the worker's queue has
// room, a publisher faster than the map is held back by DDS's own flow control instead of losing
// clouds. A best-effort one matches every publisher (ROS 2's sensor-data QoS is best effort) and
// skips the samples of publishers the reliable reader has: one reader alone could not have both.
constexpr int32_t kReliableSamples = 16;
dds::DataReaderQos ReliableSensorReader() {
  dds::DataReaderQos q = ReaderQos(dds::RELIABLE_RELIABILITY_QOS, dds::VOLATILE_DURABILITY_QOS, 1);
  q.history().kind = dds::KEEP_ALL_HISTORY_QOS;
  q.resource_limits().max_samples = kReliableSamples;
  q.resource_limits().max_instances = 1;
  q.resource_limits().max_samples_per_instance = kReliableSamples;
  q.resource_limits().allocated_samples = 1;
  return q;
}
const dds::DataReaderQos kBestEffortSensorReader =
    ReaderQos(dds::BEST_EFFORT_RELIABILITY_QOS, dds::VOLATILE_DURABILITY_QOS, 5);

enum class SensorKind { kCloud, kScan, kRange };

// One sensor topic's readers, and the reliable publishers its reliable reader has matched.
struct SensorTopic {
  SensorKind kind;
  std::string name;  // the DDS topic, rt/...
  dds::DataReader* reliable = nullptr;
  dds::DataReader* best_effort = nullptr;
  std::set<dds::InstanceHandle_t> reliable_writers;  // guarded by the bridge's mutex
};

// The map topics: reliable, keep last 1, transient local when latched (octomap_server's latch).
dds::DataWriterQos MapWriterQos(bool latch) {
  dds::DataWriterQos q = detail::WorldStateWriterQos();  // reliable, transient local, keep last 1
  if (!latch) q.durability().kind = dds::VOLATILE_DURABILITY_QOS;
  q.endpoint().history_memory_policy = eprosima::fastrtps::rtps::DYNAMIC_RESERVE_MEMORY_MODE;
  return q;
}

}  // namespace

struct Ros2Bridge::Impl : dds::DataReaderListener {
  Ros2BridgeOptions o;
  std::optional<perception::SensorModel> model;  // the clouds' model when it is not OctoMap's
  MapService* map = nullptr;
  bags::TfBuffer tf{120};
  bags::BagOptions placement;
  dds::DomainParticipant* participant = nullptr;
  dds::Publisher* publisher = nullptr;
  dds::Subscriber* subscriber = nullptr;
  dds::DataReader* tf_reader = nullptr;
  dds::DataReader* tf_static_reader = nullptr;
  std::vector<std::unique_ptr<SensorTopic>> sensors;
  dds::DataWriter* binary_writer = nullptr;
  dds::DataWriter* full_writer = nullptr;
  dds::DataWriter* projected_writer = nullptr;
  dds::DataWriter* markers_writer = nullptr;
  dds::TypeSupport tf_type{new ::tf2_msgs::msg::dds_::TFMessage_PubSubType()};
  dds::TypeSupport cloud_type{new msg::PointCloud2_PubSubType()};
  dds::TypeSupport scan_type{new msg::LaserScan_PubSubType()};
  dds::TypeSupport range_type{new msg::Range_PubSubType()};
  dds::TypeSupport octomap_type{new ::octomap_msgs::msg::dds_::Octomap_PubSubType()};
  dds::TypeSupport grid_type{new ::nav_msgs::msg::dds_::OccupancyGrid_PubSubType()};
  dds::TypeSupport markers_type{new ::visualization_msgs::msg::dds_::MarkerArray_PubSubType()};

  static constexpr size_t kMaxPending = 256;  // samples queued for the worker
  mutable std::mutex m;  // guards everything below
  std::deque<PendingSample> pending;
  IngestCountsMsg counts;
  int32_t last_sec = 0;  // stamp of the newest sample applied: the published map's header.stamp
  uint32_t last_nanosec = 0;
  std::condition_variable wake;
  bool stop = false;
  std::thread publishing;

  ~Impl() override {
    {
      std::lock_guard<std::mutex> hold(m);
      stop = true;
    }
    wake.notify_all();
    if (publishing.joinable()) publishing.join();
    if (participant) {
      participant->delete_contained_entities();
      dds::DomainParticipantFactory::get_instance()->delete_participant(participant);
    }
  }

  // Called holding `m`: the counts as the `stats` map query shows them.
  void Report() { map->ReportIngest(counts); }

  Status Create(const DdsConfig& base) {
    DdsConfig config = base;
    config.domain_id = o.domain_id;
    config.partitions.clear();  // ROS 2 topics live in the default partition
    config.participant_name = "cairnd_ros2";
    if (o.localhost_only) {
      config.profile = TransportProfile::kLoopback;
      config.initial_peers.clear(), config.interfaces.clear(), config.discovery_servers.clear();
    }
    participant = dds::DomainParticipantFactory::get_instance()->create_participant(
        config.domain_id, detail::MakeParticipantQos(config), nullptr, dds::StatusMask::none());
    if (!participant) return Error{"the ROS 2 participant (domain " + std::to_string(o.domain_id) + ") was refused"};
    publisher = participant->create_publisher(dds::PUBLISHER_QOS_DEFAULT);
    subscriber = participant->create_subscriber(dds::SUBSCRIBER_QOS_DEFAULT);
    if (!publisher || !subscriber) return Error{"the ROS 2 participant refused a publisher or subscriber"};
    for (auto* type : {&tf_type, &cloud_type, &scan_type, &range_type, &octomap_type, &grid_type, &markers_type})
      if (type->register_type(participant) != ReturnCode_t::RETCODE_OK) return Error{"a ROS 2 type was refused"};
    const auto reader = [&](const std::string& ros_name, dds::TypeSupport& type, const dds::DataReaderQos& qos) {
      return detail::CreateReaderOfNewTopic(participant, subscriber, Ros2TopicName(ros_name), type.get_type_name(), qos,
                                            this);
    };
    tf_reader = reader("/tf", tf_type, kTfReader);
    tf_static_reader = reader("/tf_static", tf_type, kStaticTfReader);
    if (!tf_reader || !tf_static_reader) return Error{"the ROS 2 participant refused rt/tf or rt/tf_static"};
    const std::pair<const std::vector<std::string>*, std::pair<SensorKind, dds::TypeSupport*>> kinds[] = {
        {&o.clouds, {SensorKind::kCloud, &cloud_type}},
        {&o.scans, {SensorKind::kScan, &scan_type}},
        {&o.ranges, {SensorKind::kRange, &range_type}}};
    for (const auto& [topics, kind] : kinds)
      for (const auto& t : *topics) {
        auto sensor = std::make_unique<SensorTopic>();
        sensor->kind = kind.first;
        sensor->name = Ros2TopicName(t);
        sensor->reliable = reader(t, *kind.second, ReliableSensorReader());
        auto* description = participant->lookup_topicdescription(sensor->name);
        sensor->best_effort =
            description ? subscriber->create_datareader(description, kBestEffortSensorReader, this) : nullptr;
        if (!sensor->reliable || !sensor->best_effort)
          return Error{"the ROS 2 participant refused " + sensor->name};
        sensors.push_back(std::move(sensor));
      }
    const auto writer = [&](const std::string& ros_name, dds::TypeSupport& type) -> dds::DataWriter* {
      auto* topic = participant->create_topic(Ros2TopicName(ros_name), type.get_type_name(), dds::TOPIC_QOS_DEFAULT);
      return topic ? publisher->create_datawriter(topic, MapWriterQos(o.latch)) : nullptr;
    };
    binary_writer = writer("/octomap_binary", octomap_type);
    full_writer = writer("/octomap_full", octomap_type);
    projected_writer = writer("/projected_map", grid_type);
    markers_writer = writer("/occupied_cells_vis_array", markers_type);
    if (!binary_writer || !full_writer || !projected_writer || !markers_writer)
      return Error{"the ROS 2 participant refused a map topic (rt/octomap_binary, rt/octomap_full, rt/projected_map, "
                   "rt/occupied_cells_vis_array)"};
    {
      std::lock_guard<std::mutex> hold(m);
      counts.source = "ros2";
      Report();
    }
    publishing = std::thread([this] { Work(); });
    return Status();
  }

  SensorTopic* SensorOf(dds::DataReader* r) const {
    for (const auto& s : sensors)
      if (s->reliable == r || s->best_effort == r) return s.get();
    return nullptr;
  }

  void on_data_available(dds::DataReader* reader) override {
    if (reader == tf_reader || reader == tf_static_reader) return ReceiveTransforms(reader, reader == tf_static_reader);
    if (SensorTopic* s = SensorOf(reader)) Take(*s, reader);
  }

  void on_subscription_matched(dds::DataReader* reader, const dds::SubscriptionMatchedStatus& info) override {
    SensorTopic* s = SensorOf(reader);
    if (!s || reader != s->reliable) return;
    std::lock_guard<std::mutex> hold(m);
    if (info.current_count_change > 0) s->reliable_writers.insert(info.last_publication_handle);
    if (info.current_count_change < 0) s->reliable_writers.erase(info.last_publication_handle);
  }

  // Samples DDS knows were lost: a reliable publisher's history overwrote them before they were
  // delivered (keep last), or a best-effort one's never came whole. The best-effort reader's are
  // counted only while no reliable publisher is matched (it also sees their samples, and its
  // losses cannot be told apart by publisher).
  void on_sample_lost(dds::DataReader* reader, const dds::SampleLostStatus& status) override {
    SensorTopic* s = SensorOf(reader);
    if (!s) return;
    std::lock_guard<std::mutex> hold(m);
    if (reader == s->reliable || s->reliable_writers.empty()) {
      counts.lost += status.total_count_change;
      Report();
    }
  }

  // Takes what `reader` holds: from the reliable reader only while the queue has room (the rest
  // waits in DDS, holding the publisher back), from the best-effort one everything (what does not
  // fit is dropped and counted as overflow), skipping reliable publishers' samples there.
  void Take(SensorTopic& s, dds::DataReader* reader) {
    const bool reliable = reader == s.reliable;
    const auto room = [&] {
      std::lock_guard<std::mutex> hold(m);
      return pending.size() < kMaxPending;
    };
    const auto take = [&](auto sample) {
      dds::SampleInfo info;
      while ((!reliable || room()) && reader->take_next_sample(&sample, &info) == ReturnCode_t::RETCODE_OK) {
        if (!info.valid_data) continue;
        if (!reliable) {
          std::lock_guard<std::mutex> hold(m);
          if (s.reliable_writers.count(info.publication_handle)) continue;
        }
        Receive(s.name, sample, reliable);
      }
    };
    switch (s.kind) {
      case SensorKind::kCloud: return take(msg::PointCloud2_());
      case SensorKind::kScan: return take(msg::LaserScan_());
      case SensorKind::kRange: return take(msg::Range_());
    }
  }

  // The worker's refill: reliable readers' samples left in DDS while the queue was full.
  void TakeWaiting() {
    for (const auto& s : sensors)
      if (s->reliable->get_unread_count() > 0) Take(*s, s->reliable);
  }

  void ReceiveTransforms(dds::DataReader* reader, bool is_static) {
    detail::TakeEach<::tf2_msgs::msg::dds_::TFMessage_>(reader, [&](const ::tf2_msgs::msg::dds_::TFMessage_& msg) {
      std::lock_guard<std::mutex> hold(m);
      for (const auto& t : msg.transforms()) {
        bags::StampedTransform s;
        s.parent = t.header().frame_id(), s.child = t.child_frame_id();
        s.sec = t.header().stamp().sec(), s.nanosec = t.header().stamp().nanosec();
        const auto& tr = t.transform().translation();
        const auto& q = t.transform().rotation();
        s.translation = {tr.x(), tr.y(), tr.z()};
        s.rotation = Eigen::Quaterniond(q.w(), q.x(), q.y(), q.z());
        if (tf.Add(s, is_static)) ++counts.transforms;
      }
      Report();
    });
    wake.notify_all();
  }

  // Decoding, as the bag readers decode the same messages (bags/point_cloud2.h, laser_scan.h,
  // range.h): a refusal is counted and logged with the reason.
  static Result<PendingSample> Decode(const msg::PointCloud2_& c) {
    bags::PointCloud2View v;
    v.height = c.height(), v.width = c.width(), v.is_bigendian = c.is_bigendian();
    v.point_step = c.point_step(), v.row_step = c.row_step();
    for (const auto& f : c.fields()) v.fields.push_back({f.name(), f.offset(), f.datatype(), f.count()});
    v.data = c.data().data(), v.size = c.data().size();
    auto decoded = bags::DecodePointCloud2(v);
    if (!decoded) return Error{decoded.message()};
    PendingSample p;
    p.p_S = std::move(decoded->p_S);
    return p;
  }
  static Result<PendingSample> Decode(const msg::LaserScan_& s) {
    bags::LaserScanView v;
    v.angle_min = s.angle_min(), v.angle_increment = s.angle_increment();
    v.range_min = s.range_min(), v.range_max = s.range_max();
    v.ranges = s.ranges().data(), v.count = s.ranges().size();
    auto decoded = bags::DecodeLaserScan(v);
    if (!decoded) return Error{decoded.message()};
    PendingSample p;
    p.p_S = std::move(decoded->p_S);
    p.max_range = decoded->max_range;
    return p;
  }
  static Result<PendingSample> Decode(const msg::Range_& r) {
    auto decoded = bags::DecodeRange({r.field_of_view(), r.min_range(), r.max_range(), r.range()});
    if (!decoded) return Error{decoded.message()};
    PendingSample p;
    p.cone = *decoded;
    return p;
  }

  // `held`: from a reliable reader, which is taken only while there is room, so it is never the
  // one to overflow the queue (two listeners may pass the room check together).
  template <typename Msg>
  void Receive(const std::string& topic, const Msg& message, bool held) {
    auto decoded = Decode(message);
    std::lock_guard<std::mutex> hold(m);
    ++counts.received;
    if (!decoded) {
      ++counts.rejected;
      Report();
      spdlog::warn("{}: a message refused: {}", topic, decoded.message());
      return;
    }
    if (!held && pending.size() >= kMaxPending) {  // the worker is far behind: the oldest goes, counted
      pending.pop_front();
      ++counts.overflow;
    }
    PendingSample& p = *decoded;
    p.topic = topic, p.frame = message.header().frame_id();
    p.sec = message.header().stamp().sec(), p.nanosec = message.header().stamp().nanosec();
    p.arrived = Clock::now();
    pending.push_back(std::move(p));
    Report();
    wake.notify_all();
  }

  // Places and applies the waiting samples in arrival order; one whose transform has not come
  // waits (and the samples behind it), until tf_wait has passed: then it is dropped and counted.
  // Runs on the worker thread, called holding `m` and letting it go while it places and applies:
  // the listeners only decode and queue, so DDS's receive thread is never held up by the map
  // (when it was, a burst overflowed loopback's socket buffers and clouds were lost).
  void Drain(std::unique_lock<std::mutex>& hold) {
    for (;;) {
      if (pending.size() < kMaxPending / 2) {  // room again: what waits in the reliable readers
        hold.unlock();
        TakeWaiting();
        hold.lock();
      }
      if (pending.empty() || stop) return;
      PendingSample c = std::move(pending.front());
      pending.pop_front();
      hold.unlock();  // placing and applying take time: the listeners go on queueing meanwhile
      bags::TopicReport scratch;
      auto placed = tf.Place(c.topic, o.frame_id, c.frame, c.sec, c.nanosec, c.p_S, c.max_range, placement, &scratch,
                             c.cone ? &*c.cone : nullptr);
      if (!placed) {
        const bool waited_enough = Clock::now() - c.arrived >= std::chrono::duration<double>(o.tf_wait);
        const bool hopeless = c.sec < 0 || (c.sec == 0 && c.nanosec == 0) || c.frame.empty();
        if (!waited_enough && !hopeless) {
          hold.lock();
          pending.push_front(std::move(c));
          return;
        }
        spdlog::warn("{}: a sample in frame {} at {}.{:09d} dropped: {}", c.topic, c.frame, c.sec, c.nanosec,
                     scratch.skipped.empty() ? std::string("?") : scratch.skipped.begin()->first);
        hold.lock();
        ++counts.no_transform;
        Report();
        continue;
      }
      auto accepted = map->Accept(SampleFromPlaced(*placed, o.max_range, this->model));
      if (!accepted) spdlog::warn("{}: a sample refused: {}", c.topic, accepted.message());
      hold.lock();
      if (accepted) {
        ++counts.applied;
        last_sec = c.sec, last_nanosec = c.nanosec;
      } else {
        ++counts.rejected;
      }
      Report();
    }
  }

  // The four map topics from one reading of the map; written after the map's lock is let go (a
  // large map takes a while on the wire, and the map's writer must not wait for it).
  bool Publish(const ros2::MapHeader& h) {
    struct Messages {
      ::octomap_msgs::msg::dds_::Octomap_ binary, full;
      ros2::DisplayMessages display;
    };
    Messages out = map->Read([&](const perception::WorldModel& w) {
      return Messages{ros2::BinaryMapMessage(w, h), ros2::FullMapMessage(w, h),
                      ros2::DisplayMessagesOf(w, h, o.occupancy_min_z, o.occupancy_max_z, o.filter_speckles)};
    });
    // Every writer gets its message even when one fails: a failure is reported, not hidden.
    bool ok = binary_writer->write(&out.binary);
    ok &= full_writer->write(&out.full);
    ok &= projected_writer->write(&out.display.projected);
    ok &= markers_writer->write(&out.display.occupied);
    return ok;
  }

  // The worker: applies queued samples as their transforms allow, and publishes the map when it
  // changed and map_period has passed.
  void Work() {
    uint64_t published = std::numeric_limits<uint64_t>::max();  // the first map goes out, empty or not
    auto last = Clock::now() - std::chrono::hours(1);
    std::unique_lock<std::mutex> hold(m);
    while (!stop) {
      wake.wait_for(hold, std::chrono::milliseconds(50));
      if (stop) break;
      Drain(hold);
      if (Clock::now() - last < std::chrono::duration<double>(o.map_period)) continue;
      const uint64_t seq = map->last_seq();
      if (seq == published) continue;
      const ros2::MapHeader header{last_sec, last_nanosec, o.frame_id};
      hold.unlock();  // serialising a large map must not hold the samples back
      const bool written = Publish(header);
      hold.lock();
      if (!written) {
        spdlog::warn("ROS 2: a map topic refused the map at seq {}", seq);
        continue;
      }
      published = seq;
      last = Clock::now();
      ++counts.maps_published;
      Report();
    }
  }
};

Ros2Bridge::Ros2Bridge(std::unique_ptr<Impl> impl) : impl_(std::move(impl)) {}
Ros2Bridge::~Ros2Bridge() = default;

Result<std::unique_ptr<Ros2Bridge>> Ros2Bridge::Start(const Ros2BridgeOptions& options, const DdsConfig& dds,
                                                      MapService* map) {
  if (const std::string bad = CheckRos2BridgeOptions(options); !bad.empty()) return Error{bad};
  auto impl = std::make_unique<Impl>();
  impl->o = options;
  impl->map = map;
  impl->placement.min_z = options.min_z, impl->placement.max_z = options.max_z;
  if (options.sensor_model != perception::SensorModel{}) impl->model = options.sensor_model;
  impl->placement.filter_ground = options.filter_ground;
  impl->placement.base_frame = options.base_frame;
  impl->placement.ground = options.ground;
  CAIRN_RETURN_IF_ERROR(impl->Create(dds));
  return std::unique_ptr<Ros2Bridge>(new Ros2Bridge(std::move(impl)));
}

IngestCountsMsg Ros2Bridge::counts() const {
  std::lock_guard<std::mutex> hold(impl_->m);
  return impl_->counts;
}

}  // namespace cairn::services
