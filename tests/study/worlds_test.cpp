#include "study/worlds.hpp"

#include <gtest/gtest.h>

#include <filesystem>

#include "base/errors.hpp"
#include "fake_run.hpp"
#include "png_check.hpp"
#include "study/robustness.hpp"

namespace wmsim {
namespace {

namespace fs = std::filesystem;
using testing::fake_run;
using testing::finding_index;
using testing::fresh_dir;
using testing::slurp;

// A design of eight points over a number k (S's ball errors are k; SC's are 1.5 everywhere, and
// every variant sees the same noise) and a key of levels m (which changes nothing). Finding 7 (SC
// higher than S in ball position and velocity) agrees where k is well below 1.5 and differs where
// it is above, by construction; finding 6 (S vs SB) is not run. Ten seeds.
const std::vector<std::string> kK = {"0.5", "2", "0.8", "1.9", "1.1", "2.4", "0.6", "2.2"};
const std::vector<std::string> kM = {"a", "b", "a", "b", "b", "a", "b", "a"};

SweepGrid design(const std::vector<std::string>& variants) {
  return SweepGrid{
      variants, {"good"}, {1, 2, 3, 4, 5, 6, 7, 8, 9, 10}, {{"k", kK}, {"m", kM}}, {}, "lhs:8, design seed 1"};
}

void run_design(const fs::path& dir, const std::vector<std::string>& variants) {
  const SweepGrid g = design(variants);
  write_sweep_definition(dir.string(), g);
  for (const auto& j : make_sweep_jobs(dir.string(), g)) {
    const double k = std::stod(j.axis_values()[0]);
    fake_run(j, 30, [k](const std::string& v, const std::string&, Statistic s) {
      if (s.kind != TargetKind::ball) return 0.1;
      return v == "S" ? k : 1.5;
    });
  }
}

TEST(Worlds, EveryFindingIsJudgedAtEveryPointWithTheFalseDiscoveryRateHeld) {
  const auto dir = fresh_dir("worlds_points");
  run_design(dir, {"S", "SC"});
  const SweepIndex pooled = pool_design({dir.string()});
  const Worlds w = judge_worlds(pooled, {dir.string()}, thesis_findings());
  ASSERT_EQ(w.points(), 8u);
  EXPECT_EQ(w.runs, 2u * 8u * 10u);
  EXPECT_EQ(w.seeds, 10u);
  ASSERT_EQ(w.keys.size(), 2u);
  EXPECT_EQ(w.keys[0].values, kK);
  const std::size_t f7 = finding_index(7), f6 = finding_index(6);
  for (std::size_t p = 0; p < 8; ++p) {
    const double k = std::stod(kK[p]);
    EXPECT_EQ(w.results[p][f7].verdict, k < 1.5 ? Verdict::agrees : Verdict::differs) << "point " << p << ", k " << k;
    EXPECT_EQ(w.results[p][f6].verdict, Verdict::not_run);
    // The q-values are Benjamini-Hochberg's over every point: never below the raw p.
    const CheckResult& c = w.results[p][f7].checks[0];
    EXPECT_GE(c.adjusted_direction, c.tests.direction());
  }
  EXPECT_EQ(w.count(f7, Verdict::agrees), 4u);
  EXPECT_EQ(w.count(f7, Verdict::differs), 4u);
  EXPECT_EQ(w.count(f6, Verdict::not_run), 8u);
}

TEST(Worlds, AKeyOfNumbersSplitsAtItsMedianAndAKeyOfLevelsByLevel) {
  const KeyGroups k = key_groups(GridAxis{"k", kK});
  EXPECT_TRUE(k.numeric);
  EXPECT_DOUBLE_EQ(k.median, 1.5);  // between 1.1 and 1.9
  EXPECT_EQ(k.groups, (std::vector<std::vector<std::size_t>>{{0, 2, 4, 6}, {1, 3, 5, 7}}));
  const KeyGroups m = key_groups(GridAxis{"m", kM});
  EXPECT_FALSE(m.numeric);
  EXPECT_EQ(m.labels, (std::vector<std::string>{"a", "b"}));
  EXPECT_EQ(m.groups, (std::vector<std::vector<std::size_t>>{{0, 2, 5, 7}, {1, 3, 4, 6}}));
  // A YAML list is named by its length.
  const KeyGroups teams = key_groups(GridAxis{"robots.team", {"[{a: 1}, {b: [1, 2]}]", "[{a: 1}]"}});
  EXPECT_EQ(teams.labels, (std::vector<std::string>{"a list of 2", "a list of 1"}));
  // Two lists of one length are told apart by their order of appearance.
  const KeyGroups alike = key_groups(GridAxis{"robots.team", {"[{a: 1}]", "[{b: 2}]", "[{a: 1}]"}});
  EXPECT_EQ(alike.labels, (std::vector<std::string>{"a list of 1 (1)", "a list of 1 (2)"}));
  EXPECT_EQ(alike.groups, (std::vector<std::vector<std::size_t>>{{0, 2}, {1}}));
}

TEST(Worlds, TheReportOfADesignTablesTheSharesWhereItFlipsAndEveryCheck) {
  const auto root = fresh_dir("worlds_report");
  run_design(root / "s", {"S"});
  run_design(root / "sc", {"SC"});
  ReportOptions options;
  options.robustness = {(root / "sc").string()};
  const std::string md = slurp(write_report((root / "s").string(), options));
  EXPECT_NE(md.find("## Protocol"), std::string::npos);
  EXPECT_NE(md.find("Benjamini and Hochberg's step-up"), std::string::npos) << md;
  EXPECT_NE(md.find("## The findings across worlds"), std::string::npos);
  EXPECT_NE(md.find("| 7 (S vs SC) | 4 (50 %) | 4 (50 %) | 0 (0 %) | 0 | k (share that agrees: 100 % below 1.5, 0 % "
                    "1.5 or more) |"),
            std::string::npos)
      << md;
  EXPECT_NE(md.find("| 6 (S vs SB) | 0 (–) | 0 (–) | 0 (–) | 8 | – (the same verdict at every point) |"),
            std::string::npos)
      << md;
  // Where it flips: k moves it, m (a key of levels, a and b alike) does not; the share is of the
  // finding's most common verdict (a tie of agrees and differs: agrees).
  EXPECT_NE(md.find("| key | 7 (S vs SC): agrees |"), std::string::npos) << md;
  EXPECT_NE(md.find("| k | 100 % / 0 % |"), std::string::npos) << md;
  EXPECT_NE(md.find("| m | 50 % / 50 % |"), std::string::npos) << md;
  const auto info = testing::inspect_png((root / "s" / "figures" / "worlds-7.png").string());
  EXPECT_TRUE(info.signature_ok);
  EXPECT_FALSE(fs::exists(root / "s" / "figures" / "worlds-6.png"));
  // worlds.csv: a row per point, finding and check (a header, then 8 points x 27 checks).
  const std::string csv = slurp(root / "s" / "worlds.csv");
  EXPECT_EQ(csv.rfind("point,k,m,finding,check,network,n,effect,lo,hi,relative,margin,", 0), 0u);
  EXPECT_EQ(static_cast<std::size_t>(std::count(csv.begin(), csv.end(), '\n')), 1u + 8u * 27u);
  EXPECT_NE(csv.find("1,0.5,a,7 (S vs SC),ball position: SC higher than S,good,10,"), std::string::npos);
  // One point alone is a cell like any other.
  options.where = {{"k", "2"}};
  const std::string cell = slurp(write_report((root / "s").string(), options));
  EXPECT_NE(cell.find("| 7 | S vs SC | **differs** |"), std::string::npos);
  EXPECT_EQ(cell.find("## The findings across worlds"), std::string::npos);
}

TEST(Worlds, ADesignIsNotARobustnessStudyOfAnotherSweep) {
  const auto root = fresh_dir("worlds_mixed");
  run_design(root / "points", {"S", "SC"});
  for (const auto& j : make_sweep_jobs((root / "flat").string(), {"S", "SC"}, {"good"}, {1, 2, 3})) fake_run(j, 30);
  ReportOptions options;
  options.figures = false;
  options.robustness = {(root / "points").string()};
  try {
    write_report((root / "flat").string(), options);
    ADD_FAILURE() << "a design of points taken as a robustness study";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("a design of points is judged by reporting on it"), std::string::npos)
        << e.what();
  }
  // Two designs that differ are not pooled.
  SweepGrid other = design({"SC"});
  other.points = "lhs:8, design seed 2";
  write_sweep_definition((root / "other").string(), other);
  EXPECT_THROW(pool_design({(root / "points").string(), (root / "other").string()}), InputError);
}

}  // namespace
}  // namespace wmsim
