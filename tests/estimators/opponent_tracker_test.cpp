// The opponent tracker gnn on scripted scenes: opponents moving on known paths, seen by scripted
// observers with the sensor model's noise, every 30 ms. Bounds are loose multiples of the vision
// noise (a few cm at 2 m), so the tests check what the tracker does, not its tuning.
#include "base/errors.hpp"
#include "estimators/builtin_components.hpp"
#include "estimators/components.hpp"
#include "estimators/opponent_tracker.hpp"

#include <Eigen/LU>
#include <gtest/gtest.h>

#include <cmath>
#include <functional>
#include <map>
#include <set>

#include "base/rng.hpp"
#include "estimators/world_model.hpp"
#include "tests/support/counters.hpp"

namespace wmsim {

using test_support::counters_of;
namespace {

constexpr TimeNs kPeriod = 30'000'000;

struct Scene {
  OpponentTrackerParams params;
  SensorModelParams sensor;
  GnnOpponentTracker tracker{params, sensor, 0.25};
  Rng rng{11, "scene"};

  // Noisy relative sightings of `targets` from `observer`, the visible ones (in range, not behind
  // another target) only.
  std::vector<Vec2> look_at(const Pose2& observer, const std::vector<Vec2>& targets) {
    std::vector<Vec2> out;
    for (std::size_t i = 0; i < targets.size(); ++i) {
      if (norm(targets[i] - observer.p) > sensor.vision_range) continue;
      bool hidden = false;
      for (std::size_t j = 0; j < targets.size(); ++j)
        hidden |= j != i && segment_blocked(observer.p, targets[i], targets[j], 0.25);
      if (hidden) continue;
      const Vec2 rel = to_frame(observer, targets[i]);
      const double d = norm(rel);
      const Vec2 along = rel / d, across{-along.y, along.x};
      out.push_back(rel + rng.normal(0.0, std::sqrt(sensor.vision_variance_along * d)) * along +
                    rng.normal(0.0, std::sqrt(sensor.vision_variance_across * d)) * across);
    }
    return out;
  }

  std::vector<OpponentTrack> report(TimeNs now) {
    std::vector<OpponentTrack> out;
    tracker.report(now, true, true, out);
    return out;
  }
};

// The track nearest to p, or nullptr.
const OpponentTrack* nearest(const std::vector<OpponentTrack>& tracks, Vec2 p) {
  const OpponentTrack* best = nullptr;
  for (const auto& t : tracks)
    if (!best || norm(t.estimate.pose.p - p) < norm(best->estimate.pose.p - p)) best = &t;
  return best;
}

TEST(OpponentTracker, TwoOpponentsCrossingKeepTheirTracksAndIds) {
  Scene s;
  const Pose2 observer{{0.0, -3.0}, kPi / 2};
  // A from (-2, 0.3) to (2, 0.3), B from (2, -0.3) to (-2, -0.3): they pass 0.6 m apart at t = 2 s.
  const auto a = [](double t) { return Vec2{-2.0 + t, 0.3}; };
  const auto b = [](double t) { return Vec2{2.0 - t, -0.3}; };
  std::uint64_t id_a = 0, id_b = 0;
  for (int k = 0; k <= 133; ++k) {
    const TimeNs t = k * kPeriod;
    const double ts = to_seconds(t);
    s.tracker.look(t, observer, s.look_at(observer, {a(ts), b(ts)}), true);
    if (k < 5) continue;  // confirmation
    const auto tracks = s.report(t);
    ASSERT_EQ(tracks.size(), 2u) << "t = " << ts;
    const OpponentTrack* ta = nearest(tracks, a(ts));
    const OpponentTrack* tb = nearest(tracks, b(ts));
    ASSERT_NE(ta, tb);
    // Within two standard deviations of the vision noise along the line of sight at 4 m (11 cm).
    EXPECT_LT(norm(ta->estimate.pose.p - a(ts)), 0.25) << "t = " << ts;
    EXPECT_LT(norm(tb->estimate.pose.p - b(ts)), 0.25) << "t = " << ts;
    if (id_a == 0) id_a = ta->id, id_b = tb->id;
    EXPECT_EQ(ta->id, id_a) << "A's track changed at t = " << ts;
    EXPECT_EQ(tb->id, id_b) << "B's track changed at t = " << ts;
  }
  // Velocities learnt: A goes +x at 1 m/s.
  const auto tracks = s.report(133 * kPeriod);
  EXPECT_NEAR(nearest(tracks, a(3.99))->estimate.velocity_in_field.x, 1.0, 0.3);
}

TEST(OpponentTracker, OneHiddenBehindAnotherKeepsItsTrack) {
  Scene s;
  const Pose2 observer{{0.0, 0.0}, 0.0};
  const Vec2 a{2.0, 0.0};
  // B stands at (3, 1), walks behind A to (3, 0) at 2 m/s, stays there, and walks back out:
  // hidden from about t = 1.3 s to 2.4 s.
  const auto b = [](double t) {
    if (t < 1.0) return Vec2{3.0, 1.0};
    if (t < 1.5) return Vec2{3.0, 1.0 - 2.0 * (t - 1.0)};
    if (t < 2.2) return Vec2{3.0, 0.0};
    if (t < 2.7) return Vec2{3.0, 2.0 * (t - 2.2)};
    return Vec2{3.0, 1.0};
  };
  std::uint64_t id_b = 0;
  int hidden_looks = 0;
  for (int k = 0; k <= 166; ++k) {
    const TimeNs t = k * kPeriod;
    const double ts = to_seconds(t);
    const auto seen = s.look_at(observer, {a, b(ts)});
    hidden_looks += seen.size() < 2;
    s.tracker.look(t, observer, seen, true);
    if (k < 5) continue;
    const auto tracks = s.report(t);
    ASSERT_EQ(tracks.size(), 2u) << "t = " << ts;
    if (seen.size() < 2) continue;  // while hidden, B's track coasts wherever its velocity takes it
    const OpponentTrack* tb = nearest(tracks, b(ts));
    if (id_b == 0) id_b = tb->id;
    EXPECT_EQ(tb->id, id_b) << "B's track changed at t = " << ts;
  }
  EXPECT_GT(hidden_looks, 30);  // B was hidden for a second
  const auto tracks = s.report(166 * kPeriod);
  EXPECT_LT(norm(nearest(tracks, b(4.98))->estimate.pose.p - b(4.98)), 0.15);
}

TEST(OpponentTracker, OneLeavingEveryRobotsViewIsDeleted) {
  Scene s;
  const Pose2 observer{{-4.0, 0.0}, 0.0};
  // The opponent drives away along +x at 1.5 m/s: out of the 4 m range after 2 s.
  const auto p = [](double t) { return Vec2{-3.0 + 1.5 * t, 0.0}; };
  double left_at = -1.0, deleted_at = -1.0;
  for (int k = 0; k <= 200; ++k) {
    const TimeNs t = k * kPeriod;
    const double ts = to_seconds(t);
    s.tracker.look(t, observer, s.look_at(observer, {p(ts)}), true);
    const auto tracks = s.report(t);
    if (k == 10) {
      EXPECT_EQ(tracks.size(), 1u);
    }
    if (left_at < 0 && norm(p(ts) - observer.p) > s.sensor.vision_range) left_at = ts;
    if (left_at >= 0 && deleted_at < 0 && tracks.empty()) deleted_at = ts;
  }
  ASSERT_GT(left_at, 0.0);
  ASSERT_GT(deleted_at, 0.0) << "the track outlived its target's leaving by the whole run";
  // Nobody saw it leave, so the coast limit deletes it (no misses in view).
  EXPECT_NEAR(deleted_at - left_at, s.params.max_coast, 0.1);
}

// A teammate's looks, 210 ms late, at an opponent moving +y at 0.5 m/s; the own robot at `self`.
Counters late_scene(Scene& s, const Pose2& self, std::vector<OpponentTrack>& tracks, Vec2& truth_now) {
  const Pose2 mate{{3.0, 0.0}, kPi};
  const auto p = [](double t) { return Vec2{3.5, -1.0 + 0.5 * t}; };
  const TimeNs lag = 7 * kPeriod;
  for (int k = 0; k <= 100; ++k) {
    const TimeNs t = k * kPeriod;
    s.tracker.look(t, self, s.look_at(self, {p(to_seconds(t))}), true);
    if (k >= 7) {
      const TimeNs stamp = t - lag;
      s.tracker.look(stamp, mate, s.look_at(mate, {p(to_seconds(stamp))}), false);
    }
  }
  const TimeNs now = 100 * kPeriod;
  tracks = s.report(now);
  truth_now = p(to_seconds(now));
  Counters c;
  s.tracker.add_counters(c);
  return c;
}

TEST(OpponentTracker, TeammatesLateSightingsTrackWhatTheOwnRobotCannotSee) {
  Scene s;
  std::vector<OpponentTrack> tracks;
  Vec2 truth;
  const Counters c = late_scene(s, {{-4.0, 0.0}, 0.0}, tracks, truth);  // 7.5 m away: out of view
  ASSERT_EQ(tracks.size(), 1u);
  // Predicted over the 210 ms lag to now.
  EXPECT_LT(norm(tracks[0].estimate.pose.p - truth), 0.15);
  EXPECT_NEAR(tracks[0].estimate.velocity_in_field.y, 0.5, 0.25);
  EXPECT_EQ(count_of(c, "opponent_tracks_born"), 1u);
}

TEST(OpponentTracker, LateSightingsRefineTheOwnTrackByRetrodiction) {
  Scene s;
  std::vector<OpponentTrack> tracks;
  Vec2 truth;
  const Counters c = late_scene(s, {{0.5, 0.0}, 0.0}, tracks, truth);  // 3 m away: in view
  ASSERT_EQ(tracks.size(), 1u);
  EXPECT_LT(norm(tracks[0].estimate.pose.p - truth), 0.1);
  EXPECT_GT(count_of(c, "opponent_late"), 80u);  // the teammate's sightings were older than the track they updated
  EXPECT_EQ(count_of(c, "opponent_tracks_born"), 1u);
}

TEST(OpponentTracker, ASightingIsTakenExactlyWhenItsMahalanobisDistanceIsWithinTheGate) {
  // A track made sure by eight sightings 2 m ahead, then, at the same time, a look without
  // sightings (its gating prediction is kept) and a look with one sighting farther along the line
  // of sight, the long axis of a strongly anisotropic vision noise: taken when its squared
  // Mahalanobis distance to the track is just below the gate, a new track when just above. Along
  // that axis the distance is within 5 % of |nu|^2 / tr(P + R), so a shortcut that skipped far
  // pairs with a smaller bound, or left R out of the trace, would skip the pair inside the gate.
  for (const double target : {0.999, 1.001}) {
    OpponentTrackerParams params;
    params.observer_variance = 0.0;
    SensorModelParams sensor;
    sensor.vision_variance_across = 0.0001;  // along 0.0036: 36 to 1
    const SensorModel model(sensor);
    GnnOpponentTracker tracker(params, sensor, 0.25);
    const Pose2 observer{{0.0, 0.0}, 0.0};
    for (int k = 0; k < 8; ++k) tracker.look(0, observer, {{2.0, 0.0}}, true);
    tracker.look(0, observer, {}, true);
    ASSERT_EQ(tracker.tracks().size(), 1u);
    const BallKf::State& k = tracker.tracks()[0].filter.kf;
    Eigen::Matrix2d P;
    P << k.P(0, 0), k.P(0, 2), k.P(2, 0), k.P(2, 2);
    // The offset d along x whose squared distance is target x gate (R depends on the distance).
    double d = 0.1;
    double d2 = 0.0;
    Eigen::Matrix2d R;
    for (int it = 0; it < 60; ++it) {
      R = builtin::vision_sighting(model, observer, {2.0 + d, 0.0}, 0.0).R;
      d2 = d * d * (P + R).inverse()(0, 0);
      d *= std::sqrt(target * params.gate / d2);
    }
    R = builtin::vision_sighting(model, observer, {2.0 + d, 0.0}, 0.0).R;
    d2 = d * d * (P + R).inverse()(0, 0);
    ASSERT_NEAR(d2 / params.gate, target, 1e-6);
    EXPECT_GT(d * d / (P + R).trace(), 0.95 * d2);
    EXPECT_LT(P.trace(), 0.2 * R.trace());
    tracker.look(0, observer, {{2.0 + d, 0.0}}, true);
    EXPECT_EQ(tracker.tracks().size(), target < 1.0 ? 1u : 2u) << "squared distance " << d2;
  }
}

TEST(OpponentTracker, TeammatesSightingsAreIgnoredWhenSwitchedOff) {
  Scene s;
  s.params.use_teammates = false;
  GnnOpponentTracker tracker(s.params, s.sensor, 0.25);
  for (int k = 0; k < 20; ++k) tracker.look(k * kPeriod, {{0, 0}, 0}, {{1.0, 0.0}}, false);
  std::vector<OpponentTrack> out;
  tracker.report(20 * kPeriod, true, true, out);
  EXPECT_TRUE(out.empty());
}

TEST(OpponentTracker, ASpuriousSightingIsNeverConfirmedAndIdsAreNotReused) {
  Scene s;
  const Pose2 observer{{0.0, 0.0}, 0.0};
  std::set<std::uint64_t> ids;
  for (int k = 0; k < 100; ++k) {
    const TimeNs t = k * kPeriod;
    std::vector<Vec2> seen = s.look_at(observer, {{2.0, 0.0}});
    if (k % 10 == 3)
      seen.push_back({1.5 * std::cos(0.7 * k), 1.5 * std::sin(0.7 * k)});  // clutter, each somewhere else
    s.tracker.look(t, observer, seen, true);
    for (const auto& tr : s.report(t)) ids.insert(tr.id);
    for (const auto& tr : s.tracker.tracks())
      EXPECT_LE(std::count_if(s.tracker.tracks().begin(), s.tracker.tracks().end(),
                              [&](const auto& o) { return o.id == tr.id; }),
                1);
  }
  EXPECT_EQ(ids.size(), 1u) << "only the real opponent's track is ever reported";
  Counters c;
  s.tracker.add_counters(c);
  EXPECT_EQ(count_of(c, "opponent_tracks_born"), 11u);  // the opponent's and ten clutter tracks, each a new id
  EXPECT_EQ(count_of(c, "opponent_tracks_confirmed"), 1u);
}

// Two tracks of one opponent: a teammate that believes itself 0.6 m behind where it is sees the
// opponent 0.6 m short of where the own robot sees it, and starts a second track (the own track
// hidden behind it from where the teammate believes it stands). As the teammate's error shrinks,
// its track moves onto the other, and when they are closer than a robot radius the younger goes,
// whether it is the one that moved or the one that stood still.
TEST(OpponentTracker, TwoTracksOfOneOpponentMergeIntoTheOlderWhicheverMoves) {
  const Vec2 opponent{2.0, 0.0};
  const Pose2 own{{0.0, 0.0}, 0.0};
  for (const bool teammate_first : {false, true}) {
    SCOPED_TRACE(teammate_first ? "the teammate's track is the older" : "the own track is the older");
    Scene s;
    const std::vector<Vec2> seen{to_frame(own, opponent)};  // noise-free: both robots stand at own
    const auto teammate_look = [&](TimeNs t, double error) { s.tracker.look(t, {{-error, 0.0}, 0.0}, seen, false); };
    for (int k = 0; k < 4; ++k) {
      const TimeNs t = k * kPeriod;
      if (teammate_first) teammate_look(t, 0.6);
      s.tracker.look(t, own, seen, true);
      if (!teammate_first) teammate_look(t, 0.6);
    }
    const std::vector<OpponentTrack> two = s.report(3 * kPeriod);
    ASSERT_EQ(two.size(), 2u);
    // Only the teammate looks now, its error shrinking to nothing: the other track stands still.
    // After every look, no two confirmed tracks are closer than a robot radius.
    for (int k = 4; k < 40; ++k) {
      teammate_look(k * kPeriod, std::max(0.0, 0.6 * (34 - k) / 30.0));
      const auto& tracks = s.tracker.tracks();
      for (std::size_t a = 0; a < tracks.size(); ++a) {
        for (std::size_t b = a + 1; b < tracks.size(); ++b) {
          if (tracks[a].confirmed && tracks[b].confirmed) {
            EXPECT_GE(norm(BallKf::position(tracks[a].filter.kf) - BallKf::position(tracks[b].filter.kf)), 0.25)
                << "look " << k;
          }
        }
      }
    }
    const std::vector<OpponentTrack> one = s.report(39 * kPeriod);
    ASSERT_EQ(one.size(), 1u);
    EXPECT_EQ(one[0].id, 1u);
    EXPECT_LT(norm(one[0].estimate.pose.p - opponent), 0.05);
  }
}

TEST(OpponentTracker, RegistryHasTheBuiltInsAndRefusesBadNames) {
  EXPECT_NE(find_component(opponent_trackers(), "gnn"), nullptr);
  EXPECT_NE(find_component(opponent_trackers(), "none"), nullptr);
  EXPECT_EQ(find_component(opponent_trackers(), "jpda"), nullptr);
  const auto nothing = [](const ComponentContext&, Rng&) -> std::unique_ptr<OpponentTracker> { return nullptr; };
  EXPECT_THROW(register_component(ComponentEntry<OpponentTracker>("gnn", "again", nothing)), InputError);
  EXPECT_THROW(register_component(ComponentEntry<OpponentTracker>("bad name", "x", nothing)), InputError);
  EXPECT_THROW(register_component(ComponentEntry<OpponentTracker>("no_factory", "x", {})), InputError);
  EstimatorParams p;
  p.opponents = "jpda";
  try {
    resolve_components(p);
    ADD_FAILURE() << "an unknown tracker was accepted";
  } catch (const std::exception& e) {
    EXPECT_NE(std::string(e.what()).find("estimators.opponents: 'jpda' is not allowed; allowed:"), std::string::npos)
        << e.what();
  }
}

}  // namespace
}  // namespace wmsim

namespace wmsim {
namespace {

TEST(OpponentTracker, WithoutOutOfSequenceHandlingLateSightingsLagTheTrack) {
  // The teammate alone sees the opponent, 210 ms late, while it moves at 2 m/s: taken as if made
  // now, its sightings put the track about 0.4 m behind; retrodicted, the track is predicted over
  // the lag.
  const auto error = [](LateSightings late) {
    Scene s;
    s.params.late = late;
    GnnOpponentTracker tracker(s.params, s.sensor, 0.25);
    const Pose2 self{{-4.0, 0.0}, 0.0}, mate{{2.0, 0.0}, kPi};
    const auto p = [](double t) { return Vec2{3.0, -2.0 + 2.0 * t}; };
    const TimeNs lag = 7 * kPeriod;
    for (int k = 0; k <= 60; ++k) {
      const TimeNs t = k * kPeriod;
      tracker.look(t, self, s.look_at(self, {p(to_seconds(t))}), true);
      if (k >= 7) tracker.look(t - lag, mate, s.look_at(mate, {p(to_seconds(t - lag))}), false);
    }
    std::vector<OpponentTrack> out;
    tracker.report(60 * kPeriod, true, true, out);
    EXPECT_EQ(out.size(), 1u);
    return out.empty() ? 1e9 : norm(out[0].estimate.pose.p - p(to_seconds(60 * kPeriod)));
  };
  const double retrodicted = error(LateSightings::retrodict), as_current = error(LateSightings::as_current);
  EXPECT_LT(retrodicted, 0.15);
  EXPECT_GT(as_current, 0.3);
}

}  // namespace
}  // namespace wmsim
