// `cairn build-map RUN.bag ...`: ROS bags into the map (docs/ros.md). Linked by cairn-tools only:
// ROS's libraries want the shared libstdc++, and the lean `cairn` front links it statically (it
// hands bag builds to cairn-tools, as MPI and PCL builds).
#include <algorithm>
#include <cstdio>
#include <iostream>
#include <nlohmann/json.hpp>

#include "build_map.h"
#include "cairn/bags/ros1_bag.h"

namespace cairn::app {
namespace {

constexpr int kExitNothingToRead = 2;

nlohmann::json TopicJson(const bags::TopicReport& t) {
  nlohmann::json skipped = nlohmann::json::object();
  for (const auto& [why, n] : t.skipped) skipped[why] = n;
  return {{"type", t.type},           {"messages", t.messages},
          {"used", t.used},           {"points", t.points},
          {"nonfinite_points", t.nonfinite_points}, {"no_return_beams", t.no_return_beams},
          {"invalid_beams", t.invalid_beams},       {"skipped", skipped},
          {"first_stamp", t.first_stamp},           {"last_stamp", t.last_stamp}};
}

}  // namespace

// The bags' samples into the map, one at a time; *status becomes kExitNothingToRead when they
// hold no PointCloud2 or LaserScan topic (nothing is written then).
Status BuildFromBags(const BuildMapArgs& a, perception::WorldModel* map, nlohmann::json* r, int* status) {
  bags::BagOptions options;
  options.topics = a.topics;
  options.fixed_frame = a.fixed_frame;
  options.tf_tolerance = a.tf_tolerance;
  int64_t samples = 0;
  auto sink = [&](const bags::PlacedScan& s) {
    const double max_range = CombinedMaxRange(s.max_range, a.max_range);
    if (!a.quiet && ++samples % 100 == 0) std::fprintf(stderr, "\r%lld samples", static_cast<long long>(samples));
    return map->InsertPointCloud(s.p_W, s.p_WS_W, max_range, !a.plain);
  };
  auto report = bags::ReadRos1Bags(a.inputs, options, sink);
  if (!a.quiet && samples >= 100) std::fprintf(stderr, "\n");
  if (!report) return report.error();
  (*r)["kind"] = "ros1_bag";
  (*r)["messages"] = report->messages;
  nlohmann::json others = nlohmann::json::object();
  for (const auto& [topic, type] : report->other_topics) others[topic] = type;
  (*r)["other_topics"] = others;
  if (report->topics.empty()) {
    std::string held;
    for (const auto& [topic, type] : report->other_topics) held += (held.empty() ? "" : ", ") + topic + " (" + type + ")";
    *status = kExitNothingToRead;
    return Error{"the bags hold no sensor_msgs/PointCloud2 or LaserScan topic; they hold: " +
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
    for (const auto& [why, n] : t.skipped) std::cerr << "cairn: " << topic << ": " << n << " message(s) skipped: " << why << "\n";
  }
  if (used == 0) return Error{"no message of the bags could be placed in frame " + report->fixed_frame +
                              " (see the reasons above; --fixed-frame, --tf-tolerance)"};
  return Status();
}


}  // namespace cairn::app
