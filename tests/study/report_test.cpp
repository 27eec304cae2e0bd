#include "study/report.hpp"

#include <gtest/gtest.h>

#include <filesystem>

#include "base/errors.hpp"
#include "fake_run.hpp"
#include "png_check.hpp"

namespace wmsim {
namespace {

namespace fs = std::filesystem;
using testing::fake_run;
using testing::fresh_dir;
using testing::slurp;

// Every variant sees the same noise (fake_run), so per-seed medians order as the scales do and
// each verdict below is decided by construction:
//  finding 1 (O vs P): P's self pose 10x better (agrees), self twist equal (close: agrees), ball
//    velocity 2x worse (differs) -> differs;
//  finding 5 (R vs S): S's ball position gains 2, 1 and 0.5 on good, medium, bad -> agrees;
//  finding 9 (S vs T): T only on good with 3 seeds -> inconclusive there, not run elsewhere.
// Twelve seeds: the family's smallest Holm-adjusted p must fall below alpha (2^(1-n) x 16).
double scale(const std::string& variant, const std::string& network, Statistic s) {
  const bool self = s.kind == TargetKind::self, ball = s.kind == TargetKind::ball;
  if (variant == "O" && self && s.quantity == Quantity::pose) return 1.0;
  if (variant == "P" && ball && s.quantity == Quantity::velocity) return 0.2;
  if (ball && s.quantity == Quantity::position) {
    if (variant == "R") return 0.3;
    if (variant == "S") return network == "good" ? 0.1 : network == "medium" ? 0.2 : 0.25;
  }
  return 0.1;
}

fs::path make_sweep(const std::string& name) {
  const auto dir = fresh_dir(name);
  const auto run = [&](const std::vector<std::string>& v, const std::vector<std::string>& n,
                       const std::vector<std::uint64_t>& seeds) {
    for (const auto& j : make_sweep_jobs(dir.string(), v, n, seeds)) fake_run(j, 60, scale);
  };
  const std::vector<std::uint64_t> twelve = {1, 2, 3, 4, 5, 6, 7, 8, 9, 10, 11, 12};
  run({"O", "P"}, {"good"}, twelve);
  run({"R", "S"}, {"good", "medium", "bad"}, twelve);
  run({"T"}, {"good"}, {1, 2, 3});
  return dir;
}

const FindingResult& finding(const std::vector<FindingResult>& rs, int number) {
  for (const auto& r : rs) {
    if (r.finding.number == number) return r;
  }
  throw std::logic_error("no finding");
}

TEST(Report, NineFindingsWithChecks) {
  const auto& f = thesis_findings();
  ASSERT_EQ(f.size(), 9u);
  for (std::size_t i = 0; i < f.size(); ++i) {
    EXPECT_EQ(f[i].number, static_cast<int>(i + 1));
    EXPECT_FALSE(f[i].checks.empty());
    EXPECT_FALSE(f[i].claim.empty());
  }
  EXPECT_EQ(f[4].figure_network, "all");
  EXPECT_EQ(f[8].figure_network, "all");
  EXPECT_EQ(f[0].figure_network, "good");
}

TEST(Report, TheFindingsAreTheComparisonsOfDocsThesis) {
  // docs/thesis.md §7 numbers the nine findings "N. **A against B**": the report judges those
  // pairs, in that order, and not a list that only agrees with itself.
  const std::string thesis = slurp(fs::path(WMSIM_SOURCE_DIR) / "docs" / "thesis.md");
  const std::size_t section = thesis.find("## 7. The findings");
  ASSERT_NE(section, std::string::npos);
  const std::string text = thesis.substr(section, thesis.find("\n## ", section + 1) - section);
  for (const Finding& f : thesis_findings()) {
    const std::string item = "\n" + std::to_string(f.number) + ". **" + f.a + " against " + f.b + "**";
    EXPECT_NE(text.find(item), std::string::npos) << item;
    EXPECT_EQ(f.checks.front().a, f.a) << f.number;
    for (const FindingCheck& c : f.checks) {
      // Each check judges the finding's pair, or (finding 8: "close to SC") the variant named in the claim.
      EXPECT_TRUE(c.b == f.b) << f.number;
      EXPECT_TRUE(c.a == f.a || f.claim.find(c.a) != std::string::npos) << f.number << ": " << c.a;
    }
  }
}

TEST(Report, VerdictsFollowTheRule) {
  const auto dir = make_sweep("report_verdicts");
  const auto results = evaluate_findings(scan_sweep(dir.string()));
  const auto& f1 = finding(results, 1);
  ASSERT_EQ(f1.checks.size(), 3u);
  EXPECT_EQ(f1.checks[0].verdict, Verdict::agrees);
  EXPECT_EQ(f1.checks[0].decision, Decision::lower);
  EXPECT_EQ(f1.checks[0].paired.size(), 12u);
  EXPECT_LT(f1.checks[0].effect.hl_interval.hi, -f1.checks[0].margin);
  EXPECT_LT(f1.checks[0].adjusted_direction, 0.05);
  EXPECT_GE(f1.checks[0].adjusted_direction, f1.checks[0].tests.direction());  // adjusted never below the raw p
  EXPECT_LT(f1.checks[0].pooled_b.median, 0.2 * f1.checks[0].pooled_a.median);
  // P's pose is 10x better: the relative effect is about -90 % of A's median.
  EXPECT_NEAR(f1.checks[0].effect.hodges_lehmann / f1.checks[0].a_median, -0.9, 0.02);
  // Identical errors: equivalent within the 2 % margin, so "close to" agrees.
  EXPECT_EQ(f1.checks[1].decision, Decision::equivalent);
  EXPECT_EQ(f1.checks[1].verdict, Verdict::agrees);
  EXPECT_EQ(f1.checks[1].effect.hodges_lehmann, 0.0);
  EXPECT_NEAR(f1.checks[1].margin, 0.02 * f1.checks[1].a_median, 1e-12);
  EXPECT_EQ(f1.checks[2].decision, Decision::higher);
  EXPECT_EQ(f1.checks[2].verdict, Verdict::differs);
  EXPECT_EQ(f1.verdict, Verdict::differs);

  const auto& f5 = finding(results, 5);
  for (const auto& c : f5.checks) EXPECT_EQ(c.verdict, Verdict::agrees) << c.check.network;
  EXPECT_EQ(f5.verdict, Verdict::agrees);

  EXPECT_EQ(finding(results, 2).verdict, Verdict::not_run);  // no Q
  const auto& f9 = finding(results, 9);
  EXPECT_EQ(f9.checks[0].verdict, Verdict::inconclusive);  // 3 seeds: too few for any decision
  EXPECT_FALSE(f9.checks[0].effect.hl_interval.valid);
  EXPECT_EQ(f9.checks[2].verdict, Verdict::not_run);
  EXPECT_EQ(f9.verdict, Verdict::inconclusive);
}

TEST(Report, TooFewSeedsForTheFamilyDecideNothing) {
  // Five seeds: the smallest two-sided p is 2^-4 = 0.0625 > 0.05, whatever the effect.
  const auto dir = fresh_dir("report_five_seeds");
  for (const auto& j : make_sweep_jobs(dir.string(), {"O", "P"}, {"good"}, {1, 2, 3, 4, 5})) fake_run(j, 60, scale);
  const auto results = evaluate_findings(scan_sweep(dir.string()));
  for (const auto& c : finding(results, 1).checks) {
    EXPECT_EQ(c.decision, Decision::inconclusive);
    EXPECT_EQ(c.verdict, Verdict::inconclusive);
    EXPECT_GT(c.tests.direction(), 0.05);
  }
}

TEST(Report, AMarginLargerThanTheEffectMakesItEquivalent) {
  // S's ball position gain over R is 2/3 of R's on the good network: a margin of 0.9 of R's
  // median holds it.
  const auto dir = make_sweep("report_margin");
  ReportOptions wide;
  wide.margin = 0.9;
  const auto results = evaluate_findings(scan_sweep(dir.string()), wide);
  const auto& c = finding(results, 5).checks[0];
  EXPECT_EQ(c.decision, Decision::equivalent);
  EXPECT_EQ(c.verdict, Verdict::differs);  // "lower" claimed; no practical difference found
}

TEST(Report, AChecksRepeatedNumbersAreCountedOnce) {
  // Against the baseline R, S on three networks: only the ball position differs between networks
  // (fake_run's noise depends on the seed alone), so 18 checks are 8 distinct ones.
  const auto dir = make_sweep("report_once");
  const SweepIndex index = scan_sweep(dir.string());
  const auto results =
      evaluate_findings(index, baseline_findings("R", {"R", "S"}, {"good", "medium", "bad"}), ReportOptions{});
  ASSERT_EQ(results.size(), 1u);
  const FamilySize f = family_size(results);
  EXPECT_EQ(f.checks, 18u);
  EXPECT_EQ(f.distinct, 8u);
  EXPECT_EQ(f.hypotheses, 16u);
  for (const auto& c : results[0].checks) {
    const bool ball_position =
        c.check.statistic.kind == TargetKind::ball && c.check.statistic.quantity == Quantity::position;
    if (c.check.network == "good" || ball_position) {
      EXPECT_TRUE(c.same_as.empty()) << c.check.network;
    } else {
      EXPECT_EQ(c.same_as, "good");
    }
  }
}

TEST(Report, WritesMarkdownWithTablesAndFigures) {
  const auto dir = make_sweep("report_write");
  fs::create_directories(dir / "runs" / "R-good-99");  // an unfinished run
  const std::string path = write_report(dir.string());
  EXPECT_EQ(path, (dir / "report.md").string());
  const std::string md = slurp(path);
  EXPECT_NE(md.find("### Finding 1: O vs P (good network)"), std::string::npos);
  EXPECT_NE(md.find("**Claim (docs/thesis.md §7):** O vs P (good network): filtering improves"), std::string::npos);
  EXPECT_NE(md.find("![O vs P](figures/compare-O-P-good.png)"), std::string::npos);
  EXPECT_NE(md.find("![R vs S](figures/compare-R-S-all.png)"), std::string::npos);
  EXPECT_NE(md.find("![S vs T](figures/compare-S-T-all.png)"), std::string::npos);
  EXPECT_EQ(md.find("compare-P-Q"), std::string::npos);  // Q was not run
  EXPECT_NE(md.find("| 1 | O vs P | **differs** |"), std::string::npos);
  EXPECT_NE(md.find("| 5 | R vs S | **agrees** |"), std::string::npos);
  EXPECT_NE(md.find("| 2 | P vs Q | **not run** |"), std::string::npos);
  EXPECT_NE(md.find("### ball position (m)"), std::string::npos);
  EXPECT_NE(md.find("| R | medium | 12 | 2160 |"), std::string::npos);
  EXPECT_NE(md.find("R-good-99"), std::string::npos);  // the unfinished run is named
  EXPECT_NE(md.find("## Protocol"), std::string::npos);
  EXPECT_LT(md.find("## Protocol"), md.find("## Findings of the thesis"));  // the rule stands at the top
  EXPECT_NE(md.find("- **Seeds:** 1–12 (3 to 12 per variant and network)"), std::string::npos);
  EXPECT_NE(md.find("none of these seeds is in it"), std::string::npos);
  EXPECT_NE(md.find("Holm's step-down over the family's 16 hypotheses"), std::string::npos);
  EXPECT_NE(md.find("margin m = 2 % of A's median"), std::string::npos);
  // Twelve seeds: every distinct check judged again on 5 and 10 of them, with its figure.
  EXPECT_NE(md.find("## How the intervals narrow with the seeds"), std::string::npos);
  EXPECT_NE(md.find("| check | network | 5 seeds | 10 seeds |"), std::string::npos);
  const std::size_t row = md.find("| 1: self pose: P lower than O | good | -");
  ASSERT_NE(row, std::string::npos);
  const std::string line = md.substr(row, md.find('\n', row) - row);
  EXPECT_NE(line.find("(too few seeds), inconclusive | -"), std::string::npos) << line;  // no interval at 5
  EXPECT_NE(line.find(", lower |"), std::string::npos) << line;                          // decided at 10
  EXPECT_NE(md.find("![seeds](figures/seeds.png)"), std::string::npos);
  for (const char* f : {"compare-O-P-good.png", "compare-R-S-all.png", "compare-S-T-all.png", "seeds.png"}) {
    const auto info = testing::inspect_png((dir / "figures" / f).string());
    EXPECT_TRUE(info.signature_ok) << f;
    EXPECT_GT(info.distinct_colours, 100u) << f;
  }
}

// The ANEES over runs lines the runs' nees.csv rows up by their time: a run with nothing scored in
// one second has no row for it, and its later rows still meet the others' of the same time.
TEST(Report, TheAneesOverRunsLinesTheRunsUpByTime) {
  const auto dir = fresh_dir("report_anees");
  const auto jobs = make_sweep_jobs(dir.string(), {"S"}, {"good"}, {1, 2, 3});
  const char* series[] = {"t,self_pose:alpha\n0.030000,1\n1.020000,2\n2.010000,3\n",
                          "t,self_pose:alpha\n0.030000,1\n2.010000,3\n",  // no row at 1.02 s
                          "t,self_pose:alpha\n0.030000,1\n1.020000,2\n2.010000,3\n"};
  for (std::size_t i = 0; i < jobs.size(); ++i) {
    fake_run(jobs[i], 10);
    std::ofstream(jobs[i].run_dir() + "/nees.csv") << series[i];
  }
  ReportOptions o;
  o.figures = false;
  const std::string md = slurp(write_report(dir.string(), o));
  // Times 0.03 and 2.01 s have all three runs (ANEES 1 and 3: their average 2); 1.02 s lacks one.
  const std::size_t row = md.find("| S | good | self pose | 3 | 3 | [");
  ASSERT_NE(row, std::string::npos) << md;
  const std::string line = md.substr(row, md.find('\n', row) - row);
  std::vector<std::string> cells;
  for (std::size_t a = 1, b; (b = line.find(" |", a)) != std::string::npos; a = b + 2)
    cells.push_back(line.substr(a + 1, b - a - 1));
  ASSERT_GE(cells.size(), 9u) << line;
  EXPECT_EQ(cells[6], "2") << line;  // times
  EXPECT_EQ(cells[8], "2") << line;  // ANEES
}

TEST(Report, BadInputIsAnInputErrorNamingTheFile) {
  const auto dir = fresh_dir("report_bad");
  EXPECT_THROW(write_report((dir / "missing").string()), InputError);
  fs::create_directories(dir / "runs");
  EXPECT_THROW(write_report(dir.string()), InputError);  // no finished runs
  const auto jobs = make_sweep_jobs(dir.string(), {"R"}, {"good"}, {1});
  fake_run(jobs[0], 10);
  const std::string bin = jobs[0].run_dir() + "/errors.bin";
  std::ofstream(bin, std::ios::binary) << "WMSERRS";
  ReportOptions o;
  o.figures = false;
  try {
    write_report(dir.string(), o);
    FAIL();
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find(bin), std::string::npos) << e.what();
  }
  EXPECT_FALSE(fs::exists(dir / "report.md"));
}

}  // namespace
}  // namespace wmsim
