// Writes the seed corpora of the fuzz harnesses (tests/fuzz/corpus/, committed): every docs
// example as JSON and as its CDR request, a few sensor samples as CDR, and one small file of
// every format the file readers take. Run by scripts/fuzz --seeds; the seeds are the project's
// own output, so they stay in step with the formats.
#include <fastdds/rtps/common/SerializedPayload.h>
#include <octomap/ScanGraph.h>

#include <dirent.h>
#include <sys/stat.h>
#include <unistd.h>

#include <fstream>
#include <nlohmann/json.hpp>
#include <iostream>
#include <sstream>

#include "cairn/perception/point_cloud_io.h"
#include "cairn/perception/world_model.h"
#include "cairn/services/detail/query_idl.h"
#include "cairn/services/json_codec.h"
#include "cairn/services/sensor_log.h"

using namespace cairn::services;  // NOLINT

namespace {

std::string Slurp(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

void Put(const std::string& path, const std::string& bytes) {
  std::ofstream(path, std::ios::binary | std::ios::trunc) << bytes;
}

template <typename PubSub, typename Idl>
std::string Cdr(Idl& idl) {
  PubSub type;
  eprosima::fastrtps::rtps::SerializedPayload_t payload(type.getSerializedSizeProvider(&idl)());
  if (!type.serialize(&idl, &payload)) return {};
  return std::string(reinterpret_cast<const char*>(payload.data), payload.length);
}

}  // namespace

int main(int argc, char** argv) {
  if (argc != 3) {
    std::cerr << "usage: make_fuzz_seeds SOURCE_DIR CORPUS_DIR\n";
    return 2;
  }
  const std::string src = argv[1], out = argv[2];
  for (const char* d : {"", "/query_json", "/query_idl", "/sensor_sample", "/file_reader"})
    ::mkdir((out + d).c_str(), 0755);
  // Queries: every docs example, as JSON and (index byte + CDR) as cairnd receives it.
  const std::string examples = src + "/docs/examples/";
  DIR* dir = ::opendir(examples.c_str());
  int written = 0;
  for (dirent* e; dir && (e = ::readdir(dir));) {
    const std::string name = e->d_name;
    if (name.size() < 6 || name.substr(name.size() - 5) != ".json" || name.rfind("dds_", 0) == 0) continue;
    // Seeds stay small enough to replay in seconds under the sanitizers.
    nlohmann::json doc = nlohmann::json::parse(Slurp(examples + name));
    if (doc["type"] == "stewart_workspace") doc["resolution"] = 0.12;
    if (doc["type"] == "workspace_map") doc["cells"] = {20, 20};
    const std::string text = doc.dump(1);
    Put(out + "/query_json/" + name, text);
    auto type = RequestType(text);
    if (!type) continue;
    uint8_t index = 0, k = 0;
    ForEachQuery([&](auto q) {
      using Q = decltype(q);
      if (*type == Q::kName) {
        index = k;
        typename Q::Request request;
        if (Q::ParseJson(text, &request).ok()) {
          auto idl = detail::ToIdl(request);
          const std::string cdr = Cdr<typename detail::QueryIdl<Q>::RequestPubSub>(idl);
          Put(out + "/query_idl/" + name.substr(0, name.size() - 5) + ".cdr", std::string(1, char(index)) + cdr);
          ++written;
        }
      }
      ++k;
    });
  }
  if (dir) ::closedir(dir);
  // Sensor samples: a small cloud, a sonar cone, a skin ray (topic byte + CDR).
  CloudSample cloud;
  cloud.origin = Eigen::Vector3d(0, 0, 0.5);
  for (int i = 0; i < 8; ++i) cloud.points.emplace_back(3.0f, 0.1f * i, 0.8f);
  auto c = detail::ToIdl(cloud, "cloud", 1.0);
  Put(out + "/sensor_sample/cloud.cdr", std::string(1, '\0') + Cdr<cairn::proto::PointCloudSamplePubSubType>(c));
  SonarSample sonar;
  sonar.reading.origin_W = Eigen::Vector3d(0, 0, 0.5);
  sonar.reading.axis_W = Eigen::Vector3d(1, 0, 0);
  sonar.reading.range = 2.0;
  auto r = detail::ToIdl(sonar, "sonar", 2.0);
  Put(out + "/sensor_sample/sonar.cdr", std::string(1, '\1') + Cdr<cairn::proto::RangeSamplePubSubType>(r));
  SkinRaySample skin;
  skin.hits.push_back({0, 0, 1, Eigen::Vector3d(0, 0, 1), Eigen::Vector3d(0, 1, 0), 0.2, true});
  auto s = detail::ToIdl(skin, "skin", 3.0);
  Put(out + "/sensor_sample/skin.cdr", std::string(1, '\2') + Cdr<cairn::proto::SkinSamplePubSubType>(s));
  // Files (format byte + bytes): a log of those samples, clouds, trees and a ScanGraph.
  const std::string tmp = out + "/.seed_tmp";
  {
    ::unlink((tmp + ".cairnlog").c_str());
    auto log = SensorLogWriter::Open(tmp + ".cairnlog");
    SensorSample a;
    a.seq = 1;
    a.cloud = cloud;
    SensorSample b;
    b.seq = 2;
    b.kind = SampleKind::kSonar;
    b.sonar = sonar;
    if (log) (void)log->Append(a, false), (void)log->Append(b, false), (void)log->MarkFailed(2, "seed", false);
  }
  Put(out + "/file_reader/log.seed", std::string(1, '\0') + Slurp(tmp + ".cairnlog"));
  std::vector<Eigen::Vector3d> pts = {{1, 2, 3}, {4, 5, 6}, {0.5, 0.25, -1}};
  (void)cairn::perception::WritePcd(pts, tmp + ".pcd");
  (void)cairn::perception::WritePly(pts, tmp + ".ply");
  Put(out + "/file_reader/cloud.pcd.seed", std::string(1, '\1') + Slurp(tmp + ".pcd"));
  Put(out + "/file_reader/cloud.ply.seed", std::string(1, '\2') + Slurp(tmp + ".ply"));
  Put(out + "/file_reader/cloud.xyz.seed", std::string(1, '\3') + "1 2 3\n4 5 6\n# comment\n0.5 0.25 -1\n");
  cairn::perception::WorldModel map(0.5);
  std::vector<Eigen::Vector3d> hits = {{2, 0, 0}, {2, 0.5, 0.5}, {0, 2, 1}};
  (void)map.InsertPointCloud(hits, Eigen::Vector3d::Zero(), -1, false);
  (void)map.WriteBinary(tmp + ".bt");
  (void)map.WriteFull(tmp + ".ot");
  Put(out + "/file_reader/tree.bt.seed", std::string(1, '\4') + Slurp(tmp + ".bt"));
  Put(out + "/file_reader/tree.ot.seed", std::string(1, '\5') + Slurp(tmp + ".ot"));
  octomap::ScanGraph graph;
  auto* scan = new octomap::Pointcloud();
  scan->push_back(2, 0, 0);
  scan->push_back(2, 1, 0);
  graph.addNode(scan, octomap::pose6d(0, 0, 0, 0, 0, 0));
  auto* scan2 = new octomap::Pointcloud();
  scan2->push_back(0, 2, 0);
  graph.addNode(scan2, octomap::pose6d(0.5, 0, 0, 0, 0, 0.1));
  graph.connectPrevious();
  graph.writeBinary(tmp + ".graph");
  Put(out + "/file_reader/scans.graph.seed", std::string(1, '\6') + Slurp(tmp + ".graph"));
  for (const char* ext : {".cairnlog", ".pcd", ".ply", ".bt", ".ot", ".graph"}) ::unlink((tmp + ext).c_str());
  std::cout << "make_fuzz_seeds: " << written << " CDR requests and the sample and file seeds in " << out << "\n";
  return 0;
}
