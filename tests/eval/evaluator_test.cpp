#include "eval/evaluator.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <limits>

#include "eval/metrics.hpp"
#include "tests/support/files.hpp"

namespace wmsim {
namespace {

namespace fs = std::filesystem;
std::filesystem::path fresh_dir(const std::string& name) { return test_support::fresh_test_dir("eval/" + name); }
using test_support::slurp;

EvaluatorOptions two_robots(const std::string& errors_csv = "") {
  EvaluatorOptions o;
  o.robot_names = {"alpha", "beta"};
  o.errors_csv_path = errors_csv;
  return o;
}

TEST(Evaluator, ScoresEachQuantityIntoItsStatistic) {
  Evaluator ev(two_robots());
  const Pose2 truth{{1, 1}, 0.0};
  // Self: 0.5 m off, no rotation; twist off by 0.3 m/s.
  ev.score_robot(30 * kNsPerMs, 0, 0, {{1.5, 1}, 0.0}, {0.3, 0}, 0.0, truth, {0, 0}, 0.0);
  // Teammate: a half turn.
  ev.score_robot(30 * kNsPerMs, 0, 1, {{1, 1}, kPi}, {0, 0}, 0.0, truth, {0, 0}, 0.0);
  ev.score_ball(30 * kNsPerMs, 1, {3, 4}, {0, 1}, {0, 0}, {0, 0});
  const auto& s = ev.samples();
  ASSERT_EQ(s.of(TargetKind::self, Quantity::pose).size(), 1u);
  EXPECT_FLOAT_EQ(s.of(TargetKind::self, Quantity::pose)[0], 0.5f);
  EXPECT_FLOAT_EQ(s.of(TargetKind::self, Quantity::twist)[0], 0.3f);
  EXPECT_FLOAT_EQ(s.of(TargetKind::teammate, Quantity::pose)[0], static_cast<float>(2 * std::sqrt(0.025)));
  EXPECT_FLOAT_EQ(s.of(TargetKind::teammate, Quantity::twist)[0], 0.0f);
  EXPECT_FLOAT_EQ(s.of(TargetKind::ball, Quantity::position)[0], 5.0f);
  EXPECT_FLOAT_EQ(s.of(TargetKind::ball, Quantity::velocity)[0], 1.0f);
  EXPECT_DOUBLE_EQ(ev.inertia_per_mass_m2(), 0.025);
}

TEST(Evaluator, ScoresOpponentTracksAsASetAndWritesTheirRowsOnlyThen) {
  const auto d = fresh_dir("evaluator_opponents");
  Evaluator ev(two_robots((d / "errors.csv").string()));
  const std::vector<Vec2> truth = {{0, 0}, {3, 0}};
  // alpha: one track 0.3 m off the first opponent, a false one far away, the second missed.
  const std::vector<Vec2> tracks = {{3.0, 3.0}, {0.3, 0.0}};
  ev.score_opponents(30 * kNsPerMs, 0, tracks, truth);
  // beta: no tracks at all.
  ev.score_opponents(30 * kNsPerMs, 1, {}, truth);
  const auto& s = ev.samples();
  EXPECT_FLOAT_EQ(s.of(TargetKind::opponents, Quantity::gospa)[0], static_cast<float>(std::sqrt(0.09 + 0.5 + 0.5)));
  EXPECT_FLOAT_EQ(s.of(TargetKind::opponents, Quantity::gospa_localization)[0], 0.3f);
  EXPECT_FLOAT_EQ(s.of(TargetKind::opponents, Quantity::gospa_missed)[0], static_cast<float>(std::sqrt(0.5)));
  EXPECT_FLOAT_EQ(s.of(TargetKind::opponents, Quantity::gospa_false)[0], static_cast<float>(std::sqrt(0.5)));
  EXPECT_FLOAT_EQ(s.of(TargetKind::opponents, Quantity::cardinality_error)[0], 0.0f);
  EXPECT_FLOAT_EQ(s.of(TargetKind::opponents, Quantity::ospa)[0], static_cast<float>(std::sqrt((0.09 + 1.0) / 2)));
  EXPECT_FLOAT_EQ(s.of(TargetKind::opponents, Quantity::gospa)[1], 1.0f);  // sqrt(2 x 1/2)
  EXPECT_FLOAT_EQ(s.of(TargetKind::opponents, Quantity::cardinality_error)[1], 2.0f);
  EXPECT_TRUE(s.has_opponents());
  ev.finish(d.string(), "T", "good");
  const std::string csv = slurp(d / "errors.csv");
  EXPECT_NE(csv.find("0.030000,alpha,opponents,gospa_missed,0.707107\n"), std::string::npos) << csv;
  EXPECT_NE(csv.find("0.030000,beta,opponents,cardinality_error,2.000000\n"), std::string::npos) << csv;
  // Twelve statistics in every file, read back alike.
  const ErrorSamples back = read_error_samples((d / "errors.bin").string());
  for (std::size_t i = 0; i < kNumAllStatistics; ++i) EXPECT_EQ(back.series[i], ev.samples().series[i]) << i;
  const auto rows = read_summary_csv((d / "summary.csv").string());
  ASSERT_EQ(rows.size(), kNumAllStatistics);
  EXPECT_EQ(rows[6].kind, TargetKind::opponents);
  EXPECT_EQ(rows[6].quantity, Quantity::gospa);
  EXPECT_EQ(rows[6].summary.n, 2u);
  EXPECT_EQ(rows[0].summary.n, 0u);
}

TEST(Evaluator, TheSetScoresTakeTheScenariosCutOffAndOrder) {
  // The same tracks as above, scored with c = 2 m and p = 1 (evaluation.gospa).
  EvaluatorOptions o = two_robots("");
  o.params.gospa = {2.0, 1.0};
  Evaluator ev(o);
  const std::vector<Vec2> truth = {{0, 0}, {3, 0}};
  const std::vector<Vec2> tracks = {{3.0, 3.0}, {0.3, 0.0}};
  ev.score_opponents(30 * kNsPerMs, 0, tracks, truth);
  const auto& s = ev.samples();
  // p = 1: the assigned pair's 0.3 m, and c for the pair farther apart than c (3 m > 2 m), which
  // is one missed target and one false track at c / 2 each.
  EXPECT_FLOAT_EQ(s.of(TargetKind::opponents, Quantity::gospa)[0], 0.3f + 2.0f);
  EXPECT_FLOAT_EQ(s.of(TargetKind::opponents, Quantity::gospa_missed)[0], 1.0f);
  EXPECT_FLOAT_EQ(s.of(TargetKind::opponents, Quantity::gospa_false)[0], 1.0f);
  // OSPA with c = 2 and p = 1: (0.3 + 2) / 2.
  EXPECT_FLOAT_EQ(s.of(TargetKind::opponents, Quantity::ospa)[0], static_cast<float>((0.3 + 2.0) / 2));
}

TEST(Evaluator, FinishWritesErrorsCsvErrorsBinAndSummary) {
  const auto d = fresh_dir("evaluator_finish");
  EvaluatorOptions o = two_robots((d / "errors.csv").string());
  o.expected_ticks = 2;  // two scored periods: 2 x 2 report times for self and the ball, 2 x 2 x 1 for teammates
  Evaluator ev(o);
  ev.score_robot(30 * kNsPerMs, 0, 0, {{1.5, 1}, 0.0}, {0, 0}, 0.0, {{1, 1}, 0.0}, {0, 0}, 0.0);
  ev.score_robot(30 * kNsPerMs, 1, 0, {{1, 1.25}, 0.0}, {0, 0}, 0.0, {{1, 1}, 0.0}, {0, 0}, 0.0);
  ev.score_ball(60 * kNsPerMs, 0, {1, 0}, {0, 0}, {0, 0}, {0, 0});
  EXPECT_FALSE(fs::exists(d / "errors.csv"));  // only the .partial until finish
  ev.finish(d.string(), "R", "good");
  EXPECT_EQ(slurp(d / "errors.csv"),
            "t,observer,target,quantity,error\n"
            "0.030000,alpha,self,pose,0.500000\n"
            "0.030000,alpha,self,twist,0.000000\n"
            "0.030000,beta,alpha,pose,0.250000\n"
            "0.030000,beta,alpha,twist,0.000000\n"
            "0.060000,alpha,ball,position,1.000000\n"
            "0.060000,alpha,ball,velocity,0.000000\n");
  const ErrorSamples back = read_error_samples((d / "errors.bin").string());
  for (std::size_t i = 0; i < kNumStatistics; ++i) EXPECT_EQ(back.series[i], ev.samples().series[i]);
  EXPECT_EQ(slurp(d / "summary.csv"),
            "variant,network,target_kind,quantity,n,min,q1,median,q3,max,mean,report_times,coverage\n"
            "R,good,self,pose,1,0.500000,0.500000,0.500000,0.500000,0.500000,0.500000,4,0.250000\n"
            "R,good,self,twist,1,0.000000,0.000000,0.000000,0.000000,0.000000,0.000000,4,0.250000\n"
            "R,good,teammate,pose,1,0.250000,0.250000,0.250000,0.250000,0.250000,0.250000,4,0.250000\n"
            "R,good,teammate,twist,1,0.000000,0.000000,0.000000,0.000000,0.000000,0.000000,4,0.250000\n"
            "R,good,ball,position,1,1.000000,1.000000,1.000000,1.000000,1.000000,1.000000,4,0.250000\n"
            "R,good,ball,velocity,1,0.000000,0.000000,0.000000,0.000000,0.000000,0.000000,4,0.250000\n");
  const auto rows = read_summary_csv((d / "summary.csv").string());
  EXPECT_EQ(rows[0].report_times, 4u);
  EXPECT_DOUBLE_EQ(rows[0].coverage(), 0.25);
  EXPECT_THROW(ev.finish(d.string(), "R", "good"), std::logic_error);
  EXPECT_THROW(ev.score_ball(90 * kNsPerMs, 0, {}, {}, {}, {}), std::logic_error);
}

// The NEES series: the first report time at or after each whole second, every track's NEES
// there, empty where a track was not scored and nan where its covariance was singular.
TEST(Evaluator, KeepsEachTracksNeesAtTheFirstReportTimeOfEachSecond) {
  const auto d = fresh_dir("evaluator_nees_series");
  Evaluator ev(two_robots());
  const Cov2 unit{1, 0, 1};
  const PoseCov unit_pose{unit, 1.0};
  for (int k = 1; k <= 120; ++k) {  // 30 ms periods to 3.6 s
    const TimeNs t = 30 * k * kNsPerMs;
    // Own pose 1 m off in x, heading exact, unit variances: NEES 1 (beta's from 1.5 s on only).
    ev.score_robot_consistency(t, 0, 0, {{1, 0}, 0.0}, {{0, 0}, 0.0}, unit_pose);
    if (k >= 50) ev.score_robot_consistency(t, 1, 1, {{0, 2}, 0.0}, {{0, 0}, 0.0}, unit_pose);
    // alpha's ball: a singular position covariance at 2.01 s, else NEES 4 and 0.
    const Cov2 position = k == 67 ? Cov2{0, 0, 0} : unit;
    ev.score_ball_consistency(t, 0, {2, 0}, {0, 0}, {0, 0}, {0, 0}, position, unit);
  }
  ev.finish(d.string(), "T", "good");
  EXPECT_EQ(slurp(d / "nees.csv"),
            "t,self_pose:alpha,ball_position:alpha,ball_velocity:alpha,self_pose:beta\n"
            "0.030000,1,4,0,\n"
            "1.020000,1,4,0,\n"
            "2.010000,1,nan,0,4\n"
            "3.000000,1,4,0,4\n");
  const NeesSeries back = read_nees_series_csv((d / "nees.csv").string());
  EXPECT_EQ(back.times, (std::vector<double>{0.03, 1.02, 2.01, 3.0}));
  ASSERT_EQ(back.tracks.size(), 4u);
  EXPECT_EQ(back.tracks[3].target, NeesTarget::self_pose);
  EXPECT_EQ(back.tracks[3].observer, "beta");
  EXPECT_EQ(back.tracks[3].nees, (std::vector<double>{kNeesNotScored, kNeesNotScored, 4, 4}));
  EXPECT_TRUE(std::isnan(back.tracks[1].nees[2]));
  // The sums count every sample, the singular one apart.
  const NeesSums& ball = ev.consistency()[static_cast<std::size_t>(NeesTarget::ball_position)];
  EXPECT_EQ(ball.n, 119u);
  EXPECT_EQ(ball.singular, 1u);
}

TEST(Evaluator, SummaryIsWrittenOnlyAfterErrorsBin) {
  const auto d = fresh_dir("evaluator_order");
  // errors.bin.partial cannot be opened for writing: finish must fail before summary.csv.
  fs::create_directories(d / "errors.bin.partial");
  Evaluator ev(two_robots());
  ev.score_ball(30 * kNsPerMs, 0, {1, 0}, {0, 0}, {0, 0}, {0, 0});
  EXPECT_THROW(ev.finish(d.string(), "R", "good"), std::runtime_error);
  EXPECT_FALSE(fs::exists(d / "summary.csv"));
  EXPECT_FALSE(fs::exists(d / "summary.csv.partial"));
}

TEST(Evaluator, NonFiniteEstimatesAreInternalErrors) {
  Evaluator ev(two_robots());
  const double nan = std::numeric_limits<double>::quiet_NaN();
  try {
    ev.score_ball(90 * kNsPerMs, 1, {nan, 0}, {0, 0}, {0, 0}, {0, 0});
    FAIL();
  } catch (const std::logic_error& e) {
    const std::string m = e.what();
    EXPECT_NE(m.find("0.090000"), std::string::npos) << m;
    EXPECT_NE(m.find("observer beta"), std::string::npos) << m;
    EXPECT_NE(m.find("target ball"), std::string::npos) << m;
    EXPECT_NE(m.find("position"), std::string::npos) << m;
  }
  EXPECT_THROW(ev.score_robot(0, 0, 1, {{0, 0}, std::numeric_limits<double>::infinity()}, {}, 0, {}, {}, 0),
               std::logic_error);
  EXPECT_THROW(ev.score_robot(0, 0, 0, {}, {}, nan, {}, {}, 0), std::logic_error);
  // Nothing of the failed scores was kept.
  EXPECT_TRUE(ev.samples().of(TargetKind::ball, Quantity::position).empty());
  EXPECT_TRUE(ev.samples().of(TargetKind::teammate, Quantity::pose).empty());
}

TEST(Evaluator, RejectsUnknownRobots) {
  Evaluator ev(two_robots());
  EXPECT_THROW(ev.score_robot(0, 2, 0, {}, {}, 0, {}, {}, 0), std::out_of_range);
  EXPECT_THROW(ev.score_robot(0, 0, -1, {}, {}, 0, {}, {}, 0), std::out_of_range);
  EXPECT_THROW(ev.score_ball(0, 5, {}, {}, {}, {}), std::out_of_range);
  EXPECT_THROW(Evaluator(EvaluatorOptions{}), std::invalid_argument);
}

TEST(Evaluator, ReservesForTheRun) {
  EvaluatorOptions o;
  o.robot_names = {"alpha", "beta", "gamma"};
  o.expected_ticks = 6000;
  Evaluator ev(o);
  EXPECT_GE(ev.samples().of(TargetKind::teammate, Quantity::pose).capacity(), 36000u);
  EXPECT_GE(ev.samples().of(TargetKind::ball, Quantity::velocity).capacity(), 18000u);
}

}  // namespace
}  // namespace wmsim
