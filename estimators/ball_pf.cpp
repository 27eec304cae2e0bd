#include "estimators/ball_pf.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace wmsim {

namespace {

// Folds a coordinate back into [-b, b] as walls at -b and b reflect it, as often as it takes (a
// long prediction may cross the field several times); each reflection reverses the velocity.
inline void reflect(double& p, double& v, double b) {
  if (p >= -b && p <= b) return;
  double y = std::fmod(p + b, 4.0 * b);
  if (y < 0.0) y += 4.0 * b;
  if (y > 2.0 * b) {
    p = 3.0 * b - y;
    v = -v;
  } else {
    p = y - b;
  }
}

// The estimate: the weighted means of the particles.
void set_estimate(BallPf::State& s, const double* w) {
  const auto m = weighted_means<4>({s.x.data(), s.y.data(), s.vx.data(), s.vy.data()}, w, s.x.size());
  s.position = {m[0], m[1]};
  s.velocity = {m[2], m[3]};
}

}  // namespace

BallPf::BallPf(const BallPfParams& p, const SensorModel& sensor_model, Vec2 bounds)
    : p_(p),
      sensor_model_(sensor_model),
      bounds_(bounds),
      log_unseen_inside_(p.unseen_inside_weight > 0.0 ? std::log(p.unseen_inside_weight)
                                                      : -std::numeric_limits<double>::infinity()) {
  scratch_.resize(static_cast<std::size_t>(p.particles));
}

void BallPf::initialize(State& s, const Measurement& m, TimeNs t, Rng& rng) const {
  const std::size_t n = static_cast<std::size_t>(p_.particles);
  for (auto* v : {&s.x, &s.y, &s.vx, &s.vy}) v->resize(n);
  // Positions drawn from the vision noise around the sighting (docs/thesis.md §2), in the observer's frame.
  const Vec2 rel = m.ball_in_observer;
  const double r = norm(rel);
  const Vec2 u = r > 0.0 ? rel / r : Vec2{1.0, 0.0}, nrm{-u.y, u.x};
  const double sa = std::sqrt(sensor_model_.variance_along(r) + p_.observer_variance);
  const double sc = std::sqrt(sensor_model_.variance_across(r) + p_.observer_variance);
  for (std::size_t i = 0; i < n; ++i) {
    const Vec2 q = to_parent(m.observer, rel + (sa * standard_normal(rng)) * u + (sc * standard_normal(rng)) * nrm);
    s.x[i] = std::clamp(q.x, -bounds_.x, bounds_.x);
    s.y[i] = std::clamp(q.y, -bounds_.y, bounds_.y);
    s.vx[i] = p_.initial_velocity_sigma * standard_normal(rng);
    s.vy[i] = p_.initial_velocity_sigma * standard_normal(rng);
  }
  s.recovery = {};
  s.position = to_parent(m.observer, rel);
  s.velocity = {};
  s.t = t;
  s.initialized = true;
}

void BallPf::predict(State& s, TimeNs t, Rng& rng) const {
  const double dt = to_seconds(t - s.t);
  s.t = t;
  if (dt <= 0.0 || !s.initialized) return;
  const double sv = std::sqrt(p_.process_noise * dt);
  const std::size_t n = s.x.size();
  for (std::size_t i = 0; i < n; ++i) {
    s.vx[i] += sv * standard_normal(rng);
    s.vy[i] += sv * standard_normal(rng);
    s.x[i] += s.vx[i] * dt;
    s.y[i] += s.vy[i] * dt;
    // The walls reflect the ball (docs/thesis.md §1).
    reflect(s.x[i], s.vx[i], bounds_.x);
    reflect(s.y[i], s.vy[i], bounds_.y);
  }
}

void BallPf::apply(State& s, const Measurement& m, TimeNs t, Rng& rng) {
  if (!s.initialized) {
    if (m.seen) {
      initialize(s, m, t, rng);
    } else {
      s.t = t;
    }
    return;
  }
  predict(s, t, rng);
  const std::size_t n = s.x.size();
  double* log_w = scratch_.log_w.data();
  const double c = std::cos(m.observer.theta), sn = std::sin(m.observer.theta);
  const double ox = m.observer.p.x, oy = m.observer.p.y;

  if (!m.seen) {
    // Optional data: the ball was not seen, so it is less likely where the observer could see it.
    bool any_inside = false, any_outside = false;
    for (std::size_t i = 0; i < n; ++i) {
      const double dx = s.x[i] - ox, dy = s.y[i] - oy;
      const Vec2 rel{c * dx + sn * dy, -sn * dx + c * dy};
      bool inside = sensor_model_.in_view(rel);
      for (std::size_t k = 0; inside && k < m.occluders.size(); ++k) {
        if (segment_blocked(m.observer.p, {s.x[i], s.y[i]}, m.occluders[k], m.occluder_radius)) inside = false;
      }
      log_w[i] = inside ? log_unseen_inside_ : 0.0;
      any_inside |= inside;
      any_outside |= !inside;
    }
    // All on one side: the weights are equal and the particles stay as they are.
    if (!(any_inside && any_outside)) {
      s.position = {weighted_mean(s.x.data(), nullptr, n), weighted_mean(s.y.data(), nullptr, n)};
      s.velocity = {weighted_mean(s.vx.data(), nullptr, n), weighted_mean(s.vy.data(), nullptr, n)};
    } else {
      normalize_log_weights(log_w, n, scratch_.w.data());
      set_estimate(s, scratch_.w.data());
      resample(s, rng);
    }
    return;
  }

  const Vec2 z = m.ball_in_observer;
  const double extra = p_.observer_variance;
  double best = -std::numeric_limits<double>::infinity();
  for (std::size_t i = 0; i < n; ++i) {
    // The particle relative to the observer: the exact vision noise at its distance.
    const double dx = s.x[i] - ox, dy = s.y[i] - oy;
    log_w[i] = sensor_model_.vision_log_likelihood({c * dx + sn * dy, -sn * dx + c * dy}, z, extra);
    best = std::max(best, log_w[i]);
  }
  // No particle near the sighting: the ball was lost (a bounce, a long gap); start again there.
  if (best < p_.restart_log_likelihood) {
    const RecoveryState kept = s.recovery;
    initialize(s, m, t, rng);
    s.recovery = kept;
    return;
  }
  const double log_w_avg = normalize_log_weights(log_w, n, scratch_.w.data());
  const double prob = update_recovery(s.recovery, p_.recovery, log_w_avg);
  const double* w = scratch_.w.data();
  set_estimate(s, w);
  resample(s, rng);
  if (prob > 0.0) {
    const RecoveryParams& rp = p_.recovery;
    for (std::size_t i = 0; i < n; ++i) {
      if (!rng.bernoulli(prob)) continue;
      s.x[i] = std::clamp(gaussian(rng, s.position.x, rp.sigma_xy), -bounds_.x, bounds_.x);
      s.y[i] = std::clamp(gaussian(rng, s.position.y, rp.sigma_xy), -bounds_.y, bounds_.y);
      s.vx[i] = gaussian(rng, s.velocity.x, rp.sigma_v);
      s.vy[i] = gaussian(rng, s.velocity.y, rp.sigma_v);
    }
  }
}

void BallPf::resample(State& s, Rng& rng) {
  const std::size_t n = s.x.size();
  systematic_resample(scratch_.w.data(), n, rng.uniform(), scratch_.idx.data());
  scratch_.gather<4>({&s.x, &s.y, &s.vx, &s.vy});
}

}  // namespace wmsim
