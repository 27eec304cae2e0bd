// The quantile sketch (eval/sketch.hpp): its stated error bound against exact type-7 quantiles,
// merging, order independence, the file and its size.

#include "eval/sketch.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <random>
#include <string>
#include <vector>

#include "base/errors.hpp"
#include "tests/support/files.hpp"

namespace wmsim {
namespace {

namespace fs = std::filesystem;

constexpr double kBound = 0.005;  // the documented bound: 0.5 % relative

// Error-like data of several shapes, each with a fixed seed.
std::vector<float> data(int shape, std::size_t n, unsigned seed) {
  std::mt19937_64 rng(seed);
  std::vector<float> xs(n);
  std::lognormal_distribution<double> lognormal(std::log(0.05), 1.2);
  std::uniform_real_distribution<double> uniform(0.0, 3.0);
  std::exponential_distribution<double> expo(4.0);
  std::student_t_distribution<double> heavy(1.5);
  for (auto& x : xs) {
    switch (shape) {
      case 0:
        x = static_cast<float>(lognormal(rng));
        break;
      case 1:
        x = static_cast<float>(uniform(rng));
        break;
      case 2:
        x = static_cast<float>(expo(rng));
        break;
      case 3:
        x = static_cast<float>(std::abs(heavy(rng)) * 0.1);
        break;  // heavy tail
      default:
        x = (rng() % 4 == 0) ? 0.0f : static_cast<float>(expo(rng));
        break;  // a quarter exact zeros
    }
  }
  return xs;
}

double exact_quantile(std::vector<double> sorted, double p) { return quantile_sorted(sorted, p); }

TEST(Sketch, EveryQuantileIsWithinTheStatedBoundOfTheExactOne) {
  for (int shape = 0; shape < 5; ++shape) {
    for (std::size_t n : {1u, 2u, 3u, 10u, 101u, 5000u, 200000u}) {
      const std::vector<float> xs = data(shape, n, 17 + static_cast<unsigned>(shape));
      QuantileSketch s;
      s.add(xs);
      std::vector<double> sorted(xs.begin(), xs.end());
      std::sort(sorted.begin(), sorted.end());
      for (int k = 0; k <= 200; ++k) {
        const double p = k / 200.0;
        const double exact = exact_quantile(sorted, p), est = s.quantile(p);
        ASSERT_LE(std::abs(est - exact), kBound * exact + 1e-300)
            << "shape " << shape << ", n " << n << ", p " << p << ": " << est << " vs exact " << exact;
      }
      const Summary m = s.summary(), e = summarize(std::span<const float>(xs));
      EXPECT_EQ(m.n, e.n);
      EXPECT_EQ(m.min, e.min);
      EXPECT_EQ(m.max, e.max);
      EXPECT_EQ(m.mean, e.mean) << "one run's sketch sums in the samples' order, as summarize does";
    }
  }
}

TEST(Sketch, MergingGivesTheSketchOfAllSamplesInAnyOrderAndSplit) {
  const std::vector<float> xs = data(0, 30000, 5);
  QuantileSketch whole;
  whole.add(xs);
  for (std::size_t parts : {2u, 3u, 7u, 100u}) {
    std::vector<QuantileSketch> pieces(parts);
    for (std::size_t i = 0; i < xs.size(); ++i) pieces[i % parts].add(xs[i]);
    QuantileSketch forward, backward;
    for (std::size_t i = 0; i < parts; ++i) forward.merge(pieces[i]);
    for (std::size_t i = parts; i-- > 0;) backward.merge(pieces[i]);
    for (const QuantileSketch* m : {&forward, &backward}) {
      EXPECT_EQ(m->count(), whole.count());
      for (double p : {0.0, 0.1, 0.25, 0.5, 0.75, 0.9, 1.0})
        EXPECT_EQ(m->quantile(p), whole.quantile(p)) << parts << " " << p;
      EXPECT_NEAR(m->summary().mean, whole.summary().mean, 1e-12 * whole.summary().mean);
    }
  }
}

TEST(Sketch, SamplesSpreadWiderThanTheBucketsFoldTheLowestOnly) {
  // From 1e-12 to 1e3: wider than kMaxBuckets buckets reach (about 5e8).
  QuantileSketch s, reversed;
  std::vector<double> xs;
  for (int i = 0; i <= 1500; ++i) xs.push_back(std::pow(10.0, -12.0 + 15.0 * i / 1500.0));
  for (double x : xs) s.add(x);
  for (auto it = xs.rbegin(); it != xs.rend(); ++it) reversed.add(*it);
  // Folding depends only on the samples, not their order (the sums differ by rounding only).
  for (int k = 0; k <= 100; ++k) EXPECT_EQ(s.quantile(k / 100.0), reversed.quantile(k / 100.0)) << k;
  std::vector<double> sorted = xs;
  // The upper quantiles lie within the kept span and keep the bound.
  for (double p : {0.5, 0.75, 0.9, 0.99}) {
    const double exact = exact_quantile(sorted, p);
    EXPECT_LE(std::abs(s.quantile(p) - exact), kBound * exact) << p;
  }
  EXPECT_EQ(s.quantile(0.0), 1e-12);  // min and max stay exact
  EXPECT_DOUBLE_EQ(s.quantile(1.0), 1e3);
}

TEST(Sketch, ABatchOfSamplesIsTheirAddsOneByOne) {
  // add(span) takes the histogram at once: the same counts, extremes and sums as one add per
  // sample, bit for bit, into an empty sketch or one that has samples, with zeros, and with
  // batches spread wider than the buckets (folding) above or below what the sketch holds.
  std::mt19937_64 rng(17);
  std::uniform_real_distribution<double> exponent(-14.0, 4.0);
  std::vector<std::vector<float>> batches;
  for (int shape = 0; shape < 5; ++shape) batches.push_back(data(shape, 4000, 40u + static_cast<unsigned>(shape)));
  for (double lo : {-14.0, 1.0, -3.0}) {  // wide, high and low spreads
    std::vector<float> b(3000);
    for (float& x : b)
      x = static_cast<float>(std::pow(10.0, lo + (exponent(rng) + 14.0) / 18.0 * (lo < 0 ? 13.0 : 2.0)));
    batches.push_back(b);
  }
  // Small samples, then large ones: the large batch's span leaves every bucket held below it.
  batches.push_back({1e-4f, 3e-4f, 1e-3f, 1e-2f});
  batches.push_back({1e7f, 3e7f, 1e8f});
  batches.push_back({});
  batches.push_back({0.0f, 0.0f});
  for (std::size_t start = 0; start < batches.size(); ++start) {
    QuantileSketch batched, one_by_one;
    for (std::size_t k = 0; k < batches.size(); ++k) {
      const std::vector<float>& b = batches[(start + k) % batches.size()];
      batched.add(std::span<const float>(b));
      for (float x : b) one_by_one.add(static_cast<double>(x));
      ASSERT_TRUE(batched == one_by_one) << "start " << start << ", after batch " << k;
    }
  }
  // A bad sample anywhere in a batch changes nothing.
  QuantileSketch s, before;
  s.add(std::span<const float>(batches[0]));
  before = s;
  const std::vector<float> bad = {0.5f, -1.0f, 0.25f};
  EXPECT_THROW(s.add(std::span<const float>(bad)), std::invalid_argument);
  EXPECT_TRUE(s == before);
}

TEST(Sketch, BoxStatsFollowTheQuartilesAndCountEverySample) {
  const std::vector<float> xs = data(3, 50000, 9);
  QuantileSketch s;
  s.add(xs);
  const BoxStats b = s.box_stats(), e = box_stats(std::span<const float>(xs));
  EXPECT_NEAR(b.summary.median, e.summary.median, kBound * e.summary.median);
  EXPECT_NEAR(b.whisker_hi, e.whisker_hi, 0.02 * e.whisker_hi);
  // Samples near the fence may fall on either side by one bucket: the counts agree to a bucket's share.
  EXPECT_NEAR(static_cast<double>(b.outliers_above), static_cast<double>(e.outliers_above), 0.02 * xs.size());
  EXPECT_LE(b.whisker_lo, b.summary.q1);
  EXPECT_GE(b.whisker_hi, b.summary.q3);
}

TEST(Sketch, RejectsNegativeAndNonFiniteSamples) {
  QuantileSketch s;
  EXPECT_THROW(s.add(-1e-9), std::invalid_argument);
  EXPECT_THROW(s.add(std::nan("")), std::invalid_argument);
  EXPECT_THROW(s.add(INFINITY), std::invalid_argument);
  EXPECT_EQ(s.count(), 0u);
  EXPECT_TRUE(std::isnan(s.quantile(0.5)));
  EXPECT_TRUE(std::isnan(s.summary().median));
}

ErrorSketches six(std::size_t n, unsigned seed) {
  ErrorSamples samples;
  for (std::size_t i = 0; i < kNumStatistics; ++i) samples.series[i] = data(static_cast<int>(i % 5), n, seed + i);
  return ErrorSketches::of(samples);
}

TEST(Sketch, AnOpponentsRunsSketchesRoundTripAllTwelve) {
  const fs::path dir = test_support::fresh_test_dir("sketch_opponents");
  const std::string path = (dir / "errors.sketch").string();
  ErrorSamples samples;
  samples.of(TargetKind::self, Quantity::pose) = {0.1f, 0.2f};
  samples.of(TargetKind::opponents, Quantity::ospa) = {0.3f, 1.0f, 0.7f};
  const ErrorSketches s = ErrorSketches::of(samples);
  EXPECT_TRUE(s.has_opponents());
  write_error_sketches(path, s);
  const ErrorSketches back = read_error_sketches(path);
  for (std::size_t i = 0; i < kNumAllStatistics; ++i) EXPECT_TRUE(back.series[i] == s.series[i]) << i;
  EXPECT_EQ(back.series[statistic_index(TargetKind::opponents, Quantity::ospa)].count(), 3u);
}

TEST(Sketch, FileRoundTripsAndRejectsDamage) {
  const fs::path dir = test_support::fresh_test_dir("sketch_file");
  const std::string path = (dir / "errors.sketch").string();
  const ErrorSketches s = six(20000, 3);
  write_error_sketches(path, s);
  const ErrorSketches back = read_error_sketches(path);
  for (std::size_t i = 0; i < kNumStatistics; ++i) EXPECT_TRUE(back.series[i] == s.series[i]) << i;

  std::ifstream in(path, std::ios::binary);
  const std::string bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  const auto expect_rejected = [&](const std::string& damaged, const char* why) {
    std::ofstream(path, std::ios::binary | std::ios::trunc) << damaged;
    try {
      read_error_sketches(path);
      ADD_FAILURE() << "accepted a file with " << why;
    } catch (const InputError& e) {
      EXPECT_NE(std::string(e.what()).find(path), std::string::npos) << e.what();
    }
  };
  expect_rejected(bytes.substr(0, bytes.size() / 2), "half its bytes");
  expect_rejected("", "no bytes");
  std::string flipped = bytes;
  flipped[bytes.size() / 3] = static_cast<char>(flipped[bytes.size() / 3] ^ 0x10);
  expect_rejected(flipped, "a flipped bit");
  expect_rejected(bytes + "x", "a trailing byte");
  expect_rejected("WMSERRS" + bytes.substr(7), "another file's magic");
  EXPECT_THROW(read_error_sketches((dir / "missing").string()), InputError);
}

TEST(Sketch, ATenHourRunsSketchesStaySmall) {
  // Ten hours at 30 ms with three robots: 1.2 million samples per robot and statistic, 7.2
  // million for the teammate pairs; errors spread over five decades.
  const fs::path dir = test_support::fresh_test_dir("sketch_size");
  ErrorSketches s;
  std::mt19937_64 rng(11);
  std::lognormal_distribution<double> wide(std::log(0.05), 2.0);
  for (std::size_t i = 0; i < kNumStatistics; ++i) {
    const std::size_t n = (kStatistics[i].kind == TargetKind::teammate ? 7200000u : 3600000u);
    for (std::size_t k = 0; k < n; ++k) s.series[i].add(wide(rng));
  }
  write_error_sketches((dir / "errors.sketch").string(), s);
  const auto bytes = fs::file_size(dir / "errors.sketch");
  std::printf("ten hours' errors.sketch: %llu bytes\n", static_cast<unsigned long long>(bytes));
  EXPECT_LT(bytes, 40u * 1024u) << "with scenario.yaml and summary.csv, a run folder must stay under 64 KB";
}

}  // namespace
}  // namespace wmsim
