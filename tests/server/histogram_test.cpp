#include "server/histogram.h"

#include <cmath>
#include <limits>
#include <thread>
#include <vector>

#include <gtest/gtest.h>

namespace cave {
namespace {

TEST(Histogram, CountsEachValueInTheFirstBucketWhoseBoundHoldsIt) {
  Histogram h({1, 2, 5});
  for (double v : {0.5, 1.0, 1.5, 2.0, 4.0, 5.0, 6.0, 100.0}) h.Observe(v);
  const HistogramSnapshot s = h.Snapshot();
  // le=1: 0.5 1.0 | le=2: 1.5 2.0 | le=5: 4 5 | +Inf: 6 100 (bounds are inclusive).
  EXPECT_EQ(s.counts, (std::vector<uint64_t>{2, 2, 2, 2}));
  EXPECT_EQ(s.count, 8u);
  EXPECT_DOUBLE_EQ(s.sum, 120.0);
  EXPECT_EQ(s.bounds, (std::vector<double>{1, 2, 5}));
}

TEST(Histogram, IgnoresNaNAndCountsInfinityInTheOverflowBucket) {
  Histogram h({1});
  h.Observe(std::numeric_limits<double>::quiet_NaN());
  h.Observe(-std::numeric_limits<double>::infinity());
  h.Observe(std::numeric_limits<double>::infinity());
  const HistogramSnapshot s = h.Snapshot();
  EXPECT_EQ(s.counts, (std::vector<uint64_t>{1, 1}));
  EXPECT_EQ(s.count, 2u);
  EXPECT_TRUE(std::isnan(s.sum));  // -inf + inf: the sum of the values, as Prometheus would
}

TEST(Histogram, ConcurrentObserversLoseNothing) {
  Histogram h({0.5});
  constexpr int kThreads = 4, kEach = 20000;
  std::vector<std::thread> threads;
  for (int t = 0; t < kThreads; ++t) {
    threads.emplace_back([&h, t] {
      for (int i = 0; i < kEach; ++i) h.Observe(t % 2 == 0 ? 0.25 : 1.0);
    });
  }
  for (std::thread& t : threads) t.join();
  const HistogramSnapshot s = h.Snapshot();
  EXPECT_EQ(s.count, uint64_t{kThreads} * kEach);
  EXPECT_EQ(s.counts[0], uint64_t{kThreads / 2} * kEach);
  // Every partial sum is a multiple of 0.25 well below 2^53: exact in a double.
  EXPECT_EQ(s.sum, kThreads / 2 * kEach * 0.25 + kThreads / 2 * kEach * 1.0);
}

}  // namespace
}  // namespace cave
