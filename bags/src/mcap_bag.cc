#include "cairn/bags/mcap_bag.h"

#include <algorithm>
#include <filesystem>
#include <limits>
#include <optional>
#include <set>

#include "cairn/bags/ros1_bag.h"
#include "cairn/geometry/polygon.h"  // FullPrecision
#include "bag_directory.h"
#include "db3_reader.h"
#include "mcap_reader.h"
#include "placement.h"
#include "ros2_files.h"
#include "ros2_messages.h"

namespace cairn::bags {

bool IsDb3Path(const std::string& path);

namespace {

constexpr const char* kPointCloud2 = "sensor_msgs/msg/PointCloud2";
constexpr const char* kLaserScan = "sensor_msgs/msg/LaserScan";
constexpr const char* kRange = "sensor_msgs/msg/Range";
constexpr const char* kTfMessage = "tf2_msgs/msg/TFMessage";

bool Readable(const std::string& type) { return type == kPointCloud2 || type == kLaserScan || type == kRange; }

using detail::ForEachMessage;
using detail::Ros2Message;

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
  return detail::Place(tf, W, options, m.topic, frame, stamp, p_S, max_range, r, sink,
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
  if (const std::string bad = detail::CheckOptions(options); !bad.empty()) return Error{bad};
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
  CAIRN_RETURN_IF_ERROR(detail::ForEachMessageInLogTimeOrder(paths, [&](const Ros2Message& m) -> Status {
    if (!chosen.count(m.topic)) return Status();
    return Sample(m, tf, W, options, &report.topics[m.topic], sink);
  }));
  return report;
}

namespace {

// What bag-info gathers, file after file.
struct InfoBuilder {
  BagInfo* info;
  uint64_t first = std::numeric_limits<uint64_t>::max(), last = 0;
  std::map<std::pair<std::string, std::string>, size_t> edges;

  void Transforms(const std::string& topic, const std::string& type, const std::string& encoding, const uint8_t* data,
                  size_t size) {
    const bool is_static = topic == "/tf_static";
    if (!(topic == "/tf" || is_static) || type != kTfMessage || encoding != "cdr") return;
    auto tf = detail::DecodeRos2TfMessage(data, size);
    if (!tf) return;  // counted with the topic; its transforms are not in the tree
    for (const auto& t : *tf) {
      auto [it, added] = edges.emplace(std::make_pair(t.header.frame_id, t.child_frame_id), info->tf_tree.size());
      if (added) info->tf_tree.push_back({t.header.frame_id, t.child_frame_id, is_static, 0});
      ++info->tf_tree[it->second].samples;
    }
  }

  // Every message of the file.
  Status Scan(const std::string& file) {
    return ForEachMessage(file, [&](const Ros2Message& m) -> Status {
      ++info->messages;
      first = std::min(first, m.log_time), last = std::max(last, m.log_time);
      auto& topic = info->topics[m.topic];
      topic.type = m.type, topic.serialization = m.encoding;
      ++topic.messages;
      Transforms(m.topic, m.type, m.encoding, m.data, m.size);
      return Status();
    });
  }

  // An MCAP file by its summary: counts and times from its Statistics record, the TF tree from
  // the chunks that hold /tf or /tf_static messages only (their ChunkIndex records say which).
  // False, with nothing gathered, when the summary cannot answer: none, damaged, no statistics,
  // or transforms outside any indexed chunk.
  bool FromSummary(const std::string& file) {
    const auto summary = detail::ReadMcapSummary(file);
    if (!summary || !summary->has_statistics) return false;
    std::set<uint16_t> tf_channels;
    uint64_t counted = 0;
    for (const auto& [id, n] : summary->channel_message_counts) {
      if (!summary->channels.count(id)) return false;
      counted += n;
      const std::string& topic = summary->channels.at(id).topic;
      if (n > 0 && (topic == "/tf" || topic == "/tf_static")) tf_channels.insert(id);
    }
    if (counted != summary->message_count) return false;
    std::vector<const detail::McapSummary::Chunk*> tf_chunks;
    for (const auto& c : summary->chunks)
      if (std::any_of(c.channels.begin(), c.channels.end(), [&](uint16_t id) { return tf_channels.count(id) > 0; }))
        tf_chunks.push_back(&c);
    if (!tf_channels.empty() && summary->chunks.empty()) return false;  // unchunked: only a scan finds them
    BagInfo scratch = *info;
    InfoBuilder part{&scratch, first, last, edges};
    for (const auto* c : tf_chunks) {
      const Status read = detail::ReadMcapChunk(
          file, *summary, c->start_offset, c->length,
          [&](const detail::McapChannel& ch, const detail::McapSchema* schema, const detail::McapMessage& m) {
            part.Transforms(ch.topic, schema ? schema->name : std::string(), ch.message_encoding, m.data, m.size);
            return Status();
          });
      if (!read.ok()) return false;
    }
    for (const auto& [id, n] : summary->channel_message_counts) {
      const auto& ch = summary->channels.at(id);
      auto& topic = scratch.topics[ch.topic];
      const auto schema = summary->schemas.find(ch.schema_id);
      topic.type = schema == summary->schemas.end() ? "(no schema)" : schema->second.name;
      topic.serialization = ch.message_encoding;
      topic.messages += static_cast<int64_t>(n);
    }
    scratch.messages += static_cast<int64_t>(summary->message_count);
    if (summary->message_count > 0) {
      part.first = std::min(part.first, summary->message_start_time);
      part.last = std::max(part.last, summary->message_end_time);
    }
    *info = std::move(scratch);
    first = part.first, last = part.last, edges = std::move(part.edges);
    return true;
  }
};

}  // namespace

Result<BagInfo> Ros2BagInfo(const std::string& path) {
  BagInfo info;
  info.path = path;
  std::vector<std::string> files = {path};
  if (detail::IsBagDirectory(path)) {
    auto named = detail::BagDirectoryFiles(path);
    if (!named) return named.error();
    files = *named;
    info.files = files;
  }
  info.storage = IsDb3Path(files.empty() ? path : files.front()) ? "sqlite3" : "mcap";
  InfoBuilder b{&info, std::numeric_limits<uint64_t>::max(), 0, {}};
  info.summary_used = !files.empty();
  for (const auto& file : files) {
    std::error_code ec;
    info.bytes += static_cast<int64_t>(std::filesystem::file_size(file, ec));
    if (IsMcapPath(file) && b.FromSummary(file)) continue;
    info.summary_used = false;
    CAIRN_RETURN_IF_ERROR(b.Scan(file));
  }
  if (info.messages > 0) info.start = double(b.first) * 1e-9, info.end = double(b.last) * 1e-9;
  return info;
}

Result<BagInfo> ReadBagInfo(const std::string& path) {
  if (IsRos1BagPath(path)) return Ros1BagInfo(path);
  if (IsMcapPath(path) || IsDb3Path(path) || detail::IsBagDirectory(path)) return Ros2BagInfo(path);
  return Error{"bag-info reads ROS 1 bags (.bag) and ROS 2 bags (.mcap, .db3, a bag directory); got " + path};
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
