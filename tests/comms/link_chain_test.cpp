#include "comms/link_chain.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <stdexcept>
#include <vector>

#include "tests/comms/stats.hpp"

namespace wmsim {
namespace {

// Walks a chain from 0 to horizon_ns switch by switch, measuring exactly the time spent in each
// state and the length of every dwell that starts and ends inside the horizon.
struct ChainRun {
  double good_s = 0.0, bad_s = 0.0;
  std::vector<double> good_dwells_s, bad_dwells_s;
};

ChainRun walk(LinkChain& chain, TimeNs horizon_ns) {
  ChainRun run;
  TimeNs t_ns = 0;
  bool first = true;
  chain.state_at(0);
  while (t_ns < horizon_ns) {
    const LinkState s = chain.state();
    const TimeNs end_ns = std::min(chain.next_switch_ns(), horizon_ns);
    const double dwell_s = to_seconds(end_ns - t_ns);
    (s == LinkState::good ? run.good_s : run.bad_s) += dwell_s;
    if (!first && end_ns < horizon_ns) (s == LinkState::good ? run.good_dwells_s : run.bad_dwells_s).push_back(dwell_s);
    first = false;
    t_ns = end_ns;
    chain.state_at(t_ns);
  }
  return run;
}

TEST(LinkChain, FractionsZeroAndOneNeverSwitch) {
  for (double f : {0.0, 1.0}) {
    LinkChain chain(f, 1.0, Rng(3, "chain"));
    const LinkState expected = f == 1.0 ? LinkState::good : LinkState::bad;
    EXPECT_EQ(chain.next_switch_ns(), kNeverNs);
    for (TimeNs t_ns = 0; t_ns < 1'000'000 * kNsPerSecond; t_ns += 7 * kNsPerSecond + 12345) {
      ASSERT_EQ(chain.state_at(t_ns), expected);
    }
    EXPECT_EQ(chain.next_switch_ns(), kNeverNs);
  }
}

TEST(LinkChain, StationaryFractionAndDwellTimesOfEachPreset) {
  // docs/thesis.md §3 presets with the default mean bad dwell of 1 s.
  const double bad_dwell_s = 1.0;
  const double horizon_s = 200000.0;
  for (double f : {0.8, 0.5, 0.2}) {
    LinkChain chain(f, bad_dwell_s, Rng(5, "network/state"));
    const double g = chain.mean_good_dwell_s(), b = chain.mean_bad_dwell_s();
    EXPECT_NEAR(g / (g + b), f, 1e-12);
    const ChainRun run = walk(chain, seconds_to_ns(horizon_s));
    const double fraction = run.good_s / (run.good_s + run.bad_s);
    // The fraction is a renewal-reward ratio over N = T / (G + B) independent good+bad cycles;
    // the delta method gives Var = Var(G_i - f (G_i + B_i)) / (N (G + B)^2)
    // = 2 G^2 B^2 / (T (G + B)^3) for exponential dwells of means G and B.
    const double var = 2.0 * g * g * b * b / (horizon_s * std::pow(g + b, 3));
    EXPECT_NEAR(fraction, f, test::kSigmas * std::sqrt(var)) << f;

    // Dwell means: exponential, so the standard deviation equals the mean.
    const test::Moments bad_dwells = test::moments(run.bad_dwells_s);
    const test::Moments good_dwells = test::moments(run.good_dwells_s);
    EXPECT_NEAR(bad_dwells.mean, bad_dwell_s, test::mean_bound(b * b, run.bad_dwells_s.size())) << f;
    EXPECT_NEAR(good_dwells.mean, g, test::mean_bound(g * g, run.good_dwells_s.size())) << f;
    std::vector<double> dwells = run.bad_dwells_s;
    EXPECT_LT(test::ks_statistic(dwells, [&](double x) { return -std::expm1(-x / b); }),
              test::ks_critical(dwells.size()))
        << f;
    std::printf(
        "good fraction %.1f: measured %.4f (bound %.4f), mean bad dwell %.4f s over %zu dwells, "
        "mean good dwell %.4f s (expected %.4f)\n",
        f, fraction, test::kSigmas * std::sqrt(var), bad_dwells.mean, run.bad_dwells_s.size(), good_dwells.mean, g);
  }
}

TEST(LinkChain, InitialStateFollowsTheStationaryDistribution) {
  for (double f : {0.8, 0.2}) {
    const int n = 20000;
    int good = 0;
    for (int seed = 0; seed < n; ++seed) {
      good += LinkChain(f, 1.0, Rng(static_cast<std::uint64_t>(seed), "network/state")).state() == LinkState::good;
    }
    EXPECT_NEAR(good / static_cast<double>(n), f, test::proportion_bound(f, n)) << f;
  }
}

TEST(LinkChain, StateChangesOnlyAtSwitchTimes) {
  LinkChain chain(0.5, 1.0, Rng(9, "chain"));
  for (int i = 0; i < 1000; ++i) {
    const LinkState before = chain.state();
    const TimeNs switch_ns = chain.next_switch_ns();
    ASSERT_EQ(chain.state_at(switch_ns - 1), before);
    ASSERT_NE(chain.state_at(switch_ns), before);
    ASSERT_GT(chain.next_switch_ns(), switch_ns);
  }
}

TEST(LinkChain, RejectsTimeGoingBackwardsAndBadArguments) {
  LinkChain chain(0.5, 1.0, Rng(1, "chain"));
  chain.state_at(10 * kNsPerSecond);
  EXPECT_NO_THROW(chain.state_at(10 * kNsPerSecond));
  EXPECT_THROW(chain.state_at(10 * kNsPerSecond - 1), std::logic_error);
  EXPECT_THROW(LinkChain(1.5, 1.0, Rng(1)), std::invalid_argument);
  EXPECT_THROW(LinkChain(0.5, 0.0, Rng(1)), std::invalid_argument);
}

TEST(LinkState, Names) {
  EXPECT_STREQ(to_string(LinkState::good), "good");
  EXPECT_STREQ(to_string(LinkState::bad), "bad");
}

}  // namespace
}  // namespace wmsim
