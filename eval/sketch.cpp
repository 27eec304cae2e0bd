#include "eval/sketch.hpp"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <fstream>
#include <iterator>
#include <limits>
#include <stdexcept>

#include "base/errors.hpp"
#include "base/files.hpp"
#include "eval/binary_io.hpp"

namespace wmsim {

using namespace binary_io;

namespace {

constexpr char kMagic[8] = {'W', 'M', 'S', 'S', 'K', 'T', 'C', '\0'};
constexpr std::uint32_t kVersion = 1;
constexpr std::size_t kHeaderBytes = 28, kSeriesHeaderBytes = 64, kTrailerBytes = 8;
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

const double kGamma = (1.0 + QuantileSketch::kRelativeAccuracy) / (1.0 - QuantileSketch::kRelativeAccuracy);
const double kLogGamma = std::log(kGamma);
const double kValueFactor = 2.0 / (kGamma + 1.0);

// Neumaier's compensated addition of x to (sum, comp).
void add_compensated(double& sum, double& comp, double x) {
  const double t = sum + x;
  comp += std::abs(sum) >= std::abs(x) ? (sum - t) + x : (x - t) + sum;
  sum = t;
}

void put_varint(std::vector<unsigned char>& out, std::uint64_t x) {
  while (x >= 0x80) {
    out.push_back(static_cast<unsigned char>(x | 0x80));
    x >>= 7;
  }
  out.push_back(static_cast<unsigned char>(x));
}

}  // namespace

std::int32_t QuantileSketch::bucket_of(double x) {
  // x > 0 and finite: log(x) / log(gamma) lies within about +-76 000 for every double (+-10 500
  // for a float's).
  return static_cast<std::int32_t>(std::ceil(std::log(x) / kLogGamma));
}

double QuantileSketch::bucket_value(std::int32_t index) { return std::exp(index * kLogGamma) * kValueFactor; }

void QuantileSketch::fold_below(std::int32_t floor) {
  if (counts_.empty() || floor <= first_) return;
  const auto drop = static_cast<std::size_t>(floor - first_);
  std::uint64_t folded = 0;
  for (std::size_t j = 0; j < drop && j < counts_.size(); ++j) folded += counts_[j];
  counts_.erase(counts_.begin(), counts_.begin() + static_cast<std::ptrdiff_t>(std::min(drop, counts_.size())));
  first_ = floor;
  if (counts_.empty()) counts_.push_back(0);
  counts_.front() += folded;
}

namespace {
void require_sample(double x) {
  if (!std::isfinite(x) || x < 0.0) throw std::invalid_argument("QuantileSketch: a sample is negative or not finite");
}
}  // namespace

void QuantileSketch::add(double x) {
  require_sample(x);
  if (!add_stats(x)) return;
  // One sample's bucket; add(span) counts a block's at once (add_buckets), and a test holds the
  // two to the same result.
  std::int32_t i = bucket_of(x);
  if (counts_.empty()) {
    first_ = i;
    counts_.assign(1, 1);
    return;
  }
  const std::int32_t top = std::max(first_ + static_cast<std::int32_t>(counts_.size()) - 1, i);
  const std::int32_t floor = top - static_cast<std::int32_t>(kMaxBuckets) + 1;
  fold_below(floor);
  i = std::max(i, floor);
  if (i < first_) {
    counts_.insert(counts_.begin(), static_cast<std::size_t>(first_ - i), 0);
    first_ = i;
  } else if (i >= first_ + static_cast<std::int32_t>(counts_.size())) {
    counts_.resize(static_cast<std::size_t>(i - first_ + 1), 0);
  }
  ++counts_[static_cast<std::size_t>(i - first_)];
}

bool QuantileSketch::add_stats(double x) {
  if (n_ == 0) {
    min_ = max_ = x;
  } else {
    min_ = std::min(min_, x);
    max_ = std::max(max_, x);
  }
  ++n_;
  add_compensated(sum_, comp_, x);
  if (x == 0.0) ++zeros_;
  return x != 0.0;
}

void QuantileSketch::add(std::span<const float> xs) {
  // As add(x) for each sample in order, a block at a time: the extremes, the count and the
  // compensated sum sample by sample, then the block's histogram at once. Its counts are those of
  // the adds one by one (they depend only on the multiset): every bucket below the span's floor
  // counts in the floor's.
  for (float x : xs) require_sample(x);
  constexpr std::size_t kBlock = 1024;
  std::array<std::int32_t, kBlock> index;
  for (std::size_t begin = 0; begin < xs.size(); begin += kBlock) {
    const std::size_t end = std::min(xs.size(), begin + kBlock);
    std::size_t buckets = 0;
    for (std::size_t k = begin; k < end; ++k)
      if (add_stats(xs[k])) index[buckets++] = bucket_of(xs[k]);
    if (buckets > 0) add_buckets(std::span<const std::int32_t>(index.data(), buckets));
  }
}

void QuantileSketch::add_buckets(std::span<const std::int32_t> index) {
  const auto [lo, hi] = std::minmax_element(index.begin(), index.end());
  const std::int32_t top =
      counts_.empty() ? *hi : std::max(first_ + static_cast<std::int32_t>(counts_.size()) - 1, *hi);
  const std::int32_t floor = top - static_cast<std::int32_t>(kMaxBuckets) + 1;
  if (counts_.empty()) {
    first_ = std::max(*lo, floor);
    counts_.assign(static_cast<std::size_t>(top - first_ + 1), 0);
  } else {
    fold_below(floor);
    const std::int32_t first = std::max(std::min(first_, *lo), floor);
    if (first < first_) {
      counts_.insert(counts_.begin(), static_cast<std::size_t>(first_ - first), 0);
      first_ = first;
    }
    counts_.resize(static_cast<std::size_t>(top - first_ + 1), 0);
  }
  for (std::int32_t i : index) ++counts_[static_cast<std::size_t>(std::max(i, floor) - first_)];
}

void QuantileSketch::merge(const QuantileSketch& o) {
  if (o.n_ == 0) return;
  if (n_ == 0) {
    *this = o;
    return;
  }
  n_ += o.n_;
  zeros_ += o.zeros_;
  min_ = std::min(min_, o.min_);
  max_ = std::max(max_, o.max_);
  add_compensated(sum_, comp_, o.sum_);
  comp_ += o.comp_;
  if (o.counts_.empty()) return;
  if (counts_.empty()) {
    first_ = o.first_;
    counts_ = o.counts_;
    return;
  }
  const std::int32_t top = std::max(first_ + static_cast<std::int32_t>(counts_.size()),
                                    o.first_ + static_cast<std::int32_t>(o.counts_.size())) -
                           1;
  const std::int32_t floor = top - static_cast<std::int32_t>(kMaxBuckets) + 1;
  fold_below(floor);
  const std::int32_t lo = std::max(std::min(first_, o.first_), floor);
  if (lo < first_) {
    counts_.insert(counts_.begin(), static_cast<std::size_t>(first_ - lo), 0);
    first_ = lo;
  }
  counts_.resize(static_cast<std::size_t>(top - first_ + 1), 0);
  for (std::size_t j = 0; j < o.counts_.size(); ++j) {
    const std::int32_t i = std::max(o.first_ + static_cast<std::int32_t>(j), floor);
    counts_[static_cast<std::size_t>(i - first_)] += o.counts_[j];
  }
}

double QuantileSketch::order_statistic(std::uint64_t k) const {
  if (k == 0) return min_;
  if (k + 1 >= n_) return max_;
  if (k < zeros_) return 0.0;
  std::uint64_t below = zeros_;
  for (std::size_t j = 0; j < counts_.size(); ++j) {
    below += counts_[j];
    if (k < below) return std::clamp(bucket_value(first_ + static_cast<std::int32_t>(j)), min_, max_);
  }
  return max_;
}

double QuantileSketch::quantile(double p) const {
  if (n_ == 0) return kNaN;
  const double h = static_cast<double>(n_ - 1) * p;
  const double lo_d = std::floor(h);
  const auto lo = static_cast<std::uint64_t>(lo_d);
  if (lo + 1 >= n_) return max_;
  const double a = order_statistic(lo);
  return a + (h - lo_d) * (order_statistic(lo + 1) - a);
}

Summary QuantileSketch::summary() const {
  Summary s;
  s.n = static_cast<std::size_t>(n_);
  if (n_ == 0) {
    s.min = s.q1 = s.median = s.q3 = s.max = s.mean = kNaN;
    return s;
  }
  s.min = min_;
  s.q1 = quantile(0.25);
  s.median = quantile(0.5);
  s.q3 = quantile(0.75);
  s.max = max_;
  s.mean = std::clamp((sum_ + comp_) / static_cast<double>(n_), min_, max_);
  return s;
}

BoxStats QuantileSketch::box_stats() const {
  WhiskerScan scan(summary());
  scan.add(0.0, static_cast<std::size_t>(zeros_));
  for (std::size_t j = 0; j < counts_.size(); ++j) {
    scan.add(std::clamp(bucket_value(first_ + static_cast<std::int32_t>(j)), min_, max_),
             static_cast<std::size_t>(counts_[j]));
  }
  return scan.box();
}

bool QuantileSketch::operator==(const QuantileSketch& o) const {
  return n_ == o.n_ && zeros_ == o.zeros_ && (n_ == 0 || (min_ == o.min_ && max_ == o.max_)) && first_ == o.first_ &&
         counts_ == o.counts_ && std::memcmp(&sum_, &o.sum_, sizeof sum_) == 0 &&
         std::memcmp(&comp_, &o.comp_, sizeof comp_) == 0;
}

ErrorSketches ErrorSketches::of(const ErrorSamples& samples) {
  ErrorSketches s;
  for (std::size_t i = 0; i < kNumAllStatistics; ++i) s.series[i].add(std::span<const float>(samples.series[i]));
  return s;
}

void ErrorSketches::merge(const ErrorSketches& other) {
  for (std::size_t i = 0; i < kNumAllStatistics; ++i) series[i].merge(other.series[i]);
}

bool ErrorSketches::has_opponents() const {
  for (std::size_t i = kNumStatistics; i < kNumAllStatistics; ++i)
    if (series[i].count() > 0) return true;
  return false;
}

// ----- errors.sketch -----------------------------------------------------------------------

void write_error_sketches(const std::string& path, const ErrorSketches& sketches) {
  std::vector<unsigned char> out;
  out.insert(out.end(), std::begin(kMagic), std::end(kMagic));
  put_u32(out, kVersion);
  const std::size_t nseries = sketches.has_opponents() ? kNumAllStatistics : kNumStatistics;
  put_u32(out, static_cast<std::uint32_t>(nseries));
  put_f64(out, QuantileSketch::kRelativeAccuracy);
  put_u32(out, QuantileSketch::kMaxBuckets);
  for (std::size_t i = 0; i < nseries; ++i) {
    const QuantileSketch& s = sketches.series[i];
    out.push_back(static_cast<unsigned char>(kAllStatistics[i].kind));
    out.push_back(static_cast<unsigned char>(kAllStatistics[i].quantity));
    out.insert(out.end(), 6, 0);
    put_u64(out, s.n_);
    put_u64(out, s.zeros_);
    for (double x : {s.min_, s.max_, s.sum_, s.comp_}) put_f64(out, x);
    put_u32(out, static_cast<std::uint32_t>(s.first_));
    put_u32(out, static_cast<std::uint32_t>(s.counts_.size()));
    for (std::uint64_t c : s.counts_) put_varint(out, c);
  }
  put_u64(out, checksum(out.data(), out.size()));
  write_file_atomically(path, std::string_view(reinterpret_cast<const char*>(out.data()), out.size()));
}

ErrorSketches read_error_sketches(const std::string& path) {
  const std::string text = read_file_bounded(path, 16u << 20, "errors.sketch");
  const auto* data = reinterpret_cast<const unsigned char*>(text.data());
  const std::size_t size = text.size();
  const auto bad = [&](const std::string& why) { return InputError(path + ": not a valid errors.sketch: " + why); };
  if (size < kHeaderBytes + kTrailerBytes) throw bad("truncated header (" + std::to_string(size) + " bytes)");
  if (std::memcmp(data, kMagic, sizeof kMagic) != 0) throw bad("wrong magic bytes");
  const std::uint32_t version = get_u32(data + 8);
  if (version != kVersion) throw bad("format version " + std::to_string(version) + ", expected 1");
  const std::uint32_t nseries = get_u32(data + 12);
  if (!known_series_count(nseries)) {
    throw bad(std::to_string(nseries) + " series, expected 6 (12 or 13 with opponents)");
  }
  const std::size_t body = size - kTrailerBytes;
  if (checksum(data, body) != get_u64(data + body)) throw bad("checksum mismatch (truncated or corrupt)");
  if (get_f64(data + 16) != QuantileSketch::kRelativeAccuracy || get_u32(data + 24) != QuantileSketch::kMaxBuckets) {
    throw bad("written with relative accuracy " + std::to_string(get_f64(data + 16)) + " and " +
              std::to_string(get_u32(data + 24)) + " buckets; this wmsim reads only " +
              std::to_string(QuantileSketch::kRelativeAccuracy) + " and " +
              std::to_string(QuantileSketch::kMaxBuckets));
  }
  ErrorSketches out;
  std::array<bool, kNumAllStatistics> seen{};
  std::size_t p = kHeaderBytes;
  for (std::size_t i = 0; i < nseries; ++i) {
    if (body - p < kSeriesHeaderBytes) throw bad("truncated series " + std::to_string(i));
    const unsigned char* e = data + p;
    std::size_t idx = 0;
    try {
      if (!known_statistic_codes(e[0], e[1])) throw std::invalid_argument("code");
      idx = statistic_index(static_cast<TargetKind>(e[0]), static_cast<Quantity>(e[1]));
    } catch (const std::invalid_argument&) {
      throw bad("unknown statistic in series " + std::to_string(i));
    }
    if (seen[idx]) throw bad("statistic listed twice");
    seen[idx] = true;
    QuantileSketch& s = out.series[idx];
    s.n_ = get_u64(e + 8);
    s.zeros_ = get_u64(e + 16);
    s.min_ = get_f64(e + 24);
    s.max_ = get_f64(e + 32);
    s.sum_ = get_f64(e + 40);
    s.comp_ = get_f64(e + 48);
    s.first_ = static_cast<std::int32_t>(get_u32(e + 56));
    const std::uint32_t buckets = get_u32(e + 60);
    p += kSeriesHeaderBytes;
    if (buckets > QuantileSketch::kMaxBuckets)
      throw bad("more than " + std::to_string(QuantileSketch::kMaxBuckets) + " buckets");
    s.counts_.resize(buckets);
    std::uint64_t total = s.zeros_;
    for (auto& c : s.counts_) {
      std::uint64_t v = 0;
      for (int shift = 0;; shift += 7) {
        if (p >= body || shift > 63) throw bad("truncated or overlong bucket count");
        const unsigned char b = data[p++];
        v |= static_cast<std::uint64_t>(b & 0x7f) << shift;
        if (!(b & 0x80)) break;
      }
      c = v;
      if (total + v < total) throw bad("bucket counts overflow");
      total += v;
    }
    const bool numbers_ok = std::isfinite(s.min_) && std::isfinite(s.max_) && std::isfinite(s.sum_) &&
                            std::isfinite(s.comp_) && s.min_ >= 0 && s.min_ <= s.max_;
    if (total != s.n_) throw bad("bucket counts do not add up to n in series " + std::to_string(i));
    if (s.n_ > 0 && !numbers_ok) throw bad("min, max or sum out of range in series " + std::to_string(i));
    if ((s.n_ == s.zeros_) != s.counts_.empty() && s.n_ > 0) throw bad("buckets present without samples");
    if (s.first_ < -80000 || s.first_ > 80000) throw bad("bucket index out of range");
  }
  if (p != body) throw bad("trailing bytes after the series");
  return out;
}

}  // namespace wmsim
