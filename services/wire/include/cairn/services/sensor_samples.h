#pragma once
// The sensor samples of the world map (topics cairn/sensors/*, docs/world_model.md), as the map
// service validates, logs and applies them.
#include <Eigen/Core>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "cairn/common/result.h"
#include "cairn/geometry/polygon.h"
#include "cairn/perception/range_sensor_models.h"
#include "cairn/perception/world_model.h"

namespace cairn::bags {
struct PlacedScan;  // bags/bag.h
}  // namespace cairn::bags

namespace cairn::services {

struct CloudSample {
  Eigen::Vector3d origin = Eigen::Vector3d::Zero();
  double max_range = -1;
  std::vector<Eigen::Vector3f> points;  // world frame (OctoMap keeps float precision)
  /// The last `ground` points are ground (octomap_server's filter_ground_plane): the rays to them
  /// clear, they are not occupied.
  uint32_t ground = 0;
  /// This cloud's inverse sensor model (octomap_server's sensor_model.{hit,miss,min,max}); none:
  /// OctoMap's (0.7, 0.4, 0.1192, 0.971). Logged with the cloud, so a replay applies the same.
  std::optional<perception::SensorModel> model;
};

struct SonarSample {
  perception::ConeReading reading;
  perception::UltrasonicModel model;
};

struct SkinRaySample {
  std::vector<perception::SensorSkin::Hit> hits;  // world-frame rays after the arm's FK
};

struct CraterSample {
  std::vector<geometry::Ring> craters;
  double depth = 0.5;
  /// The set's version on cairn/world/craters, so a restart installs the same set for planning
  /// with the same version (0: not known; records written before versions were logged).
  uint64_t version = 0;
};

enum class SampleKind : uint8_t { kCloud = 1, kSonar = 2, kSkin = 3, kCraters = 4 };

struct SensorSample {
  uint64_t seq = 0;  // assigned by the world model, strictly increasing
  double t = 0;      // sensor time stamp [s]
  SampleKind kind = SampleKind::kCloud;
  CloudSample cloud;
  SonarSample sonar;
  SkinRaySample skin;
  CraterSample craters;
};

/// Work budget of one sample (docs/world_model.md, "Limits"): every coordinate inside the octree's
/// addressable cube (|x| < 32767 voxels), and at most this many voxels traversed by its rays or
/// scanned in its cones, so one sample can neither exhaust memory nor stall the map's writer.
inline constexpr double kMaxSampleVoxels = 4e7;

/// Validates a sample (sizes, finiteness, models, extent and work at map `resolution` [m]); the
/// message names the problem. Runs before a sample is logged and again at replay.
Status ValidateSample(const SensorSample& s, double resolution = 0.1);

/// A sample placed from a ROS bag or ROS 2 topic as the sensor sample cairnd takes: a point cloud
/// (max_range: its own within `max_range_option`, < 0 none), or a Range reading as an ultrasonic
/// cone (its field of view and max_range, the model's 0.1 m range resolution). build-map, play and
/// cairnd's ROS 2 bridge all use it, so their maps agree byte for byte.
/// A cloud takes `model` (none: OctoMap's) and the placed sample's ground points.
SensorSample SampleFromPlaced(const bags::PlacedScan& placed, double max_range_option,
                              const std::optional<perception::SensorModel>& model = std::nullopt);
/// The ray length limit of a placed sample: its own (`sample`: a LaserScan's range_max, a Range's
/// max_range; <= 0: none) within `option` (--max-range; <= 0: none).
double CombinedMaxRange(double sample, double option);

}  // namespace cairn::services
