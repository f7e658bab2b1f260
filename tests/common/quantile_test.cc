// cairn/common/quantile.h: the one quantile definition of Cairn's reports (type 7).
#include "cairn/common/quantile.h"

#include <gtest/gtest.h>

namespace cairn {
namespace {

TEST(Quantile, TwoRunsInterpolateBetweenThem) {
  // bench-planners' summary.csv used to give p50 = p90 = the larger of two runs.
  EXPECT_DOUBLE_EQ(Quantile({0.00383, 0.00104}, 0.5), (0.00104 + 0.00383) / 2);
  EXPECT_DOUBLE_EQ(Quantile({0.00383, 0.00104}, 0.9), 0.00104 + 0.9 * (0.00383 - 0.00104));
}

TEST(Quantile, AgreesWithNumpysDefaultOnAKnownSample) {
  // numpy.percentile([15, 20, 35, 40, 50], [0, 25, 40, 50, 90, 100]) -> 15, 20, 29, 35, 46, 50.
  const std::vector<double> v = {50, 15, 40, 20, 35};
  EXPECT_DOUBLE_EQ(Quantile(v, 0.0), 15);
  EXPECT_DOUBLE_EQ(Quantile(v, 0.25), 20);
  EXPECT_DOUBLE_EQ(Quantile(v, 0.4), 29);
  EXPECT_DOUBLE_EQ(Quantile(v, 0.5), 35);
  EXPECT_DOUBLE_EQ(Quantile(v, 0.9), 46);
  EXPECT_DOUBLE_EQ(Quantile(v, 1.0), 50);
}

TEST(Quantile, EmptyIsNanAndOneValueIsItself) {
  EXPECT_TRUE(std::isnan(Quantile({}, 0.5)));
  EXPECT_EQ(Quantile({7}, 0.9), 7);
}

}  // namespace
}  // namespace cairn
