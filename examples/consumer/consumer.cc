// Asks an installed cairnd for a path and a map query, the way another robot project's tests
// would, and checks the answers by their properties (not against numbers copied from Cairn).
#include <cairn/geometry/polygon.h>
#include <cairn/services/dds_client.h>
#include <cairn/services/json_codec.h>
#include <cairn/testing/server.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <string>

using namespace std::chrono_literals;
using cairn::services::DdsClient;

namespace {

int failures = 0;
void Check(bool ok, const std::string& what) {
  std::printf("%s %s\n", ok ? "ok  " : "FAIL", what.c_str());
  failures += ok ? 0 : 1;
}

}  // namespace

int main() {
  cairn::testing::Server server;  // this prefix's cairnd, a free domain, a temporary data dir
  if (!server.ok()) {
    std::fprintf(stderr, "consumer: %s\n", server.error().c_str());
    return 2;
  }
  std::printf("cairnd on domain %d, data dir %s\n", server.domain(), server.data_dir().c_str());
  auto client = DdsClient::Create(server.dds_config());
  if (!client || !client->WaitForServer(20s).ok()) {
    std::fprintf(stderr, "consumer: no DDS match with cairnd: %s\n", client.message().c_str());
    return 2;
  }

  // A path around a square crater of the request's own (the documented JSON form).
  cairn::services::PathRequestMsg path_request;
  const cairn::Status parsed = cairn::services::ParsePathRequest(
      R"({"type": "path", "id": "consumer-path", "start": [0, 0], "goal": [30, 0], "robot_radius": 1.0,
          "craters": [[[10, -5], [20, -5], [20, 5], [10, 5]]]})",
      &path_request);
  Check(parsed.ok(), "path request parses: " + parsed.message());
  auto path = client->Call<cairn::services::PathQuery>(path_request, 20s);
  Check(path.ok(), "path reply arrives: " + path.message());
  if (path.ok()) {
    Check(path->status == cairn::services::QueryStatus::kOk, "path status OK: " + path->message);
    Check(path->id == "consumer-path", "path reply echoes the id");
    Check(!path->path.empty() && path->path.front() == cairn::geometry::Vec2{0, 0} &&
              path->path.back() == cairn::geometry::Vec2{30, 0},
          "path runs from start to goal");
    double length = 0, clearance = 1e300;
    const cairn::geometry::Ring crater =
        path_request.craters && !path_request.craters->empty() ? (*path_request.craters)[0] : cairn::geometry::Ring{};
    for (size_t i = 1; i < path->path.size(); ++i) {
      length += cairn::geometry::Distance(path->path[i - 1], path->path[i]);
      clearance = std::min(clearance, cairn::geometry::SegmentDistanceToPolygon(crater, path->path[i - 1], path->path[i]));
    }
    Check(std::abs(length - path->length) < 1e-6, "reported length is the polyline's");
    Check(clearance >= 1.0 - 1e-6, "every segment keeps the robot radius from the crater");
    Check(length > 30.0, "the straight line is blocked, so the path is longer than 30 m");
  }

  // The live world map: one point cloud in, acknowledged, then the map's statistics.
  cairn::services::CloudSample cloud;
  for (int i = 0; i < 50; ++i) cloud.points.push_back(Eigen::Vector3f(5.0f, -1.0f + 0.04f * i, 0.5f));
  const bool readers = client->WaitForSensorReaders("pointcloud", 1, 20s).ok();
  Check(readers, "cairnd subscribes to cairn/sensors/pointcloud");
  const cairn::Status published = client->PublishCloud("consumer-cloud", 1.0, cloud);
  Check(published.ok(), "point cloud published: " + published.message());
  const auto ack = client->WaitAck("consumer-cloud", 20s);
  Check(ack && ack->accepted, "point cloud acknowledged" + (ack ? ": " + ack->message : std::string()));
  cairn::services::MapQueryRequestMsg stats_request;
  const cairn::Status stats_parsed = cairn::services::ParseMapQueryRequest(
      R"({"type": "map_query", "id": "consumer-map", "kind": "stats"})", &stats_request);
  Check(stats_parsed.ok(), "map_query request parses: " + stats_parsed.message());
  auto stats = client->Call<cairn::services::MapQueryQuery>(stats_request, 20s);
  Check(stats.ok(), "map_query reply arrives: " + stats.message());
  if (stats.ok()) {
    Check(stats->status == cairn::services::QueryStatus::kOk, "map_query status OK: " + stats->message);
    Check(stats->stats.resolution > 0, "the map has a resolution");
    Check(stats->stats.occupied_leaves > 0, "the cloud's points are occupied voxels");
    Check(stats->seq >= 1, "the map has applied the sample (seq >= 1)");
  }
  Check(server.Stop() == 0, "cairnd stops cleanly on SIGTERM");
  std::printf("%s\n", failures ? "consumer: FAILED" : "consumer: all checks passed");
  return failures ? 1 : 0;
}
