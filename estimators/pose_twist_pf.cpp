#include "estimators/pose_twist_pf.hpp"

#include <algorithm>
#include <array>
#include <bit>
#include <cmath>
#include <limits>
#include <sstream>

#include "base/errors.hpp"

namespace wmsim {

// ---- KLD-sampling -------------------------------------------------------------------------------

double kld_sample_bound(std::size_t k, double epsilon, double z) {
  if (k <= 1) return 0.0;
  const double km1 = static_cast<double>(k - 1);
  const double c = 2.0 / (9.0 * km1);
  const double x = 1.0 - c + std::sqrt(c) * z;
  return km1 / (2.0 * epsilon) * x * x * x;
}

std::size_t kld_particle_count(std::size_t k, const KldParams& p, double z) {
  const double lo = p.min_particles, hi = p.max_particles;
  if (k <= 1) return static_cast<std::size_t>(lo);
  const double n = std::ceil(kld_sample_bound(k, p.error, z));
  return static_cast<std::size_t>(std::clamp(n, lo, hi));  // NaN cannot occur: error > 0
}

void check_kld(const KldParams& p, const std::string& key) {
  if (p.max_particles < p.min_particles) {
    std::ostringstream os;
    os << key << ".max_particles: " << p.max_particles << " must be at least min_particles (" << p.min_particles << ")";
    throw InputError(os.str());
  }
}

double standard_normal_quantile(double p) {
  // Phi(z) = erfc(-z / sqrt 2) / 2 increases with z: bisect until the interval stops shrinking.
  double lo = -40.0, hi = 40.0;
  for (int i = 0; i < 200; ++i) {
    const double mid = 0.5 * (lo + hi);
    if (mid <= lo || mid >= hi) break;
    (0.5 * std::erfc(-mid / std::sqrt(2.0)) < p ? lo : hi) = mid;
  }
  return 0.5 * (lo + hi);
}

void BinSet::reserve(std::size_t max_bins) {
  const std::size_t n = std::bit_ceil(std::max<std::size_t>(2 * max_bins, 2));
  keys_.assign(n, 0);
  stamp_.assign(n, 0);
  mask_ = n - 1;
  generation_ = 1;
  size_ = 0;
}

void BinSet::clear() {
  size_ = 0;
  if (++generation_ == 0) {  // wrapped: stamps of 2^32 resamplings ago would look current
    std::fill(stamp_.begin(), stamp_.end(), 0u);
    generation_ = 1;
  }
}

bool BinSet::insert(std::int64_t ix, std::int64_t iy, std::int64_t itheta) {
  constexpr std::uint64_t kBits = 21, kMask = (std::uint64_t{1} << kBits) - 1;
  const std::uint64_t key = ((static_cast<std::uint64_t>(ix) & kMask) << (2 * kBits)) |
                            ((static_cast<std::uint64_t>(iy) & kMask) << kBits) |
                            (static_cast<std::uint64_t>(itheta) & kMask);
  // splitmix64's finalizer spreads neighbouring bins over the table.
  std::uint64_t h = key;
  h = (h ^ (h >> 30)) * 0xbf58476d1ce4e5b9ull;
  h = (h ^ (h >> 27)) * 0x94d049bb133111ebull;
  h ^= h >> 31;
  std::size_t i = static_cast<std::size_t>(h) & mask_;
  while (stamp_[i] == generation_) {
    if (keys_[i] == key) return false;
    i = (i + 1) & mask_;
  }
  stamp_[i] = generation_;
  keys_[i] = key;
  ++size_;
  return true;
}

namespace {

// floor(v * inv) as an integer, saturated (and 0 for NaN) so that the conversion is defined.
std::int64_t bin_index(double v, double inv) {
  const double f = std::floor(v * inv);
  if (!(f == f)) return 0;
  return static_cast<std::int64_t>(std::clamp(f, -1e15, 1e15));
}

}  // namespace

// ---- The filter ---------------------------------------------------------------------------------

PoseTwistPf::PoseTwistPf(const PoseTwistPfParams& p, const SensorModel& sensor_model, const LandmarkModel& landmarks,
                         Vec2 bounds, bool kld)
    : p_(p), kld_(kld), sensor_model_(sensor_model), landmarks_(&landmarks), bounds_(bounds) {
  if (!kld_) {
    scratch_.resize(static_cast<std::size_t>(p.particles));
    return;
  }
  check_kld(p.kld, "pose_twist_pf.kld");
  const std::size_t max = static_cast<std::size_t>(p.kld.max_particles);
  scratch_.resize(max);
  bins_.reserve(max);
  kld_z_ = standard_normal_quantile(p.kld.quantile);
}

void PoseTwistPf::initialize(State& s, const Pose2& pose, TimeNs t, Rng& rng) const {
  const std::size_t n = static_cast<std::size_t>(kld_ ? p_.kld.max_particles : p_.particles);
  for (auto* v : {&s.x, &s.y, &s.theta, &s.cos_theta, &s.sin_theta, &s.vx, &s.vy, &s.omega}) v->resize(n);
  for (std::size_t i = 0; i < n; ++i) {
    draw_pose(s, i, rng, pose, p_.initial_sigma_xy, p_.initial_sigma_theta);
    draw_twist(s, i, rng, Twist2{}, p_.initial_sigma_v, p_.initial_sigma_omega);
  }
  s.recovery = {};
  s.estimate = {pose, {}, t};
  s.initialized = true;
}

void PoseTwistPf::update(State& s, const SensorFrame& frame, Rng& rng) {
  const std::size_t n = s.x.size();
  const double dt = std::max(0.0, to_seconds(frame.t - s.estimate.t));
  const double sv = p_.linear_acceleration_sigma * std::sqrt(dt);
  const double sw = p_.angular_acceleration_sigma * std::sqrt(dt);
  const OdometryVariance odo_var = sensor_model_.odometry_variance(frame.odometry);
  frame_.observe(*landmarks_, frame.landmarks);
  double* log_w = scratch_.log_w.data();
  if (kld_) {
    // The spares hold the cloud of the resampling before the last, which may have been smaller.
    for (auto& v : scratch_.spare) v.resize(n);
  }

  // Motion: perturb the twist, then hold it for dt; the displacements are kept for the odometry.
  double* dx = scratch_.spare[0].data();
  double* dy = scratch_.spare[1].data();
  double* dth = scratch_.spare[2].data();
  for (std::size_t i = 0; i < n; ++i) {
    const Pose2 delta = propagate_pose_twist(s.x[i], s.y[i], s.theta[i], s.cos_theta[i], s.sin_theta[i], s.vx[i],
                                             s.vy[i], s.omega[i], dt, sv, sw, rng);
    dx[i] = delta.p.x;
    dy[i] = delta.p.y;
    dth[i] = delta.theta;
  }
  // Measurement: landmarks and compass at the new pose, odometry against the displacement.
  weigh_cloud(frame_, s, n, bounds_, p_.alpha, log_w, scratch_.aux.data(), [&](std::size_t i, double ln) {
    const double ln_compass = sensor_model_.compass_log_likelihood(s.theta[i], frame.compass);
    const double ln_odometry = sensor_model_.odometry_log_likelihood({{dx[i], dy[i]}, dth[i]}, frame.odometry, odo_var);
    return ln + p_.beta * ln_compass + p_.gamma * ln_odometry;
  });
  double* w = scratch_.w.data();
  normalize_log_weights(log_w, n, w);

  // One pass for all the means; the heading's is the direction of the mean unit vector.
  const auto m = weighted_means<7>(
      {s.x.data(), s.y.data(), s.cos_theta.data(), s.sin_theta.data(), s.vx.data(), s.vy.data(), s.omega.data()}, w, n);
  const Pose2 mean_pose{{m[0], m[1]}, std::atan2(m[3], m[2])};
  const Twist2 mean_twist{{m[4], m[5]}, m[6]};
  s.estimate = {mean_pose, mean_twist, frame.t};

  // Recovery follows the average landmark factor alone: it is what reveals a wrong position, and
  // its scale does not change with speed the way the odometry factor's does. No landmark seen:
  // nothing to follow.
  const double prob = frame_.observation_count() > 0
                          ? update_recovery(s.recovery, p_.recovery, log_mean_exp(scratch_.aux.data(), n))
                          : 0.0;
  if (kld_) {
    const std::size_t m = kld_resample(s, n, rng);
    inject_recovery(s, m, rng, prob, p_.recovery, mean_pose, mean_twist);
    return;
  }
  systematic_resample(w, n, rng.uniform(), scratch_.idx.data());
  scratch_.gather<8>({&s.x, &s.y, &s.theta, &s.cos_theta, &s.sin_theta, &s.vx, &s.vy, &s.omega});
  inject_recovery(s, n, rng, prob, p_.recovery, mean_pose, mean_twist);
}

std::size_t PoseTwistPf::kld_resample(State& s, std::size_t n, Rng& rng) {
  // The cumulative weights, in the landmark factors' array (recovery has used them).
  const double* w = scratch_.w.data();
  double* cum = scratch_.aux.data();
  double total = 0.0;
  for (std::size_t i = 0; i < n; ++i) cum[i] = total += w[i];

  // Draw one particle at a time (multinomial: the first whose cumulative weight exceeds u, so one
  // of weight zero never), add its bin, and stop at the bound for the bins occupied so far.
  const KldParams& kp = p_.kld;
  const std::size_t max = static_cast<std::size_t>(kp.max_particles);
  const double inv_xy = 1.0 / kp.bin_xy, inv_theta = 1.0 / kp.bin_theta;
  std::uint32_t* idx = scratch_.idx.data();
  bins_.clear();
  std::size_t limit = kld_particle_count(0, kp, kld_z_), m = 0;
  while (m < max) {
    const double u = rng.uniform() * total;
    std::size_t j = static_cast<std::size_t>(std::upper_bound(cum, cum + n, u) - cum);
    if (j >= n) j = n - 1;  // u at the rounded top of the sum
    idx[m++] = static_cast<std::uint32_t>(j);
    if (bins_.insert(bin_index(s.x[j], inv_xy), bin_index(s.y[j], inv_xy), bin_index(s.theta[j], inv_theta)))
      limit = kld_particle_count(bins_.size(), kp, kld_z_);
    if (m >= limit) break;
  }

  // The copy into the spares, swapped in. Every array has capacity for max_particles (initialize
  // and the constructor sized them so, swaps only exchange them), so the resizes never allocate.
  const std::array<std::vector<double>*, 8> cloud{&s.x,         &s.y,  &s.theta, &s.cos_theta,
                                                  &s.sin_theta, &s.vx, &s.vy,    &s.omega};
  for (std::size_t k = 0; k < cloud.size(); ++k) {
    std::vector<double>& to = scratch_.spare[k];
    to.resize(m);
    const double* from = cloud[k]->data();
    for (std::size_t i = 0; i < m; ++i) to[i] = from[idx[i]];
    cloud[k]->swap(to);
  }
  return m;
}

}  // namespace wmsim
