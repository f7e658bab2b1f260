#include "cairn/bags/ros1_bag.h"

#include <rosbag/bag.h>
#include <rosbag/view.h>
#include <sensor_msgs/LaserScan.h>
#include <sensor_msgs/PointCloud2.h>
#include <sensor_msgs/Range.h>
#include <tf2/buffer_core.h>
#include <tf2/exceptions.h>
#include <tf2_msgs/TFMessage.h>

#include <Eigen/Geometry>
#include <algorithm>
#include <memory>
#include <optional>
#include <set>

#include "cairn/bags/laser_scan.h"
#include "cairn/bags/point_cloud2.h"
#include "cairn/bags/range.h"
#include "cairn/geometry/polygon.h"  // FullPrecision
#include "placement.h"

namespace cairn::bags {
namespace {

constexpr const char* kPointCloud2 = "sensor_msgs/PointCloud2";
constexpr const char* kLaserScan = "sensor_msgs/LaserScan";
constexpr const char* kRange = "sensor_msgs/Range";

bool Readable(const std::string& type) { return type == kPointCloud2 || type == kLaserScan || type == kRange; }

// The bags open at once (a View reads them merged, in record-time order).
struct OpenBags {
  std::vector<std::unique_ptr<rosbag::Bag>> bags;
};

Result<OpenBags> Open(const std::vector<std::string>& paths) {
  OpenBags open;
  for (const auto& path : paths) {
    auto bag = std::make_unique<rosbag::Bag>();
    try {
      bag->open(path, rosbag::bagmode::Read);
    } catch (const std::exception& e) {
      return Error{path + ": not a readable ROS 1 bag: " + e.what()};
    }
    open.bags.push_back(std::move(bag));
  }
  return open;
}

template <typename Query>
std::unique_ptr<rosbag::View> ViewOf(const OpenBags& open, const Query& query) {
  auto view = std::make_unique<rosbag::View>();
  for (const auto& bag : open.bags) view->addQuery(*bag, query);
  return view;
}

// Pass 1: every transform of the bags, so that each sample can be placed by the transforms on
// both sides of its stamp (a /tf sample recorded after the cloud it places is still used).
Status LoadTransforms(const OpenBags& open, tf2::BufferCore* tf, BagReport* report) {
  auto view = ViewOf(open, rosbag::TopicQuery(std::vector<std::string>{"/tf", "/tf_static"}));
  for (const rosbag::MessageInstance& m : *view) {
    const bool is_static = m.getTopic() == "/tf_static";
    auto msg = m.instantiate<tf2_msgs::TFMessage>();
    if (!msg) continue;  // another type on /tf: reported with the topics
    for (const auto& t : msg->transforms) {
      // tf2 refuses (and logs) a non-finite or non-unit-norm transform; counted as not loaded.
      if (!detail::SetTransform(tf, t, is_static)) continue;
      ++(is_static ? report->tf_static_transforms : report->tf_transforms);
    }
  }
  return Status();
}

// One sample's points in its frame, from either message type.
struct SensorSample {
  std::string frame;
  ros::Time stamp;
  std::vector<Eigen::Vector3d> p_S;
  double max_range = -1;
  std::optional<DecodedRange> cone;  // a Range reading
};

Result<SensorSample> Decode(const rosbag::MessageInstance& m, TopicReport* r) {
  SensorSample s;
  if (m.getDataType() == kPointCloud2) {
    auto msg = m.instantiate<sensor_msgs::PointCloud2>();
    if (!msg) return Error{"not a " + std::string(kPointCloud2) + " (its definition differs)"};
    PointCloud2View v;
    v.height = msg->height, v.width = msg->width, v.is_bigendian = msg->is_bigendian;
    v.point_step = msg->point_step, v.row_step = msg->row_step;
    for (const auto& f : msg->fields) v.fields.push_back({f.name, f.offset, f.datatype, f.count});
    v.data = msg->data.data(), v.size = msg->data.size();
    auto cloud = DecodePointCloud2(v);
    if (!cloud) return cloud.error();
    r->nonfinite_points += cloud->nonfinite;
    s.p_S = std::move(cloud->p_S);
    s.frame = msg->header.frame_id, s.stamp = msg->header.stamp;
  } else if (m.getDataType() == kRange) {
    auto msg = m.instantiate<sensor_msgs::Range>();
    if (!msg) return Error{"not a " + std::string(kRange) + " (its definition differs)"};
    auto cone = DecodeRange({msg->field_of_view, msg->min_range, msg->max_range, msg->range});
    if (!cone) return cone.error();
    s.cone = *cone;
    s.frame = msg->header.frame_id, s.stamp = msg->header.stamp;
  } else {
    auto msg = m.instantiate<sensor_msgs::LaserScan>();
    if (!msg) return Error{"not a " + std::string(kLaserScan) + " (its definition differs)"};
    LaserScanView v;
    v.angle_min = msg->angle_min, v.angle_increment = msg->angle_increment;
    v.range_min = msg->range_min, v.range_max = msg->range_max;
    v.ranges = msg->ranges.data(), v.count = msg->ranges.size();
    auto scan = DecodeLaserScan(v);
    if (!scan) return scan.error();
    r->no_return_beams += scan->no_return;
    r->invalid_beams += scan->invalid;
    s.p_S = std::move(scan->p_S);
    s.max_range = scan->max_range;
    s.frame = msg->header.frame_id, s.stamp = msg->header.stamp;
  }
  CAIRN_RETURN_IF_ERROR(detail::CheckHeader(s.stamp, &s.frame));
  return s;
}

// The topics to read: the asked ones (each must be a PointCloud2 or LaserScan topic of the
// bags), else every such topic.
Result<std::set<std::string>> ChooseTopics(rosbag::View& all, const BagOptions& options, BagReport* report) {
  std::map<std::string, std::string> types;
  for (const rosbag::ConnectionInfo* c : all.getConnections()) types[c->topic] = c->datatype;
  std::set<std::string> chosen;
  for (const auto& topic : options.topics) {
    auto it = types.find(topic);
    if (it == types.end()) return Error{"--topics: the bags have no topic " + topic};
    if (!Readable(it->second))
      return Error{"--topics: " + topic + " is a " + it->second + "; only " + kPointCloud2 + ", " + kLaserScan +
                   " and " + kRange + " topics are read"};
    chosen.insert(topic);
  }
  for (const auto& [topic, type] : types) {
    if (options.topics.empty() && Readable(type)) chosen.insert(topic);
    if (chosen.count(topic))
      report->topics[topic].type = type;
    else if (topic != "/tf" && topic != "/tf_static")
      report->other_topics[topic] = type;
  }
  return chosen;
}

}  // namespace

Result<BagReport> ReadRos1BagsInProcess(const std::vector<std::string>& paths, const BagOptions& options,
                                        const ScanSink& sink) {
  if (const std::string bad = detail::CheckOptions(options); !bad.empty()) return Error{bad};
  auto open = Open(paths);
  if (!open) return open.error();
  BagReport report;
  try {
    auto all = ViewOf(*open, [](const rosbag::ConnectionInfo*) { return true; });
    report.messages = static_cast<int64_t>(all->size());
    auto topics = ChooseTopics(*all, options, &report);
    if (!topics) return topics.error();
    if (topics->empty()) return report;
    // The buffer keeps every transform of the bags: its cache spans their whole time range.
    tf2::BufferCore tf{detail::CacheFor((all->getEndTime() - all->getBeginTime()).toSec())};
    CAIRN_RETURN_IF_ERROR(LoadTransforms(*open, &tf, &report));
    const std::string W = detail::ChooseFixedFrame(options, tf, &report.fixed_frame_reason);
    report.fixed_frame = W;
    auto samples = ViewOf(*open, rosbag::TopicQuery(std::vector<std::string>(topics->begin(), topics->end())));
    for (const rosbag::MessageInstance& m : *samples) {
      TopicReport& r = report.topics[m.getTopic()];
      ++r.messages;
      auto sample = Decode(m, &r);
      if (!sample) {
        ++r.skipped[sample.message()];
        continue;
      }
      CAIRN_RETURN_IF_ERROR(detail::Place(tf, W, options, m.getTopic(), sample->frame, sample->stamp,
                                          sample->p_S, sample->max_range, &r, sink,
                                          sample->cone ? &*sample->cone : nullptr));
    }
  } catch (const std::exception& e) {
    std::string names;
    for (const auto& p : paths) names += (names.empty() ? "" : ", ") + p;
    return Error{names + ": the bag could not be read: " + e.what()};
  }
  return report;
}

Result<BagInfo> Ros1BagInfoInProcess(const std::string& path) {
  auto open = Open({path});
  if (!open) return open.error();
  BagInfo info;
  info.path = path;
  info.storage = "rosbag";
  try {
    info.bytes = static_cast<int64_t>(open->bags[0]->getSize());
    auto all = ViewOf(*open, [](const rosbag::ConnectionInfo*) { return true; });
    info.messages = static_cast<int64_t>(all->size());
    if (info.messages > 0) info.start = all->getBeginTime().toSec(), info.end = all->getEndTime().toSec();
    for (const rosbag::ConnectionInfo* c : all->getConnections()) {
      auto one = ViewOf(*open, rosbag::TopicQuery(c->topic));
      info.topics[c->topic] = {c->datatype, static_cast<int64_t>(one->size()), ""};
    }
    std::map<std::pair<std::string, std::string>, size_t> edges;
    auto tf = ViewOf(*open, rosbag::TopicQuery(std::vector<std::string>{"/tf", "/tf_static"}));
    for (const rosbag::MessageInstance& m : *tf) {
      auto msg = m.instantiate<tf2_msgs::TFMessage>();
      if (!msg) continue;
      for (const auto& t : msg->transforms) {
        auto [it, added] = edges.emplace(std::make_pair(t.header.frame_id, t.child_frame_id), info.tf_tree.size());
        if (added) info.tf_tree.push_back({t.header.frame_id, t.child_frame_id, m.getTopic() == "/tf_static", 0});
        ++info.tf_tree[it->second].samples;
      }
    }
  } catch (const std::exception& e) {
    return Error{path + ": the bag could not be read: " + e.what()};
  }
  return info;
}

}  // namespace cairn::bags
