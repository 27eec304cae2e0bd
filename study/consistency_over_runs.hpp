#pragma once
// Filter consistency over independent runs, as Bar-Shalom, Li and Kirubarajan (2001, section
// 5.4.2) test it: at each report time k the average NEES over the N runs,
// ANEES_k = (1/N) sum_r NEES_{r,k}, is chi-square(N d) / N for a consistent filter (d the
// state's dimension), because the runs are independent. Samples within one run are
// autocorrelated, so a band built from all of them pooled would be far too narrow.
//
// A NEES that is not a number (a covariance that is singular or not positive definite, from a
// collapsed particle cloud) is degenerate: counted apart and never averaged in.

#include <cstddef>
#include <limits>
#include <utility>
#include <vector>

#include "eval/statistics.hpp"
#include "study/sweep.hpp"

namespace wmsim {

// The mean of independent values (one per run) with its Student t interval; invalid for fewer
// than two.
Interval mean_interval(const std::vector<double>& x, double confidence = 0.95);

// The two-sided band of ANEES over `runs` runs of a d-dimensional state: [chi2(N d) quantiles
// (1 -+ confidence) / 2] / N.
struct AneesBand {
  double lo = 0, hi = 0;
};
AneesBand anees_band(std::size_t runs, int dof, double confidence = 0.95);

struct AneesOverRuns {
  std::size_t runs = 0;
  std::size_t times = 0;    ///< report times at which every run has a finite NEES
  AneesBand band;           ///< of ANEES over `runs` runs
  std::size_t inside = 0;   ///< of those times, how many have their ANEES in the band
  double share_inside = 0;  ///< inside / times
  double mean = 0;          ///< the time average of ANEES over those times
  Interval mean_over_runs;  ///< per-run time-averaged NEES: their mean with a t interval
  double median_nees = std::numeric_limits<double>::quiet_NaN();  ///< of every finite NEES, beside the mean
  std::size_t degenerate = 0;  ///< NEES values that are not finite, over every run and time
};

// nees[r][k]: run r's NEES at report time k (the runs share their report times; a shorter run
// ends early; a negative value: not scored at that time, neither a sample nor degenerate). `dof`:
// the state's dimension.
AneesOverRuns anees_over_runs(const std::vector<std::vector<double>>& nees, int dof, double confidence = 0.95);

// The same over several tracks (a team's robots: each robot's own pose, say): tracks[i][r][k] is
// track i's NEES in run r at report time k. Each track is tested over the runs on its own (the
// runs are independent; the tracks of one run need not be): `times` and `share_inside` count the
// (track, report time) pairs, `mean` averages their ANEES, `band` is that of the most runs of a
// track; the per-run time averages take every track of the run, the median every finite NEES.
AneesOverRuns anees_over_runs_of_tracks(const std::vector<std::vector<std::vector<double>>>& tracks, int dof,
                                        double confidence = 0.95);

// The consistency over runs of the finished runs given (one variant, network and cell, in seed
// order), from each run's nees.csv (a run without one, of an earlier version, is left out): per
// NEES target (an index into kNeesTargets, eval/consistency.hpp) that any run scored, each track
// (an observer's own pose, its estimate of one teammate, its ball) tested over the runs, their
// rows lined up by time, the pairs of track and time pooled (anees_over_runs_of_tracks).
std::vector<std::pair<std::size_t, AneesOverRuns>> anees_of_runs(const std::vector<const SweepJob*>& runs,
                                                                 double confidence = 0.95);

}  // namespace wmsim
