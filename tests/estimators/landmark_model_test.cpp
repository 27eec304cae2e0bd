#include "estimators/landmark_model.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <memory>
#include <vector>

#include "model/params.hpp"
#include "base/rng.hpp"

namespace wmsim {
namespace {

// Algorithm III.1 written out directly, with the exact variances at the predicted distance.
double reference(const SensorModel& m, const std::vector<Vec2>& map, const Pose2& pose, const std::vector<Vec2>& obs) {
  if (obs.empty()) return 0.0;
  double vis = 0.0;
  for (const Vec2& o : obs) {
    double best = 0.0;
    for (const Vec2& l : map) best = std::max(best, std::exp(m.vision_log_likelihood(o, to_frame(pose, l))));
    vis += best;
  }
  return std::log(vis / static_cast<double>(obs.size()));
}

// The whole-cloud evaluation gives each particle exactly what the one-particle call gives: near
// the truth, far off (every likelihood underflows: the log-domain average), and outside the grid.
TEST(LandmarkModel, CloudAtOnceEqualsOneAtATime) {
  const SensorModel sm(SensorModelParams{});
  const std::vector<Vec2> map = VisionParams{}.landmarks;
  LandmarkModel lm(sm, map, {5.5, 4.0});
  LandmarkFrame f;
  Rng rng(9, "cloud");
  const Pose2 truth{{1.0, -0.5}, 0.4};
  std::vector<Vec2> obs;
  for (const Vec2& l : map) {
    const Vec2 rel = to_frame(truth, l);
    if (norm(rel) < 4.0) obs.push_back(rel + Vec2{0.03 * rng.normal(), 0.03 * rng.normal()});
  }
  ASSERT_GE(obs.size(), 3u);
  f.observe(lm, obs);
  std::vector<double> x, y, c, s;
  for (int i = 0; i < 203; ++i) {
    const double spread = i % 3 == 0 ? 0.05 : (i % 3 == 1 ? 2.0 : 40.0);  // 40 m: off the grid
    const double th = truth.theta + 0.1 * spread * rng.normal();
    x.push_back(truth.p.x + spread * rng.normal());
    y.push_back(truth.p.y + spread * rng.normal());
    c.push_back(std::cos(th));
    s.push_back(std::sin(th));
  }
  std::vector<double> out(x.size());
  f.log_likelihoods(x.data(), y.data(), c.data(), s.data(), x.size(), out.data());
  int underflowed = 0;
  for (std::size_t i = 0; i < x.size(); ++i) {
    ASSERT_EQ(out[i], f.log_likelihood(x[i], y[i], c[i], s[i])) << "particle " << i;
    underflowed += out[i] < -700.0;
  }
  EXPECT_GT(underflowed, 0);
  f.observe(lm, {});
  f.log_likelihoods(x.data(), y.data(), c.data(), s.data(), x.size(), out.data());
  EXPECT_EQ(*std::max_element(out.begin(), out.end()), 0.0);
  EXPECT_EQ(*std::min_element(out.begin(), out.end()), 0.0);
}

TEST(LandmarkModel, MatchesAlgorithmIII1) {
  // The model takes variances at the observed distance; the reference at the same distance
  // (its first argument is the observation), so both must agree to rounding.
  const SensorModel sm(SensorModelParams{});
  const std::vector<Vec2> map = VisionParams{}.landmarks;
  LandmarkModel lm(sm, map, {5.5, 4.0});
  LandmarkFrame f;
  ASSERT_TRUE(lm.has_grid());
  Rng rng(5, "landmarks");
  for (int trial = 0; trial < 300; ++trial) {
    const Pose2 truth{{rng.uniform(-5.0, 5.0), rng.uniform(-3.7, 3.7)}, rng.uniform(-kPi, kPi)};
    std::vector<Vec2> obs;
    for (const Vec2& l : map) {
      const Vec2 rel = to_frame(truth, l);
      if (norm(rel) < 4.0) obs.push_back(rel + Vec2{0.05 * rng.normal(), 0.05 * rng.normal()});
    }
    f.observe(lm, obs);
    // Evaluate at the truth and at poses around it, near and far.
    for (double spread : {0.0, 0.1, 1.0, 4.0}) {
      const Pose2 p{{truth.p.x + spread * rng.normal(), truth.p.y + spread * rng.normal()},
                    truth.theta + 0.2 * spread * rng.normal()};
      const double c = std::cos(p.theta), s = std::sin(p.theta);
      const double got = f.log_likelihood(p.p.x, p.p.y, c, s);
      const double exhaustive = f.log_likelihood_exhaustive(p.p.x, p.p.y, c, s);
      // The grid never changes the result: the landmarks it skips cannot be the best match.
      ASSERT_EQ(got, exhaustive) << "trial " << trial;
      const double ref = reference(sm, map, p, obs);
      if (std::isfinite(ref) && ref > -700.0) {
        ASSERT_NEAR(got, ref, 1e-9 * std::max(1.0, std::abs(ref))) << "trial " << trial;
      }
    }
  }
  // The grid leaves few candidates per cell (16 without it).
  EXPECT_LT(lm.mean_candidates(), 8.0);
}

TEST(LandmarkModel, NothingObservedGivesZero) {
  const SensorModel sm(SensorModelParams{});
  LandmarkModel lm(sm, VisionParams{}.landmarks, {5.5, 4.0});
  LandmarkFrame f;
  f.observe(lm, {});
  EXPECT_EQ(f.log_likelihood(1.0, 2.0, 1.0, 0.0), 0.0);
}

TEST(LandmarkModel, TruePoseScoresBetterThanAShiftedOne) {
  const SensorModel sm(SensorModelParams{});
  const std::vector<Vec2> map = VisionParams{}.landmarks;
  LandmarkModel lm(sm, map, {5.5, 4.0});
  LandmarkFrame f;
  const Pose2 truth{{-2.0, 0.5}, 0.3};
  std::vector<Vec2> obs;
  for (const Vec2& l : map) {
    if (norm(l - truth.p) < 4.0) obs.push_back(to_frame(truth, l));
  }
  ASSERT_GE(obs.size(), 3u);
  f.observe(lm, obs);
  const double at_truth = f.log_likelihood(truth.p.x, truth.p.y, std::cos(truth.theta), std::sin(truth.theta));
  EXPECT_NEAR(at_truth, 0.0, 1e-12);  // noiseless observations match exactly
  const double shifted = f.log_likelihood(truth.p.x + 0.2, truth.p.y, std::cos(truth.theta), std::sin(truth.theta));
  EXPECT_LT(shifted, at_truth - 1.0);
}

TEST(LandmarkModel, WithoutAnisotropyBoundItTriesEveryLandmark) {
  SensorModelParams p;
  p.vision_variance_across = 0.0;  // the ratio of variances is unbounded: no grid
  const SensorModel sm(p);
  LandmarkModel lm(sm, VisionParams{}.landmarks, {5.5, 4.0});
  LandmarkFrame f;
  EXPECT_FALSE(lm.has_grid());
  f.observe(lm, {{1.0, 0.0}});
  EXPECT_EQ(f.log_likelihood(-3.5, 2.0, 1.0, 0.0), f.log_likelihood_exhaustive(-3.5, 2.0, 1.0, 0.0));
}

// World models that ask for the map of the same field and sensor model get one map; any other
// input gets its own; a map no one holds any more is let go.
TEST(LandmarkModel, OneMapIsSharedForTheSameInputs) {
  const SensorModel sm(SensorModelParams{});
  const std::vector<Vec2> map = VisionParams{}.landmarks;
  auto a = shared_landmark_model(sm, map, {5.5, 4.0});
  auto b = shared_landmark_model(SensorModel(SensorModelParams{}), map, {5.5, 4.0});
  EXPECT_EQ(a.get(), b.get());
  EXPECT_EQ(a->landmarks(), map);
  SensorModelParams wider;
  wider.vision_range = 5.0;
  EXPECT_NE(shared_landmark_model(SensorModel(wider), map, {5.5, 4.0}).get(), a.get());
  EXPECT_NE(shared_landmark_model(sm, map, {6.5, 4.0}).get(), a.get());
  std::vector<Vec2> moved = map;
  moved[3].x += 1e-12;
  EXPECT_NE(shared_landmark_model(sm, moved, {5.5, 4.0}).get(), a.get());
  // The shared map is the one built directly: the same candidates in every cell.
  const LandmarkModel direct(sm, map, {5.5, 4.0});
  EXPECT_EQ(a->mean_candidates(), direct.mean_candidates());
  const std::weak_ptr<const LandmarkModel> held = a;
  a.reset();
  EXPECT_FALSE(held.expired());  // b still holds it
  b.reset();
  EXPECT_TRUE(held.expired());
  EXPECT_EQ(shared_landmark_model(sm, map, {5.5, 4.0})->landmarks(), map);
}

}  // namespace
}  // namespace wmsim
