#pragma once
// A mergeable quantile summary of error samples, so that a run's folder stays small whatever its
// duration and thousands of runs pool in seconds (README "Storage and pooling").
//
// QuantileSketch keeps, for non-negative samples, the exact count, minimum, maximum and
// compensated sum, the count of exact zeros, and a histogram over logarithmic buckets: bucket i
// holds the samples x with gamma^(i-1) < x <= gamma^i, gamma = (1 + a) / (1 - a), and stands for
// the value 2 gamma^i / (gamma + 1), which lies within a relative distance a of every sample in
// it (DDSketch's mapping). a = kRelativeAccuracy = 0.49 %. The buckets span at most kMaxBuckets
// consecutive indices: when the samples spread wider, the lowest buckets are folded into the
// lowest one kept (a factor gamma^kMaxBuckets, about 5e8, below the largest sample). The counts,
// and so every quantile, depend only on the multiset of samples, never on their order or on how
// sketches were merged; the compensated sum (the mean) may differ in its last bits, so sweeps
// merge in a fixed order.
//
// Error bound. A quantile is computed as Summary's (type 7, eval/statistics.hpp) with each order
// statistic replaced by its bucket's value clamped to [min, max]; the smallest and the largest
// order statistics are the exact min and max. Since each replaced order statistic is within a
// relative a of the true one and the interpolation weights are non-negative, every quantile is
// within a relative a (below 0.5 %) of the exact one, for every quantile whose order statistics
// are zero or lie within the kept span (tests/eval/sketch_test.cpp checks this against exact
// quantiles). n, min and max are exact; the mean differs from the exact one only by rounding.
//
// errors.sketch, the file of a run's six sketches (kStatistics order), little-endian:
//   offset 0   8 bytes  magic "WMSSKTC\0"
//          8   u32      format version, 1
//         12   u32      number of series S (6; with opponents 13, or 12 from before assigned_error)
//         16   f64      relative accuracy a
//         24   u32      kMaxBuckets
//         28   S series, each:
//                u8 target_kind, u8 quantity, 6 zero bytes, u64 n, u64 zeros, f64 min, f64 max,
//                f64 sum, f64 sum compensation, i32 first bucket index, u32 bucket count B,
//                then B unsigned LEB128 varints: the counts of buckets first .. first + B - 1
//   last       u64      FNV-1a 64 of every byte before it
// At most 6 x (72 + 4 x kMaxBuckets) bytes for fewer than 2^28 samples per bucket (about 49 KB);
// a 180 s thesis run's is about 6 KB.

#include <array>
#include <cstdint>
#include <span>
#include <string>
#include <vector>

#include "eval/samples.hpp"
#include "eval/statistics.hpp"

namespace wmsim {

struct ErrorSketches;

class QuantileSketch {
 public:
  static constexpr double kRelativeAccuracy = 0.0049;
  static constexpr std::uint32_t kMaxBuckets = 2048;

  void add(double x);  ///< x finite and >= 0 (std::invalid_argument otherwise)
  // Every sample of xs, as add(x) one by one would take them; a bad sample anywhere throws before
  // any is taken.
  void add(std::span<const float> xs);
  // Merges other's samples into this one's; the same multiset gives the same counts.
  void merge(const QuantileSketch& other);

  std::uint64_t count() const { return n_; }
  // The type-7 quantile estimate, 0 <= p <= 1 (NaN without samples).
  double quantile(double p) const;
  // n, min, quartiles, max, mean: as summarize() of the samples, quartiles within the bound.
  Summary summary() const;
  // As box_stats() of the samples: whiskers at the most extreme bucket values within 1.5 IQR of
  // the box (clamped to min and max), outliers counted by bucket.
  BoxStats box_stats() const;

  // Equal counts, extremes and sums (bit for bit).
  bool operator==(const QuantileSketch& o) const;

  // The bucket that holds x > 0, and the value that stands for a bucket.
  static std::int32_t bucket_of(double x);
  static double bucket_value(std::int32_t index);

 private:
  friend void write_error_sketches(const std::string&, const ErrorSketches&);
  friend ErrorSketches read_error_sketches(const std::string&);

  void fold_below(std::int32_t floor);
  // The count, extremes, compensated sum and zeros with x; true when x needs a bucket (x > 0).
  bool add_stats(double x);
  // Counts samples of the given buckets (x > 0), as one add each would.
  void add_buckets(std::span<const std::int32_t> index);
  // The k-th smallest sample's estimate, 0 <= k < n.
  double order_statistic(std::uint64_t k) const;

  std::uint64_t n_ = 0, zeros_ = 0;
  double min_ = 0, max_ = 0, sum_ = 0, comp_ = 0;
  std::int32_t first_ = 0;             ///< index of counts_[0]
  std::vector<std::uint64_t> counts_;  ///< consecutive buckets from first_; empty: none
};

// The sketches of a run, indexed as kAllStatistics; the file holds the first six, or all twelve
// when an opponent statistic has samples (as errors.bin).
struct ErrorSketches {
  std::array<QuantileSketch, kNumAllStatistics> series;

  bool has_opponents() const;

  static ErrorSketches of(const ErrorSamples& samples);
  void merge(const ErrorSketches& other);
};

// Writes errors.sketch atomically; throws std::runtime_error when it cannot.
void write_error_sketches(const std::string& path, const ErrorSketches& sketches);
// Reads and checks errors.sketch; a missing, truncated or corrupt file is an InputError naming it.
ErrorSketches read_error_sketches(const std::string& path);

}  // namespace wmsim
