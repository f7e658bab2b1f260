#include "cairn/bags/range.h"

#include <cmath>
#include <string>

#include "cairn/geometry/polygon.h"  // FullPrecision

namespace cairn::bags {

Result<DecodedRange> DecodeRange(const RangeView& m) {
  using geometry::FullPrecision;
  if (!(m.field_of_view > 0 && m.field_of_view < M_PI))
    return Error{"Range field_of_view " + FullPrecision(m.field_of_view) +
                 " is not in (0, pi) rad"};
  if (!(m.max_range > 0) || !std::isfinite(m.max_range) || !(m.min_range >= 0) ||
      !(m.min_range <= m.max_range))
    return Error{"Range min_range " + FullPrecision(m.min_range) + " / max_range " +
                 FullPrecision(m.max_range) + " is not 0 <= min_range <= max_range < inf"};
  DecodedRange out;
  out.max_range = m.max_range;
  out.half_angle = m.field_of_view / 2.0;
  if (std::isinf(m.range) && m.range > 0) {
    out.range = m.max_range;
    out.no_detection = true;
    return out;
  }
  if (std::isinf(m.range))
    return Error{"Range reading -inf (something closer than min_range): tells nothing"};
  if (std::isnan(m.range)) return Error{"Range reading NaN"};
  if (m.range < m.min_range || m.range > m.max_range)
    return Error{"Range reading outside [min_range, max_range] (sensor_msgs/Range: discarded)"};
  out.range = m.range;
  return out;
}

}  // namespace cairn::bags
