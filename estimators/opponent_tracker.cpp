#include "estimators/opponent_tracker.hpp"

#include <Eigen/LU>
#include <algorithm>
#include <cmath>

#include "base/errors.hpp"
#include "model/variants.hpp"
#include "estimators/builtin_components.hpp"

namespace wmsim {

namespace {

// The ball filter's parameters as a track's: its q, velocity spread at birth and observer error
// (measurement_sigma is unused: every sighting brings its own R).
BallKfParams track_filter_params(const OpponentTrackerParams& p) {
  BallKfParams k;
  k.process_noise = p.process_noise;
  k.initial_velocity_sigma = p.initial_velocity_sigma;
  k.observer_variance = p.observer_variance;
  return k;
}

// A cost no gated pair reaches: pairs at it are not taken.
constexpr double kNoPair = 1e12;

}  // namespace

GnnOpponentTracker::GnnOpponentTracker(const OpponentTrackerParams& p, const SensorModelParams& sensor_model,
                                       double robot_radius)
    : p_(p),
      sensor_model_(sensor_model),
      robot_radius_(robot_radius),
      max_coast_ns_(seconds_to_ns(p.max_coast)),
      tentative_coast_ns_(seconds_to_ns(p.tentative_coast)),
      max_lag_ns_(seconds_to_ns(p.max_lag)),
      filter_(track_filter_params(p), p.max_lag) {
  tracks_.reserve(16);
  measurements_.reserve(16);
  current_.reserve(16);
  merged_.reserve(16);
  merge_moved_.reserve(16);
  gated_per_sighting_.reserve(16);
  cost_.reserve(256);
  track_to_sighting_.reserve(16);
  taken_.reserve(16);
}

bool GnnOpponentTracker::certain(const Eigen::Matrix2d& P) const {
  // The larger eigenvalue of the symmetric 2 x 2 position covariance.
  const double m = 0.5 * (P(0, 0) + P(1, 1)), d = 0.5 * (P(0, 0) - P(1, 1));
  return m + std::sqrt(d * d + P(0, 1) * P(0, 1)) < p_.miss_sigma * p_.miss_sigma;
}

void GnnOpponentTracker::predicted_at(const Track& k, TimeNs t, Vec2& p, Eigen::Matrix2d& P) const {
  const BallKf::State& s = k.filter.kf;
  const double dt = to_seconds(t - s.t);  // negative: retrodicted
  // The position block of F x and of F P F' + Q (BallKf::transition and BallKf::process_noise),
  // term by term in the order of the whole products: the same doubles for a quarter of the work.
  // F's rows 0 and 2 are (1, dt, 0, 0) and (0, 0, 1, dt); the zero terms stay, as in the
  // products, so a signed zero comes out as it would.
  const BallKf::Vector4& x = s.x;
  const BallKf::Matrix4& C = s.P;
  p = {x(0) + dt * x(1) + 0.0 * x(2) + 0.0 * x(3), 0.0 * x(0) + 0.0 * x(1) + x(2) + dt * x(3)};
  double a0[4], a2[4];  // rows 0 and 2 of F P
  for (int j = 0; j < 4; ++j) {
    a0[j] = C(0, j) + dt * C(1, j) + 0.0 * C(2, j) + 0.0 * C(3, j);
    a2[j] = 0.0 * C(0, j) + 0.0 * C(1, j) + C(2, j) + dt * C(3, j);
  }
  const auto row_times_ft = [dt](const double* a, int col) {  // (F P F')(row, col) for col 0 or 2
    return col == 0 ? a[0] + a[1] * dt + a[2] * 0.0 + a[3] * 0.0 : a[0] * 0.0 + a[1] * 0.0 + a[2] + a[3] * dt;
  };
  const double qpp = BallKf::noise_terms(p_.process_noise, dt).pp;  // Q(0, 0) = Q(2, 2); Q(0, 2) = Q(2, 0) = 0
  P << row_times_ft(a0, 0) + qpp, row_times_ft(a0, 2) + 0.0, row_times_ft(a2, 0) + 0.0, row_times_ft(a2, 2) + qpp;
}

bool GnnOpponentTracker::in_view(const Pose2& observer, double cos_t, double sin_t, Vec2 p, std::size_t skip) const {
  const Vec2 v = p - observer.p;  // to_frame(observer, p), its rotation's cosine and sine given
  if (!sensor_model_.in_view({cos_t * v.x - sin_t * v.y, sin_t * v.x + cos_t * v.y})) return false;
  // Hidden behind another track (the tracks' positions as they are: a look's time is close); only
  // the tracks near the line of sight are asked.
  const Vec2 a = observer.p;
  const SegmentBox near(a, p, robot_radius_);
  for (std::size_t j = 0; j < current_.size(); ++j) {
    const Vec2 c = current_[j];
    if (near.outside(c) || j == skip) continue;
    if (segment_blocked(a, p, c, robot_radius_)) return false;
  }
  return true;
}

void GnnOpponentTracker::look(TimeNs t, const Pose2& observer, const std::vector<Vec2>& sightings, bool own) {
  if (!own && !p_.use_teammates) return;
  if (own) {
    newest_ = has_own_ ? std::max(newest_, t) : t;
    has_own_ = true;
  }
  // Nothing to take and nothing to miss (a world without opponents, mostly): the look changes
  // nothing more.
  if (sightings.empty() && tracks_.empty()) return;
  // A look older than the lag limit behind the newest own look is no longer useful.
  if (has_own_ && newest_ - t > max_lag_ns_) {
    counters_.opponent_late_dropped += sightings.size();
    return;
  }
  // Without out-of-sequence handling a late look is taken as if it had been made at the newest
  // own look's time.
  if (p_.late == LateSightings::as_current && has_own_ && t < newest_) t = newest_;
  const SensorModel& sm = sensor_model_;
  measurements_.clear();
  // The observer's rotation, taken once: into the field for the sightings, and back (to_frame's,
  // of -theta) for the view test.
  const double cos_theta = std::cos(observer.theta), sin_theta = std::sin(observer.theta);
  const double view_c = std::cos(-observer.theta), view_s = std::sin(-observer.theta);
  for (const Vec2& s : sightings)
    measurements_.push_back(builtin::vision_sighting(sm, observer, cos_theta, sin_theta, s, p_.observer_variance));
  const int n_tracks = static_cast<int>(tracks_.size()), n_sightings = static_cast<int>(measurements_.size());
  counters_.opponent_sightings += measurements_.size();

  // Gated squared Mahalanobis distances, tracks x sightings.
  cost_.assign(static_cast<std::size_t>(n_tracks) * static_cast<std::size_t>(n_sightings), kNoPair);
  for (int i = 0; i < n_tracks; ++i) {
    Track& k = tracks_[static_cast<std::size_t>(i)];
    if (!k.gated_valid || k.gated_t != t) {
      predicted_at(k, t, k.gated_p, k.gated_P);
      k.gated_sure = certain(k.gated_P);
      k.gated_t = t;
      k.gated_valid = true;
    }
    const Eigen::Matrix2d& P = k.gated_P;
    // A pair is outside the gate when |nu|^2 >= 2 gate tr(P + R): the squared Mahalanobis distance
    // is at least |nu|^2 / tr(P + R) (the trace bounds the larger eigenvalue of the positive
    // definite P + R), so the computed one is at least twice the gate, far more than
    // its rounding. Those pairs skip the inverse; the others are computed as before.
    const double trace_P = P(0, 0) + P(1, 1);
    for (int j = 0; j < n_sightings; ++j) {
      const BallKf::VisionMeasurement& m = measurements_[static_cast<std::size_t>(j)];
      const Eigen::Vector2d nu(m.position_in_field.x - k.gated_p.x, m.position_in_field.y - k.gated_p.y);
      if (nu.x() * nu.x() + nu.y() * nu.y() >= 2.0 * p_.gate * (trace_P + m.R(0, 0) + m.R(1, 1))) continue;
      const double d2 = nu.dot((P + m.R).inverse() * nu);
      if (d2 < p_.gate) cost_[static_cast<std::size_t>(i * n_sightings + j)] = d2;
    }
  }
  current_.resize(tracks_.size());
  for (std::size_t i = 0; i < tracks_.size(); ++i) current_[i] = BallKf::position(tracks_[i].filter.kf);
  assign(n_tracks, n_sightings);
  taken_.assign(measurements_.size(), 0);

  for (int i = 0; i < n_tracks; ++i) {
    Track& k = tracks_[static_cast<std::size_t>(i)];
    int j = track_to_sighting_[static_cast<std::size_t>(i)];
    if (j >= 0 && cost_[static_cast<std::size_t>(i * n_sightings + j)] >= kNoPair) j = -1;
    const bool late = t < k.filter.kf.t;
    if (j >= 0) {
      taken_[static_cast<std::size_t>(j)] = 1;
      k.moved = true;
      k.gated_valid = false;
      const BallRetrodiction::Outcome o = filter_.take(k.filter, measurements_[static_cast<std::size_t>(j)], t);
      current_[static_cast<std::size_t>(i)] = BallKf::position(k.filter.kf);
      if (o == BallRetrodiction::Outcome::dropped) {
        ++counters_.opponent_late_dropped;
        continue;
      }
      if (late) ++counters_.opponent_late;
      k.last_update = std::max(k.last_update, t);
      k.misses = 0;
      if (!k.confirmed && t >= k.born) {
        ++k.looks;
        ++k.hits;
      }
    } else if (t >= k.born && k.gated_sure &&
               in_view(observer, view_c, view_s, k.gated_p, static_cast<std::size_t>(i))) {
      ++k.misses;
      if (!k.confirmed) ++k.looks;
    }
    if (!k.confirmed && k.hits >= p_.confirm_hits) {
      k.confirmed = true;
      ++counters_.opponent_tracks_confirmed;
    }
  }

  // Births: every sighting no track took.
  for (int j = 0; j < n_sightings; ++j) {
    if (taken_[static_cast<std::size_t>(j)]) continue;
    Track k;
    k.id = next_id_++;
    filter_.in_sequence(k.filter, measurements_[static_cast<std::size_t>(j)], t);
    k.born = k.last_update = t;
    k.looks = k.hits = 1;
    k.confirmed = k.hits >= p_.confirm_hits;
    ++counters_.opponent_tracks_born;
    if (k.confirmed) ++counters_.opponent_tracks_confirmed;
    tracks_.push_back(k);
  }
  manage(has_own_ ? newest_ : t);
}

void GnnOpponentTracker::assign(int n_tracks, int n_sightings) {
  track_to_sighting_.assign(static_cast<std::size_t>(n_tracks), -1);
  if (n_tracks == 0 || n_sightings == 0) return;
  // When no track gates more than one sighting and no sighting more than one track, the gated
  // pairs are disjoint and the solver's optimum takes every one of them: leaving one out costs
  // kNoPair, six orders of magnitude above any gated cost (the gate is at most 1e6) and far more above its rounding.
  // They are taken here, and the solver is asked only when two pairs compete.
  gated_per_sighting_.assign(static_cast<std::size_t>(n_sightings), 0);
  for (int i = 0; i < n_tracks; ++i) {
    const double* row = &cost_[static_cast<std::size_t>(i * n_sightings)];
    int gated = -1;
    for (int j = 0; j < n_sightings; ++j) {
      if (row[j] >= kNoPair) continue;
      if (gated >= 0 || gated_per_sighting_[static_cast<std::size_t>(j)]++ > 0) {
        solver_.solve(cost_.data(), n_tracks, n_sightings, track_to_sighting_.data());
        return;
      }
      gated = j;
    }
    track_to_sighting_[static_cast<std::size_t>(i)] = gated;
  }
}

void GnnOpponentTracker::manage(TimeNs now) {
  const TimeNs coast = max_coast_ns_, tentative_coast = tentative_coast_ns_;
  const auto dead = [&](const Track& k) {
    if (k.confirmed) return k.misses >= p_.delete_misses || now - k.last_update > coast;
    return k.looks >= p_.confirm_looks || now - k.last_update > tentative_coast;
  };
  tracks_.erase(std::remove_if(tracks_.begin(), tracks_.end(), dead), tracks_.end());
  // Two confirmed tracks closer than a robot radius follow one opponent: the younger goes (the ids
  // count up, so it is the later one of the two in the list), pairs taken in the list's order.
  //
  // After this check no two confirmed tracks are that close, and a track that has not moved since
  // (taken no sighting, not been born) is where it was: only pairs with a moved track can be
  // close now, so the others are not compared, and nothing is when no confirmed track moved.
  merge_moved_.clear();
  for (std::size_t i = 0; i < tracks_.size(); ++i)
    if (tracks_[i].confirmed && tracks_[i].moved) merge_moved_.push_back(i);
  if (merge_moved_.empty()) {
    for (Track& k : tracks_) k.moved = false;
    return;
  }
  const std::size_t n = tracks_.size();
  merged_.assign(n, 0);
  const auto position = [this](std::size_t i) { return BallKf::position(tracks_[i].filter.kf); };
  std::size_t first_moved_after = 0;  // into merge_moved_: the first moved track after a
  for (std::size_t a = 0; a < n; ++a) {
    if (!tracks_[a].confirmed) continue;
    const bool a_moved = first_moved_after < merge_moved_.size() && merge_moved_[first_moved_after] == a;
    if (a_moved) ++first_moved_after;
    if (merged_[a]) continue;
    const Vec2 p = position(a);
    if (a_moved) {
      for (std::size_t b = a + 1; b < n; ++b) {
        if (tracks_[b].confirmed && !merged_[b] && shorter_than(p - position(b), robot_radius_)) merged_[b] = 1;
      }
    } else {
      for (std::size_t m = first_moved_after; m < merge_moved_.size(); ++m) {
        const std::size_t b = merge_moved_[m];
        if (!merged_[b] && shorter_than(p - position(b), robot_radius_)) merged_[b] = 1;
      }
    }
  }
  // The merged tracks leave the list, the others keep their order.
  std::size_t write = 0;
  for (std::size_t i = 0; i < n; ++i) {
    if (merged_[i]) continue;
    tracks_[i].moved = false;
    if (write != i) tracks_[write] = std::move(tracks_[i]);
    ++write;
  }
  tracks_.resize(write);
}

void GnnOpponentTracker::report(TimeNs now, bool predict, bool with_covariance, std::vector<OpponentTrack>& out) const {
  out.clear();
  for (const Track& k : tracks_) {
    if (!k.confirmed) continue;
    BallKf::State s = k.filter.kf;
    if (predict && now > s.t) {
      const double dt = to_seconds(now - s.t);
      const BallKf::Matrix4 F = BallKf::transition(dt);
      s.x = F * s.x;
      s.P = F * s.P * F.transpose() + BallKf::process_noise(p_.process_noise, dt);
    }
    OpponentTrack o;
    o.id = k.id;
    o.estimate = builtin::from_kf(s, with_covariance);
    o.estimate.data_t = k.filter.kf.t;
    out.push_back(o);
  }
}

void GnnOpponentTracker::add_counters(Counters& c) const {
  add_count(c, "opponent_sightings", counters_.opponent_sightings);
  add_count(c, "opponent_late", counters_.opponent_late);
  add_count(c, "opponent_late_dropped", counters_.opponent_late_dropped);
  add_count(c, "opponent_tracks_born", counters_.opponent_tracks_born);
  add_count(c, "opponent_tracks_confirmed", counters_.opponent_tracks_confirmed);
}

// ---- The registry -------------------------------------------------------------------------------

namespace {

// Tracks nothing: a world model that ignores the opponents.
class NoOpponents final : public OpponentTracker {
 public:
  void look(TimeNs, const Pose2&, const std::vector<Vec2>&, bool) override {}
  void report(TimeNs, bool, bool, std::vector<OpponentTrack>& out) const override { out.clear(); }
};

}  // namespace

namespace builtin {

extern const BuiltinComponent<OpponentTracker> kGnnOpponents{
    "gnn",
    "constant-velocity Kalman tracks, global nearest-neighbour assignment, M-of-N confirmation, retrodicted late "
    "sightings",
    [](const ComponentContext& c, Rng&) -> std::unique_ptr<OpponentTracker> {
      return std::make_unique<GnnOpponentTracker>(c.params.opponent_tracker, c.params.sensor_model,
                                                  c.setup.robot_radius);
    },
    nullptr, ""};
extern const BuiltinComponent<OpponentTracker> kNoOpponents{
    "none", "tracks no opponents",
    [](const ComponentContext&, Rng&) -> std::unique_ptr<OpponentTracker> { return std::make_unique<NoOpponents>(); },
    nullptr, ""};

}  // namespace builtin

}  // namespace wmsim
