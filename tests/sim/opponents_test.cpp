// End to end on scenarios/match.yaml (three against three): the opponents are recorded, sensed,
// tracked by every robot's world model, reported with stable ids and scored by GOSPA; the
// teammates' shared sightings feed the trackers; and a world without opponents has no opponents'
// rows at all; and a match is the same at any number of threads.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <map>
#include <set>
#include <sstream>
#include <string>
#include <vector>

#include "base/csv.hpp"
#include "model/run_layout.hpp"
#include "eval/samples.hpp"
#include "scenarios/scenario_io.hpp"
#include "sim/run.hpp"
#include "tests/support/files.hpp"

namespace wmsim {
namespace {

namespace fs = std::filesystem;

Scenario match(double duration, const std::vector<std::string>& sets = {}) {
  Scenario s = load_scenario_file(std::string(WMSIM_SOURCE_DIR) + "/scenarios/match.yaml");
  s.duration = duration;
  for (const auto& a : sets) apply_override(s, a);
  validate_scenario(s, "match");
  return s;
}

fs::path run(const std::string& name, const Scenario& s, RecordLevel level = RecordLevel::full) {
  const fs::path dir = test_support::fresh_test_dir("opponents/" + name);
  RunConfig c;
  c.out_dir = dir.string();
  c.record = level;
  run_scenario(s, c);
  return dir;
}

using test_support::slurp;

const SummaryRow& row(const std::vector<SummaryRow>& rows, TargetKind k, Quantity q) {
  for (const auto& r : rows)
    if (r.kind == k && r.quantity == q) return r;
  throw std::runtime_error("no such row");
}

TEST(Opponents, AMatchRecordsTracksAndScoresTheOpponents) {
  const Scenario s = match(20.0);
  const fs::path dir = run("match", s);
  const long long periods = 666;  // 20 s / 30 ms
  const auto rows = read_summary_csv((dir / run_layout::kSummary).string());
  ASSERT_EQ(rows.size(), kNumAllStatistics);
  for (std::size_t i = kNumStatistics; i < kNumAllStatistics; ++i) {
    EXPECT_EQ(rows[i].kind, TargetKind::opponents);
    // Every period scores every quantity but the error per assigned opponent, which needs a pair.
    if (rows[i].quantity == Quantity::assigned_error) {
      EXPECT_GT(rows[i].summary.n, 0u);
      EXPECT_LE(rows[i].summary.n, static_cast<std::size_t>(3 * periods));
    } else {
      EXPECT_EQ(rows[i].summary.n, static_cast<std::size_t>(3 * periods)) << quantity_name(rows[i].quantity);
    }
  }
  // Within the cut-off of 1 m, per assigned pair.
  EXPECT_LT(row(rows, TargetKind::opponents, Quantity::assigned_error).summary.max, 1.0);
  // The robots see the opponents much of the time and track them to within the cut-off.
  EXPECT_LT(row(rows, TargetKind::opponents, Quantity::gospa).summary.median, 0.5);
  EXPECT_LE(row(rows, TargetKind::opponents, Quantity::cardinality_error).summary.max, 3.0);

  // truth.csv has the opponents; sensors.csv the robots read as opponents; errors.csv the scores.
  const CsvTable truth = CsvTable::read((dir / run_layout::kTruth).string(), run_layout::truth_columns());
  std::set<std::string> objects;
  for (std::size_t r = 0; r < truth.rows(); ++r) objects.insert(std::string(truth.text(r, 1)));
  for (const char* o : {"alpha", "beta", "gamma", "ball", "opp1", "opp2", "opp3"}) EXPECT_TRUE(objects.count(o)) << o;
  EXPECT_NE(slurp(dir / run_layout::kSensors).find(",opponent,"), std::string::npos);
  const CsvTable errors = CsvTable::read((dir / run_layout::kErrors).string(), run_layout::errors_columns());
  std::map<std::string, std::size_t> quantities;
  for (std::size_t r = 0; r < errors.rows(); ++r)
    if (errors.text(r, 2) == "opponents") ++quantities[std::string(errors.text(r, 3))];
  for (const char* q : {"gospa", "gospa_localization", "gospa_missed", "gospa_false", "cardinality_error", "ospa"})
    EXPECT_EQ(quantities[q], static_cast<std::size_t>(3 * periods)) << q;

  // estimates.csv: each track as opponent:<id>, with a covariance and no heading blocks; an id
  // lives in one unbroken run of reports per observer and is never reused.
  const CsvTable est = CsvTable::read((dir / run_layout::kEstimates).string(), run_layout::estimates_columns());
  std::map<std::pair<std::string, std::string>, std::vector<double>> times;
  for (std::size_t r = 0; r < est.rows(); ++r) {
    const std::string object(est.text(r, 2));
    if (!run_layout::is_opponent_track(object)) continue;
    times[{std::string(est.text(r, 1)), object}].push_back(est.number(r, 0));
    EXPECT_FALSE(est.text(r, 9).empty());  // cov_xx
    EXPECT_TRUE(est.text(r, 12).empty());  // cov_theta
  }
  ASSERT_GE(times.size(), 9u);  // at least three tracks per robot
  for (const auto& [key, ts] : times) {
    for (std::size_t i = 1; i < ts.size(); ++i) {
      EXPECT_NEAR(ts[i] - ts[i - 1], s.period, 1e-9) << key.first << " " << key.second << " reappears at t = " << ts[i];
    }
  }
}

TEST(Opponents, AMatchIsAPureFunctionOfItsScenario) {
  const Scenario s = match(10.0, {"network.condition=bad"});
  const fs::path a = run("pure-a", s), b = run("pure-b", s);
  for (std::string_view f : run_layout::kFiles) {
    if (!fs::exists(a / f)) continue;
    EXPECT_EQ(slurp(a / f), slurp(b / f)) << f;
  }
}

// The robots' world models share a team of threads (RunConfig::threads): every file is the same
// whatever its size, for the thesis's best variant and the best one, late messages and all.
TEST(Opponents, AMatchIsTheSameAtOneTwoAndFourThreads) {
  for (const std::string variant : {"T", "U"}) {
    const Scenario s = match(6.0, {"network.condition=bad", "estimators.variant=" + variant});
    std::vector<fs::path> dirs;
    for (const int threads : {1, 2, 4}) {
      const fs::path dir = test_support::fresh_test_dir("opponents/threads-" + variant + std::to_string(threads));
      RunConfig c;
      c.out_dir = dir.string();
      c.record = RecordLevel::particles;
      c.threads = threads;
      run_scenario(s, c);
      dirs.push_back(dir);
    }
    int compared = 0;
    for (std::string_view f : run_layout::kFiles) {
      ASSERT_EQ(fs::exists(dirs[0] / f), fs::exists(dirs[1] / f)) << f;
      ASSERT_EQ(fs::exists(dirs[0] / f), fs::exists(dirs[2] / f)) << f;
      if (!fs::exists(dirs[0] / f) || f == run_layout::kProvenance) continue;
      const std::string one = slurp(dirs[0] / f);
      EXPECT_EQ(one, slurp(dirs[1] / f)) << variant << ": " << f << " differs at 2 threads";
      EXPECT_EQ(one, slurp(dirs[2] / f)) << variant << ": " << f << " differs at 4 threads";
      ++compared;
    }
    EXPECT_GE(compared, 8) << "the files of a run at record level particles";
  }
}

TEST(Opponents, SharedSightingsReachTheTrackers) {
  const auto gospa_mean = [](const fs::path& dir) {
    return row(read_summary_csv((dir / run_layout::kSummary).string()), TargetKind::opponents, Quantity::gospa)
        .summary.mean;
  };
  const double shared = gospa_mean(run("shared", match(30.0), RecordLevel::summary));
  const double own =
      gospa_mean(run("own", match(30.0, {"estimators.opponent_tracker.use_teammates=false"}), RecordLevel::summary));
  EXPECT_NE(shared, own);
  // With vision range 2 m each robot sees a small part of the field; the teammates' sightings
  // cover what the own robot cannot see, so the shared trackers miss less.
  const double shared_blind =
      gospa_mean(run("shared-blind", match(30.0, {"sensors.vision.range=2"}), RecordLevel::summary));
  const double own_blind = gospa_mean(
      run("own-blind", match(30.0, {"sensors.vision.range=2", "estimators.opponent_tracker.use_teammates=false"}),
          RecordLevel::summary));
  EXPECT_LT(shared_blind, own_blind);
}

TEST(Opponents, NoneTrackerMissesEveryOpponent) {
  const fs::path dir = run("none", match(5.0, {"estimators.opponents=none"}), RecordLevel::summary);
  const auto rows = read_summary_csv((dir / run_layout::kSummary).string());
  // Three opponents, no tracks: GOSPA sqrt(3 c^2 / 2), cardinality error 3, OSPA c, every period.
  EXPECT_NEAR(row(rows, TargetKind::opponents, Quantity::gospa).summary.min, std::sqrt(1.5), 1e-6);
  EXPECT_NEAR(row(rows, TargetKind::opponents, Quantity::gospa).summary.max, std::sqrt(1.5), 1e-6);
  EXPECT_EQ(row(rows, TargetKind::opponents, Quantity::cardinality_error).summary.min, 3.0);
  EXPECT_EQ(row(rows, TargetKind::opponents, Quantity::ospa).summary.median, 1.0);
  EXPECT_EQ(row(rows, TargetKind::opponents, Quantity::gospa_false).summary.max, 0.0);
}

TEST(Opponents, AHiddenOpponentIsMissedByEveryone) {
  // opp1 hidden from 2 s on: once its track is gone (max_coast), every robot misses it.
  const Scenario s = match(8.0, {"events=[{t: 2, kind: hide, object: opp1, duration: 100}]"});
  const fs::path dir = run("hidden", s, RecordLevel::errors);
  const CsvTable errors = CsvTable::read((dir / run_layout::kErrors).string(), run_layout::errors_columns());
  std::size_t late = 0, missed = 0;
  for (std::size_t r = 0; r < errors.rows(); ++r) {
    if (errors.text(r, 2) != "opponents" || errors.text(r, 3) != "gospa_missed" || errors.number(r, 0) < 4.5) continue;
    ++late;
    missed += errors.number(r, 4) >= std::sqrt(0.5) - 1e-9;
  }
  ASSERT_GT(late, 0u);
  EXPECT_EQ(missed, late);
}

TEST(Opponents, AWorldWithoutOpponentsHasNoOpponentsRows) {
  Scenario s = load_default_scenario();
  s.duration = 3.0;
  apply_override(s, "sensors.vision.team_misread_probability=0.5");  // teammates read as opponents
  const fs::path dir = run("none-in-thesis", s);
  EXPECT_EQ(read_summary_csv((dir / run_layout::kSummary).string()).size(), kNumStatistics);
  EXPECT_EQ(slurp(dir / run_layout::kErrors).find(",opponents,"), std::string::npos);
  // The misread teammates are reported as opponents by vision, and tracked as such.
  EXPECT_NE(slurp(dir / run_layout::kSensors).find(",opponent,"), std::string::npos);
  EXPECT_NE(slurp(dir / run_layout::kEstimates).find(",opponent:"), std::string::npos);
}

}  // namespace
}  // namespace wmsim
