#include "cairn/render/box_plot.h"

#include <gtest/gtest.h>
#include <unistd.h>

#include <cmath>
#include <filesystem>
#include <random>

#include "common/status_testing.h"

namespace cairn::render {
namespace {

// Quartiles as numpy.percentile's default (linear) gives them; whiskers and outliers by 1.5 IQR.
TEST(BoxPlot, StatsAreTheLinearQuartilesAndTukeyWhiskers) {
  BoxStats b = ComputeBoxStats({9, 1, 8, 2, 7, 3, 6, 4, 5});
  EXPECT_DOUBLE_EQ(b.q1, 3);
  EXPECT_DOUBLE_EQ(b.median, 5);
  EXPECT_DOUBLE_EQ(b.q3, 7);
  EXPECT_DOUBLE_EQ(b.whisker_lo, 1);
  EXPECT_DOUBLE_EQ(b.whisker_hi, 9);
  EXPECT_TRUE(b.outliers.empty());
  b = ComputeBoxStats({1, 2, 3, 4, 5, 6, 7, 8, 9, 100});
  EXPECT_DOUBLE_EQ(b.q1, 3.25);  // numpy.percentile(range(1, 10) + [100], 25)
  EXPECT_DOUBLE_EQ(b.median, 5.5);
  EXPECT_DOUBLE_EQ(b.q3, 7.75);
  EXPECT_DOUBLE_EQ(b.whisker_hi, 9);
  ASSERT_EQ(b.outliers.size(), 1u);
  EXPECT_DOUBLE_EQ(b.outliers[0], 100);
  b = ComputeBoxStats({0.5});
  EXPECT_DOUBLE_EQ(b.q1, 0.5);
  EXPECT_DOUBLE_EQ(b.q3, 0.5);
  // On seeded samples: the box holds half of the values, whiskers and outliers all of them.
  std::mt19937 rng(1992);
  std::lognormal_distribution<double> d(0, 1);
  std::vector<double> v(401);
  for (double& x : v) x = d(rng);
  b = ComputeBoxStats(v);
  int inside = 0, beyond = 0;
  for (double x : v) {
    inside += x >= b.q1 && x <= b.q3;
    beyond += x < b.whisker_lo || x > b.whisker_hi;
  }
  EXPECT_NEAR(inside, 201, 2);
  EXPECT_EQ(beyond, static_cast<int>(b.outliers.size()));
}

TEST(BoxPlot, WritesPngAndSvgAndRefusesWhatCannotBePlotted) {
  const std::string stem = ::testing::TempDir() + "/box_" + std::to_string(getpid());
  const std::vector<BoxSeries> series = {{"RRTConnect", {0.01, 0.02, 0.015, 0.2}}, {"PRMstar", {1.0, 1.0, 1.01}}, {"none", {}}};
  ASSERT_TRUE(cairn::testing::IsOk(WriteBoxPlot(stem, "time", "time [s]", series, true)));
  EXPECT_GT(std::filesystem::file_size(stem + ".png"), 1000u);
  EXPECT_GT(std::filesystem::file_size(stem + ".svg"), 1000u);
  const Status bad = WriteBoxPlot(stem + "_bad", "time", "time [s]", {{"zero", {0.0, 1.0}}}, true);
  EXPECT_FALSE(bad.ok());
  EXPECT_NE(bad.message().find("zero"), std::string::npos) << bad.message();
  EXPECT_FALSE(WriteBoxPlot(stem + "_nan", "ratio", "ratio", {{"nan", {NAN}}}, false).ok());
  EXPECT_FALSE(WriteBoxPlot(stem + "_empty", "ratio", "ratio", {}, false).ok());
  std::filesystem::remove(stem + ".png");
  std::filesystem::remove(stem + ".svg");
}

}  // namespace
}  // namespace cairn::render
