// End-to-end tests of network.model ns3 (docs/network.md): every built-in variant runs on the
// thesis world over ns-3's WiFi, the same seed gives the same bytes at any thread count, and a
// run repeats from its own scenario.yaml.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <string>

#include "base/csv.hpp"
#include "cli_support.hpp"
#include "model/variants.hpp"

namespace wmsim {
namespace {

namespace fs = std::filesystem;
using test::fresh_dir;
using test::slurp;
using test::wmsim;

void write(const fs::path& p, const std::string& text) { std::ofstream(p, std::ios::binary) << text; }

TEST(NetworkNs3, EveryBuiltInVariantRunsOnTheThesisWorldOverNs3) {
  const auto d = fresh_dir("ns3_variants");
  write(d / "scenario.yaml", "network:\n  model: ns3\n");
  for (const std::string& v : variant_names()) {
    const fs::path out = d / v;
    const auto r = wmsim("run " + (d / "scenario.yaml").string() + " --variant " + v +
                         " --duration 5 --record full --out " + out.string());
    ASSERT_EQ(r.status, 0) << v << ": " << r.err;
    const CsvTable est = CsvTable::read((out / "estimates.csv").string(), {"x", "y", "theta"});
    for (std::size_t i = 0; i < est.rows(); ++i)
      for (const char* c : {"x", "y", "theta"}) ASSERT_TRUE(std::isfinite(est.number(i, est.column(c)))) << v;
    const CsvTable msg =
        CsvTable::read((out / "messages.csv").string(), {"sent_t", "network_state", "delivered", "latency"});
    // 167 periods of 3 robots broadcasting to 2, each message's row once its fate is known.
    ASSERT_EQ(msg.rows(), 167u * 3u * 2u) << v;
    std::size_t delivered = 0;
    for (std::size_t i = 0; i < msg.rows(); ++i) {
      EXPECT_EQ(msg.text(i, msg.column("network_state")), "ns3");
      if (i > 0) {
        EXPECT_GE(msg.number(i, msg.column("sent_t")), msg.number(i - 1, msg.column("sent_t")));
      }
      if (msg.number(i, msg.column("delivered")) == 1.0) {
        ++delivered;
        EXPECT_GT(msg.number(i, msg.column("latency")), 0.0);
      }
    }
    EXPECT_GT(delivered, msg.rows() * 8 / 10) << v;
  }
}

TEST(NetworkNs3, TheSameSeedGivesTheSameBytesAtAnyThreadCountAndFromItsOwnScenario) {
  const auto d = fresh_dir("ns3_same");
  write(d / "scenario.yaml",
        "network:\n  model: ns3\n  ns3:\n    fading: rayleigh\n    background: {stations: 2, rate: 200}\n");
  const std::string base = "run " + (d / "scenario.yaml").string() + " --variant U --duration 4 --record full";
  ASSERT_EQ(wmsim(base + " --threads 1 --out " + (d / "a").string()).status, 0);
  ASSERT_EQ(wmsim(base + " --threads 2 --out " + (d / "b").string()).status, 0);
  const auto again =
      wmsim("run " + (d / "a" / "scenario.yaml").string() + " --record full --out " + (d / "c").string());
  ASSERT_EQ(again.status, 0) << again.err;
  for (const char* f : {"messages.csv", "estimates.csv", "errors.csv", "summary.csv", "scenario.yaml"}) {
    EXPECT_EQ(slurp(d / "a" / f), slurp(d / "b" / f)) << f;
    EXPECT_EQ(slurp(d / "a" / f), slurp(d / "c" / f)) << f;
  }
  const std::string scenario = slurp(d / "a" / "scenario.yaml");
  EXPECT_NE(scenario.find("  model: ns3"), std::string::npos);
  EXPECT_NE(scenario.find("    fading: rayleigh"), std::string::npos);
  EXPECT_EQ(scenario.find("  trace:"), std::string::npos);
  const auto other = wmsim(base + " --seed 2 --out " + (d / "e").string());
  ASSERT_EQ(other.status, 0);
  EXPECT_NE(slurp(d / "a" / "messages.csv"), slurp(d / "e" / "messages.csv"));
}

TEST(NetworkNs3, BadKeysAreRefusedBeforeAnythingIsWritten) {
  const auto d = fresh_dir("ns3_bad");
  const auto r = wmsim("run --set network.model=ns3 --set network.ns3.path_loss_exponent=0.5 --duration 2 --out " +
                       (d / "out").string());
  EXPECT_EQ(r.status, 2);
  EXPECT_NE(r.err.find("network.ns3.path_loss_exponent: 0.5 is out of range"), std::string::npos) << r.err;
  EXPECT_FALSE(fs::exists(d / "out"));
}

}  // namespace
}  // namespace wmsim
