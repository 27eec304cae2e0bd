// Faults: the run survives total loss, latencies far beyond the history, a map without landmarks,
// a ball out of sight for a minute, a kidnapped robot (whose particle weights all underflow), with
// finite estimates throughout, and the estimates recover when information returns.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <string>
#include <vector>

#include <unistd.h>

#include "base/csv.hpp"
#include "base/errors.hpp"
#include "scenarios/scenario_io.hpp"
#include "sim/run.hpp"
#include "tests/support/files.hpp"

namespace wmsim {
namespace {

namespace fs = std::filesystem;

struct Faulty {
  fs::path dir;
  std::vector<SummaryRow> summary;

  // Runs the thesis scenario with the overrides; every estimate must be finite (the evaluator
  // refuses NaN and infinity, which would fail the run).
  Faulty(const std::string& name, const std::vector<std::string>& sets) {
    dir = test_support::fresh_test_dir("faults/" + name);
    Scenario s = load_default_scenario();
    for (const auto& a : sets) apply_override(s, a);
    validate_scenario(s, name);
    RunConfig c;
    c.out_dir = dir.string();
    c.record = RecordLevel::errors;
    summary = run_scenario(s, c).summary;
  }

  // Median error of (observer, target, quantity) over t in [from, to).
  double median(const std::string& observer, const std::string& target, const std::string& quantity, double from,
                double to) const {
    const CsvTable t = CsvTable::read((dir / "errors.csv").string(), {"t", "observer", "target", "quantity", "error"});
    std::vector<double> xs;
    for (std::size_t r = 0; r < t.rows(); ++r) {
      const double time = t.number(r, 0);
      if (time < from || time >= to || t.text(r, 1) != observer || t.text(r, 2) != target || t.text(r, 3) != quantity)
        continue;
      xs.push_back(t.number(r, 4));
    }
    if (xs.empty()) return std::nan("");
    std::nth_element(xs.begin(), xs.begin() + static_cast<long>(xs.size() / 2), xs.end());
    return xs[xs.size() / 2];
  }

  // Largest error of (observer, target, quantity) over t in [from, to).
  double max(const std::string& observer, const std::string& target, const std::string& quantity, double from,
             double to) const {
    const CsvTable t = CsvTable::read((dir / "errors.csv").string(), {"t", "observer", "target", "quantity", "error"});
    double m = 0.0;
    for (std::size_t r = 0; r < t.rows(); ++r) {
      const double time = t.number(r, 0);
      if (time < from || time >= to || t.text(r, 1) != observer || t.text(r, 2) != target || t.text(r, 3) != quantity)
        continue;
      m = std::max(m, t.number(r, 4));
    }
    return m;
  }

  std::size_t samples(std::string_view kind, std::string_view quantity) const {
    for (const auto& r : summary)
      if (target_kind_name(r.kind) == kind && quantity_name(r.quantity) == quantity) return r.summary.n;
    return 0;
  }
};

TEST(Faults, TotalLossLeavesTeammatesUnknownButEverythingElseWorks) {
  for (const char* v : {"S", "T"}) {
    const Faulty f(std::string("loss_") + v, {"network.good.loss=1", "network.bad.loss=1", "duration=30",
                                              std::string("estimators.variant=") + v});
    // Never heard of, a teammate has no identity to give its sightings: it is never estimated
    // (and never scored), while the robot's own pose and the ball are.
    EXPECT_EQ(f.samples("teammate", "pose"), 0u) << v;
    EXPECT_LT(f.median("alpha", "self", "pose", 5, 30), 0.1) << v;
    EXPECT_LT(f.median("alpha", "ball", "position", 5, 30), 1.5) << v;  // own sightings only
  }
}

TEST(Faults, LatencyFarBeyondTheHistory) {
  // Every message takes 3 to 5 s: older than any filter history, so all late data is dropped.
  const Faulty f("latency", {"estimators.variant=T", "duration=30",
                             "network.good={latency_min: 3, latency_mean: 3.5, latency_sd: 0.3}",
                             "network.bad={latency_min: 4, latency_mean: 4.5, latency_sd: 0.3}"});
  EXPECT_LT(f.median("alpha", "self", "pose", 5, 30), 0.1);
  EXPECT_LT(f.median("alpha", "ball", "position", 5, 30), 1.0);
}

TEST(Faults, NoLandmarksAtAll) {
  const Faulty f("blind", {"estimators.variant=T", "duration=30", "sensors.vision.landmarks=[]"});
  EXPECT_TRUE(std::isfinite(f.median("alpha", "self", "pose", 0, 30)));
}

TEST(Faults, BallOutOfSightForAMinuteIsFoundAgain) {
  const Faulty f("hidden_ball",
                 {"estimators.variant=T", "duration=100", "events=[{t: 10, kind: hide, object: ball, duration: 60}]"});
  const double before = f.median("beta", "ball", "position", 0, 10);
  EXPECT_LT(before, 0.2);
  EXPECT_GT(f.median("beta", "ball", "position", 40, 70), 1.0);   // lost while hidden
  EXPECT_LT(f.median("beta", "ball", "position", 75, 100), 0.3);  // found within 5 s of reappearing
}

TEST(Faults, AnUnseenBallStaysInsideTheWallsWhenTheyAreOn) {
  // Hidden for a minute, the ball is extrapolated from its last estimate at constant velocity:
  // without the walls it drifts far out of the field; with them no estimate leaves it, so no
  // error exceeds the walled field's diagonal (11 m x 8 m less the ball's radius).
  const double diagonal = 2.0 * std::hypot(5.5 - 0.11, 4.0 - 0.11);
  for (const char* v : {"T", "SC"}) {
    const std::vector<std::string> common = {std::string("estimators.variant=") + v, "duration=70",
                                             "events=[{t: 5, kind: hide, object: ball, duration: 65}]"};
    std::vector<std::string> off = common, on = common;
    off.push_back("estimators.ball_walls=off");
    on.push_back("estimators.ball_walls=on");
    const Faulty unbounded(std::string("walls_off_") + v, off), bounded(std::string("walls_on_") + v, on);
    EXPECT_GT(unbounded.max("beta", "ball", "position", 5, 70), diagonal) << v;
    EXPECT_LE(bounded.max("beta", "ball", "position", 5, 70), diagonal) << v;
    // Before the ball hides, the walls change little: the same order of error.
    EXPECT_LT(bounded.median("beta", "ball", "position", 1, 5), 0.3) << v;
  }
}

TEST(Faults, KidnappedRobotRecovers) {
  // Carried 5 m away and turned: every particle is far off, so all weights underflow at first.
  for (const char* v : {"P", "T"}) {
    const Faulty f(std::string("kidnap_") + v, {std::string("estimators.variant=") + v, "duration=60",
                                                "events=[{t: 20, kind: teleport, object: alpha, to: [3, -2, 2.0]}]"});
    EXPECT_LT(f.median("alpha", "self", "pose", 5, 20), 0.1) << v;
    EXPECT_GT(f.median("alpha", "self", "pose", 20, 20.5), 1.0) << v;
    EXPECT_LT(f.median("alpha", "self", "pose", 35, 60), 0.1) << v << ": not recovered within 15 s";
  }
}

TEST(Faults, EventsAreValidated) {
  EXPECT_THROW(load_scenario_text("events:\n  - {t: 1, kind: teleport, object: delta, to: [0, 0, 0]}\n", "e.yaml"),
               InputError);
  EXPECT_THROW(load_scenario_text("events:\n  - {t: 1, kind: teleport, object: ball, to: [9, 0, 0]}\n", "e.yaml"),
               InputError);
  EXPECT_THROW(load_scenario_text("events:\n  - {t: 1, kind: vanish, object: ball}\n", "e.yaml"), InputError);
}

}  // namespace
}  // namespace wmsim
