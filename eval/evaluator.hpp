#pragma once
// The evaluator of one run (docs/thesis.md §6): scores every world model's reported estimates against
// ground truth every reporting period and writes the run's error files.
//
// Files, in the order finish() writes them (each complete before the next, each renamed into
// place when whole): errors.csv (only when asked for; rows are written during the run), errors.bin
// (every sample, see eval/samples.hpp; only when keep_samples), errors.sketch (the samples'
// quantile sketches, eval/sketch.hpp), consistency.csv and nees.csv (eval/consistency.hpp), summary.csv LAST: its
// presence marks the run finished.
//
// Non-finite errors: an estimate (or truth) with NaN or infinite components cannot be scored and
// would poison the statistics, so score_* throws std::logic_error naming the time, observer,
// target and quantity. That is an internal error: the run fails (exit status 1) and, since
// summary.csv is never written, a sweep sees the run as unfinished.

#include <memory>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "base/csv.hpp"
#include "base/geometry.hpp"
#include "wmsim/types.hpp"
#include "model/params.hpp"
#include "eval/consistency.hpp"
#include "eval/gospa.hpp"
#include "eval/samples.hpp"

namespace wmsim {

struct EvaluatorOptions {
  std::vector<std::string> robot_names;  ///< the team, indexed by RobotId; names appear in errors.csv
  double robot_radius = 0.25;            ///< m: I/M = inertia_ratio * radius^2 (docs/thesis.md §6)
  EvaluationParams params;
  std::string errors_csv_path;      ///< where to write errors.csv; empty: not written
  std::size_t expected_ticks = 0;   ///< scored periods of the run: the report slots (coverage) and reserved storage
  bool keep_samples = true;         ///< write errors.bin (every sample); errors.sketch is always written
  bool opponents = false;           ///< the run has opponents: reserve their samples
  double nees_series_period = 1.0;  ///< s between the times of nees.csv (nees_series_period of the duration)
};

class Evaluator {
 public:
  explicit Evaluator(EvaluatorOptions options);

  // Own pose and twist when target == observer ("self"), else a teammate's. Linear velocities
  // are in the field frame.
  void score_robot(TimeNs t, RobotId observer, RobotId target, const Pose2& est, Vec2 v_est_in_field, double omega_est,
                   const Pose2& truth, Vec2 v_true_in_field, double omega_true);
  // The observer's ball estimate: position and velocity in the field frame.
  void score_ball(TimeNs t, RobotId observer, Vec2 p_est, Vec2 v_est, Vec2 p_true, Vec2 v_true);

  // The observer's opponent tracks against the true opponents, as sets (eval/gospa.hpp): GOSPA
  // (c and p of the scenario's evaluation.gospa, by default 1 m and 2; alpha = 2) and its parts,
  // the cardinality error and OSPA (the same c and p), target "opponents" in errors.csv.
  void score_opponents(TimeNs t, RobotId observer, std::span<const Vec2> tracks, std::span<const Vec2> truth);

  // The NEES of an estimate's reported covariance (eval/consistency.hpp): a robot's pose (own when
  // target == observer) with its whole 3 x 3 covariance; the observer's ball position
  // and velocity with theirs. Summed for consistency.csv and, at the first report time of each
  // second, kept for nees.csv (NeesSeries).
  void score_robot_consistency(TimeNs t, RobotId observer, RobotId target, const Pose2& est, const Pose2& truth,
                               const PoseCov& covariance);
  void score_ball_consistency(TimeNs t, RobotId observer, Vec2 p_est, Vec2 v_est, Vec2 p_true, Vec2 v_true,
                              const Cov2& position, const Cov2& velocity);

  // Writes errors.csv (if asked for), errors.bin (if kept), errors.sketch, consistency.csv, nees.csv,
  // then summary.csv into run_dir (created if needed), and returns summary.csv's rows. Call once, after
  // the last score.
  std::vector<SummaryRow> finish(const std::string& run_dir, std::string_view variant, std::string_view network);

  const ErrorSamples& samples() const { return samples_; }
  const NeesTable& consistency() const { return nees_; }
  const NeesSeries& nees_series() const { return series_; }
  double inertia_per_mass_m2() const { return inertia_per_mass_m2_; }

 private:
  void check(TimeNs t, RobotId observer, std::string_view target, Quantity q, double error) const;
  void record(TimeNs t, RobotId observer, std::string_view target, TargetKind kind, Quantity q, double error);
  const std::string& name_of(RobotId id) const;
  // Whether time t is this second's sample of the NEES series (starting it if it is the first
  // report time at or after the next whole second).
  bool series_sample(TimeNs t);
  void keep_nees(TimeNs t, NeesTarget target, RobotId observer, RobotId object, double nees);

  EvaluatorOptions options_;
  double inertia_per_mass_m2_;
  ErrorSamples samples_;
  NeesTable nees_{};
  NeesSeries series_;
  TimeNs series_t_ = -1, series_next_ = 0;  ///< the current sample's time; the next sample from then on
  double inside2_, inside3_;                ///< chi-square 0.95 quantiles of 2 and 3 degrees of freedom
  std::unique_ptr<CsvWriter> errors_csv_;
  GospaScorer gospa_;
  bool finished_ = false;
};

}  // namespace wmsim
