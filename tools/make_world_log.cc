// Generates data/world/: a Cairn sensor log recorded by a simulated vehicle driving down the bundled
// runway (data/runway), its sensors ray-cast with Embree against a scene of the runway surface with
// crater depressions and two boxes — a 16-sonar ring at every metre and a forward stereo pair
// (Walsh-matched into a cloud) every 5 m — and a PUMA 560 by the crate sweeping its sensor skin
// (1D/1) past the crate's face. Deterministic: `make_world_log --out data/world`.
#include <CLI/CLI.hpp>
#include <Eigen/Geometry>
#include <filesystem>
#include <iostream>

#include "cairn/geometry/arm_presets.h"
#include "cairn/perception/walsh_stereo.h"
#include "cairn/sim/arm_simulation.h"
#include "cairn/sim/embree_scene.h"
#include "cairn/services/data_paths.h"
#include "cairn/services/json_codec.h"
#include "cairn/sim/runway.h"
#include "cairn/services/sensor_log.h"

int main(int argc, char** argv) {
  using namespace cairn;
  CLI::App app{"make_world_log: simulated sensor log of the bundled runway (Embree)"};
  app.option_defaults()->always_capture_default();  // --help shows every default
  std::string out = "data/world", craters_file;
  double depth = 0.5;
  app.add_option("--out", out, "output directory");
  app.add_option("--craters", craters_file, "crater JSON (default: bundled runway)");
  app.add_option("--depth", depth, "crater depth [m]");
  CLI11_PARSE(app, argc, argv);
  std::string error;
  const std::string file = craters_file.empty() ? services::DefaultRunwayDir() + "/craters.json" : craters_file;
  auto read = services::ReadCraterFile(file);
  if (!read) {
    std::cerr << "make_world_log: " << read.message() << "\n";
    return 1;
  }
  std::vector<geometry::Ring> craters = std::move(*read);
  sim::EmbreeScene scene;
  scene.AddRunway(-2, -2, 33, 33, 0.25, craters, depth, 1);
  scene.AddBox({12, 4, 0.5}, {1.0, 1.0, 1.0}, 2);   // a crate by the route
  scene.AddBox({22, 1, 0.75}, {0.6, 0.6, 1.5}, 3);  // a post ahead
  scene.Commit();
  std::filesystem::create_directories(out);
  const std::string path = out + "/sensors.cairnlog";
  std::filesystem::remove(path);
  auto log = services::SensorLogWriter::Open(path);
  if (!log) {
    std::cerr << "make_world_log: " << log.message() << "\n";
    return 1;
  }
  uint64_t seq = 0;
  int sonar = 0, stereo = 0;
  size_t points = 0;
  const perception::StereoCamera cam{160, 0.3, 80, 60};
  services::SensorSample craters_sample;
  craters_sample.kind = services::SampleKind::kCraters;
  craters_sample.seq = ++seq;
  craters_sample.craters = {craters, depth};
  if (auto st = log->Append(craters_sample, false); !st.ok()) error = st.message();
  for (int step = 0; step <= 28; ++step) {
    const Eigen::Vector3d base(1.0 + step, 1.5, 0.0);
    const double t = step * 1.0;
    for (int k = 0; k < 16; ++k) {  // the ring of 2A/1, 0.5 m up
      const double a = 2 * M_PI * k / 16;
      services::SensorSample s;
      s.kind = services::SampleKind::kSonar;
      s.seq = ++seq;
      s.t = t;
      s.sonar.reading.origin_W = base + Eigen::Vector3d(0, 0, 0.5);
      s.sonar.reading.axis_W = Eigen::Vector3d(std::cos(a), std::sin(a), 0);
      s.sonar.reading.range = scene.SonarRange(s.sonar.reading.origin_W, s.sonar.reading.axis_W,
                                               s.sonar.model.half_angle, s.sonar.model.max_range);
      if (auto st = log->Append(s, false); !st.ok()) error = st.message();
      ++sonar;
    }
    if (step % 5 == 0) {  // forward stereo pair, 1.2 m up, pitched 20 degrees down
      Eigen::Matrix3d R_WC;
      R_WC << 0, 0, 1, -1, 0, 0, 0, -1, 0;  // camera z forward = world x, camera x right = world -y
      R_WC = Eigen::AngleAxisd(20 * M_PI / 180, Eigen::Vector3d::UnitY()).toRotationMatrix() * R_WC;  // nose down
      const Eigen::Vector3d p = base + Eigen::Vector3d(0, 0, 1.2);
      const auto [L, R] = scene.RenderStereo(p, R_WC, cam, 160, 120);
      perception::WalshStereoOptions o;
      o.max_disparity = 48;
      const auto d = perception::MatchWalshStereo(L, R, o);
      services::SensorSample s;
      s.kind = services::SampleKind::kCloud;
      s.seq = ++seq;
      s.t = t;
      s.cloud.origin = p;
      s.cloud.max_range = 12;
      for (const auto& q : perception::DisparityToPoints(d.disparity, cam))
        s.cloud.points.push_back((p + R_WC * Eigen::Vector3d(q[0], q[1], q[2])).cast<float>());
      points += s.cloud.points.size();
      if (auto st = log->Append(s, false); !st.ok()) error = st.message();
      ++stereo;
    }
  }
  // The arm stands 0.6 m in front of the crate's south face (y = 3.5) and turns its shoulder
  // through 60 degrees; every element that sees the face within 35 cm marks it.
  const auto arm = geometry::Puma560();
  const auto skin = sim::MakeSensorSkin(arm, 24, false);
  Eigen::Isometry3d X_WB = Eigen::Isometry3d::Identity();
  X_WB.translation() = Eigen::Vector3d(12.0, 2.9, 0.0);
  int skin_samples = 0, skin_hits = 0;
  for (int k = 0; k <= 12; ++k) {
    Eigen::VectorXd q(6);
    q << M_PI / 2 - M_PI / 6 + k * M_PI / 36, -0.3, 0.2, 0.0, 0.6, 0.0;
    auto readings = scene.ReadSkin(skin, arm, q, X_WB);
    auto hits = readings ? skin.Evaluate(arm, q, X_WB, *readings) : readings.error();
    if (!hits) {
      std::cerr << "make_world_log: " << hits.message() << "\n";
      return 1;
    }
    services::SensorSample s;
    s.kind = services::SampleKind::kSkin;
    s.seq = ++seq;
    s.t = 29.0 + 0.5 * k;
    s.skin.hits = *hits;
    for (const auto& h : *hits) {
      skin_hits += h.seen;
      const Eigen::Vector3d d = (h.p_W - Eigen::Vector3d(12, 4, 0.5)).cwiseAbs();
      if (d.maxCoeff() < 0.5) {  // the scene has no arm in it: a link inside the crate is a bad pose
        std::cerr << "make_world_log: skin element " << h.address << "/" << h.element << " is inside the crate\n";
        return 1;
      }
    }
    if (auto st = log->Append(s, false); !st.ok()) error = st.message();
    ++skin_samples;
  }
  std::cout << "wrote " << path << ": 1 crater set, " << sonar << " sonar readings, " << stereo
            << " stereo clouds (" << points << " points), " << skin_samples << " skin samples (" << skin_hits
            << " elements seeing the crate), " << seq << " records\n";
  return 0;
}
