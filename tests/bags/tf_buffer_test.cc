// bags::TfBuffer, the live-topic TF buffer (cairnd --ros2): the same placement the bag readers
// give — linear + slerp between /tf samples, chained through /tf_static, never extrapolated
// (the tolerance takes the newest transform, no further), bad transforms refused.
#include "cairn/bags/tf_buffer.h"

#include <gtest/gtest.h>

#include <cmath>

namespace cairn::bags {
namespace {

StampedTransform T(const std::string& parent, const std::string& child, int32_t sec, uint32_t nanosec,
                   Eigen::Vector3d p, double yaw) {
  StampedTransform t;
  t.parent = parent, t.child = child, t.sec = sec, t.nanosec = nanosec;
  t.translation = p;
  t.rotation = Eigen::Quaterniond(Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ()));
  return t;
}

TEST(TfBuffer, InterpolatesBetweenTfSamplesThroughTfStatic) {
  TfBuffer tf;
  ASSERT_TRUE(tf.Add(T("base_link", "lidar", 0, 0, {0, 0, 1}, 0), true));
  ASSERT_TRUE(tf.Add(T("map", "base_link", 1, 0, {0, 0, 0}, 0), false));
  ASSERT_TRUE(tf.Add(T("map", "base_link", 2, 0, {1, 0, 0}, M_PI / 2), false));
  auto X = tf.Lookup("map", "/lidar", 1, 500000000);  // ROS 1's leading '/' is dropped
  ASSERT_TRUE(X) << X.message();
  EXPECT_NEAR((X->translation() - Eigen::Vector3d(0.5, 0, 1)).norm(), 0, 1e-12);
  EXPECT_NEAR((*X * Eigen::Vector3d(1, 0, 0) - Eigen::Vector3d(0.5 + std::sqrt(0.5), std::sqrt(0.5), 1)).norm(), 0,
              1e-12);
}

TEST(TfBuffer, NeverExtrapolatesAndTheToleranceTakesTheNewest) {
  TfBuffer tf;
  ASSERT_TRUE(tf.Add(T("map", "base_link", 1, 0, {0, 0, 0}, 0), false));
  ASSERT_TRUE(tf.Add(T("map", "base_link", 2, 0, {1, 0, 0}, 0), false));
  auto past = tf.Lookup("map", "base_link", 2, 300000000);
  ASSERT_FALSE(past);
  EXPECT_NE(past.message().find("stamp outside the transforms map <- base_link"), std::string::npos) << past.message();
  auto tolerated = tf.Lookup("map", "base_link", 2, 300000000, 0.5);
  ASSERT_TRUE(tolerated) << tolerated.message();
  EXPECT_EQ(tolerated->translation(), Eigen::Vector3d(1, 0, 0));  // the newest, not 1.3
  EXPECT_FALSE(tf.Lookup("map", "base_link", 0, 500000000, 10));  // before the first: never
  auto unknown = tf.Lookup("map", "sonar", 1, 0);
  ASSERT_FALSE(unknown);
  EXPECT_NE(unknown.message().find("sonar"), std::string::npos) << unknown.message();
}

TEST(TfBuffer, RefusesWhatTf2WouldRefuseOrThrowOn) {
  TfBuffer tf;
  StampedTransform nan = T("map", "a", 1, 0, {0, 0, 0}, 0);
  nan.translation.x() = std::nan("");
  EXPECT_FALSE(tf.Add(nan, false));
  EXPECT_FALSE(tf.Add(T("map", "a", -1, 0, {0, 0, 0}, 0), false));          // before ROS time
  EXPECT_FALSE(tf.Add(T("map", "a", 1, 1000000000u, {0, 0, 0}, 0), false));  // nanosec out of range
  EXPECT_FALSE(tf.Add(T("map", "a", 0, 0, {0, 0, 0}, 0), false));           // stamp 0 on /tf
  EXPECT_FALSE(tf.Lookup("map", "a", 0, 0));                                 // stamp 0: "the newest" in tf2
  EXPECT_FALSE(tf.Lookup("map", "", 1, 0));
}

TEST(TfBuffer, PlacesAsTheBagReadersDoWithTheZBand) {
  TfBuffer tf;
  ASSERT_TRUE(tf.Add(T("map", "lidar", 0, 0, {0, 0, 1}, 0), true));
  BagOptions band;
  band.min_z = 0.5, band.max_z = 1.5;
  TopicReport r;
  auto placed = tf.Place("/cloud_in", "map", "lidar", 3, 0, {{1, 0, 0}, {1, 0, 2}, {1, 0, -0.2}}, 4.0, band, &r);
  ASSERT_TRUE(placed);
  EXPECT_EQ(placed->p_WS_W, Eigen::Vector3d(0, 0, 1));
  ASSERT_EQ(placed->p_W.size(), 2u);  // z 1 and 0.8 kept, 3 dropped
  EXPECT_EQ(r.z_filtered_points, 1);
  EXPECT_EQ(placed->max_range, 4.0);
  EXPECT_FALSE(tf.Place("/cloud_in", "map", "nowhere", 3, 0, {{1, 0, 0}}, -1, {}, &r));
  EXPECT_EQ(r.skipped.size(), 1u);
}

}  // namespace
}  // namespace cairn::bags
