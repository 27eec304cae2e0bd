#include "estimators/pose_twist_pf.hpp"

#include <gtest/gtest.h>

#include <atomic>
#include <cmath>
#include <cstdlib>
#include <new>
#include <string>
#include <vector>

#include "base/errors.hpp"
#include "estimators/components.hpp"
#include "estimators/world_model.hpp"
#include "localization_harness.hpp"
#include "synthetic_team.hpp"

#include "tests/allocation_counter.hpp"

namespace wmsim {
namespace {

using synthetic::RunErrors;

RunErrors run(std::uint64_t seed, double seconds, const PoseTwistPfParams& pp = {}) {
  return synthetic::run_localization<PoseTwistPf>(seed, seconds, pp, "pose_twist_pf");
}

TEST(PoseTwistPf, ConvergesAndStaysWithinBounds) {
  // Measured over 20 seeds x 60 s: median pose error 0.026 m, 90 % below 0.050 m, largest 0.16 m
  // (120 seeds: 0.44 m); median twist error 0.27 m/s, under a third of the pose PF's 0.94 m/s
  // (docs/thesis.md §7 finding 2).
  for (std::uint64_t seed : {1, 2, 3}) {
    const RunErrors r = run(seed, 30.0);
    EXPECT_LT(synthetic::median(r.pose_error), 0.06) << "seed " << seed;
    EXPECT_LT(r.max_error, 0.5) << "seed " << seed;
    EXPECT_LT(synthetic::median(r.twist_error), 0.45) << "seed " << seed;
  }
}

TEST(PoseTwistPf, PooledAccuracyHasNotRegressed) {
  // The bounds above leave room for a 2x regression; this one does not. Seeds 1-3 x 30 s pooled:
  // the medians measured when the bound was set, 0.0234 m and 0.229 m/s; a run is
  // a pure function of its seed, so a change beyond a quarter is a change of the filter.
  std::vector<double> pose, twist;
  for (std::uint64_t seed : {1, 2, 3}) {
    const RunErrors r = run(seed, 30.0);
    pose.insert(pose.end(), r.pose_error.begin(), r.pose_error.end());
    twist.insert(twist.end(), r.twist_error.begin(), r.twist_error.end());
  }
  EXPECT_LT(synthetic::median(pose), 1.25 * 0.0234);
  EXPECT_LT(synthetic::median(twist), 1.25 * 0.229);
}

TEST(PoseTwistPf, FarBetterThanOdometryAlone) {
  synthetic::expect_far_better_than_odometry<PoseTwistPf>(PoseTwistPfParams{}, "pose_twist_pf");
}

TEST(PoseTwistPf, RecoversFromAKidnapping) {
  // The robot is carried 1 m towards the centre without its odometry noticing. Measured over 8
  // seeds: back within 0.2 m after 0.5 to 4.4 s; bound 8 s, and within 0.3 m for the rest. (Carried
  // 1.5 m it took up to 12 s, and once longer than 20 s: recovery particles drawn around the mean
  // twist disagree with the odometry, so fewer of them survive than in the pose filter.)
  for (std::uint64_t seed : {1, 2, 3}) {
    synthetic::expect_kidnap_recovery<PoseTwistPf>(seed, PoseTwistPfParams{}, "pose_twist_pf", 1.0, 0.7, 8.0);
  }
}

TEST(PoseTwistPf, SameSeedSameEstimates) {
  const RunErrors a = run(5, 3.0), b = run(5, 3.0);
  EXPECT_EQ(a.pose_error, b.pose_error);
}

}  // namespace
}  // namespace wmsim

// ---- KLD-sampling (pose_twist_pf_kld) -----------------------------------------------------------

namespace wmsim {
namespace {

using KldLocalization = synthetic::Localization<PoseTwistPfKld, PoseTwistPfParams>;

TEST(PoseTwistPfKld, BoundMatchesHandComputedValues) {
  // epsilon 0.05, z 2.326 (quantile 0.99); by hand, c = 2 / (9 (k - 1)), x = 1 - c + sqrt(c) z:
  // k = 2: c = 0.22222, x = 1.87445, n = 10 x^3 = 65.86;
  // k = 10: c = 0.024691, x = 1.341059, n = 90 x^3 = 216.97;
  // k = 100: c = 0.0022447, x = 1.107971, n = 990 x^3 = 1346.6.
  const double z = standard_normal_quantile(0.99);
  EXPECT_NEAR(z, 2.3263478740408408, 1e-12);
  EXPECT_NEAR(standard_normal_quantile(0.5), 0.0, 1e-12);
  EXPECT_NEAR(standard_normal_quantile(0.975), 1.959963984540054, 1e-12);
  EXPECT_NEAR(kld_sample_bound(2, 0.05, z), 65.86, 0.01);
  EXPECT_NEAR(kld_sample_bound(10, 0.05, z), 216.97, 0.01);
  EXPECT_NEAR(kld_sample_bound(100, 0.05, z), 1346.6, 0.1);
  // nav2's epsilon 0.01 at k = 2: five times as many, 329.3.
  EXPECT_NEAR(kld_sample_bound(2, 0.01, z), 329.29, 0.01);
  EXPECT_EQ(kld_sample_bound(1, 0.05, z), 0.0);
  // Rounded up and clamped to [min, max] = [50, 200]; k <= 1 is min.
  KldParams p;
  p.error = 0.05;
  EXPECT_EQ(kld_particle_count(0, p, z), 50u);
  EXPECT_EQ(kld_particle_count(1, p, z), 50u);
  EXPECT_EQ(kld_particle_count(2, p, z), 66u);
  EXPECT_EQ(kld_particle_count(3, p, z), 93u);    // 92.21
  EXPECT_EQ(kld_particle_count(10, p, z), 200u);  // 216.97, clamped
  p.min_particles = 70;
  EXPECT_EQ(kld_particle_count(2, p, z), 70u);
}

TEST(PoseTwistPfKld, BinSetCountsDistinctBinsAndClears) {
  BinSet b;
  b.reserve(4);
  EXPECT_EQ(b.capacity(), 8u);
  EXPECT_TRUE(b.insert(0, 0, 0));
  EXPECT_FALSE(b.insert(0, 0, 0));
  EXPECT_TRUE(b.insert(-1, 0, 0));
  EXPECT_TRUE(b.insert(0, -1, 0));
  EXPECT_TRUE(b.insert(0, 0, -1));
  EXPECT_EQ(b.size(), 4u);
  b.clear();
  EXPECT_EQ(b.size(), 0u);
  EXPECT_TRUE(b.insert(0, 0, -1));
  EXPECT_FALSE(b.insert(0, 0, -1));
  EXPECT_EQ(b.size(), 1u);
}

TEST(PoseTwistPfKld, ConvergedCloudShrinksSpreadCloudKeepsMax) {
  // Defaults: max 200. Measured over 6 seeds x 30 s: 117 particles on average once converged
  // (4.3 occupied bins). Bound: three quarters of max over the last 200 of 400 periods.
  const PoseTwistPfParams pp;
  const std::size_t max = static_cast<std::size_t>(pp.kld.max_particles);
  for (std::uint64_t seed : {1, 2, 3}) {
    KldLocalization loc(seed, pp, "pose_twist_pf");
    EXPECT_EQ(loc.s.x.size(), max);  // it starts with max_particles
    double sum = 0.0;
    std::size_t least = max;
    for (int k = 0; k < 400; ++k) {
      loc.step();
      const std::size_t n = loc.s.x.size();
      EXPECT_GE(n, static_cast<std::size_t>(pp.kld.min_particles));
      EXPECT_LE(n, max);
      for (const auto* v :
           {&loc.s.y, &loc.s.theta, &loc.s.cos_theta, &loc.s.sin_theta, &loc.s.vx, &loc.s.vy, &loc.s.omega})
        ASSERT_EQ(v->size(), n);
      if (k >= 200) sum += static_cast<double>(n), least = std::min(least, n);
    }
    EXPECT_LT(sum / 200.0, 0.75 * static_cast<double>(max)) << "seed " << seed;
    EXPECT_LT(least, max / 2) << "seed " << seed;
  }
  // A cloud spread over metres and radians, weighed by nothing (alpha, beta, gamma zero) so that
  // the resampling keeps its spread: every update draws max_particles.
  PoseTwistPfParams wide = pp;
  wide.initial_sigma_xy = 1.0;
  wide.initial_sigma_theta = 1.0;
  wide.alpha = wide.beta = wide.gamma = 0.0;
  wide.recovery.slow_rate = 0.0;
  KldLocalization loc(4, wide, "pose_twist_pf");
  for (int k = 0; k < 5; ++k) {
    loc.step();
    EXPECT_EQ(loc.s.x.size(), max) << "period " << k;
    EXPECT_GT(loc.pf.occupied_bins(), 60u);
  }
}

TEST(PoseTwistPfKld, AccuracyComparableToTheFixedFilter) {
  // Measured over 6 seeds x 30 s (after 1.5 s): median pose error 0.0269 m with KLD (117
  // particles on average) against 0.0233 m fixed at 200 and 0.0257 m fixed at 100. Bounds: the
  // fixed filter's own test bounds per seed, and the pooled median within 1.4 times the fixed
  // filter's (measured 1.15).
  std::vector<double> kld_all, fixed_all;
  for (std::uint64_t seed : {1, 2, 3}) {
    const RunErrors k = synthetic::run_localization<PoseTwistPfKld>(seed, 30.0, PoseTwistPfParams{}, "pose_twist_pf");
    const RunErrors f = run(seed, 30.0);
    EXPECT_LT(synthetic::median(k.pose_error), 0.06) << "seed " << seed;
    EXPECT_LT(k.max_error, 0.5) << "seed " << seed;
    EXPECT_LT(synthetic::median(k.twist_error), 0.45) << "seed " << seed;
    kld_all.insert(kld_all.end(), k.pose_error.begin() + 50, k.pose_error.end());
    fixed_all.insert(fixed_all.end(), f.pose_error.begin() + 50, f.pose_error.end());
  }
  EXPECT_LT(synthetic::median(kld_all), 1.4 * synthetic::median(fixed_all));
}

TEST(PoseTwistPfKld, RecoversFromAKidnapping) {
  // As the fixed filter's test: carried 1 m, back within 0.2 m within 8 s.
  for (std::uint64_t seed : {1, 2, 3}) {
    synthetic::expect_kidnap_recovery<PoseTwistPfKld>(seed, PoseTwistPfParams{}, "pose_twist_pf", 1.0, 0.7, 8.0);
  }
}

TEST(PoseTwistPfKld, UpdateAllocatesNothing) {
  KldLocalization loc(6, PoseTwistPfParams{}, "pose_twist_pf");
  for (int k = 0; k < 20; ++k) loc.step();  // the filter's arrays settle
  std::vector<SensorFrame> frames;
  for (int k = 0; k < 200; ++k) {
    loc.w.step();
    frames.push_back(loc.w.sense(0));
  }
  std::size_t smallest = 1000, largest = 0;
  const long before = g_allocations.load();
  {
    std::vector<double> probe(3);  // the counter counts
    EXPECT_EQ(g_allocations.load() - before, 1);
  }
  const long start = g_allocations.load();
  for (const SensorFrame& f : frames) {
    loc.pf.update(loc.s, f, loc.rng);
    smallest = std::min(smallest, loc.s.x.size());
    largest = std::max(largest, loc.s.x.size());
  }
  EXPECT_EQ(g_allocations.load() - start, 0);
  EXPECT_LT(smallest, largest);  // the count did change along the way
}

TEST(PoseTwistPfKld, SameSeedSameEstimates) {
  const RunErrors a = synthetic::run_localization<PoseTwistPfKld>(5, 3.0, PoseTwistPfParams{}, "pose_twist_pf");
  const RunErrors b = synthetic::run_localization<PoseTwistPfKld>(5, 3.0, PoseTwistPfParams{}, "pose_twist_pf");
  EXPECT_EQ(a.pose_error, b.pose_error);
}

std::string validation_error(const EstimatorParams& p) {
  try {
    validate(p);
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

TEST(PoseTwistPfKld, ValidationNamesTheKey) {
  EstimatorParams p;
  p.pose_twist_pf.kld.min_particles = 300;  // above max_particles (200)
  const std::string e = validation_error(p);
  EXPECT_NE(e.find("estimators.pose_twist_pf.kld.max_particles"), std::string::npos) << e;
  EXPECT_NE(e.find("min_particles (300)"), std::string::npos) << e;
  p.pose_twist_pf.kld.min_particles = 0;  // out of its range
  const std::string f = validation_error(p);
  EXPECT_NE(f.find("estimators.pose_twist_pf.kld.min_particles"), std::string::npos) << f;
  p.pose_twist_pf.kld.min_particles = 50;
  p.pose_twist_pf.kld.error = 0.0;
  const std::string g = validation_error(p);
  EXPECT_NE(g.find("estimators.pose_twist_pf.kld.error"), std::string::npos) << g;
  p.pose_twist_pf.kld.error = 0.05;
  EXPECT_EQ(validation_error(p), "");
  // The filter refuses the same when built directly.
  PoseTwistPfParams pp;
  pp.kld.max_particles = 10;
  const SensorModel sm{SensorModelParams{}};
  const LandmarkModel lm(sm, VisionParams{}.landmarks, {5.5, 4.0});
  EXPECT_THROW(PoseTwistPfKld(pp, sm, lm, {5.25, 3.75}), InputError);
}

TEST(PoseTwistPfKld, RegisteredWithMemoryOfMaxParticles) {
  const auto* e = find_component(localizers(), "pose_twist_pf_kld");
  ASSERT_NE(e, nullptr);
  EXPECT_EQ(e->memory_keys, "estimators.pose_twist_pf.kld.max_particles");
  EstimatorParams p;
  const double at200 = e->memory(p, 3);
  p.pose_twist_pf.particles = 1000;  // not the KLD filter's
  EXPECT_EQ(e->memory(p, 3), at200);
  p.pose_twist_pf.kld.max_particles = 400;
  EXPECT_GT(e->memory(p, 3), 1.9 * at200);
}

TEST(PoseTwistPfKld, WorldModelReportsTheCurrentCloud) {
  // Through the registry: the world model's particle view and covariance follow the cloud's
  // current count, which varies and, converged, averages well below max_particles.
  EstimatorParams p;
  p.variant = "T";
  p.localization = "pose_twist_pf_kld";
  synthetic::Team t(p, {}, 17);
  double sum = 0.0;
  int least = p.pose_twist_pf.kld.max_particles, most = 0;
  for (int k = 0; k < 300; ++k) {
    t.step();
    if (k < 100) continue;
    std::vector<ParticleSample> cloud;
    t.model(0).particles(cloud);
    int n = 0;
    double w = 0.0;
    for (const ParticleSample& q : cloud)
      if (q.filter == ParticleSample::kSelf) ++n, w += q.weight;
    ASSERT_GE(n, p.pose_twist_pf.kld.min_particles);
    ASSERT_LE(n, p.pose_twist_pf.kld.max_particles);
    ASSERT_NEAR(w, 1.0, 1e-9);
    sum += n, least = std::min(least, n), most = std::max(most, n);
    const Report& r = t.reports()[0];
    ASSERT_TRUE(r.self.has_covariance);
    ASSERT_GT(r.self.covariance.xx, 0.0);
    ASSERT_LT(r.self.covariance.xx, 0.01);
  }
  EXPECT_LT(least, most);
  EXPECT_LT(sum / 200.0, 0.8 * p.pose_twist_pf.kld.max_particles);
}

}  // namespace
}  // namespace wmsim
