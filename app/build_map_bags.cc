// `cairn build-map RUN.bag ...`: ROS bags into the map (docs/ros.md). Linked by cairn-tools only:
// ROS's libraries want the shared libstdc++, and the lean `cairn` front links it statically (it
// hands bag builds to cairn-tools, as MPI and PCL builds).
#include <algorithm>
#include <cstdio>
#include <iostream>
#include <nlohmann/json.hpp>

#include "build_map.h"
#include "report.h"
#include "cairn/bags/mcap_bag.h"
#include "cairn/bags/ros1_bag.h"
#include "cairn/services/sensor_log.h"

namespace cairn::app {
namespace {

constexpr int kExitNothingToRead = 2;

nlohmann::json TopicJson(const bags::TopicReport& t) {
  nlohmann::json skipped = nlohmann::json::object();
  for (const auto& [why, n] : t.skipped) skipped[why] = n;
  return {{"type", t.type},           {"messages", t.messages},
          {"used", t.used},           {"points", t.points},
          {"nonfinite_points", t.nonfinite_points}, {"no_return_beams", t.no_return_beams},
          {"invalid_beams", t.invalid_beams},       {"z_filtered_points", t.z_filtered_points},
          {"ground_points", t.ground_points},
          {"skipped", skipped},
          {"first_stamp", t.first_stamp},           {"last_stamp", t.last_stamp}};
}

}  // namespace

// The bags' samples into the map, one at a time; *status becomes kExitNothingToRead when they
// hold no PointCloud2, LaserScan or Range topic (nothing is written then).
Status BuildFromBags(const BuildMapArgs& a, perception::WorldModel* map, nlohmann::json* r, int* status) {
  bags::BagOptions options;
  options.topics = a.topics;
  options.fixed_frame = a.fixed_frame;
  options.tf_tolerance = a.tf_tolerance;
  options.min_z = a.min_z, options.max_z = a.max_z;
  options.filter_ground = a.filter_ground;
  options.base_frame = a.base_frame;
  options.ground = a.ground;
  int64_t samples = 0;
  auto sink = [&](const bags::PlacedScan& s) -> Status {
    const double max_range = services::CombinedMaxRange(s.max_range, a.max_range);
    if (!a.quiet && ++samples % 100 == 0) std::fprintf(stderr, "\r%lld samples", static_cast<long long>(samples));
    if (s.cone) {  // a Range reading: the ultrasonic cone, as cairnd applies a sonar sample
      const services::SensorSample sonar = services::SampleFromPlaced(s, a.max_range);
      CAIRN_RETURN_IF_ERROR(services::ValidateSample(sonar, map->resolution()));
      return services::TryApplySample(sonar, map);
    }
    return map->InsertPointCloud(s.p_W, s.p_WS_W, max_range, !a.plain, nullptr, s.ground);  // the map's model
  };
  auto report = bags::ReadBags(a.inputs, options, sink);
  if (!a.quiet && samples >= 100) std::fprintf(stderr, "\n");
  if (!report) return report.error();
  const std::string& first = a.inputs.front();
  (*r)["kind"] = bags::IsBagDirectoryPath(first) ? "ros2_bag_directory"
                 : bags::IsMcapPath(first)        ? "ros2_mcap"
                 : bags::IsDb3Path(first)         ? "ros2_sqlite"
                                                  : "ros1_bag";
  (*r)["messages"] = report->messages;
  nlohmann::json others = nlohmann::json::object();
  for (const auto& [topic, type] : report->other_topics) others[topic] = type;
  (*r)["other_topics"] = others;
  if (report->topics.empty()) {
    std::string held;
    for (const auto& [topic, type] : report->other_topics) held += (held.empty() ? "" : ", ") + topic + " (" + type + ")";
    *status = kExitNothingToRead;
    return Error{"the bags hold no sensor_msgs/PointCloud2, LaserScan or Range topic; they hold: " +
                 (held.empty() ? std::string("no other topic") : held)};
  }
  (*r)["fixed_frame"] = report->fixed_frame;
  (*r)["fixed_frame_reason"] = report->fixed_frame_reason;
  (*r)["tf_transforms"] = report->tf_transforms;
  (*r)["tf_static_transforms"] = report->tf_static_transforms;
  int64_t used = 0;
  for (const auto& [topic, t] : report->topics) {
    (*r)["topics"][topic] = TopicJson(t);
    used += t.used;
    // The report in text on stderr (the JSON document goes to stdout): a line per topic, then why
    // messages were skipped.
    if (!a.quiet) {
      std::fprintf(stderr, "cairn: %s (%s): %lld of %lld messages used, %lld points", topic.c_str(), t.type.c_str(),
                   static_cast<long long>(t.used), static_cast<long long>(t.messages), static_cast<long long>(t.points));
      if (t.used > 0) std::fprintf(stderr, ", stamps %.3f-%.3f s", t.first_stamp, t.last_stamp);
      if (t.nonfinite_points + t.no_return_beams + t.invalid_beams + t.z_filtered_points > 0)
        std::fprintf(stderr, "; %lld non-finite points, %lld no-return and %lld invalid beams, %lld outside the z band",
                     static_cast<long long>(t.nonfinite_points), static_cast<long long>(t.no_return_beams),
                     static_cast<long long>(t.invalid_beams), static_cast<long long>(t.z_filtered_points));
      std::fprintf(stderr, "\n");
    }
    for (const auto& [why, n] : t.skipped) std::cerr << "cairn: " << topic << ": " << n << " message(s) skipped: " << why << "\n";
  }
  if (used == 0) return Error{"no message of the bags could be placed in frame " + report->fixed_frame +
                              " (see the reasons above; --fixed-frame, --tf-tolerance)"};
  return Status();
}


namespace {

void PrintTfTree(const bags::BagInfo& info, const char* label, const char* indent) {
  for (const auto& e : info.tf_tree) {
    std::printf("%s%s -> %s (%s, %lld)\n", label, e.parent.c_str(), e.child.c_str(), e.is_static ? "/tf_static" : "/tf",
                static_cast<long long>(e.samples));
    label = indent;
  }
}

// As `rosbag info` prints a ROS 1 bag.
void PrintRos1Info(const bags::BagInfo& info) {
  size_t width = 0;
  for (const auto& [topic, t] : info.topics) width = std::max(width, topic.size());
  std::printf("path:      %s\nsize:      %lld bytes\nduration:  %.3f s\nstart:     %.6f\nend:       %.6f\nmessages:  %lld\n",
              info.path.c_str(), static_cast<long long>(info.bytes), info.end - info.start, info.start, info.end,
              static_cast<long long>(info.messages));
  const char* label = "topics:   ";
  for (const auto& [topic, t] : info.topics) {
    std::printf("%s %-*s %8lld msgs : %s\n", label, static_cast<int>(width), topic.c_str(),
                static_cast<long long>(t.messages), t.type.c_str());
    label = "          ";
  }
  PrintTfTree(info, "tf tree:   ", "           ");
}

// As `ros2 bag info` prints a ROS 2 bag.
void PrintRos2Info(const bags::BagInfo& info) {
  std::string files;
  for (const auto& f : info.files.empty() ? std::vector<std::string>{info.path} : info.files)
    files += (files.empty() ? "" : "\n                   ") + f;
  std::printf("Files:             %s\nBag size:          %lld bytes\nStorage id:        %s\nDuration:          %.9fs\n"
              "Start:             %.9f\nEnd:               %.9f\nMessages:          %lld\n",
              files.c_str(), static_cast<long long>(info.bytes), info.storage.c_str(), info.end - info.start, info.start,
              info.end, static_cast<long long>(info.messages));
  const char* label = "Topic information: ";
  for (const auto& [topic, t] : info.topics) {
    std::printf("%sTopic: %s | Type: %s | Count: %lld | Serialization Format: %s\n", label, topic.c_str(), t.type.c_str(),
                static_cast<long long>(t.messages), t.serialization.c_str());
    label = "                   ";
  }
  PrintTfTree(info, "TF tree:           ", "                   ");
}

}  // namespace

int RunBagInfo(const std::string& path) {
  auto info = bags::ReadBagInfo(path);
  if (!info) return ReportFailure(info.message(), 1);
  if (JsonOutput()) {
    nlohmann::json j = {{"path", info->path},       {"storage", info->storage}, {"bytes", info->bytes},
                        {"messages", info->messages}, {"start", info->start},   {"end", info->end},
                        {"duration", info->end - info->start}};
    if (!info->files.empty()) j["files"] = info->files;
    if (info->storage != "rosbag") j["summary_used"] = info->summary_used;
    j["topics"] = nlohmann::json::object();
    for (const auto& [topic, t] : info->topics) {
      j["topics"][topic] = {{"type", t.type}, {"messages", t.messages}};
      if (!t.serialization.empty()) j["topics"][topic]["serialization"] = t.serialization;
    }
    j["tf_tree"] = nlohmann::json::array();
    for (const auto& e : info->tf_tree)
      j["tf_tree"].push_back({{"parent", e.parent}, {"child", e.child}, {"static", e.is_static}, {"samples", e.samples}});
    std::cout << j.dump(2) << std::endl;
    return 0;
  }
  if (info->storage == "rosbag")
    PrintRos1Info(*info);
  else
    PrintRos2Info(*info);
  return 0;
}

}  // namespace cairn::app
