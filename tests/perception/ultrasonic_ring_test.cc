#include "cairn/perception/ultrasonic_ring.h"

#include <gtest/gtest.h>

namespace cairn::perception {
namespace {

TEST(UltrasonicRingTest, RangesToADiscAhead) {
  UltrasonicRingParams params;
  const auto readings = SimulateRing({0, 0}, 0.0, params, {{{5.0, 0.0}, 0.5}});
  ASSERT_EQ(readings.size(), 16u);
  // Sensor 0 looks along +x from (mount_radius, 0): the disc's near side is at 4.5.
  EXPECT_NEAR(readings[0].range, 4.5 - params.mount_radius, 1e-9);
  EXPECT_NEAR(readings[0].p_WS.x, params.mount_radius, 1e-12);
  // The sensor looking backwards sees nothing.
  EXPECT_GE(readings[8].range, params.max_range);
}

TEST(UltrasonicRingTest, NothingBeyondMaxRangeAndHeadingRotatesTheRing) {
  UltrasonicRingParams params;
  EXPECT_GE(SimulateRing({0, 0}, 0.0, params, {{{20.0, 0.0}, 0.5}})[0].range, params.max_range);
  const auto rotated = SimulateRing({0, 0}, M_PI / 2, params, {{{0.0, 5.0}, 0.5}});
  EXPECT_NEAR(rotated[0].range, 4.5 - params.mount_radius, 1e-9);
}

TEST(UltrasonicRingTest, EchoRegionContainsTheEchoPoint) {
  UltrasonicRingParams params;
  const auto reading = SimulateRing({0, 0}, 0.0, params, {{{5.0, 0.3}, 0.5}})[0];
  const auto region = EchoRegion(reading, params, 0.4);
  const Vec2 axis_point = reading.p_WS + (reading.range + 0.2) * Vec2{1.0, 0.0};
  EXPECT_TRUE(geometry::RingContains(region, axis_point));
  EXPECT_TRUE(geometry::ValidatePolygon(region, 0).ok());
}

}  // namespace
}  // namespace cairn::perception
