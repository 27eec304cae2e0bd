#pragma once
// Consistency of the reported covariances (Bar-Shalom, Li and Kirubarajan, Estimation with
// Applications to Tracking and Navigation, §5.4): the normalized estimation error squared
// NEES = e' P^-1 e of every scored estimate that came with a covariance. Ball position and ball
// velocity have 2 degrees of freedom each; a pose (own or teammate: x, y, heading) has 3, its
// heading block independent of the position's as the world-model interface reports it.
//
// A consistent filter's NEES is chi-square with dof degrees of freedom: its mean is dof, and 95 %
// of the samples lie inside the 95 % ellipse (NEES <= the chi-square 0.95 quantile). The average
// over n samples is judged against the band [chi2_0.025(n dof) / n, chi2_0.975(n dof) / n], which
// assumes independent samples: samples of one run are autocorrelated, so the band is a strict
// test and the share inside the ellipse the more telling figure.
//
// Each run writes consistency.csv (before summary.csv): per target kind and quantity the count of
// samples with a positive-definite covariance, the sum of their NEES, how many lie inside the 95 %
// ellipse, and how many covariances were singular (not scored). Sums pool exactly over runs.

#include <array>
#include <cstddef>
#include <string>
#include <string_view>
#include <vector>

#include "base/geometry.hpp"
#include "base/reflect.hpp"
#include "eval/samples.hpp"

namespace wmsim {

// A 2 x 2 covariance (m^2 or (m/s)^2).
struct Cov2 {
  double xx = 0, xy = 0, yy = 0;
};

// A pose's whole 3 x 3 covariance over (x, y, theta): the position block, the heading variance
// and the position-heading cross terms (m^2, rad^2, m rad).
struct PoseCov {
  Cov2 position;
  double theta = 0;
  double xtheta = 0, ytheta = 0;
};

// e' P^-1 e; NaN when P is not positive definite.
double nees2(Vec2 e, const Cov2& P);
// The pose's e' P^-1 e over (x, y, theta), the heading's error wrapped, with the whole covariance:
// the position's NEES plus the heading's given the position (the Schur complement), which is
// dtheta^2 / theta when the cross terms are 0. NaN when P is not positive definite.
double nees_pose(const Pose2& estimate, const Pose2& truth, const PoseCov& P);

// The chi-square quantile of probability p with dof degrees of freedom (dof > 0).
double chi_square_quantile(double p, double dof);

// The estimates the NEES is computed of.
enum class NeesTarget : unsigned char { self_pose = 0, teammate_pose = 1, ball_position = 2, ball_velocity = 3 };
WMSIM_ENUM_NAMES(NeesTarget, "self_pose", "teammate_pose", "ball_position", "ball_velocity");  // nees.csv's columns
inline constexpr std::size_t kNumNeesTargets = 4;
inline constexpr std::array<NeesTarget, kNumNeesTargets> kNeesTargets = {
    NeesTarget::self_pose, NeesTarget::teammate_pose, NeesTarget::ball_position, NeesTarget::ball_velocity};
TargetKind nees_kind(NeesTarget t);
Quantity nees_quantity(NeesTarget t);  // pose, pose, position, velocity
int nees_dof(NeesTarget t);            // 3, 3, 2, 2

// The sums of one target's NEES samples.
struct NeesSums {
  std::size_t n = 0;         ///< samples with a positive-definite covariance
  double sum = 0;            ///< of their NEES
  std::size_t inside = 0;    ///< NEES <= chi2_0.95(dof)
  std::size_t singular = 0;  ///< samples whose covariance was not positive definite

  void add(double nees, double threshold);
  NeesSums& operator+=(const NeesSums& o);
};

// What the report says of one target's pooled sums.
struct NeesVerdict {
  double mean = 0;                  ///< average NEES (NaN without samples)
  double band_lo = 0, band_hi = 0;  ///< 95 % band of the average
  double inside_share = 0;          ///< share inside the 95 % ellipse (ideal 0.95)
  bool in_band = false;
};
NeesVerdict judge_nees(const NeesSums& s, int dof);

using NeesTable = std::array<NeesSums, kNumNeesTargets>;

// consistency.csv of a run: columns variant, network, target_kind, quantity, dof, n, nees_sum,
// inside_95, singular; one row per target with any sample.
void write_consistency_csv(const std::string& path, std::string_view variant, std::string_view network,
                           const NeesTable& table);
// InputError naming the file, line and column for anything malformed.
NeesTable read_consistency_csv(const std::string& path);

// The NEES over time of a run (nees.csv), for the consistency over independent runs
// (study/consistency_over_runs.hpp, Bar-Shalom, Li and Kirubarajan 2001, §5.4.2): at the first
// report time at or after each multiple of the series' period (nees_series_period: 1 s, longer for
// runs past kNeesSeriesMaxTimes s, so a run keeps at most that many times and one more: the first
// report time, then one per period) at which some kept track is scored, the NEES of every
// track: an observer's own pose, its estimate of the next robot of the team (robot i of robot i + 1
// mod n: n of the n (n - 1) pairs, so the file grows with the team, not with its square), its
// ball's position and velocity. The runs of one sweep cell share their report times, so the NEES
// of one track at one of them over N runs is N independent samples.
inline constexpr double kNeesSeriesMaxTimes = 256;
inline constexpr double kNeesNotScored = -1.0;  ///< a track with no estimate or covariance at that time
// The period of the series of a run of `duration` s: 1 s, or the whole seconds that keep it at
// most kNeesSeriesMaxTimes times.
double nees_series_period(double duration);

struct NeesTrack {
  NeesTarget target = NeesTarget::self_pose;
  std::string observer, object;  ///< object: the teammate's name (teammate_pose), else the observer's
  std::vector<double> nees;      ///< per time; NaN: a covariance not positive definite; kNeesNotScored
  // The column's name: TARGET:OBSERVER for self and ball, teammate_pose:OBSERVER:OBJECT.
  std::string column() const;
};
struct NeesSeries {
  std::vector<double> times;  ///< s
  std::vector<NeesTrack> tracks;
  // The track's index, added (not scored at the earlier times) if new.
  std::size_t track(NeesTarget target, const std::string& observer, const std::string& object);
};

// nees.csv: column t, then one column per track (NeesTrack::column); a cell holds the NEES with
// six significant digits, "nan" for a covariance not positive definite, and is empty where the
// track was not scored. Atomic.
void write_nees_series_csv(const std::string& path, const NeesSeries& series);
// InputError naming the file, line and column for anything malformed.
NeesSeries read_nees_series_csv(const std::string& path);

}  // namespace wmsim
