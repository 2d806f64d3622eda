// A Prometheus-style histogram: fixed upper bounds chosen at construction, a count per
// bucket, the sum and the count of the observations.
//
// Observe is lock-free (one relaxed fetch_add on the bucket, one compare-exchange loop
// on the sum), so the generation workers and I/O threads record on every chunk without
// contending on a lock. A snapshot taken while others observe may see an observation in
// its bucket but not yet in the sum (or the reverse): the counts are exact once the
// observers are quiet, which is all a scrape or the final stats line needs.
//
// Thread safety: Observe and Snapshot from any thread.
#pragma once

#include <atomic>
#include <cstdint>
#include <memory>
#include <vector>

namespace cave {

struct HistogramSnapshot {
  std::vector<double> bounds;    // upper bounds ("le"), strictly increasing, finite
  std::vector<uint64_t> counts;  // per bucket, NOT cumulative; size bounds.size() + 1
                                 // (the last bucket holds values above every bound)
  double sum = 0;
  uint64_t count = 0;  // the sum of counts
};

class Histogram {
 public:
  // `bounds` must be strictly increasing and finite (asserted: they are our constants).
  explicit Histogram(std::vector<double> bounds);

  Histogram(const Histogram&) = delete;
  Histogram& operator=(const Histogram&) = delete;

  // Counts `value` in the first bucket whose bound is >= value (Prometheus's `le`), or
  // in the overflow bucket. NaN is ignored: it has no bucket and would poison the sum.
  void Observe(double value);

  HistogramSnapshot Snapshot() const;

 private:
  const std::vector<double> bounds_;
  const std::unique_ptr<std::atomic<uint64_t>[]> counts_;  // bounds_.size() + 1
  std::atomic<double> sum_{0};
};

}  // namespace cave
