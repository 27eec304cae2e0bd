#include "study/sweep.hpp"

#include <gtest/gtest.h>

#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <set>
#include <thread>

#include "base/errors.hpp"
#include "fake_run.hpp"

namespace wmsim {
namespace {

namespace fs = std::filesystem;
using testing::fake_run;
using testing::fresh_dir;
using testing::slurp;

const std::vector<std::string> kVariants = {"S", "R", "P"};  // given out of order on purpose
const std::vector<std::string> kNetworks = {"bad", "good"};
const std::vector<std::uint64_t> kSeeds = {2, 1, 3};

TEST(Sweep, JobsAreInCanonicalOrderWithTheirFolders) {
  const auto jobs = make_sweep_jobs("/tmp/x", kVariants, kNetworks, kSeeds);
  ASSERT_EQ(jobs.size(), 18u);
  EXPECT_EQ(jobs[0].name(), "P-good-1");
  EXPECT_EQ(jobs[1].name(), "P-good-2");
  EXPECT_EQ(jobs[3].name(), "P-bad-1");
  EXPECT_EQ(jobs[6].name(), "R-good-1");
  EXPECT_EQ(jobs[17].name(), "S-bad-3");
  EXPECT_EQ(jobs[0].run_dir(), "/tmp/x/runs/P-good-1");
  EXPECT_LT(variant_rank("RB"), variant_rank("S"));
  EXPECT_LT(variant_rank("T"), variant_rank("custom"));
  EXPECT_LT(network_rank("medium"), network_rank("bad"));
  EXPECT_THROW(make_sweep_jobs("/tmp/x", {"R-1"}, kNetworks, kSeeds), InputError);
  EXPECT_THROW(make_sweep_jobs("/tmp/x", {"R", "R"}, kNetworks, kSeeds), InputError);
  EXPECT_THROW(make_sweep_jobs("/tmp/x", {}, kNetworks, kSeeds), InputError);
}

TEST(Sweep, ScanListsFinishedAndUnfinishedRuns) {
  const auto dir = fresh_dir("sweep_scan");
  const auto jobs = make_sweep_jobs(dir.string(), {"T", "R"}, {"medium", "good"}, {1, 2});
  for (const auto& j : jobs) {
    if (j.seed == 1) fake_run(j, 20);
  }
  fs::create_directories(fs::path(jobs[1].run_dir()));          // R-good-2 unfinished
  fs::create_directories(dir / "runs" / "not-a-run-folder-x");  // ignored
  const SweepIndex index = scan_sweep(dir.string());
  ASSERT_EQ(index.runs.size(), 4u);
  EXPECT_EQ(index.runs[0].name(), "R-good-1");
  EXPECT_EQ(index.runs[3].name(), "T-medium-1");
  EXPECT_EQ(index.unfinished, std::vector<std::string>{"R-good-2"});
  EXPECT_EQ(index.variants(), (std::vector<std::string>{"R", "T"}));
  EXPECT_EQ(index.networks(), (std::vector<std::string>{"good", "medium"}));
  EXPECT_TRUE(index.has("T", "good"));
  EXPECT_FALSE(index.has("P", "good"));
  EXPECT_EQ(pooled_samples(index, "R", "good").series[0].size(), 60u);
}

TEST(Sweep, BadSweepFilesAreInputErrorsNamingTheFile) {
  const auto dir = fresh_dir("sweep_bad");
  EXPECT_THROW(scan_sweep((dir / "nope").string()), InputError);
  try {
    scan_sweep(dir.string());  // exists but has no runs/
    FAIL();
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("runs"), std::string::npos) << e.what();
  }
  const auto jobs = make_sweep_jobs(dir.string(), {"R"}, {"good"}, {1, 2});
  for (const auto& j : jobs) fake_run(j, 20);
  const auto expect_names = [&](const std::string& file) {
    try {
      write_sweep_summary((dir / "summary.csv").string(), jobs);
      ADD_FAILURE() << "no InputError for " << file;
    } catch (const InputError& e) {
      EXPECT_NE(std::string(e.what()).find(file), std::string::npos) << e.what();
    }
  };
  // A truncated errors.bin.
  const std::string bin = jobs[1].run_dir() + "/errors.bin";
  const std::string bytes = slurp(bin);
  std::ofstream(bin, std::ios::binary) << bytes.substr(0, bytes.size() / 2);
  expect_names(bin);
  fake_run(jobs[1], 20);
  // A summary.csv cut mid-row.
  const std::string csv = jobs[0].run_dir() + "/summary.csv";
  const std::string text = slurp(csv);
  std::ofstream(csv, std::ios::binary) << text.substr(0, text.size() - 7);
  expect_names(csv);
  fake_run(jobs[0], 20);
  // A run folder holding another variant's run.
  fake_run(SweepJob::alone((dir / "runs").string(), "S", "good", 2), 20, testing::unit_scale, jobs[1].run_dir());
  expect_names(jobs[1].run_dir() + "/summary.csv");
  EXPECT_FALSE(fs::exists(dir / "summary.csv"));
}

}  // namespace
}  // namespace wmsim

// ----- grids with axes -----------------------------------------------------------------------

namespace wmsim {
namespace {

SweepGrid two_axis_grid() {
  return SweepGrid{{"S", "P"}, {"good"},
                   {2, 1},     {{"scenario", {"thesis", "real/ball"}}, {"sensors.vision.range", {"4", "8", "[1, 2]"}}},
                   {},         {}};
}

TEST(SweepGrid, CellsAreTheProductOfTheAxesFirstAxisSlowest) {
  const SweepGrid g = two_axis_grid();
  EXPECT_EQ(g.cells(), 6u);
  EXPECT_EQ(g.runs(), 2u * 1u * 6u * 2u);
  EXPECT_EQ(g.cell_values(0), (std::vector<std::string>{"thesis", "4"}));
  EXPECT_EQ(g.cell_values(2), (std::vector<std::string>{"thesis", "[1, 2]"}));
  EXPECT_EQ(g.cell_values(3), (std::vector<std::string>{"real/ball", "4"}));
}

TEST(SweepGrid, RunFoldersNameTheCellReadablyAndUniquely) {
  const auto jobs = make_sweep_jobs("/d", two_axis_grid());
  ASSERT_EQ(jobs.size(), 24u);
  // Canonical order: variant, network, cell, seed.
  EXPECT_EQ(jobs[0].folder(), "scenario=thesis,sensors.vision.range=4/P-good-1");
  EXPECT_EQ(jobs[1].folder(), "scenario=thesis,sensors.vision.range=4/P-good-2");
  EXPECT_EQ(jobs[5].folder(), "scenario=thesis,sensors.vision.range=%5B1%2C%202%5D/P-good-2");
  EXPECT_EQ(jobs[6].folder(), "scenario=real%2Fball,sensors.vision.range=4/P-good-1");
  EXPECT_EQ(jobs[12].variant(), "S");
  EXPECT_EQ(jobs[6].run_dir(), "/d/runs/scenario=real%2Fball,sensors.vision.range=4/P-good-1");
  std::set<std::string> folders;
  for (const auto& j : jobs) folders.insert(j.folder());
  EXPECT_EQ(folders.size(), jobs.size());
  // A very long cell name is cut and keeps a hash, so it stays unique.
  const GridAxis longer{"x", {std::string(300, 'a') + "1", std::string(300, 'a') + "2"}};
  const std::string a = cell_folder_name({longer}, {longer.values[0]}),
                    b = cell_folder_name({longer}, {longer.values[1]});
  EXPECT_LE(a.size(), 200u);
  EXPECT_NE(a, b);
}

TEST(SweepGrid, AnAxisIsOrderedByNumberOnlyWhenEveryValueIsOne) {
  std::vector<std::string> v = {"0.5", "1e-2", "3", "-1"};
  EXPECT_TRUE(order_axis_values(v));
  EXPECT_EQ(v, (std::vector<std::string>{"-1", "1e-2", "0.5", "3"}));
  std::vector<std::string> w = {"b", "2", "a"};
  EXPECT_FALSE(order_axis_values(w));
  EXPECT_EQ(w, (std::vector<std::string>{"b", "2", "a"}));  // as given
  std::vector<std::string> inf = {"2", "inf", "1"};
  EXPECT_FALSE(order_axis_values(inf));  // not a finite number: as given
  EXPECT_EQ(inf.front(), "2");
}

TEST(SweepGrid, APlannedJobIsAFewNumbersAndSharesItsGridsNames) {
  // A grid of millions of runs is planned in memory: a job holds no text of its own.
  static_assert(sizeof(SweepJob) <= 48, "a planned job must stay a few numbers");
  const auto jobs = make_sweep_jobs("/d", two_axis_grid());
  ASSERT_EQ(jobs.size(), 24u);
  // Two seeds of one cell share the cell's values and name, and every job its variant's name.
  EXPECT_EQ(&jobs[0].axis_values(), &jobs[1].axis_values());
  EXPECT_EQ(&jobs[0].cell_name(), &jobs[1].cell_name());
  EXPECT_EQ(&jobs[0].variant(), &jobs[11].variant());
  EXPECT_NE(&jobs[0].cell_name(), &jobs[2].cell_name());
  // A copy (a shard, a slice) keeps the names alive.
  const SweepJob copy = [] { return make_sweep_jobs("/e", two_axis_grid())[7]; }();
  EXPECT_EQ(copy.run_dir(), "/e/runs/" + copy.folder());
  EXPECT_EQ(copy.variant(), "P");
}

TEST(SweepGrid, ShardsPartitionTheGridAndShareEveryVariant) {
  const auto jobs = make_sweep_jobs("/d", two_axis_grid());
  for (std::size_t n : {1u, 2u, 5u, 24u, 30u}) {
    std::multiset<std::string> seen;
    for (std::size_t k = 1; k <= n; ++k) {
      const auto shard = shard_jobs(jobs, k, n);
      EXPECT_LE(shard.size(), (jobs.size() + n - 1) / n);
      for (const auto& j : shard) seen.insert(j.folder());
      if (n == 2) {
        EXPECT_TRUE(std::any_of(shard.begin(), shard.end(), [](const SweepJob& j) { return j.variant() == "S"; }));
        EXPECT_TRUE(std::any_of(shard.begin(), shard.end(), [](const SweepJob& j) { return j.variant() == "P"; }));
      }
    }
    EXPECT_EQ(seen.size(), jobs.size());
    EXPECT_EQ(std::set<std::string>(seen.begin(), seen.end()).size(), jobs.size()) << "each run in exactly one shard";
  }
  EXPECT_THROW(shard_jobs(jobs, 0, 2), InputError);
  EXPECT_THROW(shard_jobs(jobs, 3, 2), InputError);
}

TEST(SweepGrid, BadGridsAreInputErrors) {
  SweepGrid g = two_axis_grid();
  g.axes[1].values.push_back("4");
  EXPECT_THROW(check_grid(g), InputError);
  g = two_axis_grid();
  g.axes.push_back(g.axes[1]);
  EXPECT_THROW(check_grid(g), InputError);
  g = two_axis_grid();
  g.axes[0].values.clear();
  EXPECT_THROW(check_grid(g), InputError);
  g = two_axis_grid();
  g.variants.push_back("S");
  EXPECT_THROW(check_grid(g), InputError);
  g = two_axis_grid();
  g.networks = {"go-od"};
  EXPECT_THROW(check_grid(g), InputError);
}

TEST(SweepGrid, ADesignOfPointsCountsOneCellPerPointHoweverManyKeys) {
  // Ten keys of 30 points: 30 cells, not 30^10.
  SweepGrid g{{"S"}, {"good"}, {1, 2}, {}, {}, "lhs:30, design seed 1"};
  for (int k = 0; k < 10; ++k) {
    GridAxis a{"key" + std::to_string(k), {}};
    for (int i = 0; i < 30; ++i) a.values.push_back(std::to_string(k == 0 ? i : (i * 7 + k) % 30));
    g.axes.push_back(a);
  }
  EXPECT_NO_THROW(check_grid(g));
  EXPECT_EQ(g.cells(), 30u);
  EXPECT_EQ(g.runs(), 60u);
}

TEST(SweepGrid, TheDefinitionFileRoundTripsAndNamesTheLineOfAnError) {
  const auto dir = fresh_dir("sweep_yaml");
  const SweepGrid g = two_axis_grid();
  write_sweep_definition(dir.string(), g);
  EXPECT_EQ(read_sweep_definition(dir.string()), g);
  std::ofstream(dir / "sweep.yaml") << "variants: [S]\nnetworks: [good]\nseeds: [1, x]\naxes: []\n";
  try {
    read_sweep_definition(dir.string());
    ADD_FAILURE() << "accepted a bad seed";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("sweep.yaml:3:"), std::string::npos) << e.what();
  }
  std::ofstream(dir / "sweep.yaml") << "variants: [S\n";
  EXPECT_THROW(read_sweep_definition(dir.string()), InputError);
  std::ofstream(dir / "sweep.yaml")
      << "variants: [S]\nnetworks: [good]\nseeds: [1]\naxes: [{key: a, values: [1, 1]}]\n";
  EXPECT_THROW(read_sweep_definition(dir.string()), InputError);
}

// A design of points: cell i is value i of every axis; its definition says so and reads back.
TEST(SweepGrid, ADesignOfPointsReadsItsAxesTogether) {
  SweepGrid g{
      {"T"}, {"good"}, {1, 2}, {{"a", {"1.5", "2.5", "3.5"}}, {"b", {"10", "30", "10"}}}, {}, "lhs:3, design seed 1"};
  ASSERT_TRUE(g.design_points());
  EXPECT_EQ(g.cells(), 3u);
  EXPECT_EQ(g.runs(), 6u);
  EXPECT_EQ(g.cell_values(2), (std::vector<std::string>{"3.5", "10"}));
  EXPECT_EQ(g.cell_name(1), "a=2.5,b=30");
  EXPECT_NO_THROW(check_grid(g));  // b repeats a value: points may share one
  const auto dir = fresh_dir("sweep_points");
  write_sweep_definition(dir.string(), g);
  EXPECT_EQ(read_sweep_definition(dir.string()), g);
  SweepGrid unequal = g;
  unequal.axes[1].values.pop_back();
  EXPECT_THROW(check_grid(unequal), InputError);
  SweepGrid twice = g;
  twice.axes[0].values = {"1.5", "2.5", "1.5"};
  twice.axes[1].values = {"10", "30", "10"};
  try {
    check_grid(twice);
    ADD_FAILURE() << "two equal points accepted";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("two points of the design are the same cell (a=1.5,b=10)"), std::string::npos)
        << e.what();
  }
}

// A grid of fake runs with one axis, its definition written: what compare, report and plot read.
std::vector<SweepJob> fake_grid(const fs::path& dir, int ticks = 40) {
  const SweepGrid g{{"R", "S"}, {"good"}, {1, 2, 3}, {{"k", {"0.5", "1", "2"}}}, {}, {}};
  write_sweep_definition(dir.string(), g);
  auto jobs = make_sweep_jobs(dir.string(), g);
  for (const auto& j : jobs) {
    const double k = std::stod(j.axis_values()[0]);
    fake_run(j, ticks, [k](const std::string& v, const std::string&, Statistic) { return (v == "S" ? 2.0 : 1.0) * k; });
  }
  return jobs;
}

// The identity of a scenario text: one text per cell gives every seed's hash.
TEST(SweepGrid, AScenariosHashFollowsFromItsCellsTextAndTheSeed) {
  const auto text = [](const std::string& seed, const std::string& rest) {
    std::string line = "seed: " + seed;
    line.resize(40, ' ');
    return "# wmsim scenario\n" + line + "# master seed\nduration: 2\n" + rest;
  };
  const std::uint64_t cell = scenario_yaml_hash_unseeded(text("0", "period: 0.03\n"));
  for (std::uint64_t seed : {1ULL, 7ULL, 123456ULL, 18446744073709551615ULL}) {
    EXPECT_EQ(scenario_yaml_hash(text(std::to_string(seed), "period: 0.03\n")), seeded_scenario_hash(cell, seed))
        << seed;
  }
  EXPECT_NE(scenario_yaml_hash(text("1", "period: 0.03\n")), scenario_yaml_hash(text("2", "period: 0.03\n")));
  EXPECT_NE(scenario_yaml_hash(text("1", "period: 0.03\n")), scenario_yaml_hash(text("1", "period: 0.04\n")));
  // A seed elsewhere (a nested key) is part of the text, not the run's seed.
  EXPECT_NE(scenario_yaml_hash_unseeded(text("0", "  seed: 3\n")),
            scenario_yaml_hash_unseeded(text("0", "  seed: 4\n")));
}

TEST(SweepGrid, TheSummaryHasAColumnPerAxisAndPoolsEachCell) {
  const auto dir = fresh_dir("grid_summary");
  const auto jobs = fake_grid(dir);
  write_sweep_summary((dir / "summary.csv").string(), jobs, read_sweep_definition(dir.string()).axes);
  const std::string csv = slurp(dir / "summary.csv");
  EXPECT_EQ(csv.substr(0, csv.find('\n')),
            "variant,network,k,target_kind,quantity,n,min,q1,median,q3,max,mean,report_times,coverage,made_by");
  EXPECT_EQ(std::count(csv.begin(), csv.end(), '\n'), 1 + 2 * 3 * 6);
  EXPECT_NE(csv.find("\nR,good,0.5,self,pose,360,"), std::string::npos) << csv.substr(0, 300);
}

TEST(SweepGrid, PoolingIsExactWithSamplesAndWithinTheBoundWithSketchesOnly) {
  const auto dir = fresh_dir("grid_pool");
  const auto jobs = fake_grid(dir, 400);
  const SweepIndex index = select_runs(scan_sweep(dir.string()), {{"k", "1"}});
  const auto runs = index.runs_of("S", "good");
  ASSERT_EQ(runs.size(), 3u);
  const PooledRuns exact = pool_runs(runs);
  EXPECT_TRUE(exact.exact);
  const ErrorSamples all = pooled_samples(index, "S", "good");
  for (std::size_t i = 0; i < kNumStatistics; ++i) {
    const Summary e = summarize(std::span<const float>(all.series[i]));
    EXPECT_EQ(exact.stats[i].summary.median, e.median);
  }
  // Without errors.bin (record level summary) the sketches pool: n, min and max exact, the
  // quartiles within 0.5 %.
  fs::remove(fs::path(runs[1]->run_dir()) / "errors.bin");
  const PooledRuns sketched = pool_runs(runs);
  EXPECT_FALSE(sketched.exact);
  for (std::size_t i = 0; i < kNumStatistics; ++i) {
    const Summary& e = exact.stats[i].summary;
    const Summary& s = sketched.stats[i].summary;
    EXPECT_EQ(s.n, e.n);
    EXPECT_EQ(s.min, e.min);
    EXPECT_EQ(s.max, e.max);
    for (auto [a, b] : {std::pair{s.q1, e.q1}, {s.median, e.median}, {s.q3, e.q3}})
      EXPECT_LE(std::abs(a - b), 0.005 * b);
    EXPECT_NEAR(s.mean, e.mean, 1e-12 * e.mean);
  }
  // A sketch that disagrees with its run's summary.csv is refused.
  fs::copy_file(fs::path(runs[0]->run_dir()) / "errors.sketch", fs::path(runs[1]->run_dir()) / "errors.sketch",
                fs::copy_options::overwrite_existing);
  fake_run(SweepJob::alone((dir / "runs").string(), "S", "good", 2), 10, testing::unit_scale,
           runs[0]->run_dir() + "-other");
  fs::copy_file(fs::path(runs[0]->run_dir() + "-other") / "errors.sketch",
                fs::path(runs[1]->run_dir()) / "errors.sketch", fs::copy_options::overwrite_existing);
  EXPECT_THROW(pool_runs(runs), InputError);
}

TEST(SweepGrid, SlicesPickACellAndNameWhatTheSweepHas) {
  const auto dir = fresh_dir("grid_slices");
  fake_grid(dir, 10);
  const SweepIndex index = scan_sweep(dir.string());
  EXPECT_EQ(index.runs.size(), 18u);
  EXPECT_EQ(index.values_of("k"), (std::vector<std::string>{"0.5", "1", "2"}));
  EXPECT_THROW(require_one_cell(index, "report"), InputError);
  EXPECT_NO_THROW(require_one_cell(index, "plot", "k"));
  const SweepIndex one = select_runs(index, {{"k", "2.0"}});  // equal as numbers
  EXPECT_EQ(one.runs.size(), 6u);
  EXPECT_NO_THROW(require_one_cell(one, "report"));
  EXPECT_THROW(select_runs(index, {{"k", "3"}}), InputError);
  EXPECT_THROW(select_runs(index, {{"q", "1"}}), InputError);
  EXPECT_THROW(parse_where("--where", "k"), InputError);
  EXPECT_EQ(parse_where("--where", "a.b=[1, 2]"), (std::pair<std::string, std::string>{"a.b", "[1, 2]"}));
  EXPECT_EQ(where_label({{"a.b", "x y"}, {"c", "1"}}), "a.b=x%20y,c=1");
}

// ----- one at a time ------------------------------------------------------------------------

SweepGrid one_at_a_time_grid() {
  return SweepGrid{{"R", "S"}, {"good"}, {1, 2}, {{"a", {"1", "2", "4"}}, {"b", {"x", "y"}}}, {"2", "x"}, {}};
}

using Values = std::vector<std::string>;

TEST(OneAtATime, CellsAreTheBaselineAndEachOtherValueAlone) {
  const SweepGrid g = one_at_a_time_grid();
  ASSERT_TRUE(g.one_at_a_time());
  EXPECT_EQ(g.cells(), 4u);  // the baseline, a = 1, a = 4, b = y
  EXPECT_EQ(g.runs(), 2u * 1u * 4u * 2u);
  EXPECT_EQ(g.cell_values(0), (Values{"2", "x"}));
  EXPECT_EQ(g.cell_values(1), (Values{"1", "x"}));
  EXPECT_EQ(g.cell_values(2), (Values{"4", "x"}));
  EXPECT_EQ(g.cell_values(3), (Values{"2", "y"}));
  EXPECT_THROW(g.cell_values(4), std::out_of_range);
  EXPECT_EQ(g.cell_name(0), "baseline");
  EXPECT_EQ(g.cell_name(1), "a=1");
  EXPECT_EQ(g.cell_name(3), "b=y");
  const auto jobs = make_sweep_jobs("/nonexistent", g);
  ASSERT_EQ(jobs.size(), 16u);
  EXPECT_EQ(jobs.front().folder(), "baseline/R-good-1");
  EXPECT_EQ(jobs.back().folder(), "b=y/S-good-2");
  EXPECT_EQ(jobs[2].axis_values(), (Values{"1", "x"}));
  // The same axes as a product: 3 x 2 cells.
  SweepGrid product = g;
  product.baseline.clear();
  EXPECT_EQ(product.cells(), 6u);
}

TEST(OneAtATime, TheBaselineIsTheScenariosValueAddedWhereItBelongs) {
  SweepGrid g{{"S"}, {"good"}, {1}, {{"n", {"50", "200"}}, {"q", {"0.10", "0.4"}}, {"m", {"a", "b"}}}, {}, {}};
  set_one_at_a_time_baselines(g, {"100", "0.1", "c"});
  EXPECT_EQ(g.axes[0].values, (Values{"50", "100", "200"}));  // in increasing order
  EXPECT_EQ(g.axes[1].values, (Values{"0.10", "0.4"}));       // listed already, as written there
  EXPECT_EQ(g.axes[2].values, (Values{"a", "b", "c"}));       // not numbers: after the others
  EXPECT_EQ(g.baseline, (Values{"100", "0.10", "c"}));
  EXPECT_EQ(g.cells(), 1u + 2u + 1u + 2u);
  EXPECT_NO_THROW(check_grid(g));
  EXPECT_THROW(set_one_at_a_time_baselines(g, {"1"}), std::invalid_argument);
}

TEST(OneAtATime, TheDefinitionKeepsItsDesignAndBaselines) {
  const auto dir = fresh_dir("oat_definition");
  const SweepGrid g = one_at_a_time_grid();
  write_sweep_definition(dir.string(), g);
  const std::string text = slurp(dir / "sweep.yaml");
  EXPECT_NE(text.find("design: one_at_a_time"), std::string::npos) << text;
  EXPECT_NE(text.find("baseline: \"2\""), std::string::npos) << text;
  EXPECT_EQ(read_sweep_definition(dir.string()), g);
  // A product grid's definition has neither.
  SweepGrid product = g;
  product.baseline.clear();
  write_sweep_definition(dir.string(), product);
  EXPECT_EQ(slurp(dir / "sweep.yaml").find("baseline"), std::string::npos);
  EXPECT_EQ(read_sweep_definition(dir.string()), product);
  // Broken ones name the file and what is wrong.
  const auto refused = [&](const std::string& yaml, const std::string& what) {
    std::ofstream(dir / "sweep.yaml") << yaml;
    try {
      read_sweep_definition(dir.string());
      ADD_FAILURE() << "accepted: " << yaml;
    } catch (const InputError& e) {
      EXPECT_NE(std::string(e.what()).find((dir / "sweep.yaml").string()), std::string::npos) << e.what();
      EXPECT_NE(std::string(e.what()).find(what), std::string::npos) << e.what();
    }
  };
  refused(
      "variants: [R]\nnetworks: [good]\nseeds: [1]\naxes:\n  - {key: a, values: [\"1\", \"2\"]}\ndesign: "
      "one_at_a_time\n",
      "needs its 'baseline'");
  refused("variants: [R]\nnetworks: [good]\nseeds: [1]\naxes: []\ndesign: sideways\n", "'sideways' is not allowed");
  refused(
      "variants: [R]\nnetworks: [good]\nseeds: [1]\naxes:\n  - {key: a, values: [\"1\", \"2\"], baseline: \"3\"}\n"
      "design: one_at_a_time\n",
      "the baseline value 3 is not one of its values");
}

TEST(SweepIndex, ADefinedSweepWhoseRunsHaveNotStartedHasNone) {
  // A sweep submitted to a cluster has its definition before any task made DIR/runs.
  const auto dir = fresh_dir("defined_no_runs");
  write_sweep_definition(dir.string(), one_at_a_time_grid());
  const SweepIndex index = scan_sweep(dir.string());
  EXPECT_TRUE(index.runs.empty());
  EXPECT_TRUE(index.unfinished.empty());
  EXPECT_THROW(scan_sweep((dir / "nothing").string()), InputError);
  fs::remove(dir / "sweep.yaml");
  EXPECT_THROW(scan_sweep(dir.string()), InputError);  // neither a definition nor runs
}

TEST(OneAtATime, SlicesPinTheAxesTheyLeaveOpenToTheBaseline) {
  const auto dir = fresh_dir("oat_slices");
  const SweepGrid g = one_at_a_time_grid();
  write_sweep_definition(dir.string(), g);
  for (const auto& j : make_sweep_jobs(dir.string(), g)) fake_run(j, 20);
  const SweepIndex index = scan_sweep(dir.string());
  ASSERT_EQ(index.runs.size(), 16u);
  EXPECT_EQ(index.values_of("a"), (Values{"1", "2", "4"}));
  EXPECT_EQ(at_baseline(index, {}), (Where{{"a", "2"}, {"b", "x"}}));
  EXPECT_EQ(at_baseline(index, {{"a", "4"}}), (Where{{"a", "4"}, {"b", "x"}}));
  EXPECT_EQ(at_baseline(index, {}, "a"), (Where{{"b", "x"}}));
  const SweepIndex cell = select_runs(index, at_baseline(index, {{"a", "4"}}));
  ASSERT_EQ(cell.runs.size(), 4u);
  for (const auto& r : cell.runs) EXPECT_EQ(r.cell_name(), "a=4");
  EXPECT_NO_THROW(require_one_cell(cell, "report"));
  // Along a: the baseline and a's other cells, b at its baseline.
  const SweepIndex line = select_runs(index, at_baseline(index, {}, "a"));
  EXPECT_EQ(line.runs.size(), 12u);
  // Without the pinning, b = x holds the baseline and a's cells: more than one cell.
  EXPECT_THROW(require_one_cell(select_runs(index, {{"b", "x"}}), "report"), InputError);
  // A product grid's slices are left as they are.
  SweepIndex product = index;
  product.grid->baseline.clear();
  EXPECT_EQ(at_baseline(product, {{"a", "4"}}), (Where{{"a", "4"}}));
}

}  // namespace
}  // namespace wmsim
