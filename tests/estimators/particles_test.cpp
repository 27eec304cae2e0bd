#include "estimators/particles.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>
#include <vector>

#include "base/geometry.hpp"
#include "base/rng.hpp"

namespace wmsim {
namespace {

TEST(Particles, LogMeanExpIsStable) {
  const std::vector<double> v{-1.0, -2.0, -3.0};
  EXPECT_NEAR(log_mean_exp(v.data(), 3), std::log((std::exp(-1.0) + std::exp(-2.0) + std::exp(-3.0)) / 3.0), 1e-12);
  // Values whose exponentials underflow to zero one by one.
  const std::vector<double> tiny{-1000.0, -1001.0, -1002.0};
  EXPECT_NEAR(log_mean_exp(tiny.data(), 3), -1000.0 + std::log((1.0 + std::exp(-1.0) + std::exp(-2.0)) / 3.0), 1e-9);
  EXPECT_TRUE(std::isinf(log_mean_exp(v.data(), 0)));
}

TEST(Particles, NormalizeLogWeights) {
  const std::vector<double> lw{-800.0, -801.0, -INFINITY, -800.0 + std::log(2.0)};
  std::vector<double> w(4);
  const double log_avg = normalize_log_weights(lw.data(), 4, w.data());
  const double total = 1.0 + std::exp(-1.0) + 2.0;
  EXPECT_NEAR(w[0], 1.0 / total, 1e-12);
  EXPECT_NEAR(w[1], std::exp(-1.0) / total, 1e-12);
  EXPECT_EQ(w[2], 0.0);
  EXPECT_NEAR(w[3], 2.0 / total, 1e-12);
  EXPECT_NEAR(log_avg, -800.0 + std::log(total / 4.0), 1e-9);

  // Nothing finite: uniform weights and an average of zero.
  const std::vector<double> none(3, -INFINITY);
  std::vector<double> u(3);
  EXPECT_TRUE(std::isinf(normalize_log_weights(none.data(), 3, u.data())));
  for (double x : u) EXPECT_DOUBLE_EQ(x, 1.0 / 3.0);
}

std::vector<double> random_weights(Rng& rng, std::size_t n, double zero_fraction) {
  std::vector<double> w(n);
  for (auto& x : w) x = rng.bernoulli(zero_fraction) ? 0.0 : rng.uniform() * rng.uniform();
  const double s = std::accumulate(w.begin(), w.end(), 0.0);
  for (auto& x : w) x /= s;
  return w;
}

TEST(Particles, ExpNonpositiveMatchesTheLibrary) {
  // The polynomial's truncation error is below 1e-14 relative anywhere in [-700, 0].
  double worst = 0.0;
  for (double x = -699.999; x <= 0.0; x += 0.00731) {
    worst = std::max(worst, std::abs(exp_nonpositive(x) - std::exp(x)) / std::exp(x));
  }
  EXPECT_LT(worst, 1e-14);
  EXPECT_EQ(exp_nonpositive(0.0), 1.0);
  EXPECT_EQ(exp_nonpositive(-700.0), 0.0);
  EXPECT_EQ(exp_nonpositive(-std::numeric_limits<double>::infinity()), 0.0);
  EXPECT_EQ(exp_nonpositive(std::numeric_limits<double>::quiet_NaN()), 0.0);
}

TEST(Particles, SincVersincMatchTheLibrary) {
  for (double phi = -2.0005; phi <= 2.0; phi += 0.001) {
    double s = 0.0, v = 0.0;
    sinc_versinc(phi, s, v);
    EXPECT_NEAR(s * phi, std::sin(phi), 1e-15) << phi;
    EXPECT_NEAR(v * phi, 1.0 - std::cos(phi), 1e-15) << phi;
  }
  double s = 0.0, v = 1.0;
  sinc_versinc(0.0, s, v);
  EXPECT_EQ(s, 1.0);
  EXPECT_EQ(v, 0.0);
}

TEST(Particles, PropagationMatchesTheExactTwistIntegration) {
  // With no noise, 1000 steps of the kept cosine and sine stay on the unit circle and agree with
  // integrate_twist and with the heading.
  Rng rng(1, "propagate");
  double x = 0.3, y = -0.2, theta = 3.0, c = std::cos(theta), s = std::sin(theta), vx = 1.2, vy = -0.4, omega = 2.5;
  Pose2 pose{{x, y}, theta};
  for (int k = 0; k < 1000; ++k) {
    const Pose2 delta = propagate_pose_twist(x, y, theta, c, s, vx, vy, omega, 0.03, 0.0, 0.0, rng);
    const Pose2 expect_delta = twist_displacement({{vx, vy}, omega}, 0.03);
    EXPECT_NEAR(delta.p.x, expect_delta.p.x, 1e-15);
    EXPECT_NEAR(delta.p.y, expect_delta.p.y, 1e-15);
    pose = integrate_twist(pose, {{vx, vy}, omega}, 0.03);
  }
  EXPECT_NEAR(x, pose.p.x, 1e-9);
  EXPECT_NEAR(y, pose.p.y, 1e-9);
  EXPECT_NEAR(wrap_angle(theta - pose.theta), 0.0, 1e-9);
  EXPECT_NEAR(c, std::cos(theta), 1e-12);
  EXPECT_NEAR(s, std::sin(theta), 1e-12);
  EXPECT_NEAR(c * c + s * s, 1.0, 1e-14);
}

TEST(Particles, WeightedMeansInOnePassEqualSeparateMeans) {
  const std::vector<double> a{1.0, 2.0, 4.0}, b{-3.0, 0.5, 7.0}, w{0.2, 0.3, 0.5};
  const auto m = weighted_means<2>({a.data(), b.data()}, w.data(), 3);
  EXPECT_DOUBLE_EQ(m[0], weighted_mean(a.data(), w.data(), 3));
  EXPECT_DOUBLE_EQ(m[1], weighted_mean(b.data(), w.data(), 3));
}

TEST(Particles, SystematicResamplingCountsAreFloorOrCeil) {
  Rng rng(3, "resample");
  for (int trial = 0; trial < 200; ++trial) {
    const std::size_t n = 1 + rng.below(300);
    const auto w = random_weights(rng, n, 0.3);
    std::vector<std::uint32_t> idx(n);
    systematic_resample(w.data(), n, rng.uniform(), idx.data());
    ASSERT_TRUE(std::is_sorted(idx.begin(), idx.end()));
    std::vector<int> count(n, 0);
    for (auto i : idx) {
      ASSERT_LT(i, n);
      ++count[i];
    }
    for (std::size_t i = 0; i < n; ++i) {
      const double expected = static_cast<double>(n) * w[i];
      EXPECT_GE(count[i], std::floor(expected - 1e-9)) << "trial " << trial << " particle " << i;
      EXPECT_LE(count[i], std::ceil(expected + 1e-9)) << "trial " << trial << " particle " << i;
      if (w[i] == 0.0) {
        EXPECT_EQ(count[i], 0);
      }
    }
  }
}

TEST(Particles, SystematicResamplingPreservesTheWeightedMean) {
  Rng rng(4, "resample-mean");
  const std::size_t n = 200;
  // Values increasing with the index: the resampled empirical CDF is within 1/n of the weighted
  // one everywhere, so the means differ by at most (max - min) / n.
  std::vector<double> v(n);
  for (std::size_t i = 0; i < n; ++i) v[i] = static_cast<double>(i) / 10.0 + rng.uniform() * 0.05;
  std::sort(v.begin(), v.end());
  std::vector<std::uint32_t> idx(n);
  for (int trial = 0; trial < 50; ++trial) {
    const auto w = random_weights(rng, n, 0.2);
    systematic_resample(w.data(), n, rng.uniform(), idx.data());
    double resampled = 0.0;
    for (auto i : idx) resampled += v[i];
    resampled /= static_cast<double>(n);
    EXPECT_NEAR(resampled, weighted_mean(v.data(), w.data(), n), (v.back() - v.front()) / n + 1e-12);
  }
  // Values in any order: unbiased, so over many offsets the mean converges to the weighted mean.
  std::vector<double> shuffled = v;
  for (std::size_t i = n; i > 1; --i) std::swap(shuffled[i - 1], shuffled[rng.below(i)]);
  const auto w = random_weights(rng, n, 0.2);
  const double target = weighted_mean(shuffled.data(), w.data(), n);
  const int draws = 20000;
  double sum = 0.0, sum_sq = 0.0;
  for (int k = 0; k < draws; ++k) {
    systematic_resample(w.data(), n, rng.uniform(), idx.data());
    double m = 0.0;
    for (auto i : idx) m += shuffled[i];
    m /= static_cast<double>(n);
    sum += m;
    sum_sq += m * m;
  }
  const double mean = sum / draws, sd = std::sqrt(std::max(0.0, sum_sq / draws - mean * mean));
  // 5 standard errors of the average over the draws.
  EXPECT_NEAR(mean, target, 5.0 * sd / std::sqrt(draws) + 1e-12);
}

TEST(Particles, GatherPermutesEveryArrayThroughTheSpares) {
  ParticleScratch scratch;
  scratch.resize(4);
  scratch.idx = {3, 3, 0, 2};
  std::vector<double> a{10, 11, 12, 13}, b{0, 1, 2, 3};
  const double* old_a = a.data();
  scratch.gather<2>({&a, &b});
  EXPECT_EQ(a, (std::vector<double>{13, 13, 10, 12}));
  EXPECT_EQ(b, (std::vector<double>{3, 3, 0, 2}));
  // The old array became a spare: the next gather reuses it instead of allocating.
  EXPECT_EQ(scratch.spare[0].data(), old_a);
  EXPECT_EQ(scratch.spare[0], (std::vector<double>{10, 11, 12, 13}));
}

TEST(Particles, CircularMeanAcrossTheCut) {
  const std::vector<double> th{kPi - 0.1, -kPi + 0.1, kPi - 0.05, -kPi + 0.05};
  const double m = circular_mean(th.data(), nullptr, th.size());
  EXPECT_NEAR(std::abs(wrap_angle(m - kPi)), 0.0, 1e-12);
  const std::vector<double> w{0.0, 1.0, 0.0, 0.0};
  EXPECT_NEAR(circular_mean(th.data(), w.data(), 4), -kPi + 0.1, 1e-12);
  EXPECT_NEAR(effective_sample_size(w.data(), 4), 1.0, 1e-12);
}

TEST(Particles, RecoveryFiresOnASuddenDropOnly) {
  RecoveryParams p;
  p.slow_rate = 0.01;
  p.fast_rate = 0.2;
  p.max_probability = 1.0;
  RecoveryState s;
  // A steady average weight: w_fast tracks it faster than w_slow, never falling below it.
  for (int k = 0; k < 2000; ++k) ASSERT_EQ(update_recovery(s, p, std::log(0.3)), 0.0);
  // The average falls a thousandfold: w_fast follows within a few updates, w_slow does not.
  double prob = 0.0;
  for (int k = 0; k < 10; ++k) prob = update_recovery(s, p, std::log(0.3e-3));
  EXPECT_GT(prob, 0.8);
  EXPECT_LT(prob, 1.0);
  // The average comes back: the probability returns to zero.
  for (int k = 0; k < 30; ++k) prob = update_recovery(s, p, std::log(0.3));
  EXPECT_EQ(prob, 0.0);
  // Every weight zero: both decay, w_fast faster, so the probability rises.
  for (int k = 0; k < 20; ++k) prob = update_recovery(s, p, -INFINITY);
  EXPECT_GT(prob, 0.9);
  // Capped.
  RecoveryParams capped = p;
  capped.max_probability = 0.25;
  EXPECT_EQ(update_recovery(s, capped, -INFINITY), 0.25);
  // Switched off.
  RecoveryParams off = p;
  off.slow_rate = 0.0;
  RecoveryState s2;
  EXPECT_EQ(update_recovery(s2, off, std::log(1e-9)), 0.0);
}

}  // namespace
}  // namespace wmsim
