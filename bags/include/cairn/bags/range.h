#pragma once
// sensor_msgs/Range as one cone of the ultrasonic model (2A/1, perception/range_sensor_models.h;
// docs/ros.md). The reading lies along the +x axis of its frame (sensor_msgs/Range), and the cone's
// half-angle is field_of_view / 2. As sensor_msgs/Range and REP 117 say: a reading in
// [min_range, max_range] is an echo (the arc at the reading becomes occupied, the cone before it
// free); +inf is "nothing within max_range" (the cone is cleared up to max_range, nothing marked);
// -inf (something closer than min_range), NaN and finite readings outside [min_range, max_range]
// tell nothing and are skipped.
#include <cstdint>

#include "cairn/common/result.h"

namespace cairn::bags {

struct RangeView {
  float field_of_view = 0, min_range = 0, max_range = 0, range = 0;
};

struct DecodedRange {
  double range = 0;           // [m]; max_range for a no-detection (+inf) reading
  double max_range = 0;       // [m]
  double half_angle = 0;      // [rad] field_of_view / 2
  bool no_detection = false;  // +inf: the cone is free up to max_range
};

/// The cone of one reading, or why the message is skipped (also for a cone the ultrasonic model
/// cannot take: field_of_view outside (0, pi), max_range not finite and > 0).
Result<DecodedRange> DecodeRange(const RangeView& range);

}  // namespace cairn::bags
