#include "study/robustness.hpp"

#include <gtest/gtest.h>

#include <filesystem>

#include "base/errors.hpp"
#include "fake_run.hpp"
#include "png_check.hpp"

namespace wmsim {
namespace {

namespace fs = std::filesystem;
using testing::fake_run;
using testing::finding_index;
using testing::fresh_dir;
using testing::slurp;

// A one-at-a-time design over two axes: k scales S's ball errors (0.5, 1 at the baseline, 2),
// m changes nothing. SC's ball errors are 1.5 everywhere, and every variant sees the same noise
// (fake_run), so finding 7 (SC higher than S in ball position and velocity) agrees at k = 0.5 and
// 1 and differs at k = 2, by construction; finding 6 (S vs SB) is not run. Ten seeds: enough for
// the rule to decide over the family of findings 7 and 8.
SweepGrid design(const std::vector<std::string>& variants) {
  return SweepGrid{variants,   {"good"}, {1, 2, 3, 4, 5, 6, 7, 8, 9, 10}, {{"k", {"0.5", "1", "2"}}, {"m", {"1", "3"}}},
                   {"1", "1"}, {}};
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

const RobustnessAxis& axis_of(const Robustness& r, const std::string& key) {
  for (const auto& a : r.axes)
    if (a.key == key) return a;
  throw std::logic_error("no axis " + key);
}

TEST(Robustness, VerdictsAlongEachAxisAndTheRangeWhereTheyHold) {
  const auto dir = fresh_dir("robustness_axes");
  run_design(dir, {"S", "SC"});
  const Robustness r = judge_robustness({dir.string()}, thesis_findings());
  ASSERT_EQ(r.axes.size(), 2u);
  EXPECT_EQ(r.runs, 2u * 4u * 10u);
  EXPECT_EQ(r.seeds, 10u);
  const RobustnessAxis& k = axis_of(r, "k");
  EXPECT_EQ(k.values, (std::vector<std::string>{"0.5", "1", "2"}));
  EXPECT_EQ(k.baseline, 1u);
  const std::size_t f7 = finding_index(7);
  ASSERT_EQ(k.results[f7].size(), 3u);
  EXPECT_EQ(k.results[f7][0].verdict, Verdict::agrees);
  EXPECT_EQ(k.results[f7][1].verdict, Verdict::agrees);
  EXPECT_EQ(k.results[f7][2].verdict, Verdict::differs);
  EXPECT_TRUE(k.depends[f7]);
  EXPECT_FALSE(k.holds_everywhere(f7));
  EXPECT_EQ(k.holding_range(f7), (std::pair<std::size_t, std::size_t>{0, 1}));
  // m is read by nothing: the same numbers at every value, so nothing depends on it.
  const RobustnessAxis& m = axis_of(r, "m");
  EXPECT_FALSE(m.depends[f7]);
  EXPECT_TRUE(m.holds_everywhere(f7));
  EXPECT_EQ(holds_over(r, f7), "k 0.5–1 of 0.5–2");
  EXPECT_EQ(holds_over(r, finding_index(6)), "not run");
}

TEST(Robustness, NumbersSortAndTheBaselineIsFoundWhereverItStands) {
  const auto dir = fresh_dir("robustness_order");
  SweepGrid g{{"S", "SC"}, {"good"}, {1, 2, 3, 4, 5, 6, 7, 8, 9, 10}, {{"k", {"2", "0.5", "1"}}}, {"1"}, {}};
  write_sweep_definition(dir.string(), g);
  for (const auto& j : make_sweep_jobs(dir.string(), g)) {
    const double k = std::stod(j.axis_values()[0]);
    fake_run(j, 30, [k](const std::string& v, const std::string&, Statistic) { return v == "S" ? k : 1.5; });
  }
  const Robustness r = judge_robustness({dir.string()}, thesis_findings());
  const RobustnessAxis& k = axis_of(r, "k");
  EXPECT_EQ(k.values, (std::vector<std::string>{"0.5", "1", "2"}));
  EXPECT_EQ(k.baseline, 1u);
  EXPECT_EQ(value_range(k, 0, 2), "0.5–2");
  EXPECT_EQ(value_range(k, 1, 1), "1");
}

TEST(Robustness, ACheckThatChangesUnderAVerdictThatHoldsIsReported) {
  // Finding 7 differs at every value of m (S's ball position 2 against SC's 1.5); its velocity
  // check agrees at m = 1 (S 1) and differs at m = 3 (S 2).
  const auto dir = fresh_dir("robustness_checks");
  const SweepGrid g{{"S", "SC"}, {"good"}, {1, 2, 3, 4, 5, 6, 7, 8, 9, 10}, {{"m", {"1", "3"}}}, {"1"}, {}};
  write_sweep_definition(dir.string(), g);
  for (const auto& j : make_sweep_jobs(dir.string(), g)) {
    const double m = std::stod(j.axis_values()[0]);
    fake_run(j, 30, [m](const std::string& v, const std::string&, Statistic s) {
      if (s.kind != TargetKind::ball) return 0.1;
      if (v == "SC") return 1.5;
      return s.quantity == Quantity::position ? 2.0 : (m > 1 ? 2.0 : 1.0);
    });
  }
  const Robustness r = judge_robustness({dir.string()}, thesis_findings());
  const RobustnessAxis& m = axis_of(r, "m");
  const std::size_t f7 = finding_index(7);
  EXPECT_EQ(m.results[f7][0].verdict, Verdict::differs);
  EXPECT_EQ(m.results[f7][1].verdict, Verdict::differs);
  EXPECT_TRUE(m.holds_everywhere(f7));
  EXPECT_TRUE(m.checks_change(f7));
  EXPECT_EQ(holds_over(r, f7), "every value of the one parameter it depends on (a check's verdict changes with m)");
  ReportOptions options;
  options.figures = false;
  options.robustness = {dir.string()};
  const std::string md = slurp(write_report(dir.string(), options));
  EXPECT_NE(md.find("| m | **1**, 3 |"), std::string::npos);
  EXPECT_NE(md.find(" all, checks change |"), std::string::npos);
  EXPECT_NE(md.find("#### Finding 7 (S vs SC) against m (the finding's verdict holds; a check's changes)"),
            std::string::npos);
}

TEST(Robustness, SweepsOfOneDesignPoolAndOthersAreRefused) {
  const auto root = fresh_dir("robustness_pool");
  run_design(root / "both", {"S", "SC"});
  run_design(root / "s", {"S"});
  run_design(root / "sc", {"SC"});
  const Robustness one = judge_robustness({(root / "both").string()}, thesis_findings());
  const Robustness two = judge_robustness({(root / "s").string(), (root / "sc").string()}, thesis_findings());
  const std::size_t f7 = finding_index(7);
  for (std::size_t a = 0; a < one.axes.size(); ++a) {
    for (std::size_t v = 0; v < one.axes[a].values.size(); ++v) {
      EXPECT_EQ(one.axes[a].results[f7][v].verdict, two.axes[a].results[f7][v].verdict);
      EXPECT_EQ(one.axes[a].results[f7][v].checks[0].paired, two.axes[a].results[f7][v].checks[0].paired);
    }
  }
  // A run both hold counts once.
  EXPECT_EQ(pool_design({(root / "both").string(), (root / "s").string()}).runs.size(), 80u);
  // Another design, a product grid, a folder without sweep.yaml.
  const auto other = root / "other";
  SweepGrid g = design({"S"});
  g.baseline = {"2", "1"};
  write_sweep_definition(other.string(), g);
  fs::create_directories(other / "runs");
  EXPECT_THROW(pool_design({(root / "s").string(), other.string()}), InputError);
  const auto product = root / "product";
  g.baseline.clear();
  write_sweep_definition(product.string(), g);
  fs::create_directories(product / "runs");
  try {
    pool_design({product.string()});
    ADD_FAILURE() << "a product grid was pooled";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("neither a one-at-a-time sweep nor a design of points"), std::string::npos)
        << e.what();
  }
  fs::create_directories(root / "flat" / "runs");
  EXPECT_THROW(pool_design({(root / "flat").string()}), InputError);
}

TEST(Robustness, TheReportOfADesignJudgesItsBaselineAndDrawsEachFlip) {
  const auto root = fresh_dir("robustness_report");
  run_design(root / "s", {"S"});
  run_design(root / "sc", {"SC"});
  ReportOptions options;
  options.robustness = {(root / "sc").string()};
  const std::string path = write_report((root / "s").string(), options);
  const std::string md = slurp(path);
  // The findings at the baseline, with the range each holds over.
  EXPECT_NE(md.find("| 7 | S vs SC | **agrees** | k 0.5–1 of 0.5–2 |"), std::string::npos) << md.substr(0, 2000);
  EXPECT_NE(md.find("## Robustness of the verdicts"), std::string::npos);
  EXPECT_NE(md.find("| k | 0.5, **1**, 2 |"), std::string::npos);
  EXPECT_NE(md.find("agrees at 0.5–1, differs at 2"), std::string::npos);
  EXPECT_NE(md.find("| m | **1**, 3 |"), std::string::npos);
  // One figure: finding 7 flips along k, and along nothing else.
  const fs::path png = root / "s" / "figures" / "robustness-7-k.png";
  EXPECT_NE(md.find("(figures/robustness-7-k.png)"), std::string::npos);
  const auto info = testing::inspect_png(png.string());
  EXPECT_TRUE(info.signature_ok);
  EXPECT_FALSE(fs::exists(root / "s" / "figures" / "robustness-7-m.png"));
  // A cell of the design is judged alone, without the section.
  options.where = {{"k", "2"}};
  const std::string cell = slurp(write_report((root / "s").string(), options));
  EXPECT_NE(cell.find("| 7 | S vs SC | **differs** |"), std::string::npos);
  EXPECT_EQ(cell.find("## Robustness of the verdicts"), std::string::npos);
}

TEST(Robustness, AProductSweepsReportTakesTheSectionFromTheDesignItIsGiven) {
  const auto root = fresh_dir("robustness_product");
  run_design(root / "design", {"S", "SC"});
  // A flat sweep at the baseline's scales: the same verdict, and the section beside it.
  for (const auto& j :
       make_sweep_jobs((root / "flat").string(), {"S", "SC"}, {"good"}, {1, 2, 3, 4, 5, 6, 7, 8, 9, 10})) {
    fake_run(j, 30, [](const std::string& v, const std::string&, Statistic s) {
      return s.kind != TargetKind::ball ? 0.1 : v == "S" ? 1.0 : 1.5;
    });
  }
  ReportOptions options;
  options.figures = false;
  options.robustness = {(root / "design").string()};
  const std::string md = slurp(write_report((root / "flat").string(), options));
  EXPECT_NE(md.find("| 7 | S vs SC | **agrees** | k 0.5–1 of 0.5–2 |"), std::string::npos);
  EXPECT_NE(md.find("| 7 (S vs SC) | agrees | k 0.5–1 of 0.5–2 |"), std::string::npos);
  // No --robustness, no section.
  options.robustness.clear();
  EXPECT_EQ(slurp(write_report((root / "flat").string(), options)).find("Robustness"), std::string::npos);
}

}  // namespace
}  // namespace wmsim
