#include "eval/evaluator.hpp"

#include <cmath>
#include <filesystem>
#include <limits>
#include <stdexcept>

#include "model/run_layout.hpp"
#include "eval/sketch.hpp"
#include "eval/metrics.hpp"

namespace wmsim {

Evaluator::Evaluator(EvaluatorOptions options)
    : options_(std::move(options)),
      inertia_per_mass_m2_(inertia_per_mass(options_.params, options_.robot_radius)),
      inside2_(chi_square_quantile(0.95, 2.0)),
      inside3_(chi_square_quantile(0.95, 3.0)),
      gospa_(options_.params.gospa.cutoff, options_.params.gospa.order, 2.0) {
  if (options_.robot_names.empty()) throw std::invalid_argument("Evaluator needs the robots' names");
  if (!(options_.nees_series_period > 0.0) || !std::isfinite(options_.nees_series_period)) {
    throw std::invalid_argument("Evaluator: nees_series_period must be positive");
  }
  if (!(inertia_per_mass_m2_ >= 0.0) || !std::isfinite(inertia_per_mass_m2_)) {
    throw std::invalid_argument("Evaluator: inertia_ratio and robot_radius must be finite and non-negative");
  }
  const std::size_t n = options_.robot_names.size();
  const std::size_t ticks = options_.expected_ticks;
  // Per tick: n self, n (n - 1) teammate and n ball samples of each quantity.
  for (auto q : {Quantity::pose, Quantity::twist}) {
    samples_.of(TargetKind::self, q).reserve(ticks * n);
    samples_.of(TargetKind::teammate, q).reserve(ticks * n * (n - 1));
  }
  for (auto q : {Quantity::position, Quantity::velocity}) samples_.of(TargetKind::ball, q).reserve(ticks * n);
  if (options_.opponents) {
    for (std::size_t i = kNumStatistics; i < kNumAllStatistics; ++i) samples_.series[i].reserve(ticks * n);
  }
  if (!options_.errors_csv_path.empty()) {
    errors_csv_ = std::make_unique<CsvWriter>(options_.errors_csv_path, run_layout::errors_columns());
  }
}

const std::string& Evaluator::name_of(RobotId id) const {
  if (id < 0 || static_cast<std::size_t>(id) >= options_.robot_names.size()) {
    throw std::out_of_range("Evaluator: robot id " + std::to_string(id) + " is not in the team");
  }
  return options_.robot_names[static_cast<std::size_t>(id)];
}

void Evaluator::record(TimeNs t, RobotId observer, std::string_view target, TargetKind kind, Quantity q, double error) {
  samples_.of(kind, q).push_back(static_cast<float>(error));
  if (errors_csv_) {
    errors_csv_->cell(to_seconds(t)).cell(name_of(observer)).cell(target).cell(quantity_name(q)).cell(error);
    errors_csv_->end_row();
  }
}

void Evaluator::check(TimeNs t, RobotId observer, std::string_view target, Quantity q, double error) const {
  if (finished_) throw std::logic_error("Evaluator: score after finish()");
  // Samples are kept as float32: an error beyond its range would become infinite there.
  if (!std::isfinite(error) || error > std::numeric_limits<float>::max()) {
    throw std::logic_error("non-finite " + std::string(quantity_name(q)) +
                           " error at t = " + format_number(to_seconds(t)) + " s: observer " + name_of(observer) +
                           ", target " + std::string(target) + " (a NaN, infinite or astronomically far estimate)");
  }
}

void Evaluator::score_robot(TimeNs t, RobotId observer, RobotId target, const Pose2& est, Vec2 v_est_in_field,
                            double omega_est, const Pose2& truth, Vec2 v_true_in_field, double omega_true) {
  name_of(observer);  // validates the id
  const bool self = observer == target;
  const std::string_view target_name = self ? std::string_view("self") : std::string_view(name_of(target));
  const TargetKind kind = self ? TargetKind::self : TargetKind::teammate;
  const double pose = pose_distance(est, truth, inertia_per_mass_m2_);
  const double twist = twist_distance(v_est_in_field, omega_est, v_true_in_field, omega_true, inertia_per_mass_m2_);
  // Both are checked before either is kept.
  check(t, observer, target_name, Quantity::pose, pose);
  check(t, observer, target_name, Quantity::twist, twist);
  record(t, observer, target_name, kind, Quantity::pose, pose);
  record(t, observer, target_name, kind, Quantity::twist, twist);
}

void Evaluator::score_ball(TimeNs t, RobotId observer, Vec2 p_est, Vec2 v_est, Vec2 p_true, Vec2 v_true) {
  name_of(observer);  // validates the id
  const double position = position_distance(p_est, p_true), velocity = velocity_distance(v_est, v_true);
  check(t, observer, "ball", Quantity::position, position);
  check(t, observer, "ball", Quantity::velocity, velocity);
  record(t, observer, "ball", TargetKind::ball, Quantity::position, position);
  record(t, observer, "ball", TargetKind::ball, Quantity::velocity, velocity);
}

void Evaluator::score_opponents(TimeNs t, RobotId observer, std::span<const Vec2> tracks, std::span<const Vec2> truth) {
  name_of(observer);  // validates the id
  for (const Vec2& p : tracks) check(t, observer, "opponents", Quantity::gospa, norm(p));
  const GospaScorer::Scores scores = gospa_.score(tracks, truth);
  const GospaParts& g = scores.gospa;
  const double ospa = scores.ospa;
  const std::pair<Quantity, double> values[] = {
      {Quantity::gospa, g.gospa},
      {Quantity::gospa_localization, g.localization},
      {Quantity::gospa_missed, g.missed},
      {Quantity::gospa_false, g.false_tracks},
      {Quantity::cardinality_error, g.cardinality_error},
      {Quantity::ospa, ospa},
  };
  for (const auto& [q, x] : values) check(t, observer, "opponents", q, x);
  for (const auto& [q, x] : values) record(t, observer, "opponents", TargetKind::opponents, q, x);
  if (g.assigned > 0) {
    check(t, observer, "opponents", Quantity::assigned_error, g.assigned_error);
    record(t, observer, "opponents", TargetKind::opponents, Quantity::assigned_error, g.assigned_error);
  }
}

bool Evaluator::series_sample(TimeNs t) {
  if (t == series_t_) return true;
  if (t < series_next_) return false;
  series_t_ = t;
  series_.times.push_back(to_seconds(t));
  for (NeesTrack& track : series_.tracks) track.nees.push_back(kNeesNotScored);
  const auto period = static_cast<TimeNs>(std::llround(options_.nees_series_period * 1e9));
  series_next_ = (t / period + 1) * period;
  return true;
}

void Evaluator::keep_nees(TimeNs t, NeesTarget target, RobotId observer, RobotId object, double nees) {
  nees_[static_cast<std::size_t>(target)].add(nees, nees_dof(target) == 3 ? inside3_ : inside2_);
  // Of the teammates, only the next robot's track (robot i of i + 1 mod n) is kept over time.
  const auto n = static_cast<RobotId>(options_.robot_names.size());
  if (target == NeesTarget::teammate_pose && object != (observer + 1) % n) return;
  if (!series_sample(t)) return;
  // A quadratic form of a positive-definite matrix is 0 or more; rounding may leave -1e-17.
  series_.tracks[series_.track(target, name_of(observer), name_of(object))].nees.back() = nees < 0.0 ? 0.0 : nees;
}

void Evaluator::score_robot_consistency(TimeNs t, RobotId observer, RobotId target, const Pose2& est,
                                        const Pose2& truth, const PoseCov& covariance) {
  name_of(observer);
  name_of(target);
  keep_nees(t, observer == target ? NeesTarget::self_pose : NeesTarget::teammate_pose, observer, target,
            nees_pose(est, truth, covariance));
}

void Evaluator::score_ball_consistency(TimeNs t, RobotId observer, Vec2 p_est, Vec2 v_est, Vec2 p_true, Vec2 v_true,
                                       const Cov2& position, const Cov2& velocity) {
  name_of(observer);
  keep_nees(t, NeesTarget::ball_position, observer, observer, nees2(p_est - p_true, position));
  keep_nees(t, NeesTarget::ball_velocity, observer, observer, nees2(v_est - v_true, velocity));
}

std::vector<SummaryRow> Evaluator::finish(const std::string& run_dir, std::string_view variant,
                                          std::string_view network) {
  if (finished_) throw std::logic_error("Evaluator: finish() called twice");
  finished_ = true;
  std::filesystem::create_directories(run_dir);
  const std::filesystem::path dir(run_dir);
  if (errors_csv_) errors_csv_->commit();
  if (options_.keep_samples) write_error_samples((dir / run_layout::kErrorsBin).string(), samples_);
  write_error_sketches((dir / run_layout::kErrorsSketch).string(), ErrorSketches::of(samples_));
  write_consistency_csv((dir / run_layout::kConsistency).string(), variant, network, nees_);
  write_nees_series_csv((dir / run_layout::kNeesSeries).string(), series_);
  // Last: the marker of a finished run.
  std::vector<SummaryRow> rows = summary_rows(variant, network, samples_);
  // Report slots: every observer at every scored period, for itself, each teammate, the ball and
  // the opponents as a set.
  const std::size_t n = options_.robot_names.size(), ticks = options_.expected_ticks;
  for (SummaryRow& r : rows) {
    r.report_times = ticks * (r.kind == TargetKind::teammate ? n * (n > 0 ? n - 1 : 0) : n);
  }
  write_summary_csv((dir / run_layout::kSummary).string(), rows);
  return rows;
}

}  // namespace wmsim
