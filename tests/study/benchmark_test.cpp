// The benchmark suite as data: the shipped suite reads, every world it names loads and validates
// as a scenario, its seeds stay clear of the tuning split, and a bad suite is refused with its
// line, column, key and what is allowed.

#include "study/benchmark.hpp"

#include <gtest/gtest.h>

#include <string>

#include "base/errors.hpp"
#include "scenarios/scenario_io.hpp"
#include "scenarios/shipped.hpp"

namespace wmsim {
namespace {

std::string error_of(const std::string& text) {
  try {
    parse_benchmark_suite(text, "s.yaml");
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

const char* const kGood =
    "name: t\nversion: 2\nworlds:\n  - {name: thesis, why: w}\nnetworks: [good]\nseeds: [1, 6]\nduration: 5\n"
    "margin: 0.02\nalpha: 0.05\nmin_coverage: 0.9\nmax_cpu_s: 60\n";

TEST(BenchmarkSuite, TheShippedSuiteReadsAndEveryWorldLoads) {
  const BenchmarkSuite s = shipped_benchmark_suite();
  EXPECT_EQ(s.name, "wmsim-bench");
  EXPECT_GE(s.version, 1);
  // The worlds the suite promises: the thesis world, realism-all, a five-robot per-link world, a
  // match and two of the mismatch family.
  std::size_t mismatch = 0;
  bool thesis = false, realism = false, match = false, team = false;
  for (const BenchmarkWorld& w : s.worlds) {
    const auto text = shipped_text(shipped_scenarios(), w.name);
    ASSERT_TRUE(text) << w.name;
    const Scenario sc = load_scenario_text(std::string(*text), w.name + ".yaml");
    EXPECT_NO_THROW(validate_scenario(sc, w.name + ".yaml")) << w.name;
    EXPECT_FALSE(w.why.empty());
    thesis |= w.name == "thesis";
    realism |= w.name == "realism-all";
    match |= !sc.opponents.team.empty();
    team |= sc.robots.team.size() >= 5 && sc.network.links == LinkSharing::per_link;
    mismatch += w.name.rfind("mismatch-", 0) == 0 ? 1 : 0;
  }
  EXPECT_TRUE(thesis && realism && match && team);
  EXPECT_GE(mismatch, 2u);
  EXPECT_TRUE(s.last_seed < kTuningSeeds.first || s.first_seed > kTuningSeeds.last);
  EXPECT_GE(s.last_seed - s.first_seed + 1, 20u);
}

TEST(BenchmarkSuite, AGoodSuiteReads) {
  const BenchmarkSuite s = parse_benchmark_suite(kGood, "s.yaml");
  EXPECT_EQ(s.version, 2);
  EXPECT_EQ(s.first_seed, 1u);
  EXPECT_EQ(s.last_seed, 6u);
  EXPECT_DOUBLE_EQ(s.duration, 5);
  EXPECT_NE(benchmark_suite_listing(s).find("runs per entry: 6"), std::string::npos);
}

TEST(BenchmarkSuite, BadSuitesNameWhereAndWhatIsAllowed) {
  const std::string good = kGood;
  const auto with = [&](const std::string& from, const std::string& to) {
    std::string t = good;
    t.replace(t.find(from), from.size(), to);
    return t;
  };
  std::string e = error_of(with("seeds: [1, 6]", "seeds: [1090, 1110]"));
  EXPECT_NE(e.find("s.yaml:6:"), std::string::npos) << e;
  EXPECT_NE(e.find("tuning split 1001..1100"), std::string::npos) << e;
  e = error_of(with("name: thesis", "name: nowhere"));
  EXPECT_NE(e.find("s.yaml:4:"), std::string::npos) << e;
  EXPECT_NE(e.find("'nowhere' is not a shipped scenario; allowed: "), std::string::npos) << e;
  EXPECT_NE(e.find("match"), std::string::npos) << e;
  e = error_of(with("margin: 0.02", "margni: 0.02"));
  EXPECT_NE(e.find("unknown key 'margni'"), std::string::npos) << e;
  e = error_of(with("margin: 0.02", "margin: 2"));
  EXPECT_NE(e.find("margin: 2 is out of range"), std::string::npos) << e;
  e = error_of(with("networks: [good]", "networks: [good, good]"));
  EXPECT_NE(e.find("'good' is listed twice"), std::string::npos) << e;
  e = error_of(with("networks: [good]", "networks: [fast]"));
  EXPECT_NE(e.find("allowed: good, medium, bad"), std::string::npos) << e;
  e = error_of(with("seeds: [1, 6]", "seeds: [1, 3]"));
  EXPECT_NE(e.find("at least 6"), std::string::npos) << e;
  e = error_of(with("version: 2", "version: 1.5"));
  EXPECT_NE(e.find("whole number"), std::string::npos) << e;
  e = error_of(with("duration: 5\n", ""));
  EXPECT_NE(e.find("needs 'duration'"), std::string::npos) << e;
  e = error_of("worlds: [");
  EXPECT_NE(e.find("s.yaml:1:"), std::string::npos) << e;
}

}  // namespace
}  // namespace wmsim
