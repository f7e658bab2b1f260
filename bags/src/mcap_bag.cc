#include "cairn/bags/mcap_bag.h"

#include <algorithm>
#include <limits>
#include <optional>
#include <set>

#include "cairn/bags/ros1_bag.h"
#include "cairn/geometry/polygon.h"  // FullPrecision
#include "bag_directory.h"
#include "db3_reader.h"
#include "mcap_reader.h"
#include "placement.h"
#include "ros2_messages.h"

namespace cairn::bags {

bool IsDb3Path(const std::string& path);

namespace {

constexpr const char* kPointCloud2 = "sensor_msgs/msg/PointCloud2";
constexpr const char* kLaserScan = "sensor_msgs/msg/LaserScan";
constexpr const char* kRange = "sensor_msgs/msg/Range";
constexpr const char* kTfMessage = "tf2_msgs/msg/TFMessage";

bool Readable(const std::string& type) { return type == kPointCloud2 || type == kLaserScan || type == kRange; }

// One message of a ROS 2 bag, whatever its storage (MCAP, SQLite).
struct Ros2Message {
  const std::string& topic;
  const std::string& type;      // e.g. sensor_msgs/msg/PointCloud2
  const std::string& encoding;  // cdr
  const uint8_t* data;
  size_t size;
  uint64_t log_time;  // [ns]
};
using Ros2Visitor = std::function<Status(const Ros2Message&)>;

Status ForEachMcapMessage(const std::string& path, const Ros2Visitor& visit) {
  static const std::string kNoSchema = "(no schema)";
  return detail::ScanMcap(path, [&](const detail::McapChannel& c, const detail::McapSchema* schema,
                                    const detail::McapMessage& m) {
    return visit({c.topic, schema ? schema->name : kNoSchema, c.message_encoding, m.data, m.size, m.log_time});
  });
}

Status ForEachMessage(const std::string& path, const Ros2Visitor& visit) {
  if (IsDb3Path(path)) return detail::ForEachDb3Message(path, [&](const detail::Db3Message& m) {
      return visit({m.topic, m.type, m.encoding, m.data, m.size, m.log_time});
    });
  return ForEachMcapMessage(path, visit);
}

// Pass 1: the topics, their types and counts, and every transform.
struct Survey {
  std::map<std::string, std::string> types;
  std::map<std::string, int64_t> counts;
  std::vector<std::pair<geometry_msgs::TransformStamped, bool>> transforms;  // (transform, static)
  int64_t messages = 0;
  uint64_t first = std::numeric_limits<uint64_t>::max(), last = 0;
  std::map<std::string, int64_t> tf_refused;  // reason -> messages
};

Status SurveyFile(const std::string& path, Survey* s) {
  return ForEachMessage(path, [&](const Ros2Message& m) -> Status {
    ++s->messages;
    s->first = std::min(s->first, m.log_time), s->last = std::max(s->last, m.log_time);
    s->types[m.topic] = m.type;
    ++s->counts[m.topic];
    const bool is_static = m.topic == "/tf_static";
    if ((m.topic == "/tf" || is_static) && m.type == kTfMessage && m.encoding == "cdr") {
      auto tf = detail::DecodeRos2TfMessage(m.data, m.size);
      if (!tf) {
        ++s->tf_refused[tf.message()];
        return Status();
      }
      for (auto& t : *tf) s->transforms.emplace_back(std::move(t), is_static);
    }
    return Status();
  });
}

// One sensor message into the map, or the reason it was skipped.
Status Sample(const Ros2Message& m, const tf2::BufferCore& tf, const std::string& W, const BagOptions& options,
              TopicReport* r, const ScanSink& sink) {
  ++r->messages;
  if (m.encoding != "cdr") {
    ++r->skipped["message encoding '" + m.encoding + "' (only cdr is read)"];
    return Status();
  }
  std::string frame;
  ros::Time stamp;
  std::vector<Eigen::Vector3d> p_S;
  double max_range = -1;
  std::optional<DecodedRange> cone;
  if (r->type == kPointCloud2) {
    auto msg = detail::DecodeRos2PointCloud2(m.data, m.size);
    if (!msg) return ++r->skipped[msg.message()], Status();
    auto cloud = DecodePointCloud2(msg->view);
    if (!cloud) return ++r->skipped[cloud.message()], Status();
    r->nonfinite_points += cloud->nonfinite;
    p_S = std::move(cloud->p_S);
    frame = msg->header.frame_id;
    if (!detail::StampOf(msg->header.sec, msg->header.nanosec, &stamp)) return ++r->skipped["header.stamp out of range"], Status();
  } else if (r->type == kRange) {
    auto msg = detail::DecodeRos2Range(m.data, m.size);
    if (!msg) return ++r->skipped[msg.message()], Status();
    auto decoded = DecodeRange(msg->view);
    if (!decoded) return ++r->skipped[decoded.message()], Status();
    cone = *decoded;
    frame = msg->header.frame_id;
    if (!detail::StampOf(msg->header.sec, msg->header.nanosec, &stamp)) return ++r->skipped["header.stamp out of range"], Status();
  } else {
    auto msg = detail::DecodeRos2LaserScan(m.data, m.size);
    if (!msg) return ++r->skipped[msg.message()], Status();
    auto scan = DecodeLaserScan(msg->view);
    if (!scan) return ++r->skipped[scan.message()], Status();
    r->no_return_beams += scan->no_return;
    r->invalid_beams += scan->invalid;
    p_S = std::move(scan->p_S);
    max_range = scan->max_range;
    frame = msg->header.frame_id;
    if (!detail::StampOf(msg->header.sec, msg->header.nanosec, &stamp)) return ++r->skipped["header.stamp out of range"], Status();
  }
  if (Status h = detail::CheckHeader(stamp, &frame); !h.ok()) return ++r->skipped[h.message()], Status();
  return detail::Place(tf, W, options.tf_tolerance, m.topic, frame, stamp, p_S, max_range, r, sink,
                       cone ? &*cone : nullptr);
}

}  // namespace

bool IsMcapPath(const std::string& path) {
  return path.size() > 5 && path.compare(path.size() - 5, 5, ".mcap") == 0;
}
bool IsDb3Path(const std::string& path) {
  return path.size() > 4 && path.compare(path.size() - 4, 4, ".db3") == 0;
}
bool IsBagDirectoryPath(const std::string& path) { return detail::IsBagDirectory(path); }

Result<BagReport> ReadMcapBags(const std::vector<std::string>& paths, const BagOptions& options, const ScanSink& sink) {
  if (!(options.tf_tolerance >= 0 && options.tf_tolerance <= 3600))
    return Error{"--tf-tolerance must be in [0, 3600] s, got " + geometry::FullPrecision(options.tf_tolerance)};
  Survey survey;
  for (const auto& path : paths) CAIRN_RETURN_IF_ERROR(SurveyFile(path, &survey));
  BagReport report;
  report.messages = survey.messages;
  std::set<std::string> chosen;
  for (const auto& topic : options.topics) {
    auto it = survey.types.find(topic);
    if (it == survey.types.end()) return Error{"--topics: the bags have no topic " + topic};
    if (!Readable(it->second))
      return Error{"--topics: " + topic + " is a " + it->second + "; only " + kPointCloud2 + ", " + kLaserScan +
                   " and " + kRange + " topics are read"};
    chosen.insert(topic);
  }
  for (const auto& [topic, type] : survey.types) {
    if (options.topics.empty() && Readable(type)) chosen.insert(topic);
    if (chosen.count(topic))
      report.topics[topic].type = type;
    else if (topic != "/tf" && topic != "/tf_static")
      report.other_topics[topic] = type;
  }
  if (chosen.empty()) return report;
  const double span = survey.last >= survey.first ? double(survey.last - survey.first) * 1e-9 : 0.0;
  tf2::BufferCore tf{detail::CacheFor(span)};
  for (const auto& [t, is_static] : survey.transforms)
    if (detail::SetTransform(&tf, t, is_static)) ++(is_static ? report.tf_static_transforms : report.tf_transforms);
  const std::string W = detail::ChooseFixedFrame(options, tf, &report.fixed_frame_reason);
  report.fixed_frame = W;
  for (const auto& path : paths)
    CAIRN_RETURN_IF_ERROR(ForEachMessage(path, [&](const Ros2Message& m) -> Status {
      if (!chosen.count(m.topic)) return Status();
      return Sample(m, tf, W, options, &report.topics[m.topic], sink);
    }));
  return report;
}

Result<BagReport> ReadBags(const std::vector<std::string>& given, const BagOptions& options, const ScanSink& sink) {
  // A bag directory stands for its files, in metadata.yaml's order.
  std::vector<std::string> paths;
  for (const auto& p : given) {
    if (!detail::IsBagDirectory(p)) {
      paths.push_back(p);
      continue;
    }
    auto files = detail::BagDirectoryFiles(p);
    if (!files) return files.error();
    paths.insert(paths.end(), files->begin(), files->end());
  }
  const auto ros1 = std::count_if(paths.begin(), paths.end(), IsRos1BagPath);
  const auto mcap = std::count_if(paths.begin(), paths.end(),
                                  [](const std::string& p) { return IsMcapPath(p) || IsDb3Path(p); });
  const auto n = static_cast<long>(paths.size());
  if (ros1 == n) return ReadRos1Bags(paths, options, sink);
  if (mcap == n) return ReadMcapBags(paths, options, sink);
  return Error{"give ROS 1 bags (.bag) or ROS 2 bag files (.mcap, .db3), one kind at a time"};
}

}  // namespace cairn::bags
