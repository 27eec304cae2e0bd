#include "comms/network.hpp"

#include <gtest/gtest.h>

#include "base/assert.hpp"

#include <cmath>
#include <cstdio>
#include <functional>
#include <stdexcept>
#include <string>
#include <vector>

#include "base/errors.hpp"
#include "tests/comms/stats.hpp"

namespace wmsim {
namespace {

constexpr TimeNs kPeriodNs = 30 * kNsPerMs;

NetworkParams custom(double good_fraction, LinkSharing links = LinkSharing::shared) {
  NetworkParams p;
  p.condition = NetworkCondition::custom;
  p.good_fraction = good_fraction;
  p.links = links;
  return p;
}

NetworkParams preset(const char* condition, LinkSharing links = LinkSharing::shared) {
  NetworkParams p;
  p.condition = *enum_from_name<NetworkCondition>(condition);
  p.links = links;
  return p;
}

// What docs/thesis.md §3 says of one state, written out rather than read back from the defaults.
struct SpecState {
  const char* name;
  double good_fraction;  ///< forces the state
  LinkState state;
  double min_s, mean_s, sd_s, loss;
};

class NetworkPerState : public ::testing::TestWithParam<SpecState> {};

TEST_P(NetworkPerState, LatencyAndLossFollowSpec) {
  const SpecState spec = GetParam();
  Network net(custom(spec.good_fraction), 3, 21);
  const int n_messages = 150000;
  std::vector<Delivery> out;
  std::vector<double> latencies_s;
  latencies_s.reserve(2 * n_messages);
  std::size_t n_deliveries = 0, n_lost = 0;
  for (int i = 0; i < n_messages; ++i) {
    const TimeNs t_ns = i * kPeriodNs / 3;
    net.send(i % 3, t_ns, out);
    ASSERT_EQ(out.size(), 2u);
    for (const Delivery& d : out) {
      ASSERT_EQ(d.state, spec.state);
      ++n_deliveries;
      if (!d.delivered) {
        ++n_lost;
        ASSERT_EQ(d.arrival_ns, kNeverNs);
        continue;
      }
      ASSERT_GE(d.arrival_ns - t_ns, seconds_to_ns(spec.min_s));
      latencies_s.push_back(to_seconds(d.arrival_ns - t_ns));
    }
  }
  const std::size_t n = latencies_s.size();
  const test::Moments m = test::moments(latencies_s);
  const double var = spec.sd_s * spec.sd_s;
  const double shape = std::pow((spec.mean_s - spec.min_s) / spec.sd_s, 2);
  EXPECT_GE(m.min, spec.min_s);
  EXPECT_NEAR(m.mean, spec.mean_s, test::mean_bound(var, n));
  // Excess kurtosis of a gamma law: 6 / k.
  EXPECT_NEAR(m.variance, var, test::variance_bound(var, 6.0 / shape, n));
  const ShiftedGamma law{spec.min_s, shape, var / (spec.mean_s - spec.min_s)};
  const double d = test::ks_statistic(latencies_s, [&](double x) { return law.cdf(x); });
  EXPECT_LT(d, test::ks_critical(n));
  const double loss = static_cast<double>(n_lost) / static_cast<double>(n_deliveries);
  EXPECT_NEAR(loss, spec.loss, test::proportion_bound(spec.loss, n_deliveries));
  std::printf(
      "%s: %zu latencies, min %.2f ms, mean %.3f ms, sd %.3f ms, KS D %.5f (critical %.5f), "
      "loss %.4f of %zu\n",
      spec.name, n, 1e3 * m.min, 1e3 * m.mean, 1e3 * std::sqrt(m.variance), d, test::ks_critical(n), loss,
      n_deliveries);
}

INSTANTIATE_TEST_SUITE_P(Spec, NetworkPerState,
                         ::testing::Values(SpecState{"good", 1.0, LinkState::good, 0.020, 0.035, 0.010, 0.05},
                                           SpecState{"bad", 0.0, LinkState::bad, 0.150, 0.300, 0.100, 0.65}),
                         [](const auto& info) { return std::string(info.param.name); });

TEST(Network, PresetsGiveTheirStationaryGoodFraction) {
  // The state sampled every period over a long run. Sampled every dt, the chain's indicator has
  // lag-j autocorrelation rho^j with rho = exp(-(1/G + 1/B) dt), so the mean of n samples has
  // variance f (1 - f) / n * (1 + rho) / (1 - rho).
  const double horizon_s = 20000.0;
  const struct {
    const char* condition;
    double f;
  } presets[] = {{"good", 0.8}, {"medium", 0.5}, {"bad", 0.2}};
  for (const auto& p : presets) {
    Network net(preset(p.condition), 3, 4);
    std::size_t n = 0, good = 0;
    for (TimeNs t_ns = 0; t_ns < seconds_to_ns(horizon_s); t_ns += kPeriodNs, ++n) {
      good += net.state(0, 1, t_ns) == LinkState::good;
    }
    const double g = 1.0 * p.f / (1.0 - p.f), b = 1.0;
    const double rho = std::exp(-(1.0 / g + 1.0 / b) * to_seconds(kPeriodNs));
    const double sigma = std::sqrt(p.f * (1.0 - p.f) / static_cast<double>(n) * (1.0 + rho) / (1.0 - rho));
    const double fraction = static_cast<double>(good) / static_cast<double>(n);
    EXPECT_NEAR(fraction, p.f, test::kSigmas * sigma) << p.condition;
    std::printf("%s: good fraction %.4f over %.0f s (bound %.4f)\n", p.condition, fraction, horizon_s,
                test::kSigmas * sigma);
  }
}

TEST(Network, BadStateReordersMessagesAndNothingArrivesBeforeItIsSent) {
  Network net(custom(0.0), 2, 8);
  std::vector<Delivery> out;
  std::vector<TimeNs> arrivals_ns;
  for (int i = 0; i < 2000; ++i) {
    const TimeNs t_ns = i * kPeriodNs;
    net.send(0, t_ns, out);
    if (!out[0].delivered) continue;
    ASSERT_GE(out[0].arrival_ns, t_ns + 150 * kNsPerMs);
    arrivals_ns.push_back(out[0].arrival_ns);
  }
  int overtaken = 0;
  for (std::size_t i = 1; i < arrivals_ns.size(); ++i) overtaken += arrivals_ns[i] < arrivals_ns[i - 1];
  std::printf("bad state, every 30 ms: %d of %zu delivered messages arrive before their predecessor\n", overtaken,
              arrivals_ns.size());
  EXPECT_GT(overtaken, 0);

  for (const char* condition : {"good", "medium", "bad"}) {
    Network any(preset(condition), 3, 8);
    for (int i = 0; i < 20000; ++i) {
      const TimeNs t_ns = i * 10 * kNsPerMs;
      any.send(i % 3, t_ns, out);
      for (const Delivery& d : out) {
        if (d.delivered) {
          ASSERT_GE(d.arrival_ns, t_ns + 20 * kNsPerMs) << condition;
        }
      }
    }
  }
}

TEST(Network, SharedStateIsTheSameOnEveryLink) {
  const int n_robots = 4;
  Network net(preset("medium", LinkSharing::shared), n_robots, 13);
  std::vector<Delivery> out;
  int switches = 0;
  LinkState previous = net.state(0, 1, 0);
  for (TimeNs t_ns = 0; t_ns < 600 * kNsPerSecond; t_ns += kPeriodNs) {
    const LinkState s = net.state(0, 1, t_ns);
    switches += s != previous;
    previous = s;
    for (int a = 0; a < n_robots; ++a) {
      for (int b = 0; b < n_robots; ++b) {
        if (a != b) {
          ASSERT_EQ(net.state(a, b, t_ns), s);
        }
      }
    }
    net.send(static_cast<RobotId>(t_ns / kPeriodNs % n_robots), t_ns, out);
    for (const Delivery& d : out) ASSERT_EQ(d.state, s);
  }
  // About one switch per second in the medium network (mean dwells of 1 s).
  EXPECT_GT(switches, 100);
}

TEST(Network, PerLinkStatesAreIndependent) {
  // In the medium network two independent links agree with probability 1/2. The agreement
  // indicator, sampled every dt, has lag-j autocorrelation rho^(2j), rho = exp(-2 dt) (G = B = 1 s),
  // so the mean of n samples has variance 1/4 / n * (1 + rho^2) / (1 - rho^2).
  Network net(preset("medium", LinkSharing::per_link), 3, 17);
  ASSERT_TRUE(net.per_link());
  std::vector<Delivery> out;
  std::size_t n = 0, agree_reverse = 0, agree_sibling = 0;
  for (TimeNs t_ns = 0; t_ns < 6000 * kNsPerSecond; t_ns += kPeriodNs, ++n) {
    const LinkState ab = net.state(0, 1, t_ns);
    agree_reverse += ab == net.state(1, 0, t_ns);
    agree_sibling += ab == net.state(0, 2, t_ns);
    // send() reports each receiver's own link state.
    net.send(0, t_ns, out);
    ASSERT_EQ(out[0].state, ab);
    ASSERT_EQ(out[1].state, net.state(0, 2, t_ns));
  }
  const double r = std::exp(-4.0 * to_seconds(kPeriodNs));
  const double bound = test::kSigmas * std::sqrt(0.25 / static_cast<double>(n) * (1.0 + r) / (1.0 - r));
  EXPECT_NEAR(agree_reverse / static_cast<double>(n), 0.5, bound);
  EXPECT_NEAR(agree_sibling / static_cast<double>(n), 0.5, bound);
  std::printf("per_link: agreement 0->1 vs 1->0 %.4f, 0->1 vs 0->2 %.4f (0.5 +- %.4f)\n",
              agree_reverse / static_cast<double>(n), agree_sibling / static_cast<double>(n), bound);
}

// A fixed sequence of sends from rotating senders, every delivery recorded.
std::vector<Delivery> run(const NetworkParams& p, std::uint64_t seed) {
  Network net(p, 3, seed);
  std::vector<Delivery> all, out;
  for (int i = 0; i < 6000; ++i) {
    net.send(i % 3, i * 10 * kNsPerMs, out);
    all.insert(all.end(), out.begin(), out.end());
  }
  return all;
}

bool same(const Delivery& a, const Delivery& b) {
  return a.receiver == b.receiver && a.state == b.state && a.delivered == b.delivered && a.arrival_ns == b.arrival_ns;
}

TEST(Network, SameSeedSameDeliveriesDifferentSeedDifferent) {
  for (LinkSharing links : {LinkSharing::shared, LinkSharing::per_link}) {
    const NetworkParams p = preset("medium", links);
    const std::vector<Delivery> a = run(p, 99), b = run(p, 99), c = run(p, 100);
    ASSERT_EQ(a.size(), b.size());
    ASSERT_EQ(a.size(), c.size());
    std::size_t differ = 0;
    for (std::size_t i = 0; i < a.size(); ++i) {
      ASSERT_TRUE(same(a[i], b[i])) << enum_name(links) << " " << i;
      differ += !same(a[i], c[i]);
    }
    EXPECT_GT(differ, a.size() / 2) << enum_name(links);
  }
}

TEST(Network, LossProbabilityChangesNeitherStatesNorLatencies) {
  for (LinkSharing links : {LinkSharing::shared, LinkSharing::per_link}) {
    NetworkParams lossy = preset("medium", links);
    lossy.good.loss = 0.5;
    lossy.bad.loss = 0.9;
    const std::vector<Delivery> a = run(preset("medium", links), 5), b = run(lossy, 5);
    ASSERT_EQ(a.size(), b.size());
    std::size_t both = 0, lost_more = 0;
    for (std::size_t i = 0; i < a.size(); ++i) {
      ASSERT_EQ(a[i].state, b[i].state) << enum_name(links) << " " << i;
      if (a[i].delivered && b[i].delivered) {
        ASSERT_EQ(a[i].arrival_ns, b[i].arrival_ns);
        ++both;
      }
      lost_more += a[i].delivered && !b[i].delivered;
      // Same uniform draws against a higher threshold: a message lost at low loss stays lost.
      ASSERT_FALSE(!a[i].delivered && b[i].delivered);
    }
    EXPECT_GT(both, 0u);
    EXPECT_GT(lost_more, 0u);
  }
}

TEST(Network, OneRobotHasNobodyToTalkTo) {
  Network net(NetworkParams{}, 1, 1);
  std::vector<Delivery> out(3);
  net.send(0, 0, out);
  EXPECT_TRUE(out.empty());
  EXPECT_THROW(Network(NetworkParams{}, 0, 1), std::invalid_argument);
}

TEST(NetworkDeathTest, ANonexistentLinkIsAnInternalError) {
#if WMSIM_ASSERTS_ON
  Network net(NetworkParams{}, 1, 1);
  std::vector<Delivery> out;
  EXPECT_DEATH(net.send(1, 0, out), "no such sender");
  EXPECT_DEATH(net.state(0, 0, 0), "no such link");
#else
  GTEST_SKIP() << "internal invariants are checked in Debug and sanitizer builds only";
#endif
}

TEST(Network, RejectsTimeGoingBackwards) {
  Network net(NetworkParams{}, 2, 1);
  std::vector<Delivery> out;
  net.send(0, kNsPerSecond, out);
  EXPECT_THROW(net.send(1, kNsPerSecond - 1, out), std::logic_error);
}

TEST(NetworkValidation, DefaultsAndPresetsAreValid) {
  for (const char* condition : {"good", "medium", "bad"})
    EXPECT_NO_THROW(validate(preset(condition, LinkSharing::per_link)));
  EXPECT_NO_THROW(validate(custom(0.0)));
  EXPECT_NO_THROW(validate(custom(1.0)));
}

TEST(NetworkValidation, ErrorsNameTheKey) {
  const double nan = std::nan("");
  const struct {
    const char* key;
    std::function<void(NetworkParams&)> spoil;
  } cases[] = {
      {"network.good.latency_mean", [](NetworkParams& p) { p.good.latency_mean = p.good.latency_min; }},
      {"network.bad.latency_mean", [](NetworkParams& p) { p.bad.latency_mean = 0.1; }},
      {"network.good.latency_min", [](NetworkParams& p) { p.good.latency_min = -0.001; }},
      {"network.bad.latency_sd", [](NetworkParams& p) { p.bad.latency_sd = 0.0; }},
      {"network.good.latency_sd", [nan](NetworkParams& p) { p.good.latency_sd = nan; }},
      {"network.good.loss", [](NetworkParams& p) { p.good.loss = 1.5; }},
      {"network.bad.loss", [](NetworkParams& p) { p.bad.loss = -0.1; }},
      {"network.good_fraction", [](NetworkParams& p) { p.good_fraction = 1.01; }},
      {"network.mean_bad_dwell", [](NetworkParams& p) { p.mean_bad_dwell = 0.0; }},
      {"network.mean_bad_dwell", [](NetworkParams& p) { p.mean_bad_dwell = 1e-6; }},
      {"network.condition", [](NetworkParams& p) { p.condition = static_cast<NetworkCondition>(7); }},
      {"network.links", [](NetworkParams& p) { p.links = static_cast<LinkSharing>(5); }},
  };
  for (const auto& c : cases) {
    NetworkParams p;
    c.spoil(p);
    try {
      validate(p);
      ADD_FAILURE() << "no error for " << c.key;
    } catch (const InputError& e) {
      EXPECT_EQ(std::string(e.what()).rfind(std::string(c.key) + ":", 0), 0u) << e.what();
    }
    EXPECT_THROW(Network(p, 3, 1), InputError) << c.key;
  }
  NetworkParams p;
  p.bad.latency_mean = 0.1;
  try {
    validate(p, "scenario.network");
    ADD_FAILURE();
  } catch (const InputError& e) {
    EXPECT_STREQ(e.what(),
                 "scenario.network.bad.latency_mean: must exceed scenario.network.bad.latency_min (0.15 s), got 0.1 s");
  }
}

}  // namespace
}  // namespace wmsim
