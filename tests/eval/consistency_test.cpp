#include "eval/consistency.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <fstream>

#include "base/errors.hpp"
#include "base/rng.hpp"
#include "estimators/ball_kf.hpp"
#include "tests/support/files.hpp"

namespace wmsim {
namespace {

TEST(Consistency, NeesOfHandComputedCases) {
  // Diagonal: e = (1, 2), P = diag(4, 1): 1/4 + 4 = 4.25.
  EXPECT_DOUBLE_EQ(nees2({1.0, 2.0}, {4.0, 0.0, 1.0}), 4.25);
  // Correlated: P = [[2, 1], [1, 2]], P^-1 = [[2, -1], [-1, 2]] / 3; e = (1, 1): (2 - 2 + 2) / 3.
  EXPECT_NEAR(nees2({1.0, 1.0}, {2.0, 1.0, 2.0}), 2.0 / 3.0, 1e-15);
  // Singular or indefinite: not scored.
  EXPECT_TRUE(std::isnan(nees2({1.0, 1.0}, {1.0, 1.0, 1.0})));
  EXPECT_TRUE(std::isnan(nees2({1.0, 1.0}, {0.0, 0.0, 0.0})));
  // A pose: the heading wraps, 2 pi - 0.1 from 0 is 0.1 off.
  EXPECT_NEAR(nees_pose({{1.0, 0.0}, 2.0 * kPi - 0.1}, {{0.0, 0.0}, 0.0}, {{1.0, 0.0, 1.0}, 0.01}), 1.0 + 1.0, 1e-9);
  EXPECT_TRUE(std::isnan(nees_pose({}, {}, {{1.0, 0.0, 1.0}, 0.0})));
}

// The pose's NEES uses the whole 3 x 3 covariance. P = [[2, 0, 1], [0, 1, 0], [1, 0, 1]] has
// P^-1 = [[1, 0, -1], [0, 1, 0], [-1, 0, 2]]; e = (1, 1, 1): 1 - 2 + 1 + 2 = 2, where the block
// diagonal alone would give 1/2 + 1 + 1 = 2.5.
TEST(Consistency, PoseNeesUsesThePositionHeadingCrossCovariance) {
  const PoseCov P{{2.0, 0.0, 1.0}, 1.0, 1.0, 0.0};
  EXPECT_NEAR(nees_pose({{1.0, 1.0}, 1.0}, {}, P), 2.0, 1e-12);
  // The same with y and theta correlated: P = [[1, 0, 0], [0, 2, -1], [0, -1, 1]], e = (0, 1, -1):
  // P^-1 = [[1, 0, 0], [0, 1, 1], [0, 1, 2]], 1 - 2 + 2 = 1.
  EXPECT_NEAR(nees_pose({{0.0, 1.0}, -1.0}, {}, {{1.0, 0.0, 2.0}, 1.0, 0.0, -1.0}), 1.0, 1e-12);
  // A cross term as large as the variances allow leaves P singular: not scored.
  EXPECT_TRUE(std::isnan(nees_pose({{1.0, 0.0}, 0.0}, {}, {{1.0, 0.0, 1.0}, 1.0, 1.0, 0.0})));
  // Cross terms 0: the position's NEES plus dtheta^2 / theta, to the last bit.
  const PoseCov diagonal{{0.3, 0.1, 0.7}, 0.05};
  const Pose2 est{{0.4, -0.2}, 0.3};
  EXPECT_EQ(nees_pose(est, {}, diagonal), nees2(est.p, diagonal.position) + 0.3 * 0.3 / 0.05);
}

// Errors drawn from a pose covariance whose x and heading are 0.95 correlated. Dropping the cross
// terms keeps the NEES's mean at 3 (trace(D^-1 P) = 3) but not its law: it is 1.95 z1^2 + z2^2 +
// 0.05 z3^2, inside chi2(3)'s 95 % point 7.81 about 92.4 % of the time. Of n = 8000 draws, the
// share inside with the whole covariance is within 0.95's 99.9 % binomial range (+- 3.29 sd,
// +- 0.008); with the cross terms dropped it is below it.
TEST(Consistency, PoseNeesOfCorrelatedErrorsIsChiSquareOnlyWithTheCrossTerms) {
  const PoseCov P{{0.04, 0.0, 0.09}, 0.01, 0.95 * 0.2 * 0.1, 0.0};
  const PoseCov dropped{P.position, P.theta};
  const double threshold = chi_square_quantile(0.95, 3.0);
  Rng rng(5, "pose_nees");
  const int n = 8000;
  int full = 0, block = 0;
  double full_sum = 0.0;
  for (int i = 0; i < n; ++i) {
    // (x, y, theta) = L z with P = L L': x = 0.2 z1, y = 0.3 z2, theta = 0.1 (0.95 z1 + sqrt(1 - 0.95^2) z3).
    const double z1 = rng.normal(), z2 = rng.normal(), z3 = rng.normal();
    const Pose2 est{{0.2 * z1, 0.3 * z2}, 0.1 * (0.95 * z1 + std::sqrt(1.0 - 0.95 * 0.95) * z3)};
    const double f = nees_pose(est, {}, P);
    full_sum += f;
    full += f <= threshold;
    block += nees_pose(est, {}, dropped) <= threshold;
  }
  const double sd = std::sqrt(0.95 * 0.05 / n);
  EXPECT_NEAR(static_cast<double>(full) / n, 0.95, 3.29 * sd);
  EXPECT_LT(static_cast<double>(block) / n, 0.95 - 3.29 * sd);
  // The mean of chi2(3) draws: 3 +- 3.29 sqrt(6 / n).
  EXPECT_NEAR(full_sum / n, 3.0, 3.29 * std::sqrt(6.0 / n));
}

TEST(Consistency, ChiSquareQuantilesAndBand) {
  EXPECT_NEAR(chi_square_quantile(0.95, 2.0), 5.991464547, 1e-8);
  EXPECT_NEAR(chi_square_quantile(0.95, 3.0), 7.814727903, 1e-8);
  // 100 samples of 2 dof: chi2(200) quantiles 162.728 and 241.058 (tables), over 100.
  NeesSums s;
  for (int i = 0; i < 100; ++i) s.add(2.0, 5.99);
  const NeesVerdict v = judge_nees(s, 2);
  EXPECT_NEAR(v.band_lo, 1.62728, 1e-4);
  EXPECT_NEAR(v.band_hi, 2.41058, 1e-4);
  EXPECT_DOUBLE_EQ(v.mean, 2.0);
  EXPECT_TRUE(v.in_band);
  EXPECT_DOUBLE_EQ(v.inside_share, 1.0);
  NeesSums none;
  none.add(std::nan(""), 5.99);
  EXPECT_EQ(none.singular, 1u);
  EXPECT_TRUE(std::isnan(judge_nees(none, 2).mean));
}

// A Kalman filter whose model is exact (constant velocity with white-noise acceleration, position
// measurements with noise R) is consistent: its NEES is chi-square. Independent tracks, NEES taken
// at one time step each (the last), so the band of the average holds exactly.
TEST(Consistency, AnExactKalmanFilterIsConsistent) {
  BallKfParams p;
  p.process_noise = 0.5;
  p.measurement_sigma = 0.05;
  p.initial_velocity_sigma = 1.0;
  const BallKf kf(p);
  Rng rng(11, "consistency");
  NeesSums position, velocity;
  const double threshold = chi_square_quantile(0.95, 2.0);
  const int tracks = 2000, steps = 40;
  const double dt = 0.03;
  for (int k = 0; k < tracks; ++k) {
    // The truth starts where the first measurement's noise says, at a velocity the prior allows.
    Vec2 x{0.0, 0.0}, v{rng.normal(0.0, p.initial_velocity_sigma), rng.normal(0.0, p.initial_velocity_sigma)};
    BallKf::State s;
    kf.apply(s, {{x.x + rng.normal(0.0, p.measurement_sigma), x.y + rng.normal(0.0, p.measurement_sigma)}}, 0);
    for (int i = 1; i <= steps; ++i) {
      // Exact discretization of white-noise acceleration over dt for each axis.
      for (int axis = 0; axis < 2; ++axis) {
        const double q = p.process_noise;
        const double a = std::sqrt(q * dt * dt * dt / 3.0), b = q * dt * dt / 2.0 / a, c = std::sqrt(q * dt - b * b);
        const double n1 = rng.normal(), n2 = rng.normal();
        double& xp = axis ? x.y : x.x;
        double& vp = axis ? v.y : v.x;
        xp += vp * dt + a * n1;
        vp += b * n1 + c * n2;
      }
      kf.apply(s, {{x.x + rng.normal(0.0, p.measurement_sigma), x.y + rng.normal(0.0, p.measurement_sigma)}},
               seconds_to_ns(i * dt));
    }
    position.add(nees2(BallKf::position(s) - x, {s.P(0, 0), s.P(0, 2), s.P(2, 2)}), threshold);
    velocity.add(nees2(BallKf::velocity(s) - v, {s.P(1, 1), s.P(1, 3), s.P(3, 3)}), threshold);
  }
  for (const NeesSums* s : {&position, &velocity}) {
    const NeesVerdict j = judge_nees(*s, 2);
    EXPECT_TRUE(j.in_band) << j.mean << " outside [" << j.band_lo << ", " << j.band_hi << "]";
    // The share inside is binomial(2000, 0.95): 4 standard deviations.
    EXPECT_NEAR(j.inside_share, 0.95, 4.0 * std::sqrt(0.95 * 0.05 / tracks));
  }
  // The same filter told a measurement noise 3x too small is not: its NEES leaves the band.
  BallKfParams wrong = p;
  wrong.measurement_sigma = p.measurement_sigma / 3.0;
  const BallKf overconfident(wrong);
  NeesSums bad;
  for (int k = 0; k < 200; ++k) {
    BallKf::State s;
    Vec2 x{0.0, 0.0};
    for (int i = 0; i <= steps; ++i) {
      overconfident.apply(s, {{x.x + rng.normal(0.0, p.measurement_sigma), x.y + rng.normal(0.0, p.measurement_sigma)}},
                          seconds_to_ns(i * dt));
    }
    bad.add(nees2(BallKf::position(s) - x, {s.P(0, 0), s.P(0, 2), s.P(2, 2)}), threshold);
  }
  const NeesVerdict jb = judge_nees(bad, 2);
  EXPECT_GT(jb.mean, jb.band_hi);
  EXPECT_LT(jb.inside_share, 0.8);
}

TEST(Consistency, CsvRoundTripsAndRefusesBadRows) {
  const auto dir = test_support::fresh_test_dir("consistency");
  NeesTable t{};
  t[static_cast<std::size_t>(NeesTarget::ball_position)] = {10, 21.5, 9, 1};
  t[static_cast<std::size_t>(NeesTarget::self_pose)] = {4, 12.25, 4, 0};
  const std::string path = (dir / "consistency.csv").string();
  write_consistency_csv(path, "T", "good", t);
  const NeesTable back = read_consistency_csv(path);
  for (NeesTarget target : kNeesTargets) {
    const auto i = static_cast<std::size_t>(target);
    EXPECT_EQ(back[i].n, t[i].n);
    EXPECT_DOUBLE_EQ(back[i].sum, t[i].sum);
    EXPECT_EQ(back[i].inside, t[i].inside);
    EXPECT_EQ(back[i].singular, t[i].singular);
  }
  auto refused = [&](const std::string& row, const std::string& words) {
    std::ofstream(path) << "variant,network,target_kind,quantity,dof,n,nees_sum,inside_95,singular\n" << row << "\n";
    try {
      read_consistency_csv(path);
      ADD_FAILURE() << "accepted " << row;
    } catch (const InputError& e) {
      EXPECT_NE(std::string(e.what()).find(words), std::string::npos) << e.what();
      EXPECT_NE(std::string(e.what()).find("consistency.csv:2"), std::string::npos) << e.what();
    }
  };
  refused("T,good,ball,twist,2,1,1,1,0", "is not one of");
  // nees.csv: a teammate's column names both robots; a bad column or cell names itself.
  NeesSeries s;
  s.times = {0.03, 1.02};
  s.tracks.push_back({NeesTarget::teammate_pose, "alpha", "beta", {2.5, kNeesNotScored}});
  s.track(NeesTarget::ball_velocity, "beta", "beta");
  s.tracks[1].nees.back() = 0.125;
  s.times.push_back(2.01);
  for (NeesTrack& track : s.tracks) track.nees.push_back(std::nan(""));
  const std::string series = (dir / "nees.csv").string();
  write_nees_series_csv(series, s);
  EXPECT_EQ(test_support::slurp(dir / "nees.csv"),
            "t,teammate_pose:alpha:beta,ball_velocity:beta\n0.030000,2.5,\n1.020000,,0.125\n"
            "2.010000,nan,nan\n");
  const NeesSeries read = read_nees_series_csv(series);
  EXPECT_EQ(read.tracks[0].object, "beta");
  EXPECT_EQ(read.tracks[1].nees[0], kNeesNotScored);
  for (const auto& [text, words] : std::vector<std::pair<std::string, std::string>>{
           {"t,ball_twist:alpha\n0.03,1\n", "column 'ball_twist:alpha'"},
           {"t,teammate_pose:alpha\n0.03,1\n", "column 'teammate_pose:alpha'"},
           {"t,self_pose:alpha\n0.03,-2\n", "'-2' is not a NEES"},
           {"t,self_pose:alpha\n1.02,1\n0.03,1\n", "not after the row before"}}) {
    std::ofstream(series) << text;
    try {
      read_nees_series_csv(series);
      ADD_FAILURE() << "accepted " << text;
    } catch (const InputError& e) {
      EXPECT_NE(std::string(e.what()).find(words), std::string::npos) << e.what();
    }
  }
  refused("T,good,ball,position,3,1,1,1,0", "dof 3 is not 2");
  refused("T,good,ball,position,2,1.5,1,1,0", "is not a count");
  refused("T,good,ball,position,2,1,1,2,0", "inside_95 at most n");
}

}  // namespace
}  // namespace wmsim
