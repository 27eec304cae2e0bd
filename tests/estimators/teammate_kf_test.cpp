#include "estimators/teammate_kf.hpp"

#include <gtest/gtest.h>

#include <Eigen/Cholesky>
#include <Eigen/LU>
#include <cmath>
#include <vector>

#include "tests/estimators/teammate_scenes.hpp"

namespace wmsim {
namespace {

const Vec2 kBounds{5.25, 3.75};

TEST(TeammateKf, FollowsNoisyBroadcasts) {
  // As TeammatePf's test: robot 1 broadcasts with errors like a localization's (3 cm, 0.05 rad,
  // 0.3 m/s); the filter's median pose error must stay below the raw broadcasts' bound.
  synthetic::World w({}, 2);
  const TeammatePfParams tp;
  const SensorModel sm(SensorModelParams{});
  const TeammateKf kf(tp, sm, kBounds);
  Rng noise(2, "noise");
  TeammateKf::State s;
  std::vector<double> err;
  for (int k = 0; k < 1000; ++k) {
    w.step();
    kf.apply(s, synthetic::noisy_broadcast(w, 1, noise), w.t());
    ASSERT_TRUE(s.initialized());
    if (k >= 30) err.push_back(synthetic::pose_error(s.pose(), w.pose(1)));
  }
  EXPECT_LT(synthetic::median(err), 0.05);
}

TEST(TeammateKf, SightingsAloneKeepTrackWhenBroadcastsStop) {
  // TeammatePf's scene: 3 s of broadcasts, then 3 s of sightings only from robot 0. Holding the
  // last broadcast's twist drifts metres off; the filter follows the sightings, and leaves out
  // the outlier sightings the scene has (one would pull it 1.3 m off).
  const TeammatePfParams tp;
  const SensorModel sm(SensorModelParams{});
  const TeammateKf kf(tp, sm, kBounds);
  TeammateKf::State s;
  const synthetic::Worst worst = synthetic::sightings_after_broadcasts(
      [&](const TeammateKf::Measurement& m, TimeNs t) { kf.apply(s, m, t); }, [&] { return s.pose().p; });
  const double worst_filter = worst.filter, worst_raw = worst.raw;
  EXPECT_LT(worst_filter, 0.35);
  EXPECT_GT(worst_raw, 5.0 * worst_filter);
}

TEST(TeammateKf, StartsAtTheFirstBroadcastAndRestartsWhenFarOff) {
  const TeammatePfParams tp;
  const SensorModel sm(SensorModelParams{});
  const TeammateKf kf(tp, sm, kBounds);
  TeammateKf::State s;
  TeammateKf::Measurement sighting;
  sighting.kind = TeammateKf::Measurement::Kind::sighting;
  sighting.in_observer = {1.0, 0.0};
  kf.apply(s, sighting, 0);
  EXPECT_FALSE(s.initialized());
  TeammateKf::Measurement b;
  b.pose = {{1.0, 1.0}, 0.5};
  kf.apply(s, b, 30 * kNsPerMs);
  ASSERT_TRUE(s.initialized());
  EXPECT_EQ(s.pose().p.x, 1.0);
  EXPECT_NEAR(TeammateKf::covariance(s).xx, tp.broadcast_sigma_xy * tp.broadcast_sigma_xy, 1e-15);
  // A close broadcast is averaged in: the estimate moves part of the way.
  b.pose = {{1.02, 1.0}, 0.5};
  kf.apply(s, b, 60 * kNsPerMs);
  EXPECT_GT(s.pose().p.x, 1.0);
  EXPECT_LT(s.pose().p.x, 1.02);
  // A broadcast 3 m away is unlikely beyond restart_log_likelihood: the filter starts there.
  b.pose = {{-2.0, 1.0}, 0.5};
  kf.apply(s, b, 90 * kNsPerMs);
  EXPECT_EQ(s.pose().p.x, -2.0);
  EXPECT_NEAR(TeammateKf::covariance(s).xx, tp.broadcast_sigma_xy * tp.broadcast_sigma_xy, 1e-15);
}

TEST(TeammateKf, ThePredictionIsTheWhiteNoiseAccelerationModel) {
  // From a broadcast at rest, over dt: position variance sxy^2 + sv^2 dt^2 + q dt^3 / 3 and
  // heading variance sth^2 + sw^2 dt^2 + qw dt^3 / 3; the mean moves at the broadcast velocity
  // (turned into the field) and yaw rate.
  TeammatePfParams tp;
  const SensorModel sm(SensorModelParams{});
  const TeammateKf kf(tp, sm, {50.0, 50.0});
  TeammateKf::State s;
  kf.initialize(s, {{0.0, 0.0}, kPi / 2}, {{1.0, 0.0}, 0.2}, 0);
  const double dt = 0.4;
  kf.predict(s, seconds_to_ns(dt));
  EXPECT_NEAR(s.pose().p.x, 0.0, 1e-12);
  EXPECT_NEAR(s.pose().p.y, dt, 1e-12);  // heading pi/2: body x is field y
  EXPECT_NEAR(s.pose().theta, kPi / 2 + 0.2 * dt, 1e-12);
  const Covariance c = TeammateKf::covariance(s);
  const double q = tp.linear_acceleration_sigma * tp.linear_acceleration_sigma;
  const double qw = tp.angular_acceleration_sigma * tp.angular_acceleration_sigma;
  const double sxy = tp.broadcast_sigma_xy, sv = tp.broadcast_sigma_v;
  const double sth = tp.broadcast_sigma_theta, sw = tp.broadcast_sigma_omega;
  EXPECT_NEAR(c.xx, sxy * sxy + sv * sv * dt * dt + q * dt * dt * dt / 3.0, 1e-12);
  EXPECT_NEAR(c.vxvx, sv * sv + q * dt, 1e-12);
  EXPECT_NEAR(c.theta, sth * sth + sw * sw * dt * dt + qw * dt * dt * dt / 3.0, 1e-12);
  EXPECT_NEAR(c.omega, sw * sw + qw * dt, 1e-12);
  EXPECT_EQ(c.xtheta, 0.0);
  // The velocity stays constant in the field while the heading turns; the twist is it in the
  // body frame of the heading now.
  EXPECT_NEAR(s.motion.x(1), 0.0, 1e-12);
  EXPECT_NEAR(s.motion.x(3), 1.0, 1e-12);
  const double th = kPi / 2 + 0.2 * dt;
  EXPECT_NEAR(s.twist().v.x, std::sin(th), 1e-12);
  EXPECT_NEAR(s.twist().v.y, std::cos(th), 1e-12);
}

TEST(TeammateKf, IsConsistentWhereItsModelIsTrue) {
  // Truth drawn from the filter's own model (white-noise acceleration, exact discretisation) and
  // broadcasts with exactly the assumed noise: the NEES of the 4-d motion state after 40 updates
  // is chi-square with 4 degrees of freedom, so its mean over 400 independent trials is 4 with a
  // standard error of sqrt(8 / 400) = 0.14; the bounds are 4 standard errors.
  const TeammatePfParams tp;
  const SensorModel sm(SensorModelParams{});
  const TeammateKf kf(tp, sm, {1e6, 1e6});
  const double dt = 0.03, q = tp.linear_acceleration_sigma * tp.linear_acceleration_sigma;
  const BallKf::Matrix4 F = BallKf::transition(dt);
  const BallKf::Matrix4 L = BallKf::process_noise(q, dt).llt().matrixL();
  const int trials = 400;
  double sum = 0.0;
  for (int trial = 0; trial < trials; ++trial) {
    Rng rng(static_cast<std::uint64_t>(trial + 1), "teammate_kf_nees");
    BallKf::Vector4 x(0.0, 0.5, 0.0, -0.3);
    TeammateKf::State s;
    for (int k = 0; k < 40; ++k) {
      if (k > 0) {
        BallKf::Vector4 w;
        for (int i = 0; i < 4; ++i) w(i) = rng.normal();
        x = F * x + L * w;
      }
      TeammateKf::Measurement m;
      m.kind = TeammateKf::Measurement::Kind::broadcast;
      m.pose = {{x(0) + tp.broadcast_sigma_xy * rng.normal(), x(2) + tp.broadcast_sigma_xy * rng.normal()}, 0.0};
      m.twist = {{x(1) + tp.broadcast_sigma_v * rng.normal(), x(3) + tp.broadcast_sigma_v * rng.normal()}, 0.0};
      kf.apply(s, m, seconds_to_ns(k * dt));
    }
    const BallKf::Vector4 e = s.motion.x - x;
    sum += e.dot(s.motion.P.inverse() * e);
  }
  const double mean = sum / trials;
  EXPECT_GT(mean, 4.0 - 4.0 * std::sqrt(8.0 / trials));
  EXPECT_LT(mean, 4.0 + 4.0 * std::sqrt(8.0 / trials));
}

}  // namespace
}  // namespace wmsim
