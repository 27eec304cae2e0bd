#include "estimators/world_model.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <map>
#include <utility>
#include <stdexcept>
#include <string>
#include <vector>

#include "base/errors.hpp"
#include "model/params.hpp"
#include "model/variants.hpp"
#include "synthetic_team.hpp"
#include "tests/support/counters.hpp"

namespace wmsim {

using test_support::counters_of;
namespace {

const std::vector<std::string> kVariants{"O", "P", "Q", "R", "RB", "S", "SB", "SC", "SD", "T"};

TEST(WorldModelVariants, PresetsFollowTheTable) {
  // docs/thesis.md §5.
  EXPECT_EQ(make_components("O"), (Components{"naive", "raw", "raw", false}));
  EXPECT_EQ(make_components("P"), (Components{"pose_pf", "kf", "raw", true}));
  EXPECT_EQ(make_components("Q"), (Components{"pose_twist_pf", "kf", "raw", true}));
  EXPECT_EQ(make_components("R"), (Components{"pose_twist_pf", "pf", "raw", true}));
  EXPECT_EQ(make_components("RB"), (Components{"pose_twist_pf", "pf", "raw", false}));
  EXPECT_EQ(make_components("S"), (Components{"pose_twist_pf", "oosm_pf", "raw", true}));
  EXPECT_EQ(make_components("SB"), (Components{"pose_twist_pf", "oosm_pf_optional", "raw", true}));
  EXPECT_EQ(make_components("SC"), (Components{"pose_twist_pf", "oosm_kf", "raw", true}));
  EXPECT_EQ(make_components("SD"), (Components{"pose_twist_pf", "oosm_kf_combined", "raw", true}));
  EXPECT_EQ(make_components("T"), (Components{"pose_twist_pf", "oosm_pf", "vision_pf", true}));
  // Beyond the thesis: their ball predictions respect the walls.
  EXPECT_EQ(make_components("SV"), (Components{"pose_twist_pf", "oosm_kf_vision", "raw", true, true}));
  EXPECT_EQ(make_components("U"), (Components{"pose_twist_ekf", "oosm_kf_vision", "vision_pf", true, true}));
  EXPECT_THROW(make_components("Z9"), InputError);
}

TEST(WorldModelVariants, OverridesReplaceSingleComponents) {
  EstimatorParams p;
  p.variant = "P";
  p.ball = "oosm_pf_optional";
  p.time_compensation = Override::off;
  EXPECT_EQ(resolve_components(p), (Components{"pose_pf", "oosm_pf_optional", "raw", false}));
  p.teammates = "vision_pf";
  p.localization = "naive";
  EXPECT_EQ(resolve_components(p), (Components{"naive", "oosm_pf_optional", "vision_pf", false}));
  p.ball = "ekf";
  try {
    resolve_components(p);
    FAIL() << "no error for an unknown ball estimator";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("estimators.ball"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("ekf"), std::string::npos) << e.what();
  }
  // Every variant's components are registered.
  for (const VariantPreset& v : variant_presets()) {
    EstimatorParams q;
    q.variant = v.name;
    EXPECT_NO_THROW(resolve_components(q)) << v.name;
  }
}

TEST(WorldModelVariants, ValidationNamesTheKey) {
  EstimatorParams p;
  EXPECT_NO_THROW(validate(p));
  p.ball_pf.particles = 0;
  try {
    validate(p);
    FAIL() << "no error for zero particles";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("estimators.ball_pf.particles"), std::string::npos) << e.what();
  }
  p = {};
  p.pose_twist_pf.recovery.fast_rate = 0.0005;  // slower than w_slow
  try {
    validate(p);
    FAIL() << "no error for fast_rate below slow_rate";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("estimators.pose_twist_pf.recovery.fast_rate"), std::string::npos) << e.what();
  }
  p = {};
  p.variant = "X";
  EXPECT_THROW(validate(p), InputError);
  EXPECT_THROW(WorldModel(p, WorldModelSetup{}), InputError);
}

WorldModelSetup setup_of(RobotId self, int n) {
  WorldModelSetup s;
  s.self = self;
  s.n_robots = n;
  s.landmarks = VisionParams{}.landmarks;
  s.initial_pose = {{-2.0, 0.0}, 0.0};
  return s;
}

TEST(WorldModel, SetupIsChecked) {
  const EstimatorParams p;
  WorldModelSetup s = setup_of(0, 3);
  s.self = 3;
  EXPECT_THROW(WorldModel(p, s), InputError);
  s = setup_of(0, 0);
  EXPECT_THROW(WorldModel(p, s), InputError);
  s = setup_of(0, 3);
  s.period_s = 0.0;
  EXPECT_THROW(WorldModel(p, s), InputError);
  EXPECT_NO_THROW(WorldModel(p, setup_of(2, 3)));
}

TEST(WorldModel, EveryVariantGivesFiniteEstimatesAndFiltersBeatOdometry) {
  // A synthetic 3-robot match (good network, 40 s): every variant reports finite, valid estimates
  // of itself, both teammates and the ball; every filtering variant localizes far better than O.
  // Measured (5 seeds x 60 s): median own pose error O 1.5 m, P 0.027 m, Q to T 0.026 m.
  double o_median = 0.0;
  for (const std::string& v : kVariants) {
    EstimatorParams p;
    p.variant = v;
    synthetic::Team team(p, {}, 11);
    team.run(40.0);
    for (int i = 0; i < 3; ++i) {
      const Report& r = team.reports()[static_cast<std::size_t>(i)];
      ASSERT_TRUE(r.self.valid) << v;
      ASSERT_EQ(r.teammates.size(), 3u);
      ASSERT_TRUE(r.ball.valid) << v;
      EXPECT_FALSE(r.teammates[static_cast<std::size_t>(i)].valid) << v;
      for (const ObjectEstimate* e : {&r.self, &r.teammates[(i + 1) % 3], &r.teammates[(i + 2) % 3], &r.ball}) {
        ASSERT_TRUE(e->valid) << v << " robot " << i;
        ASSERT_TRUE(std::isfinite(e->pose.p.x) && std::isfinite(e->pose.p.y) && std::isfinite(e->pose.theta)) << v;
        ASSERT_TRUE(std::isfinite(e->velocity_in_field.x) && std::isfinite(e->velocity_in_field.y) &&
                    std::isfinite(e->omega))
            << v;
        ASSERT_LE(e->data_t, team.world().t()) << v;
      }
    }
    const double med = synthetic::median(team.errors().self_pose);
    if (v == "O") {
      o_median = med;
      EXPECT_GT(med, 0.5);
    } else {
      EXPECT_LT(med, 0.06) << v;
      EXPECT_LT(10.0 * med, o_median) << v;
    }
    if (v != "O") {
      EXPECT_LT(synthetic::median(team.errors().ball_position), 0.2) << v;
    }
  }
}

TEST(WorldModel, PoseTwistFilterGivesBetterTwistThanPosePf) {
  // docs/thesis.md §7 finding 2; measured (5 seeds x 60 s): median own twist error P 0.94 m/s, Q 0.27 m/s.
  EstimatorParams p;
  p.variant = "P";
  synthetic::Team tp(p, {}, 12);
  tp.run(30.0);
  p.variant = "Q";
  synthetic::Team tq(p, {}, 12);
  tq.run(30.0);
  EXPECT_LT(2.0 * synthetic::median(tq.errors().self_twist), synthetic::median(tp.errors().self_twist));
}

TEST(WorldModel, TimeCompensationPredictsToTheReportTime) {
  EstimatorParams p;
  p.variant = "R";
  synthetic::Team team(p, {}, 13);
  team.run(5.0);
  WorldModel& m = team.model(0);
  Report at_data, later;
  const TimeNs now = team.world().t();
  m.report(now, true, at_data);
  m.report(now + 300 * kNsPerMs, true, later);
  // Robots: constant twist, integrated exactly.
  const ObjectEstimate& self = at_data.self;
  const Twist2 tw = twist_from_field(self.velocity_in_field, self.omega, self.pose.theta);
  const Pose2 expect = integrate_twist(self.pose, tw, 0.3 + to_seconds(now - self.data_t));
  EXPECT_NEAR(later.self.pose.p.x, expect.p.x, 1e-9);
  EXPECT_NEAR(later.self.pose.p.y, expect.p.y, 1e-9);
  EXPECT_NEAR(wrap_angle(later.self.pose.theta - expect.theta), 0.0, 1e-9);
  EXPECT_EQ(later.self.data_t, self.data_t);
  // The ball: constant velocity.
  const Vec2 ball = at_data.ball.pose.p + 0.3 * at_data.ball.velocity_in_field;
  EXPECT_NEAR(later.ball.pose.p.x, ball.x, 1e-9);
  EXPECT_NEAR(later.ball.pose.p.y, ball.y, 1e-9);

  // RB: the estimates as they were at their data time.
  p.variant = "RB";
  synthetic::Team rb(p, {}, 13);
  rb.run(5.0);
  Report a, b;
  rb.model(0).report(rb.world().t(), true, a);
  rb.model(0).report(rb.world().t() + 300 * kNsPerMs, true, b);
  EXPECT_EQ(a.self.pose, b.self.pose);
  EXPECT_EQ(a.ball.pose, b.ball.pose);
  EXPECT_EQ(a.teammates[1].pose, b.teammates[1].pose);
}

TEST(WorldModel, CompensationHelpsUnderLatency) {
  // docs/thesis.md §7 finding 4: R against RB, same world and network. Measured (5 seeds x 60 s): median
  // teammate pose error 0.041 m against 0.076 m.
  EstimatorParams p;
  p.variant = "R";
  synthetic::Team r(p, {}, 14);
  r.run(30.0);
  p.variant = "RB";
  synthetic::Team rb(p, {}, 14);
  rb.run(30.0);
  EXPECT_LT(1.3 * synthetic::median(r.errors().mate_pose), synthetic::median(rb.errors().mate_pose));
}

// A frame of robot 0 standing still at its start, seeing the ball at `ball_in_robot`.
SensorFrame still_frame(TimeNs t, bool ball_seen, Vec2 ball_in_robot = {}) {
  SensorFrame f;
  f.t = t;
  f.robot = 0;
  f.compass = 0.0;
  f.ball_seen = ball_seen;
  f.ball = ball_in_robot;
  return f;
}

TEST(WorldModel, BroadcastCarriesTheOwnEstimate) {
  EstimatorParams p;
  p.variant = "Q";
  WorldModel m(p, setup_of(0, 3));
  TeammateMessage out;
  m.on_sensor_frame(still_frame(30 * kNsPerMs, true, {1.5, 0.5}), out);
  Report r;
  m.report(30 * kNsPerMs, true, r);
  EXPECT_EQ(out.sender, 0);
  EXPECT_EQ(out.stamp, 30 * kNsPerMs);
  EXPECT_TRUE(out.ball_seen);
  EXPECT_EQ(out.ball, (Vec2{1.5, 0.5}));
  EXPECT_NEAR(out.pose.p.x, r.self.pose.p.x, 1e-12);
  EXPECT_NEAR(out.pose.p.y, r.self.pose.p.y, 1e-12);
  EXPECT_NEAR(norm(out.pose.p - Vec2{-2.0, 0.0}), 0.0, 0.1);
  // Stamps must increase, and the frame must be the own robot's.
  EXPECT_THROW(m.on_sensor_frame(still_frame(30 * kNsPerMs, false), out), std::logic_error);
  SensorFrame other = still_frame(60 * kNsPerMs, false);
  other.robot = 1;
  EXPECT_THROW(m.on_sensor_frame(other, out), std::logic_error);
}

TEST(WorldModel, BasicFiltersIgnoreSimultaneousTeammateSightingsAndOosmUsesThem) {
  // docs/thesis.md §4.3: a teammate's sighting stamped like the own one always arrives after it.
  TeammateMessage mate;
  mate.sender = 1;
  mate.stamp = 30 * kNsPerMs;
  mate.pose = {{0.0, 1.0}, -kPi / 2};
  mate.ball_seen = true;
  mate.ball = {1.0, 0.5};  // at (0.5, 0.0) in the field
  for (const char* v : {"P", "R", "S", "SC", "SD"}) {
    EstimatorParams p;
    p.variant = v;
    WorldModel m(p, setup_of(0, 3));
    TeammateMessage out;
    m.on_sensor_frame(still_frame(30 * kNsPerMs, true, {2.4, 0.0}), out);  // (0.4, 0.0) in the field
    m.on_message(mate);
    const Counters c = counters_of(m);
    const bool oosm = std::string(v).size() > 1 || std::string(v) == "S";
    EXPECT_EQ(count_of(c, "ball_stale_ignored"), oosm ? 0u : 1u) << v;
    EXPECT_EQ(count_of(c, "ball_used"), oosm ? 2u : 1u) << v;
    EXPECT_EQ(count_of(c, "ball_late_inserted"), std::string(v) == "SD" ? 1u : 0u) << v;  // merged into the own
    EXPECT_EQ(count_of(c, "messages"), 1u);
  }
}

TEST(WorldModel, CombinedDataAveragesSimultaneousSightings) {
  // SD: the own sighting and the teammate's, same stamp, are averaged and fed once: the first
  // estimate is their mean exactly. SC feeds both, the second as an update.
  TeammateMessage mate;
  mate.sender = 2;
  mate.stamp = 30 * kNsPerMs;
  mate.pose = {{0.0, 1.0}, -kPi / 2};
  mate.ball_seen = true;
  mate.ball = {1.0, 0.5};
  EstimatorParams p;
  p.variant = "SD";
  WorldModel sd(p, setup_of(0, 3));
  p.variant = "SC";
  WorldModel sc(p, setup_of(0, 3));
  TeammateMessage out;
  sd.on_sensor_frame(still_frame(30 * kNsPerMs, true, {2.4, 0.0}), out);
  sc.on_sensor_frame(still_frame(30 * kNsPerMs, true, {2.4, 0.0}), out);
  Report r;
  sd.report(30 * kNsPerMs, true, r);
  const Vec2 own = to_parent(out.pose, {2.4, 0.0});
  EXPECT_NEAR(r.ball.pose.p.x, own.x, 1e-12);
  sd.on_message(mate);
  sc.on_message(mate);
  const Vec2 theirs = to_parent(mate.pose, mate.ball);
  sd.report(30 * kNsPerMs, true, r);
  EXPECT_NEAR(r.ball.pose.p.x, 0.5 * (own.x + theirs.x), 1e-12);
  EXPECT_NEAR(r.ball.pose.p.y, 0.5 * (own.y + theirs.y), 1e-12);
  Report rc;
  sc.report(30 * kNsPerMs, true, rc);
  // Two equal-variance sightings through the KF: also between them, but not the plain mean
  // (the first one's velocity prior shares the update).
  EXPECT_GT(rc.ball.pose.p.x, std::min(own.x, theirs.x) - 1e-9);
  EXPECT_LT(rc.ball.pose.p.x, std::max(own.x, theirs.x) + 1e-9);
}

TEST(WorldModel, OptionalDataAdvancesTheBallEstimate) {
  // SB feeds frames without the ball too: its ball data time follows the frames; S's stays at the
  // last sighting.
  for (const char* v : {"S", "SB"}) {
    EstimatorParams p;
    p.variant = v;
    WorldModel m(p, setup_of(0, 3));
    TeammateMessage out;
    m.on_sensor_frame(still_frame(30 * kNsPerMs, true, {1.0, 0.0}), out);
    m.on_sensor_frame(still_frame(60 * kNsPerMs, false), out);
    m.on_sensor_frame(still_frame(90 * kNsPerMs, false), out);
    Report r;
    m.report(90 * kNsPerMs, true, r);
    EXPECT_EQ(r.ball.data_t, std::string(v) == "SB" ? 90 * kNsPerMs : 30 * kNsPerMs) << v;
  }
}

TEST(WorldModel, RawTeammatesKeepTheNewestMessage) {
  EstimatorParams p;
  p.variant = "S";
  WorldModel m(p, setup_of(0, 3));
  TeammateMessage a;
  a.sender = 1;
  a.stamp = 90 * kNsPerMs;
  a.pose = {{1.0, 2.0}, 0.3};
  a.twist = {{0.5, 0.0}, 0.2};
  m.on_message(a);
  TeammateMessage older = a;
  older.stamp = 60 * kNsPerMs;
  older.pose = {{9.0, 9.0}, 0.0};
  m.on_message(older);
  TeammateMessage self_msg = a;
  self_msg.sender = 0;
  m.on_message(self_msg);
  EXPECT_EQ(count_of(counters_of(m), "teammate_stale_ignored"), 1u);
  EXPECT_EQ(count_of(counters_of(m), "messages_ignored"), 1u);
  Report r;
  m.report(90 * kNsPerMs, true, r);
  EXPECT_TRUE(r.teammates[1].valid);
  EXPECT_FALSE(r.teammates[2].valid);
  EXPECT_EQ(r.teammates[1].data_t, 90 * kNsPerMs);
  EXPECT_EQ(r.teammates[1].pose, a.pose);
  m.report(390 * kNsPerMs, true, r);
  const Pose2 expect = integrate_twist(a.pose, a.twist, 0.3);
  EXPECT_NEAR(r.teammates[1].pose.p.x, expect.p.x, 1e-12);
  EXPECT_NEAR(r.teammates[1].pose.p.y, expect.p.y, 1e-12);
}

TEST(WorldModel, VisionCorrectedTeammatesBeatRawInABadNetwork) {
  // docs/thesis.md §7 finding 9 (medium and bad networks). Measured (5 seeds x 60 s, 20 % good): median
  // teammate pose error T 0.065 m, S (raw teammates) 0.097 m.
  synthetic::TeamParams tp;
  tp.good_fraction = 0.2;
  EstimatorParams p;
  p.variant = "T";
  synthetic::Team t(p, tp, 15);
  t.run(40.0);
  p.variant = "S";
  synthetic::Team s(p, tp, 15);
  s.run(40.0);
  EXPECT_LT(1.15 * synthetic::median(t.errors().mate_pose), synthetic::median(s.errors().mate_pose));
  const Counters c = counters_of(t.model(0));
  EXPECT_GT(count_of(c, "sightings_assigned"), 100u);
  EXPECT_GT(count_of(c, "teammate_late_inserted"), 100u);
}

TEST(WorldModel, SameSeedSameReports) {
  EstimatorParams p;
  p.variant = "T";
  synthetic::Team a(p, {}, 16), b(p, {}, 16);
  for (int k = 0; k < 200; ++k) {
    a.step();
    b.step();
  }
  for (int i = 0; i < 3; ++i) {
    const Report& ra = a.reports()[static_cast<std::size_t>(i)];
    const Report& rb = b.reports()[static_cast<std::size_t>(i)];
    EXPECT_EQ(ra.self.pose, rb.self.pose);
    EXPECT_EQ(ra.ball.pose, rb.ball.pose);
    for (int j = 0; j < 3; ++j) EXPECT_EQ(ra.teammates[j].pose, rb.teammates[j].pose);
  }
}

TEST(WorldModel, ParticleViewListsEachCloudAroundItsEstimate) {
  EstimatorParams p;
  p.variant = "T";
  synthetic::Team t(p, {}, 17);
  for (int k = 0; k < 200; ++k) t.step();
  std::vector<ParticleSample> cloud;
  t.model(0).particles(cloud);
  const Report& r = t.reports()[0];
  // Own localization, the ball and the two teammates, each with its configured particle count,
  // weights summing to one per cloud, centred near the reported (time-compensated) estimate.
  struct Sum {
    int n = 0;
    double w = 0, x = 0, y = 0;
  };
  std::map<int, Sum> by_filter;
  for (const ParticleSample& q : cloud) {
    Sum& s = by_filter[q.filter];
    ++s.n;
    s.w += q.weight;
    s.x += q.weight * q.x;
    s.y += q.weight * q.y;
  }
  ASSERT_EQ(by_filter.size(), 4u);
  EXPECT_EQ(by_filter[ParticleSample::kSelf].n, p.pose_twist_pf.particles);
  EXPECT_EQ(by_filter[ParticleSample::kBall].n, p.ball_pf.particles);
  EXPECT_EQ(by_filter[1].n, p.teammate_pf.particles);
  EXPECT_EQ(by_filter[2].n, p.teammate_pf.particles);
  EXPECT_EQ(by_filter.count(0), 0u);
  for (const auto& [f, s] : by_filter) EXPECT_NEAR(s.w, 1.0, 1e-9) << f;
  // Within 0.5 m: the cloud is the posterior before the time compensation of one period or so.
  EXPECT_LT(std::hypot(by_filter[ParticleSample::kSelf].x - r.self.pose.p.x,
                       by_filter[ParticleSample::kSelf].y - r.self.pose.p.y),
            0.5);
  EXPECT_LT(std::hypot(by_filter[ParticleSample::kBall].x - r.ball.pose.p.x,
                       by_filter[ParticleSample::kBall].y - r.ball.pose.p.y),
            0.5);
  EXPECT_LT(std::hypot(by_filter[1].x - r.teammates[1].pose.p.x, by_filter[1].y - r.teammates[1].pose.p.y), 0.5);

  // No particle filter at all in variant O; only the pose PF's cloud in P (Kalman ball, raw mates).
  for (const auto& [variant, expected] : {std::pair{"O", 0}, std::pair{"P", 1}}) {
    EstimatorParams q;
    q.variant = variant;
    synthetic::Team u(q, {}, 17);
    for (int k = 0; k < 20; ++k) u.step();
    u.model(0).particles(cloud);
    std::map<int, int> filters;
    for (const ParticleSample& s : cloud) ++filters[s.filter];
    EXPECT_EQ(static_cast<int>(filters.size()), expected) << variant;
    if (expected) {
      EXPECT_EQ(filters[ParticleSample::kSelf], q.pose_pf.particles);
    }
  }
}

TEST(WorldModel, MovesKeepTheFilters) {
  EstimatorParams p;
  p.variant = "T";
  std::vector<WorldModel> models;
  for (int i = 0; i < 3; ++i) models.emplace_back(p, setup_of(i, 3));  // reallocations move them
  TeammateMessage out;
  for (int i = 0; i < 3; ++i) {
    SensorFrame f = still_frame(30 * kNsPerMs, true, {1.0, 0.0});
    f.robot = i;
    models[static_cast<std::size_t>(i)].on_sensor_frame(f, out);
  }
  WorldModel moved = std::move(models[1]);
  Report r;
  moved.report(30 * kNsPerMs, true, r);
  EXPECT_TRUE(r.self.valid);
  EXPECT_EQ(moved.self(), 1);
}

// A variant line composes registered components; one naming any other, or a `like` that is no
// built-in variant, is refused and registers nothing.
TEST(WorldModel, AVariantLineNamesOnlyRegisteredComponents) {
  EXPECT_THROW(register_variant_line({"LineLost", "x", "T", "", "no_such_ball"}), InputError);
  EXPECT_THROW(register_variant_line({"LineLost2", "x", "NotAVariant"}), InputError);
  EXPECT_EQ(find_variant("LineLost"), nullptr);
  EXPECT_EQ(find_variant("LineLost2"), nullptr);
  register_variant_line({"LineKf", "T with the Kalman ball", "T", "", "kf"});
  const Components c = make_components("LineKf");
  EXPECT_EQ(c.localization, "pose_twist_pf");
  EXPECT_EQ(c.ball, "kf");
  EXPECT_EQ(c.teammates, "vision_pf");
  EstimatorParams p;
  p.variant = "LineKf";
  EXPECT_NE(make_world_model(p, WorldModelSetup{}), nullptr);
}

}  // namespace
}  // namespace wmsim
