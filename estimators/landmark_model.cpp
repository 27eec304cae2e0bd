#include "estimators/landmark_model.hpp"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <limits>
#include <memory>
#include <mutex>
#include <vector>

#include "estimators/particles.hpp"

namespace wmsim {

namespace {

// Squares of the smallest and largest distance from point l to the axis-aligned box
// [x0, x1] x [y0, y1] (squares: the grid compares them, and a square root per pair made building
// the grid cost as much as seconds of filtering).
double min_dist_sq(double x0, double x1, double y0, double y1, Vec2 l) {
  const double dx = std::max({x0 - l.x, 0.0, l.x - x1});
  const double dy = std::max({y0 - l.y, 0.0, l.y - y1});
  return dx * dx + dy * dy;
}
double max_dist_sq(double x0, double x1, double y0, double y1, Vec2 l) {
  const double dx = std::max(std::abs(l.x - x0), std::abs(l.x - x1));
  const double dy = std::max(std::abs(l.y - y0), std::abs(l.y - y1));
  return dx * dx + dy * dy;
}

// The values of a sensor model's parameters, in their fields() order.
std::vector<double> parameter_values(const SensorModelParams& p) {
  std::vector<double> v;
  auto add = [&](const char*, const double& x, auto&&...) { v.push_back(x); };
  SensorModelParams::fields(p, add);
  return v;
}

bool same_bits(double a, double b) { return std::memcmp(&a, &b, sizeof a) == 0; }
bool same_bits(Vec2 a, Vec2 b) { return same_bits(a.x, b.x) && same_bits(a.y, b.y); }

}  // namespace

std::shared_ptr<const LandmarkModel> shared_landmark_model(const SensorModel& sensor_model,
                                                           const std::vector<Vec2>& landmarks_in_field,
                                                           Vec2 half_extent_walls) {
  static std::mutex mutex;
  static std::vector<std::weak_ptr<const LandmarkModel>> built;
  const std::vector<double> params = parameter_values(sensor_model.params());
  const auto same = [&](const LandmarkModel& m) {
    const std::vector<double> q = parameter_values(m.sensor_model().params());
    const auto& l = m.landmarks();
    return std::equal(params.begin(), params.end(), q.begin(), q.end(),
                      [](double a, double b) { return same_bits(a, b); }) &&
           same_bits(m.half_extent_walls(), half_extent_walls) &&
           std::equal(l.begin(), l.end(), landmarks_in_field.begin(), landmarks_in_field.end(),
                      [](Vec2 a, Vec2 b) { return same_bits(a, b); });
  };
  const std::lock_guard<std::mutex> lock(mutex);
  std::erase_if(built, [](const std::weak_ptr<const LandmarkModel>& w) { return w.expired(); });
  for (const auto& w : built) {
    if (auto m = w.lock(); m && same(*m)) return m;
  }
  auto m = std::make_shared<const LandmarkModel>(sensor_model, landmarks_in_field, half_extent_walls);
  built.push_back(m);
  return m;
}

LandmarkModel::LandmarkModel(const SensorModel& sensor_model, std::vector<Vec2> landmarks_in_field,
                             Vec2 half_extent_walls, double cell_size)
    : sensor_model_(sensor_model), landmarks_(std::move(landmarks_in_field)), half_extent_walls_(half_extent_walls) {
  for (const Vec2& l : landmarks_) {
    lx_.push_back(l.x);
    ly_.push_back(l.y);
  }
  const SensorModelParams& p = sensor_model.params();
  // Bound on the ratio of the two variances over all distances: monotone in r, so the limits at
  // r = 0 (ratio 1, the floor alone) and r -> infinity bound it.
  const double ka = p.vision_variance_along, kc = p.vision_variance_across;
  if (landmarks_.size() < 2 || ka <= 0.0 || kc <= 0.0) return;  // no grid: every landmark is tried
  const double ratio = std::max({1.0, ka / kc, kc / ka});
  const double margin = p.vision_range + 1.0;
  h_ = cell_size;
  inv_h_ = 1.0 / h_;
  x0_ = -half_extent_walls.x - margin;
  y0_ = -half_extent_walls.y - margin;
  nx_ = static_cast<int>(std::ceil(2.0 * (half_extent_walls.x + margin) * inv_h_));
  ny_ = static_cast<int>(std::ceil(2.0 * (half_extent_walls.y + margin) * inv_h_));
  cell_start_.reserve(static_cast<std::size_t>(nx_) * ny_ + 1);
  cell_start_.push_back(0);
  for (int i = 0; i < nx_; ++i) {
    for (int k = 0; k < ny_; ++k) {
      const double cx0 = x0_ + i * h_, cx1 = cx0 + h_, cy0 = y0_ + k * h_, cy1 = cy0 + h_;
      double d_max_sq = std::numeric_limits<double>::infinity();
      for (const Vec2& l : landmarks_) d_max_sq = std::min(d_max_sq, max_dist_sq(cx0, cx1, cy0, cy1, l));
      const double limit_sq = ratio * d_max_sq * (1.0 + 1e-9);
      for (std::uint32_t j = 0; j < landmarks_.size(); ++j) {
        if (min_dist_sq(cx0, cx1, cy0, cy1, landmarks_[j]) <= limit_sq) candidates_.push_back(j);
      }
      cell_start_.push_back(static_cast<std::uint32_t>(candidates_.size()));
    }
  }
}

void LandmarkFrame::observe(const LandmarkModel& map, const std::vector<Vec2>& observed_in_robot) {
  map_ = &map;
  obs_.clear();
  const SensorModel& sm = map.sensor_model();
  for (const Vec2& o : observed_in_robot) {
    const double r = norm(o);
    LandmarkModel::Observation ob{o.x, o.y, 1.0, 0.0, 1.0 / sm.variance_along(r), 1.0 / sm.variance_across(r)};
    if (r > 0.0) {
      ob.ux = o.x / r;
      ob.uy = o.y / r;
    }
    obs_.push_back(ob);
  }
  scratch_.resize(obs_.size());
}

double LandmarkModel::best_half_q(const Observation& o, double fx, double fy, double ufx, double ufy) const {
  const double gx = fx - x0_, gy = fy - y0_;
  double best = std::numeric_limits<double>::infinity();
  if (gx >= 0.0 && gx < nx_ * h_ && gy >= 0.0 && gy < ny_ * h_) {
    const std::size_t cell =
        static_cast<std::size_t>(gx * inv_h_) * static_cast<std::size_t>(ny_) + static_cast<std::size_t>(gy * inv_h_);
    for (std::uint32_t q = cell_start_[cell]; q < cell_start_[cell + 1]; ++q) {
      best = std::min(best, half_q(o, fx, fy, ufx, ufy, candidates_[q]));
    }
  } else {
    const std::uint32_t n_lm = static_cast<std::uint32_t>(landmarks_.size());
    for (std::uint32_t j = 0; j < n_lm; ++j) best = std::min(best, half_q(o, fx, fy, ufx, ufy, j));
  }
  return best;
}

double LandmarkFrame::log_likelihood(double x, double y, double c, double s) {
  if (obs_.empty() || map_->landmark_count() == 0) return 0.0;
  if (!map_->has_grid()) return log_likelihood_exhaustive(x, y, c, s);
  for (std::size_t k = 0; k < obs_.size(); ++k) {
    const LandmarkModel::Observation& o = obs_[k];
    // The observation and its line of sight in the field, for this particle.
    const double fx = x + c * o.ox - s * o.oy, fy = y + s * o.ox + c * o.oy;
    const double ufx = c * o.ux - s * o.uy, ufy = s * o.ux + c * o.uy;
    scratch_[k] = -map_->best_half_q(o, fx, fy, ufx, ufy);
  }
  return log_average();
}

void LandmarkFrame::log_likelihoods(const double* x, const double* y, const double* c, const double* s, std::size_t n,
                                    double* out) {
  if (obs_.empty() || map_->landmark_count() == 0) {
    for (std::size_t i = 0; i < n; ++i) out[i] = 0.0;
    return;
  }
  if (!map_->has_grid()) {
    for (std::size_t i = 0; i < n; ++i) out[i] = log_likelihood_exhaustive(x[i], y[i], c[i], s[i]);
    return;
  }
  const std::size_t m = obs_.size();
  batch_.resize(m * n);
  sums_.assign(n, 0.0);
  const LandmarkModel& map = *map_;
  for (std::size_t k = 0; k < m; ++k) {
    const LandmarkModel::Observation& o = obs_[k];
    double* v = batch_.data() + k * n;
    for (std::size_t i = 0; i < n; ++i) {
      const double fx = x[i] + c[i] * o.ox - s[i] * o.oy, fy = y[i] + s[i] * o.ox + c[i] * o.oy;
      const double ufx = c[i] * o.ux - s[i] * o.uy, ufy = s[i] * o.ux + c[i] * o.uy;
      v[i] = -map.best_half_q(o, fx, fy, ufx, ufy);
    }
    // Each particle's likelihoods are added in observation order, as log_average() adds them.
    double* sum = sums_.data();
    for (std::size_t i = 0; i < n; ++i) {
      const double e = exp_nonpositive(v[i]);
      sum[i] += e;
    }
  }
  const double count = static_cast<double>(m);
  for (std::size_t i = 0; i < n; ++i) {
    if (sums_[i] > 1e-300) {
      out[i] = std::log(sums_[i] / count);
    } else {
      // Every likelihood underflowed: the average in the log domain, as log_average() does.
      for (std::size_t k = 0; k < m; ++k) scratch_[k] = batch_[k * n + i];
      out[i] = log_mean_exp(scratch_.data(), m);
    }
  }
}

double LandmarkFrame::log_likelihood_exhaustive(double x, double y, double c, double s) {
  if (obs_.empty() || map_->landmark_count() == 0) return 0.0;
  const std::uint32_t n_lm = static_cast<std::uint32_t>(map_->landmark_count());
  for (std::size_t k = 0; k < obs_.size(); ++k) {
    const LandmarkModel::Observation& o = obs_[k];
    const double fx = x + c * o.ox - s * o.oy, fy = y + s * o.ox + c * o.oy;
    const double ufx = c * o.ux - s * o.uy, ufy = s * o.ux + c * o.uy;
    double best = std::numeric_limits<double>::infinity();
    for (std::uint32_t j = 0; j < n_lm; ++j) best = std::min(best, map_->half_q(o, fx, fy, ufx, ufy, j));
    scratch_[k] = -best;
  }
  return log_average();
}

double LandmarkFrame::log_average() const {
  // The likelihoods exp(scratch) lie in (0, 1], so their sum cannot overflow; only if all of them
  // underflow is the average redone in the log domain.
  const double sum = sum_exp_nonpositive(scratch_.data(), scratch_.size(), 0.0);
  if (!(sum > 1e-300)) return log_mean_exp(scratch_.data(), scratch_.size());
  return std::log(sum / static_cast<double>(scratch_.size()));
}

double LandmarkModel::mean_candidates() const {
  if (!has_grid()) return static_cast<double>(landmarks_.size());
  return static_cast<double>(candidates_.size()) / static_cast<double>(cell_start_.size() - 1);
}

}  // namespace wmsim
