// The project's one percentile (cli_support/stats.hpp) against numpy.percentile's values.
#include <gtest/gtest.h>

#include <cmath>

#include "bigha/cli_support/stats.hpp"

using bigha::cli_support::percentile;

TEST(Percentile, InterpolatesBetweenClosestRanksAsNumpy) {
  const std::vector<double> v{7, 1, 3, 5};  // sorted 1 3 5 7
  EXPECT_DOUBLE_EQ(percentile(v, 0.0), 1.0);
  EXPECT_DOUBLE_EQ(percentile(v, 0.5), 4.0);    // numpy.percentile([1,3,5,7], 50) = 4
  EXPECT_DOUBLE_EQ(percentile(v, 0.9), 6.4);    // 90 -> 6.4
  EXPECT_DOUBLE_EQ(percentile(v, 0.99), 6.94);  // 99 -> 6.94
  EXPECT_DOUBLE_EQ(percentile(v, 1.0), 7.0);
  EXPECT_DOUBLE_EQ(percentile({2.5}, 0.99), 2.5);
}

TEST(Percentile, IgnoresNonFiniteValuesAndSaysWhenThereIsNone) {
  EXPECT_DOUBLE_EQ(percentile({NAN, 1, INFINITY, 3}, 0.5), 2.0);
  EXPECT_TRUE(std::isnan(percentile({}, 0.5)));
  EXPECT_TRUE(std::isnan(percentile({NAN}, 0.5)));
  EXPECT_TRUE(std::isnan(percentile({1, 2}, 1.5)));
}
