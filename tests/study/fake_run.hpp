#pragma once
// Deterministic stand-in for a run, for the sweep, plot and report tests: scores synthetic
// estimates through a real Evaluator. Errors are scale(variant, network, statistic) times one noise
// draw that depends on the seed only, so every variant sees the same noise and a larger scale
// gives a larger error sample by sample (what the report's verdicts are tested on).

#include <unistd.h>
#include <filesystem>
#include <fstream>
#include <functional>
#include <iterator>
#include <stdexcept>
#include <string>

#include "base/rng.hpp"
#include "eval/evaluator.hpp"
#include "study/report.hpp"
#include "study/sweep.hpp"
#include "tests/support/files.hpp"

namespace wmsim::testing {

using ScaleFn = std::function<double(const std::string& variant, const std::string& network, Statistic)>;

inline double unit_scale(const std::string&, const std::string&, Statistic) { return 1.0; }

// Scores `ticks` reporting periods of a 3-robot team and finishes the run in `run_dir` (default:
// job.run_dir()).
inline void fake_run(const SweepJob& job, int ticks = 100, const ScaleFn& scale = unit_scale,
                     const std::string& run_dir = {}) {
  EvaluatorOptions opt;
  opt.robot_names = {"alpha", "beta", "gamma"};
  opt.expected_ticks = static_cast<std::size_t>(ticks);
  Evaluator ev(opt);
  Rng truth_rng(job.seed, "fake/truth"), noise(job.seed, "fake/noise");
  const auto k = [&](TargetKind kind, Quantity q) { return scale(job.variant(), job.network(), {kind, q}); };
  for (int i = 0; i < ticks; ++i) {
    const TimeNs t = (i + 1) * 30 * kNsPerMs;
    for (RobotId obs = 0; obs < 3; ++obs) {
      for (RobotId tgt = 0; tgt < 3; ++tgt) {
        const TargetKind kind = obs == tgt ? TargetKind::self : TargetKind::teammate;
        const Pose2 truth{{truth_rng.uniform(-4, 4), truth_rng.uniform(-3, 3)}, truth_rng.uniform(-3, 3)};
        const Vec2 v{truth_rng.uniform(-2, 2), truth_rng.uniform(-2, 2)};
        const double w = truth_rng.uniform(-3, 3);
        const double sp = k(kind, Quantity::pose), st = k(kind, Quantity::twist);
        const Pose2 est{truth.p + sp * Vec2{noise.normal(), noise.normal()}, truth.theta + 0.5 * sp * noise.normal()};
        const Vec2 v_est = v + st * Vec2{noise.normal(), noise.normal()};
        ev.score_robot(t, obs, tgt, est, v_est, w + st * noise.normal(), truth, v, w);
      }
      const Vec2 p{truth_rng.uniform(-4, 4), truth_rng.uniform(-3, 3)};
      const Vec2 v{truth_rng.uniform(-2, 2), truth_rng.uniform(-2, 2)};
      const double sp = k(TargetKind::ball, Quantity::position), sv = k(TargetKind::ball, Quantity::velocity);
      ev.score_ball(t, obs, p + sp * Vec2{noise.normal(), noise.normal()},
                    v + sv * Vec2{noise.normal(), noise.normal()}, p, v);
    }
  }
  ev.finish(run_dir.empty() ? job.run_dir() : run_dir, job.variant(), job.network());
}

using test_support::slurp;

inline std::filesystem::path fresh_dir(const std::string& name) { return test_support::fresh_test_dir("eval/" + name); }

// The index of thesis finding `number` in thesis_findings().
inline std::size_t finding_index(int number) {
  const auto& f = thesis_findings();
  for (std::size_t i = 0; i < f.size(); ++i)
    if (f[i].number == number) return i;
  throw std::logic_error("no finding " + std::to_string(number));
}

}  // namespace wmsim::testing
