#pragma once
// The landmark measurement model of thesis algorithm III.1 (docs/thesis.md §4.1): landmarks are unlabeled,
// so each observation takes its best likelihood over all map landmarks; the likelihoods are
// averaged over the observations and the log taken.
//
// Two things keep it cheap enough to run for every particle of every period:
// - an observation's variances are taken at its observed distance and its axes along its observed
//   direction, the same for every particle and landmark (at 4 m the observed distance is within
//   about 3 % of the true one), so one pair costs a few multiplications;
// - a grid over the field lists, per cell, the only landmarks that can be the best match for an
//   observation falling in that cell. The list is exact: with the variance ratio
//   k = max(var_along / var_across, var_across / var_along), a landmark whose distance to the
//   cell exceeds sqrt(k) times the smallest possible distance to the nearest landmark can never
//   have the best likelihood.

#include <cmath>
#include <cstdint>
#include <limits>
#include <memory>
#include <vector>

#include "base/geometry.hpp"
#include "estimators/sensor_model.hpp"

namespace wmsim {

// The map: the landmarks and the grid, fixed for the match and shared (const) by the filters of
// a world model.
class LandmarkModel {
 public:
  // `landmarks_in_field`: the map. The grid covers the walled area (half extents
  // `half_extent_walls`) plus the vision range on every side; outside it every landmark is tried.
  LandmarkModel(const SensorModel& sensor_model, std::vector<Vec2> landmarks_in_field, Vec2 half_extent_walls,
                double cell_size = 0.25);

  bool has_grid() const { return !cell_start_.empty(); }
  // Average number of candidate landmarks per grid cell (a measure of the saving).
  double mean_candidates() const;
  std::size_t landmark_count() const { return landmarks_.size(); }
  const std::vector<Vec2>& landmarks() const { return landmarks_; }  ///< in the field
  const SensorModel& sensor_model() const { return sensor_model_; }
  Vec2 half_extent_walls() const { return half_extent_walls_; }

  // One observation of a frame, with its variances at its observed distance.
  struct Observation {
    double ox, oy;          ///< in the robot frame
    double ux, uy;          ///< unit line of sight, robot frame
    double inv_va, inv_vc;  ///< 1 / variance along and across
  };
  // 0.5 * Mahalanobis distance of landmark j from an observation seen at (fx, fy) along (ufx, ufy).
  double half_q(const Observation& o, double fx, double fy, double ufx, double ufy, std::uint32_t j) const {
    const double dx = lx_[j] - fx, dy = ly_[j] - fy;
    const double a = dx * ufx + dy * ufy;
    const double b = ufx * dy - ufy * dx;
    return 0.5 * (a * a * o.inv_va + b * b * o.inv_vc);
  }
  // Smallest half_q over the landmarks that can be the best match for an observation at (fx, fy).
  double best_half_q(const Observation& o, double fx, double fy, double ufx, double ufy) const;

 private:
  SensorModel sensor_model_;
  std::vector<Vec2> landmarks_;
  Vec2 half_extent_walls_;
  std::vector<double> lx_, ly_;
  // Grid: cell (i, k) at x0 + i h, y0 + k h; candidates of cell c are
  // candidates_[cell_start_[c] .. cell_start_[c + 1]).
  double x0_ = 0, y0_ = 0, h_ = 1, inv_h_ = 1;
  int nx_ = 0, ny_ = 0;
  std::vector<std::uint32_t> cell_start_;
  std::vector<std::uint32_t> candidates_;
};

// The map of these inputs, one for every world model that asks while any holds it: the robots of
// a run share their field, so it is built once a run (with 11 robots it was a tenth of a 10 s
// run's work). Safe to call from several threads.
std::shared_ptr<const LandmarkModel> shared_landmark_model(const SensorModel& sensor_model,
                                                           const std::vector<Vec2>& landmarks_in_field,
                                                           Vec2 half_extent_walls);

// One frame's observations against the map, and the scratch of weighing particles with them:
// owned by one filter, allocation-free once sized.
class LandmarkFrame {
 public:
  // Observations of the current frame (robot frame) against `map`, which must outlive the frame.
  void observe(const LandmarkModel& map, const std::vector<Vec2>& observed_in_robot);
  std::size_t observation_count() const { return obs_.size(); }

  // ln_vision of algorithm III.1 for a robot at (x, y) with heading cos c, sin s; 0 when nothing
  // was observed.
  double log_likelihood(double x, double y, double c, double s);

  // The same for n particles at once, into out[0..n): the same values bit for bit, computed one
  // observation at a time across the particles (the transforms and the exponentials vectorize).
  void log_likelihoods(const double* x, const double* y, const double* c, const double* s, std::size_t n, double* out);

  // The same without the grid (every landmark tried): the reference for tests.
  double log_likelihood_exhaustive(double x, double y, double c, double s);

 private:
  // log of the mean of exp(scratch_): algorithm III.1's average over the observations.
  double log_average() const;

  const LandmarkModel* map_ = nullptr;
  std::vector<LandmarkModel::Observation> obs_;
  std::vector<double> scratch_;  ///< per-observation log-likelihoods of one particle
  std::vector<double> batch_;    ///< log_likelihoods(): observation k of particle i at k * n + i
  std::vector<double> sums_;     ///< log_likelihoods(): each particle's sum of likelihoods
};

// The measurement step both localization filters share (thesis algorithm III.1), over a cloud with
// arrays x, y, cos_theta and sin_theta: landmark_factor[i] = alpha * ln_vision of particle i, and
// log_w[i] = more(i, landmark_factor[i]), where `more` adds the filter's other factors to that
// partial sum. A particle off the field (|x| > bounds.x or |y| > bounds.y) gets -infinity in both.
template <class Cloud, class More>
void weigh_cloud(LandmarkFrame& landmarks, const Cloud& s, std::size_t n, Vec2 bounds, double alpha, double* log_w,
                 double* landmark_factor, More&& more) {
  landmarks.log_likelihoods(s.x.data(), s.y.data(), s.cos_theta.data(), s.sin_theta.data(), n, landmark_factor);
  for (std::size_t i = 0; i < n; ++i) {
    if (std::abs(s.x[i]) > bounds.x || std::abs(s.y[i]) > bounds.y) {
      log_w[i] = landmark_factor[i] = -std::numeric_limits<double>::infinity();
      continue;
    }
    landmark_factor[i] *= alpha;
    log_w[i] = more(i, landmark_factor[i]);
  }
}

}  // namespace wmsim
