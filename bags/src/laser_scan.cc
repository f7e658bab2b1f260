#include "cairn/bags/laser_scan.h"

#include <cmath>
#include <string>

#include "cairn/geometry/polygon.h"  // FullPrecision

namespace cairn::bags {

Result<DecodedScan> DecodeLaserScan(const LaserScanView& s) {
  if (s.count > kMaxScanBeams)
    return Error{"LaserScan holds " + std::to_string(s.count) + " ranges, more than " + std::to_string(kMaxScanBeams)};
  if (!std::isfinite(s.angle_min) || !std::isfinite(s.angle_increment))
    return Error{"LaserScan angle_min " + geometry::FullPrecision(s.angle_min) + " / angle_increment " +
                 geometry::FullPrecision(s.angle_increment) + " is not finite"};
  if (!(s.range_max > 0) || !std::isfinite(s.range_max) || !(s.range_min >= 0) || !(s.range_min <= s.range_max))
    return Error{"LaserScan range_min " + geometry::FullPrecision(s.range_min) + " / range_max " +
                 geometry::FullPrecision(s.range_max) + " is not 0 <= range_min <= range_max < inf"};
  DecodedScan out;
  out.max_range = s.range_max;
  out.p_S.reserve(s.count);
  for (size_t i = 0; i < s.count; ++i) {
    const double a = double{s.angle_min} + double{s.angle_increment} * static_cast<double>(i);
    const float r = s.ranges[i];
    double length;
    if (std::isnan(r) || r < s.range_min) {
      ++out.invalid;
      continue;
    } else if (r > s.range_max) {  // +inf too
      ++out.no_return;
      length = 2.0 * s.range_max;
    } else {
      length = r;
    }
    out.p_S.emplace_back(length * std::cos(a), length * std::sin(a), 0.0);
  }
  return out;
}

}  // namespace cairn::bags
