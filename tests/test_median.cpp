// Tests of plumb::median (core/median.hpp) against closed forms: the
// element at index n / 2 of the sorted values (the upper of the two middle
// ones for even n, never their mean), NaN for no values.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <numeric>
#include <random>
#include <vector>

#include "core/median.hpp"

namespace {

TEST(Median, OddCountIsTheMiddleValue) {
  std::vector<double> v{3.0, -1.0, 2.0};
  EXPECT_EQ(plumb::median(v), 2.0);
  std::vector<double> one{7.5};
  EXPECT_EQ(plumb::median(one), 7.5);
}

TEST(Median, EvenCountIsTheUpperOfTheTwoMiddleValuesNotTheirMean) {
  std::vector<double> v{4.0, 1.0, 3.0, 2.0};
  EXPECT_EQ(plumb::median(v), 3.0);
  std::vector<double> two{1.0, 2.0};
  EXPECT_EQ(plumb::median(two), 2.0);
  std::vector<double> ties{2.0, 1.0, 1.0, 2.0};
  EXPECT_EQ(plumb::median(ties), 2.0);
}

TEST(Median, ShuffledRangeGivesIndexHalfTheCount) {
  std::mt19937 rng(7);
  for (std::size_t n : {1000u, 1001u, 2u, 3u}) {
    std::vector<double> v(n);
    std::iota(v.begin(), v.end(), 0.0);  // sorted: v[k] = k
    std::shuffle(v.begin(), v.end(), rng);
    EXPECT_EQ(plumb::median(v), static_cast<double>(n / 2)) << n;
  }
}

TEST(Median, ReordersTheValuesAroundTheMedian) {
  std::vector<double> v{9.0, 0.5, 8.0, -3.0, 4.0, 4.0, 1.0};
  const double m = plumb::median(v);
  EXPECT_EQ(m, 4.0);
  EXPECT_EQ(v[v.size() / 2], m);
  for (std::size_t k = 0; k < v.size() / 2; ++k) EXPECT_LE(v[k], m) << k;
  for (std::size_t k = v.size() / 2; k < v.size(); ++k) EXPECT_GE(v[k], m) << k;
  std::vector<double> sorted = v;
  std::sort(sorted.begin(), sorted.end());
  EXPECT_EQ((std::vector<double>{-3.0, 0.5, 1.0, 4.0, 4.0, 8.0, 9.0}), sorted);  // the same values
}

TEST(Median, NoValuesHaveNoMedian) {
  std::vector<double> none;
  EXPECT_TRUE(std::isnan(plumb::median(none)));
}

}  // namespace
