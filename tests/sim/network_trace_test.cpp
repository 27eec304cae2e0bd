// End-to-end tests of network.model trace (docs/network.md): every built-in variant runs on the
// thesis world replaying a measured trace; a bad trace is refused before anything is written; a
// run records the trace it read, and a sweep runs again the runs of a changed trace.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <map>
#include <string>

#include "base/csv.hpp"
#include "base/rng.hpp"
#include "cli_support.hpp"
#include "model/variants.hpp"

namespace wmsim {
namespace {

namespace fs = std::filesystem;
using test::fresh_dir;
using test::slurp;
using test::wmsim;

// A trace of 3000 messages sent every 10 ms: latencies of 20 ms plus an exponential tail, a burst
// of losses every 5 s.
fs::path write_trace(const fs::path& dir) {
  Rng rng(5, "test/trace");
  std::ofstream out(dir / "venue.csv");
  out << "send_time,latency\n";
  for (int i = 0; i < 3000; ++i) {
    const double t = 0.01 * i;
    out << t << ",";
    if (std::fmod(t, 5.0) < 0.4 || rng.uniform() < 0.05)
      out << "lost";
    else
      out << 0.02 - 0.015 * std::log(1.0 - rng.uniform());
    out << "\n";
  }
  return dir / "venue.csv";
}

void write(const fs::path& p, const std::string& text) { std::ofstream(p, std::ios::binary) << text; }

TEST(NetworkTrace, EveryBuiltInVariantRunsOnTheThesisWorldUnderATrace) {
  const auto d = fresh_dir("trace_variants");
  const fs::path trace = write_trace(d);
  write(d / "scenario.yaml", "network:\n  model: trace\n  trace:\n    file: venue.csv\n");
  for (const std::string& v : variant_names()) {
    const fs::path out = d / v;
    const auto r = wmsim("run " + (d / "scenario.yaml").string() + " --variant " + v +
                         " --duration 10 --record full --out " + out.string());
    ASSERT_EQ(r.status, 0) << v << ": " << r.err;
    EXPECT_NE(r.out.find("network trace venue.csv"), std::string::npos) << r.out;
    const CsvTable est = CsvTable::read((out / "estimates.csv").string(), {"x", "y", "theta"});
    for (std::size_t i = 0; i < est.rows(); ++i)
      for (const char* c : {"x", "y", "theta"}) ASSERT_TRUE(std::isfinite(est.number(i, est.column(c)))) << v;
    // Every message says it replayed the trace; the latencies are the trace's.
    const CsvTable msg = CsvTable::read((out / "messages.csv").string(), {"network_state", "delivered", "latency"});
    ASSERT_GT(msg.rows(), 0u) << v;
    int lost = 0;
    for (std::size_t i = 0; i < msg.rows(); ++i) {
      EXPECT_EQ(msg.text(i, msg.column("network_state")), "trace");
      if (msg.number(i, msg.column("delivered")) == 0.0)
        ++lost;
      else
        EXPECT_GE(msg.number(i, msg.column("latency")), 0.02 - 5e-7);
    }
    EXPECT_GT(lost, 0) << v;
    // The scenario names the trace by its absolute path, and loads back as it is.
    EXPECT_NE(slurp(out / "scenario.yaml").find("file: " + trace.string()), std::string::npos);
    EXPECT_NE(slurp(out / "provenance.yaml").find("role: network_trace"), std::string::npos);
  }
  // The run's scenario.yaml runs again to the same bytes.
  const auto again =
      wmsim("run " + (d / "T" / "scenario.yaml").string() + " --record full --out " + (d / "T2").string());
  ASSERT_EQ(again.status, 0) << again.err;
  for (const char* f : {"messages.csv", "estimates.csv", "summary.csv", "scenario.yaml", "provenance.yaml"})
    EXPECT_EQ(slurp(d / "T" / f), slurp(d / "T2" / f)) << f;
}

TEST(NetworkTrace, ABadTraceIsRefusedWithItsLineAndNothingIsWritten) {
  const auto d = fresh_dir("trace_bad");
  write(d / "t.csv", "latency\n0.02\n-0.5\n");
  write(d / "scenario.yaml", "network:\n  model: trace\n  trace:\n    file: t.csv\n");
  const auto r = wmsim("run " + (d / "scenario.yaml").string() + " --duration 2 --out " + (d / "out").string());
  EXPECT_EQ(r.status, 2);
  EXPECT_EQ(r.err, "wmsim: " + (d / "t.csv").string() + ":3:1: latency -0.5 is negative; allowed: >= 0\n");
  EXPECT_FALSE(fs::exists(d / "out"));
  EXPECT_FALSE(fs::exists(d / "out.partial"));
  const auto missing = wmsim("run --set network.model=trace --duration 2 --out " + (d / "out").string());
  EXPECT_EQ(missing.status, 2);
  EXPECT_NE(missing.err.find("network.trace.file: is empty"), std::string::npos) << missing.err;
  // Found from the working folder when given on the command line: the message names it whole.
  const auto gone = wmsim("run --set network.model=trace --set network.trace.file=" + (d / "none.csv").string() +
                          " --duration 2 --out " + (d / "out").string());
  EXPECT_EQ(gone.status, 2);
  EXPECT_NE(gone.err.find((d / "none.csv").string()), std::string::npos) << gone.err;
  EXPECT_FALSE(fs::exists(d / "out"));
}

TEST(NetworkTrace, TheThesisWorldsScenarioHasNoTraceKeys) {
  const auto r = wmsim("validate");
  ASSERT_EQ(r.status, 0);
  const std::size_t a = r.out.find("\nnetwork:"), b = r.out.find("\nestimators:");
  ASSERT_LT(a, b);
  const std::string network = r.out.substr(a, b - a);
  EXPECT_NE(network.find("  condition: good"), std::string::npos) << network;
  EXPECT_EQ(network.find("model:"), std::string::npos) << network;
  EXPECT_EQ(network.find("trace:"), std::string::npos) << network;
}

TEST(NetworkTrace, ASweepRunsAgainTheRunsOfAChangedTrace) {
  const auto d = fresh_dir("trace_sweep");
  write_trace(d);
  write(d / "scenario.yaml", "network:\n  model: trace\n  trace:\n    file: venue.csv\n");
  const std::string sweep = "sweep " + (d / "scenario.yaml").string() +
                            " --variants T --networks good --seeds 2 --duration 2 --jobs 1 --out " + (d / "s").string();
  const auto first = wmsim(sweep);
  ASSERT_EQ(first.status, 0) << first.err;
  EXPECT_NE(first.out.find("(0 done before, 2 run now)"), std::string::npos) << first.out;
  const auto again = wmsim(sweep);
  EXPECT_NE(again.out.find("(2 done before, 0 run now)"), std::string::npos) << again.out;
  std::ofstream(d / "venue.csv", std::ios::app) << "30.0,0.5\n";
  const auto edited = wmsim(sweep);
  ASSERT_EQ(edited.status, 0) << edited.err;
  EXPECT_NE(edited.out.find("2 of them stale: 2 made with another network_trace " + (d / "venue.csv").string()),
            std::string::npos)
      << edited.out;
}

// A one-column file of milliseconds as ping-like tools write them: bursts of slow, lossy
// messages in a fast channel.
fs::path write_ms_trace(const fs::path& dir) {
  Rng rng(7, "test/ms");
  std::ofstream out(dir / "ping.txt");
  bool slow = false;
  for (int i = 0; i < 6000; ++i) {
    if (rng.uniform() < (slow ? 0.05 : 0.01)) slow = !slow;
    if (rng.uniform() < (slow ? 0.5 : 0.02))
      out << "lost\n";
    else
      out << (slow ? 120.0 + rng.gamma(2.0, 40.0) : 15.0 + rng.gamma(3.0, 4.0)) << "\n";
  }
  return dir / "ping.txt";
}

TEST(NetworkFitCli, FitsATraceWritesItsFolderAndTheBlockRunsAsItIs) {
  const auto d = fresh_dir("fit_cli");
  const fs::path trace = write_ms_trace(d);
  const auto r = wmsim("network fit " + trace.string() + " --unit ms --out " + (d / "fit").string());
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_NE(r.out.find("6000 messages"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("BIC prefers 2"), std::string::npos) << r.out;
  for (const char* f : {"network.yaml", "fit.yaml", "cdf.csv", "qq.csv", "acf.csv", "loss_runs.csv", "fit.png"})
    EXPECT_TRUE(fs::is_regular_file(d / "fit" / f)) << f;
  EXPECT_FALSE(fs::exists(d / "fit.partial"));
  // The block printed is the file's, and the file is a scenario run accepts as it is.
  const std::string block = slurp(d / "fit" / "network.yaml");
  const std::size_t at = block.find("network:");
  ASSERT_NE(at, std::string::npos);
  EXPECT_NE(r.out.find(block.substr(at)), std::string::npos);
  const auto run = wmsim("run " + (d / "fit" / "network.yaml").string() + " --duration 2 --record summary --out " +
                         (d / "run").string());
  EXPECT_EQ(run.status, 0) << run.err;
  EXPECT_NE(slurp(d / "run" / "scenario.yaml").find("condition: custom"), std::string::npos);
  // The fit is a pure function of the trace and the seed.
  const auto again = wmsim("network fit " + trace.string() + " --unit ms --out " + (d / "fit2").string());
  for (const char* f : {"network.yaml", "fit.yaml", "cdf.csv", "qq.csv", "acf.csv", "loss_runs.csv"})
    EXPECT_EQ(slurp(d / "fit" / f), slurp(d / "fit2" / f)) << f;
  const CsvTable acf = CsvTable::read((d / "fit" / "acf.csv").string(), {"lag", "trace", "model"});
  EXPECT_EQ(acf.rows(), 50u);
}

TEST(NetworkFitCli, RefusesBadInputWithExit2AndWritesNothing) {
  const auto d = fresh_dir("fit_cli_bad");
  write(d / "neg.csv", "latency\n0.02\n-1\n");
  write(d / "ok.csv", "latency\n0.02\n");
  const std::string out = " --out " + (d / "out").string();
  const std::pair<std::string, std::string> cases[] = {
      {"network fit " + (d / "neg.csv").string() + out, (d / "neg.csv").string() + ":3:1: latency -1 is negative"},
      {"network fit " + (d / "none.csv").string() + out, "no such network trace"},
      {"network fit " + (d / "ok.csv").string() + " --states 7" + out,
       "--states 7: expected a whole number from 1 to 4"},
      {"network fit " + (d / "ok.csv").string() + " --unit us" + out, "--unit: 'us' is not allowed; allowed: s or ms"},
      {"network fit " + (d / "ok.csv").string() + " --link a->b" + out, "has no link column"},
      {"network fit " + (d / "ok.csv").string() + out, "1 messages are too few for 2 states"},
      {"network fit " + (d / "ok.csv").string() + " --interval 0" + out, "--interval: 0 is out of range"},
      {"network", "network: expected a subcommand; allowed: fit"},
  };
  for (const auto& [args, message] : cases) {
    const auto r = wmsim(args);
    EXPECT_EQ(r.status, 2) << args;
    EXPECT_NE(r.err.find(message), std::string::npos) << args << ": " << r.err;
    EXPECT_FALSE(fs::exists(d / "out")) << args;
    EXPECT_FALSE(fs::exists(d / "out.partial")) << args;
  }
}

}  // namespace
}  // namespace wmsim
