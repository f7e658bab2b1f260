#include "cairn/perception/point_cloud_filters.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <map>
#include <random>
#include <tuple>

namespace cairn::perception {
namespace {

// Each voxel keeps the centroid of its points: points placed well inside known voxels.
TEST(PointCloudFiltersTest, VoxelFilterKeepsOneCentroidPerOccupiedVoxel) {
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> inside(0.1, 0.9);  // fraction of the leaf, off the walls
  const double leaf = 0.25;
  std::map<std::tuple<int, int, int>, std::pair<Eigen::Vector3d, int>> expected;
  std::vector<Eigen::Vector3d> points;
  for (int n = 0; n < 2000; ++n) {
    const int i = int(rng() % 12), j = int(rng() % 7), k = int(rng() % 3);
    const Eigen::Vector3d p(leaf * (i + inside(rng)), leaf * (j + inside(rng)), leaf * (k + inside(rng)));
    points.push_back(p);
    auto& e = expected.try_emplace({i, j, k}, Eigen::Vector3d::Zero(), 0).first->second;
    e.first += p;
    e.second += 1;
  }
  PointCloudFilterOptions options;
  options.voxel_leaf = leaf;
  std::vector<Eigen::Vector3d> out;
  FilterStats stats;
  ASSERT_TRUE(FilterPointCloud(points, options, &out, &stats).ok());
  ASSERT_EQ(out.size(), expected.size());
  EXPECT_EQ(stats.input, points.size());
  EXPECT_EQ(stats.after_voxel, expected.size());
  for (const auto& p : out) {
    const auto key = std::make_tuple(int(std::floor(p.x() / leaf)), int(std::floor(p.y() / leaf)),
                                     int(std::floor(p.z() / leaf)));
    ASSERT_TRUE(expected.count(key)) << p.transpose();
    const auto& [sum, count] = expected[key];
    EXPECT_LT((p - sum / count).norm(), 1e-5) << p.transpose();
  }
}

// Statistical outlier removal, checked against the criterion computed by brute force.
TEST(PointCloudFiltersTest, OutlierRemovalDropsExactlyThePointsBeyondTheThreshold) {
  std::mt19937 rng(11);
  std::normal_distribution<double> g(0.0, 0.2);
  std::vector<Eigen::Vector3d> points;
  for (int n = 0; n < 600; ++n) points.emplace_back(g(rng), g(rng), 2.0 + g(rng));
  for (int n = 0; n < 12; ++n) points.emplace_back(4.0 + n, -3.0, 9.0 - n);  // far strays
  // Points are stored as float in PCL: compute the criterion on the same rounded values.
  for (auto& p : points) p = p.cast<float>().cast<double>();
  const int k = 10;
  const double stddev_mul = 1.0;
  std::vector<double> mean_d(points.size());
  for (size_t i = 0; i < points.size(); ++i) {
    std::vector<double> d;
    for (size_t j = 0; j < points.size(); ++j)
      if (j != i) d.push_back((points[i] - points[j]).norm());
    std::partial_sort(d.begin(), d.begin() + k, d.end());
    double s = 0;
    for (int m = 0; m < k; ++m) s += d[m];
    mean_d[i] = s / k;
  }
  double mean = 0, sq = 0;
  for (double v : mean_d) mean += v, sq += v * v;
  mean /= double(mean_d.size());
  const double stddev = std::sqrt((sq - double(mean_d.size()) * mean * mean) / double(mean_d.size() - 1));
  const double threshold = mean + stddev_mul * stddev;

  PointCloudFilterOptions options;
  options.outlier_k = k;
  options.outlier_stddev = stddev_mul;
  std::vector<Eigen::Vector3d> out;
  ASSERT_TRUE(FilterPointCloud(points, options, &out).ok());
  size_t expected_kept = 0, margin = 0;
  for (size_t i = 0; i < points.size(); ++i) {
    if (std::abs(mean_d[i] - threshold) < 1e-5 * threshold) ++margin;  // float ties: undecidable
    if (mean_d[i] <= threshold) ++expected_kept;
  }
  ASSERT_LE(margin, 1u);
  EXPECT_NEAR(double(out.size()), double(expected_kept), double(margin));
  for (int n = 0; n < 12; ++n) {  // every stray is gone
    const Eigen::Vector3d stray = points[600 + n];
    EXPECT_TRUE(std::none_of(out.begin(), out.end(), [&](const Eigen::Vector3d& p) { return (p - stray).norm() < 1e-6; }))
        << stray.transpose();
  }
  for (const auto& p : out) {  // and what is kept passes the test
    const auto it = std::find_if(points.begin(), points.end(), [&](const Eigen::Vector3d& q) { return (p - q).norm() < 1e-9; });
    ASSERT_NE(it, points.end());
    EXPECT_LE(mean_d[size_t(it - points.begin())], threshold * (1 + 1e-5));
  }
}

TEST(PointCloudFiltersTest, BadInputIsRejectedAndLeavesTheOutputAlone) {
  std::vector<Eigen::Vector3d> out = {Eigen::Vector3d(1, 2, 3)};
  PointCloudFilterOptions options;
  options.voxel_leaf = 0.1;
  std::vector<Eigen::Vector3d> points = {Eigen::Vector3d(0, 0, 0), Eigen::Vector3d(NAN, 0, 0)};
  auto e = FilterPointCloud(points, options, &out);
  ASSERT_FALSE(e.ok());
  EXPECT_NE(e.message().find("point 1 is not finite"), std::string::npos) << e.message();
  options.voxel_leaf = -0.5;
  e = FilterPointCloud({Eigen::Vector3d::Zero()}, options, &out);
  ASSERT_FALSE(e.ok());
  EXPECT_NE(e.message().find("-0.5"), std::string::npos) << e.message();
  options.voxel_leaf = 1e-6;  // 1 km cloud: 10^27 voxels, beyond PCL's 32-bit index
  e = FilterPointCloud({Eigen::Vector3d::Zero(), Eigen::Vector3d(1000, 1000, 1000)}, options, &out);
  ASSERT_FALSE(e.ok());
  EXPECT_NE(e.message().find("too small"), std::string::npos) << e.message();
  options.voxel_leaf = 0;
  options.outlier_k = -3;
  EXPECT_FALSE(FilterPointCloud({Eigen::Vector3d::Zero()}, options, &out).ok());
  ASSERT_EQ(out.size(), 1u);
  EXPECT_EQ(out[0], Eigen::Vector3d(1, 2, 3));
}

}  // namespace
}  // namespace cairn::perception
