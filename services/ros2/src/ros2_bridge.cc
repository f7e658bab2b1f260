#include "cairn/services/ros2_bridge.h"

#include <fastdds/dds/domain/DomainParticipantFactory.hpp>
#include <fastdds/dds/publisher/DataWriter.hpp>
#include <fastdds/dds/publisher/Publisher.hpp>
#include <fastdds/dds/topic/Topic.hpp>
#include <spdlog/spdlog.h>

#include <atomic>
#include <chrono>
#include <cmath>
#include <condition_variable>
#include <deque>
#include <mutex>
#include <thread>

#include "cairn/bags/point_cloud2.h"
#include "cairn/bags/tf_buffer.h"
#include "cairn/geometry/polygon.h"  // FullPrecision
#include "cairn/proto/ros2PubSubTypes.h"
#include "detail/participant.h"

namespace cairn::services {
namespace dds = eprosima::fastdds::dds;
namespace msg = ::sensor_msgs::msg::dds_;
using Clock = std::chrono::steady_clock;

std::string Ros2TopicName(const std::string& name) { return "rt/" + (name.rfind('/', 0) == 0 ? name.substr(1) : name); }

std::string CheckRos2BridgeOptions(const Ros2BridgeOptions& o) {
  if (!(o.domain_id >= 0 && o.domain_id <= 232)) return "ROS_DOMAIN_ID must be in [0, 232], got " + std::to_string(o.domain_id);
  if (o.clouds.empty()) return "--ros2-clouds names no topic";
  for (const auto& c : o.clouds)
    if (c.empty() || c == "/" || c.find_first_of(" \t\n") != std::string::npos)
      return "--ros2-clouds: '" + c + "' is not a ROS 2 topic name";
  if (o.frame_id.empty()) return "--ros2-frame-id is empty";
  if (!(o.tf_wait >= 0 && o.tf_wait <= 60)) return "--ros2-tf-wait must be in [0, 60] s";
  if (!(o.map_period >= 0.01 && o.map_period <= 3600)) return "--ros2-map-period must be in [0.01, 3600] s";
  if (std::isnan(o.min_z) || std::isnan(o.max_z) || !(o.min_z < o.max_z))
    return "pointcloud_min_z must be below pointcloud_max_z, got " + geometry::FullPrecision(o.min_z) + " and " +
           geometry::FullPrecision(o.max_z);
  return "";
}

namespace {

// A cloud decoded in its own frame, waiting for (or given) its transform.
struct PendingCloud {
  std::string topic, frame;
  int32_t sec = 0;
  uint32_t nanosec = 0;
  std::vector<Eigen::Vector3d> p_S;
  Clock::time_point arrived;
};

// ROS 2's tf2_ros listener QoS: /tf reliable volatile (a lost transform would change where a cloud
// lands; a best-effort reader would never have it repaired), /tf_static reliable transient local
// (its history is what a late listener needs). Clouds: best effort, so that both sensor-data
// (best-effort) and reliable publishers match.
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
const dds::DataReaderQos kCloudReader = ReaderQos(dds::BEST_EFFORT_RELIABILITY_QOS, dds::VOLATILE_DURABILITY_QOS, 5);

// The .bt stream's data part: what octomap_msgs' binaryMapToMsg puts in Octomap.data
// (OcTree::writeBinaryData, after the file header's "data" line).
std::vector<char> BinaryData(const std::string& bt) {
  const size_t at = bt.find("\ndata\n");
  if (at == std::string::npos) return {};
  return std::vector<char>(bt.begin() + static_cast<std::ptrdiff_t>(at + 6), bt.end());
}

}  // namespace

struct Ros2Bridge::Impl : dds::DataReaderListener {
  Ros2BridgeOptions o;
  MapService* map = nullptr;
  bags::TfBuffer tf{120};
  bags::BagOptions placement;
  dds::DomainParticipant* participant = nullptr;
  dds::Publisher* publisher = nullptr;
  dds::Subscriber* subscriber = nullptr;
  dds::DataReader* tf_reader = nullptr;
  dds::DataReader* tf_static_reader = nullptr;
  std::vector<dds::DataReader*> cloud_readers;
  dds::DataWriter* binary_writer = nullptr;
  dds::TypeSupport tf_type{new ::tf2_msgs::msg::dds_::TFMessage_PubSubType()};
  dds::TypeSupport cloud_type{new msg::PointCloud2_PubSubType()};
  dds::TypeSupport octomap_type{new ::octomap_msgs::msg::dds_::Octomap_PubSubType()};

  static constexpr size_t kMaxPending = 256;  // clouds queued for the worker
  mutable std::mutex m;  // guards everything below
  std::deque<PendingCloud> pending;
  Counts counts;
  int32_t last_sec = 0;  // stamp of the newest cloud applied: the published map's header.stamp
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

  Status Create(const DdsConfig& base) {
    DdsConfig config = base;
    config.domain_id = o.domain_id;
    config.partitions.clear();  // ROS 2 topics live in the default partition
    config.participant_name = "cairnd_ros2";
    participant = dds::DomainParticipantFactory::get_instance()->create_participant(
        config.domain_id, detail::MakeParticipantQos(config), nullptr, dds::StatusMask::none());
    if (!participant) return Error{"the ROS 2 participant (domain " + std::to_string(o.domain_id) + ") was refused"};
    publisher = participant->create_publisher(dds::PUBLISHER_QOS_DEFAULT);
    subscriber = participant->create_subscriber(dds::SUBSCRIBER_QOS_DEFAULT);
    if (!publisher || !subscriber) return Error{"the ROS 2 participant refused a publisher or subscriber"};
    for (auto* type : {&tf_type, &cloud_type, &octomap_type})
      if (type->register_type(participant) != ReturnCode_t::RETCODE_OK) return Error{"a ROS 2 type was refused"};
    const auto reader = [&](const std::string& ros_name, dds::TypeSupport& type, const dds::DataReaderQos& qos) {
      return detail::CreateReaderOfNewTopic(participant, subscriber, Ros2TopicName(ros_name), type.get_type_name(), qos,
                                            this);
    };
    tf_reader = reader("/tf", tf_type, kTfReader);
    tf_static_reader = reader("/tf_static", tf_type, kStaticTfReader);
    if (!tf_reader || !tf_static_reader) return Error{"the ROS 2 participant refused rt/tf or rt/tf_static"};
    for (const auto& c : o.clouds) {
      cloud_readers.push_back(reader(c, cloud_type, kCloudReader));
      if (!cloud_readers.back()) return Error{"the ROS 2 participant refused " + Ros2TopicName(c)};
    }
    auto* topic = participant->create_topic(Ros2TopicName("/octomap_binary"), octomap_type.get_type_name(),
                                            dds::TOPIC_QOS_DEFAULT);
    dds::DataWriterQos wq = detail::WorldStateWriterQos();  // reliable, transient local, keep last 1
    wq.endpoint().history_memory_policy = eprosima::fastrtps::rtps::DYNAMIC_RESERVE_MEMORY_MODE;
    binary_writer = topic ? publisher->create_datawriter(topic, wq) : nullptr;
    if (!binary_writer) return Error{"the ROS 2 participant refused rt/octomap_binary"};
    publishing = std::thread([this] { Work(); });
    return Status();
  }

  void on_data_available(dds::DataReader* reader) override {
    if (reader == tf_reader || reader == tf_static_reader) {
      const bool is_static = reader == tf_static_reader;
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
      });
      wake.notify_all();
      return;
    }
    std::string topic = reader->get_topicdescription()->get_name();
    detail::TakeEach<msg::PointCloud2_>(reader, [&](const msg::PointCloud2_& cloud) { Receive(topic, cloud); });
  }

  void Receive(const std::string& topic, const msg::PointCloud2_& c) {
    bags::PointCloud2View v;
    v.height = c.height(), v.width = c.width(), v.is_bigendian = c.is_bigendian();
    v.point_step = c.point_step(), v.row_step = c.row_step();
    for (const auto& f : c.fields()) v.fields.push_back({f.name(), f.offset(), f.datatype(), f.count()});
    v.data = c.data().data(), v.size = c.data().size();
    auto decoded = bags::DecodePointCloud2(v);
    std::lock_guard<std::mutex> hold(m);
    ++counts.clouds;
    if (!decoded) {
      ++counts.rejected;
      spdlog::warn("{}: a PointCloud2 refused: {}", topic, decoded.message());
      return;
    }
    if (pending.size() >= kMaxPending) {  // the worker is far behind: the oldest goes, counted
      pending.pop_front();
      ++counts.overflow;
    }
    pending.push_back({topic, c.header().frame_id(), c.header().stamp().sec(), c.header().stamp().nanosec(),
                       std::move(decoded->p_S), Clock::now()});
    wake.notify_all();
  }

  // Places and applies the waiting clouds in arrival order; one whose transform has not come
  // waits (and the clouds behind it), until tf_wait has passed: then it is dropped and counted.
  // Runs on the worker thread, called holding `m` and letting it go while it places and applies:
  // the listeners only decode and queue, so DDS's receive thread is never held up by the map
  // (when it was, a burst overflowed loopback's socket buffers and clouds were lost).
  void Drain(std::unique_lock<std::mutex>& hold) {
    while (!pending.empty() && !stop) {
      PendingCloud c = std::move(pending.front());
      pending.pop_front();
      hold.unlock();  // placing and applying take time: the listeners go on queueing meanwhile
      bags::TopicReport scratch;
      auto placed = tf.Place(c.topic, o.frame_id, c.frame, c.sec, c.nanosec, c.p_S, -1, placement, &scratch);
      if (!placed) {
        const bool waited_enough = Clock::now() - c.arrived >= std::chrono::duration<double>(o.tf_wait);
        const bool hopeless = c.sec < 0 || (c.sec == 0 && c.nanosec == 0) || c.frame.empty();
        if (!waited_enough && !hopeless) {
          hold.lock();
          pending.push_front(std::move(c));
          return;
        }
        spdlog::warn("{}: a cloud in frame {} at {}.{:09d} dropped: {}", c.topic, c.frame, c.sec, c.nanosec,
                     scratch.skipped.empty() ? std::string("?") : scratch.skipped.begin()->first);
        hold.lock();
        ++counts.no_transform;
        continue;
      }
      auto accepted = map->Accept(SampleFromPlaced(*placed, o.max_range));
      if (!accepted) spdlog::warn("{}: a cloud refused: {}", c.topic, accepted.message());
      hold.lock();
      if (accepted) {
        ++counts.applied;
        last_sec = c.sec, last_nanosec = c.nanosec;
      } else {
        ++counts.rejected;
      }
    }
  }

  // The worker: applies queued clouds as their transforms allow, and publishes the map when it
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
      const int32_t sec = last_sec;
      const uint32_t nanosec = last_nanosec;
      hold.unlock();  // serialising a large map must not hold the clouds back
      ::octomap_msgs::msg::dds_::Octomap_ out;
      out.header().stamp().sec(sec);
      out.header().stamp().nanosec(nanosec);
      out.header().frame_id(o.frame_id);
      out.binary(true);
      out.id("OcTree");
      map->Read([&](const perception::WorldModel& w) {
        out.resolution(w.resolution());
        out.data(BinaryData(w.BinaryBytes()));
        return 0;
      });
      const bool written = binary_writer->write(&out);
      hold.lock();
      if (!written) continue;
      published = seq;
      last = Clock::now();
      ++counts.maps_published;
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
  CAIRN_RETURN_IF_ERROR(impl->Create(dds));
  return std::unique_ptr<Ros2Bridge>(new Ros2Bridge(std::move(impl)));
}

Ros2Bridge::Counts Ros2Bridge::counts() const {
  std::lock_guard<std::mutex> hold(impl_->m);
  return impl_->counts;
}

}  // namespace cairn::services
