// Studies of any shape, end to end through the program: grid axes, worlds as an axis, slices,
// shards and collect, status, sensitivity figures, and the folder size at record level summary.

#include <gtest/gtest.h>

#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <set>
#include <string>

#include "tests/sim/cli_support.hpp"

namespace wmsim::test {
namespace {

namespace fs = std::filesystem;

const std::string kGrid =
    "--variants S,T --networks good,bad --seeds 2 --duration 2 --grid network.bad.latency_mean=0.3,0.6 --jobs 2";

std::string first_line(const std::string& text) { return text.substr(0, text.find('\n')); }

TEST(Study, AGridAxisBecomesAColumnAndAFolderLevel) {
  const auto d = fresh_dir("grid_axis") / "G";
  const CliResult r = wmsim("sweep " + kGrid + " --out " + d.string());
  ASSERT_EQ(r.status, 0) << r.err;
  const std::string csv = slurp(d / "summary.csv");
  EXPECT_EQ(first_line(csv),
            "variant,network,network.bad.latency_mean,target_kind,quantity,n,min,q1,median,q3,max,mean,report_times,"
            "coverage,made_by");
  // 2 variants x 2 networks x 2 values x 6 statistics, in order: variant, network, value.
  EXPECT_EQ(std::count(csv.begin(), csv.end(), '\n'), 1 + 2 * 2 * 2 * 6);
  EXPECT_NE(csv.find("\nS,good,0.3,self,pose,"), std::string::npos);
  EXPECT_LT(csv.find("\nS,good,0.6,"), csv.find("\nS,bad,0.3,"));
  EXPECT_TRUE(fs::is_regular_file(d / "runs" / "network.bad.latency_mean=0.6" / "T-bad-2" / "summary.csv"));
  EXPECT_NE(slurp(d / "runs" / "network.bad.latency_mean=0.6" / "T-bad-2" / "scenario.yaml").find("latency_mean: 0.6"),
            std::string::npos);
  EXPECT_NE(slurp(d / "sweep.yaml").find("network.bad.latency_mean"), std::string::npos);
}

TEST(Study, ScenariosAreAnAxisNamedByTheirFiles) {
  const auto d = fresh_dir("scenarios");
  const std::string src = std::string(WMSIM_SOURCE_DIR) + "/scenarios/";
  const CliResult r =
      wmsim("sweep --scenarios " + src + "thesis.yaml," + src +
            "realism-ball.yaml --variants R --networks good --seeds 1 --duration 2 --out " + (d / "W").string());
  ASSERT_EQ(r.status, 0) << r.err;
  const std::string csv = slurp(d / "W" / "summary.csv");
  EXPECT_EQ(first_line(csv),
            "variant,network,scenario,target_kind,quantity,n,min,q1,median,q3,max,mean,report_times,coverage,made_by");
  EXPECT_NE(csv.find("\nR,good,realism-ball,ball,position,"), std::string::npos);
  // Each world's run is the run of that scenario file.
  const CliResult one = wmsim(
      "run " + src + "realism-ball.yaml --variant R --network good --seed 1 --duration 2 --record summary --out " +
      (d / "one").string());
  ASSERT_EQ(one.status, 0) << one.err;
  EXPECT_EQ(slurp(d / "W" / "runs" / "scenario=realism-ball" / "R-good-1" / "summary.csv"),
            slurp(d / "one" / "summary.csv"));
  // A world and an axis together, and the two worlds compared in one figure.
  const CliResult c =
      wmsim("compare " + (d / "W").string() + " R R --where scenario=thesis --against-where scenario=realism-ball");
  ASSERT_EQ(c.status, 0) << c.err;
  EXPECT_TRUE(
      fs::is_regular_file(d / "W" / "figures" / "compare-R-R-all-scenario=thesis-vs-scenario=realism-ball.png"));
}

TEST(Study, ShardsAndCollectGiveTheUnshardedSummaryByteForByte) {
  const auto d = fresh_dir("shards");
  ASSERT_EQ(wmsim("sweep " + kGrid + " --out " + (d / "whole").string()).status, 0);
  const std::string out = " --out " + (d / "sharded").string();
  // Nothing run yet: collect names what is missing and exits 1.
  CliResult c = wmsim("sweep " + kGrid + out + " --collect");
  EXPECT_EQ(c.status, 1);
  EXPECT_NE(c.err.find("16 of 16 runs are not finished"), std::string::npos) << c.err;
  ASSERT_EQ(wmsim("sweep " + kGrid + out + " --shard 2/3").status, 0);
  c = wmsim("sweep " + kGrid + out + " --collect");
  EXPECT_EQ(c.status, 1);
  EXPECT_NE(c.err.find("11 of 16 runs are not finished"), std::string::npos) << c.err;
  EXPECT_NE(c.err.find("network.bad.latency_mean=0.3/S-good-1"), std::string::npos) << c.err;
  EXPECT_FALSE(fs::exists(d / "sharded" / "summary.csv"));
  const CliResult st = wmsim("sweep " + (d / "sharded").string() + " --status");
  ASSERT_EQ(st.status, 0) << st.err;
  EXPECT_NE(st.out.find("5 of 16 runs finished"), std::string::npos) << st.out;
  EXPECT_NE(st.out.find("summary.csv: not yet"), std::string::npos) << st.out;
  ASSERT_EQ(wmsim("sweep " + kGrid + out + " --shard 1/3").status, 0);
  ASSERT_EQ(wmsim("sweep " + kGrid + out + " --shard 3/3").status, 0);
  c = wmsim("sweep " + kGrid + out + " --collect");
  ASSERT_EQ(c.status, 0) << c.err;
  EXPECT_EQ(slurp(d / "sharded" / "summary.csv"), slurp(d / "whole" / "summary.csv"));
  EXPECT_EQ(slurp(d / "sharded" / "sweep.yaml"), slurp(d / "whole" / "sweep.yaml"));
  // A mistyped --collect (another grid) fails and leaves the folder's grid as it was.
  const std::string yaml = slurp(d / "sharded" / "sweep.yaml");
  EXPECT_EQ(wmsim("sweep " + kGrid + " --grid robots.max_speed=1,2" + out + " --collect").status, 1);
  EXPECT_EQ(slurp(d / "sharded" / "sweep.yaml"), yaml);
  // Shards of another slicing find every run finished and redo none.
  const CliResult again = wmsim("sweep " + kGrid + out + " --shard 1/2");
  ASSERT_EQ(again.status, 0) << again.err;
  EXPECT_NE(again.out.find("8 done before, 0 run now"), std::string::npos) << again.out;
  // A shard of another grid is refused before it touches anything.
  const CliResult other = wmsim("sweep " + kGrid + " --grid robots.max_speed=1,2" + out + " --shard 1/2");
  EXPECT_EQ(other.status, 2);
  EXPECT_NE(other.err.find("holds another grid"), std::string::npos) << other.err;
}

TEST(Study, SlicesAndFiguresOfAGrid) {
  const auto d = fresh_dir("slices") / "G";
  ASSERT_EQ(wmsim("sweep " + kGrid + " --out " + d.string()).status, 0);
  // A comparison or report pools one cell: the open axis must be pinned.
  CliResult r = wmsim("compare " + d.string() + " S T");
  EXPECT_EQ(r.status, 2);
  EXPECT_NE(r.err.find("more than one value of network.bad.latency_mean (0.3, 0.6)"), std::string::npos) << r.err;
  r = wmsim("report " + d.string() + " --where network.bad.latency_mean=0.60");  // equal as numbers
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_TRUE(fs::is_regular_file(d / "report-network.bad.latency_mean=0.60.md"));
  r = wmsim("compare " + d.string() + " S T --where network.bad.latency_mean=0.45");
  EXPECT_EQ(r.status, 2);
  EXPECT_NE(r.err.find("the sweep holds network.bad.latency_mean = 0.3, 0.6"), std::string::npos) << r.err;
  r = wmsim("compare " + d.string() + " S T --where seed=1");
  EXPECT_EQ(r.status, 2);
  EXPECT_NE(r.err.find("its axes: network.bad.latency_mean"), std::string::npos) << r.err;
  // The sensitivity figure and its numbers.
  r = wmsim("plot " + d.string() + " --x network.bad.latency_mean --target teammate --quantity twist");
  ASSERT_EQ(r.status, 0) << r.err;
  const fs::path png = d / "figures" / "sensitivity-network.bad.latency_mean-teammate-twist.png";
  const std::string bytes = slurp(png);
  EXPECT_EQ(bytes.substr(0, 8), std::string("\x89PNG\r\n\x1a\n", 8));
  EXPECT_GT(bytes.size(), 10000u);
  const std::string csv = slurp(fs::path(png).replace_extension(".csv"));
  EXPECT_EQ(first_line(csv), "variant,network,network.bad.latency_mean,seeds,n,q1,median,q3,mean");
  EXPECT_EQ(std::count(csv.begin(), csv.end(), '\n'), 1 + 2 * 2 * 2);
  EXPECT_EQ(wmsim("plot " + d.string() + " --x duration").status, 2);
  EXPECT_EQ(wmsim("plot " + d.string() + " --x network.bad.latency_mean --target ball --quantity pose").status, 2);
  EXPECT_EQ(wmsim("plot " + d.string() + " --x network.bad.latency_mean --variants Q").status, 2);
  // A cell against a sweep without axes: B's slice is not A's.
  const auto flat = d.parent_path() / "flat";
  ASSERT_EQ(wmsim("sweep --variants T --networks good,bad --seeds 2 --duration 2 --out " + flat.string()).status, 0);
  r = wmsim("compare " + d.string() + " T T --where network.bad.latency_mean=0.3 --against " + flat.string());
  EXPECT_EQ(r.status, 0) << r.err;
  // Values are trimmed; numeric ones are drawn in increasing order whatever the grid's.
  const auto unsorted = d.parent_path() / "unsorted";
  ASSERT_EQ(
      wmsim(
          "sweep --variants T --networks bad --seeds 1 --duration 2 --grid 'network.bad.latency_mean=0.6, 0.3' --out " +
          unsorted.string())
          .status,
      0);
  EXPECT_TRUE(fs::is_directory(unsorted / "runs" / "network.bad.latency_mean=0.3"));
  ASSERT_EQ(wmsim("plot " + unsorted.string() + " --x network.bad.latency_mean").status, 0);
  const std::string rows = slurp(unsorted / "figures" / "sensitivity-network.bad.latency_mean-ball-position.csv");
  EXPECT_LT(rows.find("T,bad,0.3,"), rows.find("T,bad,0.6,")) << rows;
}

TEST(Study, PlotOfASweepWithoutFinishedRunsIsRefused) {
  const auto d = fresh_dir("plot_empty") / "G";
  fs::create_directories(d / "runs");
  std::ofstream(d / "sweep.yaml")
      << "variants: [T]\nnetworks: [good]\nseeds: [1]\naxes: [{key: duration, values: [\"1\", \"2\"]}]\n";
  const CliResult r = wmsim("plot " + d.string() + " --x duration");
  EXPECT_EQ(r.status, 2);
  EXPECT_NE(r.err.find("no finished runs"), std::string::npos) << r.err;
}

TEST(Study, ASweepAskingForSamplesRerunsFinishedRunsWithoutThem) {
  const auto d = fresh_dir("samples") / "G";
  const std::string grid = "sweep --variants T --networks good --seeds 2 --duration 2 --out " + d.string();
  ASSERT_EQ(wmsim(grid).status, 0);
  EXPECT_FALSE(fs::exists(d / "runs" / "T-good-1" / "errors.bin"));
  const CliResult r = wmsim(grid + " --record samples");
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_NE(r.out.find("2 run now, 2 of them stale"), std::string::npos) << r.out;
  EXPECT_TRUE(fs::exists(d / "runs" / "T-good-1" / "errors.bin"));
  // And a sweep at level summary takes them as they are.
  EXPECT_NE(wmsim(grid).out.find("2 done before, 0 run now"), std::string::npos);
}

TEST(Study, BadGridsAreRefusedNamingTheOption) {
  const auto d = fresh_dir("bad_grid");
  const std::string out = " --out " + (d / "G").string();
  struct Case {
    std::string args, expect;
  } cases[] = {
      {"--grid network.bad.latency_mean=0.1", "network.bad.latency_mean: 0.1 must exceed latency_min"},
      {"--grid estimators.variant=S,T", "give it with --variants"},
      {"--grid seed=1,2", "give it with --seeds"},
      {"--grid [seed]=1,2", "give it with --seeds"},  // the key in its canonical form
      {"--grid duration=1 --grid [duration]=2", "given twice"},
      {"--grid duration=1,1.0", "equals another as a number"},
      {"--grid no.such.key=1,2", "no.such.key"},
      {"--grid duration=", "expected KEY=V1,V2"},
      {"--grid duration=1,,2", "an empty value"},
      {"--grid duration=1,1", "listed twice"},
      {"--grid duration=1 --grid duration=2", "given twice"},
      {"--shard 3/2", "--shard 3/2"},
      {"--shard x", "expected K/N"},
      {"--shard 1/2 --collect", "exclude each other"},
      {"--slurm-tasks 3", "go with --slurm"},
      {"thesis.yaml --scenarios a.yaml", "not both"},
      {"--scenarios -", "standard input"},
      {"- --slurm", "the cluster's tasks cannot read"},
      {"--vary duration=1,2 --grid seed_of=1", "--vary cannot be combined with --grid"},
      {"--vary no.such.key=1,2", "no.such.key"},
      {"--vary estimators.ball_pf.particles=0", "estimators.ball_pf.particles"},
      {"--vary estimators.variant=S", "give it with --variants"},
      {"--vary duration=1,1.0", "equals another as a number"},
  };
  for (const Case& c : cases) {
    const CliResult r = wmsim("sweep --seeds 1 --variants S --networks good " + c.args + out);
    EXPECT_EQ(r.status, 2) << c.args << ": " << r.err;
    EXPECT_NE(r.err.find(c.expect), std::string::npos) << c.args << ": " << r.err;
    EXPECT_FALSE(fs::exists(d / "G" / "runs")) << c.args;
  }
  EXPECT_EQ(wmsim("sweep " + (d / "nothing").string() + " --status").status, 2);
}

TEST(Study, ARunFolderAtRecordLevelSummaryStaysSmallWhateverItsDuration) {
  const auto d = fresh_dir("small");
  for (const char* duration : {"10", "600"}) {
    const fs::path run = d / duration;
    ASSERT_EQ(
        wmsim(std::string("run --variant T --duration ") + duration + " --record summary --out " + run.string()).status,
        0);
    std::uintmax_t bytes = 0;
    std::set<std::string> names;
    for (const auto& e : fs::directory_iterator(run)) {
      bytes += e.file_size();
      names.insert(e.path().filename().string());
    }
    EXPECT_EQ(names, (std::set<std::string>{"scenario.yaml", "provenance.yaml", "summary.csv", "errors.sketch",
                                            "consistency.csv", "nees.csv"}));
    EXPECT_LE(bytes, 64u * 1024u) << duration << " s";
    std::printf("a %s s run's folder at record level summary: %ju bytes\n", duration, bytes);
  }
}

TEST(Study, VaryOneKeyAtATimeFromTheScenariosValue) {
  const auto d = fresh_dir("vary") / "V";
  const CliResult r = wmsim(
      "sweep --variants S,SC --networks good --seeds 2 --duration 2 --jobs 2 "
      "--vary estimators.ball_pf.particles=50,200 --vary estimators.history.max_count=4,16 --out " +
      d.string());
  ASSERT_EQ(r.status, 0) << r.err;
  // The baseline (particles 100, max_count 16 as shipped) and one cell per other value.
  const std::string yaml = slurp(d / "sweep.yaml");
  EXPECT_NE(yaml.find("values: [\"50\", \"100\", \"200\"]"), std::string::npos) << yaml;
  EXPECT_NE(yaml.find("design: one_at_a_time"), std::string::npos) << yaml;
  std::set<std::string> cells;
  for (const auto& e : fs::directory_iterator(d / "runs")) cells.insert(e.path().filename().string());
  EXPECT_EQ(cells, (std::set<std::string>{"baseline", "estimators.ball_pf.particles=200",
                                          "estimators.ball_pf.particles=50", "estimators.history.max_count=4"}));
  // The baseline is the scenario's run, a cell the run with its one key set.
  const auto one = [&](const std::string& set, const std::string& name) {
    const CliResult o = wmsim("run --variant S --network good --seed 2 --duration 2 --record summary " + set +
                              " --out " + (d.parent_path() / name).string());
    EXPECT_EQ(o.status, 0) << o.err;
    return slurp(d.parent_path() / name / "summary.csv");
  };
  EXPECT_EQ(slurp(d / "runs" / "baseline" / "S-good-2" / "summary.csv"), one("", "plain"));
  EXPECT_EQ(slurp(d / "runs" / "estimators.ball_pf.particles=50" / "S-good-2" / "summary.csv"),
            one("--set estimators.ball_pf.particles=50", "fifty"));
  // summary.csv has a column per key, each cell's row with the baseline's other values.
  const std::string csv = slurp(d / "summary.csv");
  EXPECT_EQ(first_line(csv),
            "variant,network,estimators.ball_pf.particles,estimators.history.max_count,target_kind,"
            "quantity,n,min,q1,median,q3,max,mean,report_times,coverage,made_by");
  EXPECT_NE(csv.find("\nS,good,50,16,ball,position,"), std::string::npos);
  EXPECT_EQ(csv.find("\nS,good,50,4,"), std::string::npos);
  // The status says what the design is; a plot along one key pins the other to its baseline.
  EXPECT_NE(wmsim("sweep " + d.string() + " --status").out.find("4 cells (one axis at a time)"), std::string::npos);
  const CliResult p = wmsim("plot " + d.string() + " --x estimators.ball_pf.particles");
  ASSERT_EQ(p.status, 0) << p.err;
  // The report: the findings at the baseline, and how they move one key at a time.
  const CliResult rep = wmsim("report " + d.string());
  ASSERT_EQ(rep.status, 0) << rep.err;
  const std::string md = slurp(d / "report.md");
  EXPECT_NE(md.find("## Robustness of the verdicts"), std::string::npos);
  EXPECT_NE(md.find("| ball_pf.particles | 50, **100**, 200 |"), std::string::npos);
  EXPECT_NE(md.find("| history.max_count | 4, **16** |"), std::string::npos);
  // --robustness takes one-at-a-time sweeps only.
  const auto flat = d.parent_path() / "flat";
  ASSERT_EQ(wmsim("sweep --variants S --networks good --seeds 1 --duration 1 --out " + flat.string()).status, 0);
  const CliResult bad = wmsim("report " + d.string() + " --robustness " + flat.string());
  EXPECT_EQ(bad.status, 2);
  EXPECT_NE(bad.err.find("neither a one-at-a-time sweep nor a design of points"), std::string::npos) << bad.err;
  const CliResult good = wmsim("report " + flat.string() + " --robustness " + d.string());
  EXPECT_EQ(good.status, 0) << good.err;
  EXPECT_NE(slurp(flat / "report.md").find("## Robustness of the verdicts"), std::string::npos);
}

}  // namespace
}  // namespace wmsim::test

namespace wmsim::test {
namespace {

TEST(Study, AMatchSweepPoolsComparesAndReportsTheOpponents) {
  const auto d = fresh_dir("match_sweep") / "M";
  const std::string match = std::string(WMSIM_SOURCE_DIR) + "/scenarios/match.yaml";
  const CliResult r =
      wmsim("sweep " + match +
            " --variants O,T --networks good --seeds 2 --duration 3 --jobs 2 --record samples --out " + d.string());
  ASSERT_EQ(r.status, 0) << r.err;
  const std::string summary = slurp(d / "summary.csv");
  EXPECT_NE(summary.find("T,good,opponents,gospa,"), std::string::npos) << summary;
  EXPECT_NE(summary.find("O,good,opponents,ospa,"), std::string::npos) << summary;
  const CliResult c = wmsim("compare " + d.string() + " O T");
  ASSERT_EQ(c.status, 0) << c.err;
  EXPECT_NE(c.out.find("compare-O-T-all-opponents.png"), std::string::npos) << c.out;
  EXPECT_EQ(slurp(d / "figures" / "compare-O-T-all-opponents.png").substr(1, 3), "PNG");
  const CliResult p = wmsim("plot " + d.string() + " --x seed --target opponents --quantity gospa");
  EXPECT_EQ(p.status, 2);  // seed is no axis: the message says which there are
  const CliResult rep = wmsim("report " + d.string());
  ASSERT_EQ(rep.status, 0) << rep.err;
  const std::string md = slurp(d / "report.md");
  EXPECT_NE(md.find("## Opponents"), std::string::npos);
  EXPECT_NE(md.find("| T | good | 2 | "), std::string::npos);
  // A thesis sweep's report has no such section.
  const auto t = fresh_dir("thesis_sweep_no_opponents") / "S";
  ASSERT_EQ(wmsim("sweep --variants T --networks good --seeds 1 --duration 2 --out " + t.string()).status, 0);
  ASSERT_EQ(wmsim("report " + t.string()).status, 0);
  EXPECT_EQ(slurp(t / "report.md").find("## Opponents"), std::string::npos);
  EXPECT_EQ(slurp(t / "summary.csv").find("opponents"), std::string::npos);
}

// Grids and slices that would say one thing and do another are refused with what to do instead.
TEST(Study, AmbiguousGridsAndSlicesAreRefused) {
  const auto d = fresh_dir("study_ambiguous");
  const std::string base = "sweep --variants O --networks good --seeds 1 --duration 1 ";
  struct Case {
    std::string args, expect;
  };
  const Case cases[] = {
      // [1,2] and [1, 2] are one value.
      {base + "--grid \"robots.team.0.start=[-2,0,0],[-2, 0, 0]\" --out " + (d / "a").string(),
       "--grid robots.team.0.start: the value [-2, 0, 0] is listed twice"},
      // --set or --duration on an axis would lose to it silently.
      {base + "--grid robots.max_speed=1,2 --set robots.max_speed=3 --out " + (d / "b").string(),
       "--set robots.max_speed=3: robots.max_speed is an axis of the sweep too (--grid robots.max_speed=1,2); give its "
       "values there only"},
      {"sweep --variants O --networks good --seeds 1 --grid duration=1,2 --duration 3 --out " + (d / "c").string(),
       "--duration 3: duration is an axis of the sweep too"},
      // A grid past the bound is refused before it is built, with its product.
      {"sweep --seeds 100000 --grid robots.max_speed=1,2,3,4,5,6 --out " + (d / "e").string(),
       "the grid has 10 variants x 3 networks x 6 cells (6 robots.max_speed) x 100000 seeds = 1.8e+07 runs; at most "
       "5000000"},
  };
  for (const Case& c : cases) {
    const auto r = wmsim(c.args);
    EXPECT_EQ(r.status, 2) << c.args << "\n" << r.err;
    EXPECT_NE(r.err.find(c.expect), std::string::npos) << c.args << "\n" << r.err;
  }
  // --collect of a folder that does not exist says every run is missing, and creates nothing.
  const auto collect = wmsim(base + "--collect --out " + (d / "nowhere").string());
  EXPECT_EQ(collect.status, 1);
  EXPECT_NE(collect.err.find("1 of 1 runs are not finished (the folder does not exist)"), std::string::npos)
      << collect.err;
  EXPECT_FALSE(fs::exists(d / "nowhere"));
  // The README's own example of list values: two cells, and a slice may fix an axis once only.
  const auto ok = wmsim(base + "--grid \"robots.team.0.start=[-2, 0, 0],[-3, 1, 0]\" --out " + (d / "ok").string());
  ASSERT_EQ(ok.status, 0) << ok.err;
  const auto twice = wmsim("compare " + (d / "ok").string() +
                           " O O --where \"robots.team.0.start=[-2, 0, 0]\" "
                           "--where \"robots.team.0.start=[-3, 1, 0]\"");
  EXPECT_EQ(twice.status, 2);
  EXPECT_NE(twice.err.find("robots.team.0.start is given twice (robots.team.0.start=[-2, 0, 0] too)"),
            std::string::npos)
      << twice.err;
  // A sensitivity figure over an axis with one value says so (not gnuplot's "empty x range").
  ASSERT_EQ(wmsim(base + "--grid robots.max_speed=1 --out " + (d / "one").string()).status, 0);
  const auto plot = wmsim("plot " + (d / "one").string() + " --x robots.max_speed");
  EXPECT_EQ(plot.status, 2);
  EXPECT_NE(
      plot.err.find(
          "--x robots.max_speed: the finished runs hold one value of it (1); a sensitivity figure needs two or more"),
      std::string::npos)
      << plot.err;
}

TEST(Study, FocusOnAnOpponentSaysItIsOne) {
  const auto d = fresh_dir("study_focus");
  ASSERT_EQ(
      wmsim("run " + std::string(WMSIM_SOURCE_DIR) + "/scenarios/match.yaml --duration 1 --out " + (d / "m").string())
          .status,
      0);
  const auto r = wmsim("render " + (d / "m").string() + " --focus opp1 --frames " + (d / "f").string());
  EXPECT_EQ(r.status, 2);
  EXPECT_NE(
      r.err.find(
          "--focus opp1: an opponent, which has no world model to show; allowed: a robot of the team, one of alpha, "
          "beta or gamma"),
      std::string::npos)
      << r.err;
}

}  // namespace
}  // namespace wmsim::test

namespace wmsim::test {
namespace {

TEST(Study, ARunPastItsCpuLimitIsStoppedAndEachFinishedRunHasItsCost) {
  const fs::path dir = fresh_dir("cpu_limit");
  // T for 10 s takes a few hundredths of a CPU second; for 1000 s, several seconds: past 1 s.
  CliResult r = wmsim("sweep --variants T --networks good --seeds 1 --duration 10 --cpu-limit 1 --out " +
                      (dir / "short").string());
  ASSERT_EQ(r.status, 0) << r.err;
  const std::string cost = slurp(dir / "short" / ".costs" / "T-good-1.cost");
  double cpu = -1, rss = -1;
  ASSERT_EQ(std::sscanf(cost.c_str(), "cpu_seconds %lf\npeak_rss_bytes %lf", &cpu, &rss), 2) << cost;
  EXPECT_GT(cpu, 0.0);
  EXPECT_LT(cpu, 1.0);
  EXPECT_GT(rss, 1e6);
  r = wmsim("sweep --variants T --networks good --seeds 1 --duration 1000 --cpu-limit 1 --out " +
            (dir / "long").string());
  EXPECT_EQ(r.status, 1);
  EXPECT_NE(r.err.find("run T-good-1: stopped past its CPU limit of 1 s"), std::string::npos) << r.err;
  EXPECT_FALSE(fs::exists(dir / "long" / "runs" / "T-good-1" / "summary.csv"));
  EXPECT_FALSE(fs::exists(dir / "long" / ".costs" / "T-good-1.cost"));
  r = wmsim("sweep --variants T --cpu-limit 0 --out " + (dir / "bad").string());
  EXPECT_EQ(r.status, 2);
  EXPECT_NE(r.err.find("--cpu-limit 0: out of range"), std::string::npos) << r.err;
}

}  // namespace
}  // namespace wmsim::test
