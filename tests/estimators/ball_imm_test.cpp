#include "estimators/ball_imm.hpp"

#include <gtest/gtest.h>

#include <Eigen/LU>

#include <cmath>

#include "base/rng.hpp"
#include "estimators/components.hpp"
#include "tests/estimators/ball_kf_truth.hpp"
#include "tests/support/counters.hpp"

namespace wmsim {

using test_support::counters_of;
namespace {

BallKfParams kf_params() {
  BallKfParams p;
  p.initial_velocity_sigma = 1.0;
  return p;
}

Eigen::Matrix2d iso(double r) { return r * Eigen::Matrix2d::Identity(); }

TEST(BallImm, TransitionProbabilitiesOverDt) {
  const BallImmParams p;
  const BallImm imm(kf_params(), p);
  const Eigen::Matrix2d T = imm.transition(0.03);
  EXPECT_NEAR(T(0, 1), 1.0 - std::exp(-p.rate_to_kick * 0.03), 1e-15);
  EXPECT_NEAR(T(1, 0), 1.0 - std::exp(-p.rate_to_roll * 0.03), 1e-15);
  EXPECT_NEAR(T.row(0).sum(), 1.0, 1e-15);
  EXPECT_NEAR(T.row(1).sum(), 1.0, 1e-15);
  EXPECT_EQ(imm.transition(0.0), Eigen::Matrix2d::Identity());
  // The per-row form is the chance of leaving a mode within dt, not the matrix exponential of
  // the two-state chain (which also counts switching back): two steps of dt differ from one of
  // 2 dt at second order in dt.
  EXPECT_LT((imm.transition(0.03) * imm.transition(0.03) - imm.transition(0.06)).cwiseAbs().maxCoeff(), 0.01);
}

// With equal q in both modes the mixture is one Kalman filter: the combined estimate equals it.
TEST(BallImm, EqualModesAreOneKalmanFilter) {
  BallImmParams p;
  p.q_roll = p.q_kick = 0.7;
  const BallImm imm(kf_params(), p);
  BallKfParams kp = kf_params();
  kp.process_noise = 0.7;
  const BallKf kf(kp);
  BallImm::State s;
  BallKf::State ref;
  Rng rng(1, "imm");
  for (int k = 0; k < 30; ++k) {
    const BallKf::VisionMeasurement m{{0.5 * k * 0.03 + 0.02 * rng.normal(), 0.02 * rng.normal()}, iso(0.0004)};
    imm.apply(s, m, seconds_to_ns(0.03 * k));
    kf.apply_vision(ref, m, seconds_to_ns(0.03 * k));
  }
  EXPECT_EQ(s.combined.t, ref.t);
  EXPECT_LT((s.combined.x - ref.x).cwiseAbs().maxCoeff(), 1e-12);
  EXPECT_LT((s.combined.P - ref.P).cwiseAbs().maxCoeff(), 1e-12);
}

// One cycle from two modes at the same estimate: the mode probabilities are the prior c_j times
// the Gaussian likelihood of each mode's innovation, normalized; the combined mean and covariance
// the mixture's moments.
TEST(BallImm, OneCycleMatchesTheFormulas) {
  const BallImmParams p;
  const BallImm imm(kf_params(), p);
  BallImm::State s;
  imm.apply(s, {{0.0, 0.0}, iso(0.001)}, 0);
  EXPECT_NEAR(s.probability(BallImm::kKick), p.initial_kick_probability, 1e-15);
  const BallKf::VisionMeasurement m{{0.05, -0.02}, iso(0.001)};
  const double dt = 0.03;
  BallImm::State next = s;
  imm.apply(next, m, seconds_to_ns(dt));

  const Eigen::Matrix2d T = imm.transition(dt);
  const Eigen::Vector2d c = T.transpose() * s.probability;
  double w[2];
  BallKf::State post[2];
  for (int j = 0; j < 2; ++j) {
    BallKfParams kp = kf_params();
    kp.process_noise = j == 0 ? p.q_roll : p.q_kick;
    BallKf kf(kp);
    post[j] = s.mode[j];  // both modes hold the same start, so mixing leaves it
    kf.predict(post[j], seconds_to_ns(dt));
    // Per axis (uncorrelated): S = P_pp + r.
    const double sx = post[j].P(0, 0) + 0.001, sy = post[j].P(2, 2) + 0.001;
    const double nx = 0.05 - post[j].x(0), ny = -0.02 - post[j].x(2);
    const double like = std::exp(-0.5 * (nx * nx / sx + ny * ny / sy)) / (2.0 * kPi * std::sqrt(sx * sy));
    w[j] = c(j) * like;
    kf.update(post[j], m.position_in_field, m.R);
  }
  const double mu_kick = w[1] / (w[0] + w[1]);
  EXPECT_NEAR(next.probability(BallImm::kKick), mu_kick, 1e-12);
  const BallKf::Vector4 mean = (1.0 - mu_kick) * post[0].x + mu_kick * post[1].x;
  EXPECT_LT((next.combined.x - mean).cwiseAbs().maxCoeff(), 1e-12);
  BallKf::Matrix4 P = BallKf::Matrix4::Zero();
  for (int j = 0; j < 2; ++j) {
    const BallKf::Vector4 d = post[j].x - mean;
    P += (j == 0 ? 1.0 - mu_kick : mu_kick) * (post[j].P + d * d.transpose());
  }
  EXPECT_LT((next.combined.P - P).cwiseAbs().maxCoeff(), 1e-12);
}

// A steady track keeps the rolling mode; a sudden change of velocity moves the probability to the
// kicked mode within a few periods, and the steady track after it brings it back.
TEST(BallImm, ModeProbabilitiesFollowAKick) {
  const BallImmParams p;
  const BallImm imm(kf_params(), p);
  BallImm::State s;
  Rng rng(2, "imm");
  const double dt = 0.03, sigma = 0.01;
  Vec2 pos{0.0, 0.0}, vel{1.0, 0.0};
  int k = 0;
  auto step = [&] {
    pos = pos + vel * dt;
    ++k;
    imm.apply(s, {{pos.x + sigma * rng.normal(), pos.y + sigma * rng.normal()}, iso(sigma * sigma)},
              seconds_to_ns(k * dt));
  };
  imm.apply(s, {pos, iso(sigma * sigma)}, 0);
  for (int i = 0; i < 60; ++i) step();
  EXPECT_LT(s.probability(BallImm::kKick), 0.1);
  EXPECT_NEAR(BallKf::velocity(s.combined).x, 1.0, 0.1);
  vel = {-1.0, 1.0};  // the kick
  double most = 0.0;
  for (int i = 0; i < 5; ++i) {
    step();
    most = std::max(most, s.probability(BallImm::kKick));
  }
  EXPECT_GT(most, 0.9);
  for (int i = 0; i < 60; ++i) step();
  EXPECT_LT(s.probability(BallImm::kKick), 0.1);
  EXPECT_NEAR(BallKf::velocity(s.combined).x, -1.0, 0.1);
  EXPECT_NEAR(BallKf::velocity(s.combined).y, 1.0, 0.1);
}

// Consistency on the filter's own model: the mode follows the Markov chain with the filter's
// rates, the ball the white-noise acceleration of the mode over each period, the sightings the
// vision noise R the filter is given. The position NEES (2 dof) at the end of each of 400
// independent runs, averaged, lies in the 95 % band of chi-square(800) / 400. (The IMM's mixture
// is an approximation of the exact filter, whose number of mode histories grows without bound;
// on this model it stays inside the band with q_kick 20 and rate_to_kick 0.5. With the tuned
// defaults, q_kick 80 and rate_to_kick 0.1, the mixture is a little cautious: 1.76, below the band.)
TEST(BallImm, IsConsistentOnItsOwnModel) {
  BallImmParams p;
  p.q_kick = 20.0;
  p.rate_to_kick = 0.5;
  const BallKfParams kp = kf_params();
  const BallImm imm(kp, p);
  const SensorModel sm(SensorModelParams{});
  Rng rng(23, "imm-nees");
  const double dt = 0.03;
  const int runs = 400, steps = 80;
  const Eigen::Matrix2d T = imm.transition(dt);
  double nees_sum = 0.0;
  int kicked_steps = 0;
  for (int run = 0; run < runs; ++run) {
    test::BallTruth truth{1.5 + rng.normal(), kp.initial_velocity_sigma * rng.normal(), 0.5 + rng.normal(),
                          kp.initial_velocity_sigma * rng.normal()};
    int mode = rng.uniform() < p.initial_kick_probability ? BallImm::kKick : BallImm::kRoll;
    BallImm::State s;
    Pose2 observer{{0.0, 0.0}, 0.0};
    for (int k = 0; k < steps; ++k) {
      if (k > 0) {
        if (rng.uniform() < T(mode, 1 - mode)) mode = 1 - mode;
        truth.step(mode == BallImm::kKick ? p.q_kick : p.q_roll, dt, rng);
        kicked_steps += mode == BallImm::kKick;
      }
      observer.theta = wrap_angle(observer.theta + 0.1);
      const Eigen::Matrix2d R = test::vision_r(sm, to_frame(observer, truth.position()), observer.theta, 0.003);
      imm.apply(s, {test::draw(truth.position(), R, rng), R}, seconds_to_ns(k * dt));
    }
    const Eigen::Vector2d e(s.combined.x(0) - truth.x, s.combined.x(2) - truth.y);
    Eigen::Matrix2d Pp;
    Pp << s.combined.P(0, 0), s.combined.P(0, 2), s.combined.P(2, 0), s.combined.P(2, 2);
    nees_sum += e.dot(Pp.inverse() * e);
  }
  EXPECT_GT(kicked_steps, 0);
  const auto band = test::chi_square_mean_band(runs, 2);
  const double mean = nees_sum / runs;
  RecordProperty("mean_nees", std::to_string(mean));
  EXPECT_GT(mean, band.lo);
  EXPECT_LT(mean, band.hi);
}

}  // namespace
}  // namespace wmsim
