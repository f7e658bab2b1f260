#pragma once
// sensor_msgs/LaserScan as rays, with OctoMap's max-range semantics (docs/ros.md): a reading in
// [range_min, range_max] is an endpoint (the voxel it hits becomes occupied, the ray before it
// free); a reading past range_max or +inf is a no-return beam, cleared up to range_max with no
// endpoint (insertPointCloud's maxrange truncation); NaN, -inf or a reading below range_min
// tells nothing and is skipped.
#include <Eigen/Core>
#include <cstdint>
#include <vector>

#include "cairn/common/result.h"

namespace cairn::bags {

struct LaserScanView {
  float angle_min = 0, angle_increment = 0;
  float range_min = 0, range_max = 0;
  const float* ranges = nullptr;
  size_t count = 0;
};

struct DecodedScan {
  /// Endpoints in the scan's frame; a no-return beam's point lies at 2 x range_max along it, so
  /// inserting with max_range = range_max clears the beam and marks nothing.
  std::vector<Eigen::Vector3d> p_S;
  double max_range = 0;
  int64_t no_return = 0;  // beams past range_max or +inf
  int64_t invalid = 0;    // NaN, -inf, below range_min
};

/// Most beams one scan may hold.
constexpr size_t kMaxScanBeams = 10'000'000;

Result<DecodedScan> DecodeLaserScan(const LaserScanView& scan);

}  // namespace cairn::bags
