#include "comms/network_fit.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <string>
#include <vector>

#include "base/errors.hpp"
#include "base/rng.hpp"
#include "comms/network.hpp"

namespace wmsim {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
constexpr TimeNs kInterval = 30 * kNsPerMs;

// A trace drawn from the thesis's own model: one link of a per-link network, a message every
// 30 ms, with the state each message was sent in (what the fit must find without seeing it).
struct Drawn {
  NetworkTrace trace;
  std::vector<LinkState> state;
};

Drawn draw_from_model(const NetworkParams& p, int n, std::uint64_t seed) {
  NetworkParams q = p;
  q.links = LinkSharing::per_link;
  Network net(q, 2, seed);
  Drawn d;
  std::vector<Delivery> out;
  for (int i = 0; i < n; ++i) {
    const TimeNs t = static_cast<TimeNs>(i) * kInterval;
    net.send(0, t, out);
    d.state.push_back(out[0].state);
    d.trace.latency_s.push_back(out[0].delivered ? to_seconds(out[0].arrival_ns - t) : kNaN);
    d.trace.line.push_back(static_cast<std::size_t>(i) + 1);
  }
  d.trace.source = "drawn";
  return d;
}

// What the drawn trace's hidden states actually were: each state's share, loss, latency mean
// and sd, and the mean bad dwell (bad messages x interval / bad runs).
struct Realized {
  double share[2] = {0, 0}, loss[2] = {0, 0}, mean[2] = {0, 0}, sd[2] = {0, 0}, min[2] = {1e9, 1e9};
  double bad_dwell_s = 0;
};

Realized realized(const Drawn& d) {
  Realized r;
  double n[2] = {0, 0}, lost[2] = {0, 0}, sum[2] = {0, 0}, sum2[2] = {0, 0}, delivered[2] = {0, 0};
  int bad_runs = 0;
  for (std::size_t i = 0; i < d.state.size(); ++i) {
    const int s = d.state[i] == LinkState::good ? 0 : 1;
    ++n[s];
    if (s == 1 && (i == 0 || d.state[i - 1] != LinkState::bad)) ++bad_runs;
    const double x = d.trace.latency_s[i];
    if (std::isnan(x)) {
      ++lost[s];
      continue;
    }
    ++delivered[s];
    sum[s] += x;
    sum2[s] += x * x;
    r.min[s] = std::min(r.min[s], x);
  }
  for (int s = 0; s < 2; ++s) {
    r.share[s] = n[s] / static_cast<double>(d.state.size());
    r.loss[s] = lost[s] / n[s];
    r.mean[s] = sum[s] / delivered[s];
    r.sd[s] = std::sqrt(sum2[s] / delivered[s] - r.mean[s] * r.mean[s]);
  }
  r.bad_dwell_s = n[1] * to_seconds(kInterval) / bad_runs;
  return r;
}

NetworkParams preset(NetworkCondition c) {
  NetworkParams p;
  p.condition = c;
  return p;
}

// Recovery: the fit of 20000 messages (10 minutes) drawn from each thesis network finds what the
// hidden states were. The bounds are a few standard errors of each estimate at this size: a
// state's loss from ~4000-16000 messages (standard error under 0.008), its latency mean
// (sd / sqrt(n): under 0.2 ms good, 1.5 ms bad), the share and the dwell from ~500 dwells.
TEST(NetworkFit, RecoversTheHiddenStatesOfATraceDrawnFromTheThesisModel) {
  for (const NetworkCondition c : {NetworkCondition::good, NetworkCondition::medium, NetworkCondition::bad}) {
    const Drawn d = draw_from_model(preset(c), 20000, 3);
    const Realized r = realized(d);
    NetworkFitOptions o;
    const NetworkFit f = fit_network(d.trace, o);
    const std::string name(enum_name(c));
    ASSERT_EQ(f.states, 2);
    for (int s = 0; s < 2; ++s) {
      const FittedState& st = f.state[static_cast<std::size_t>(s)];
      EXPECT_NEAR(f.stationary[static_cast<std::size_t>(s)], r.share[s], 0.02) << name << " state " << s;
      EXPECT_NEAR(st.loss, r.loss[s], 0.03) << name << " state " << s;
      EXPECT_NEAR(st.latency_mean(), r.mean[s], s == 0 ? 0.001 : 0.008) << name << " state " << s;
      EXPECT_NEAR(st.latency_sd(), r.sd[s], s == 0 ? 0.001 : 0.008) << name << " state " << s;
      // The shift lies at or just below the least latency seen in the state.
      EXPECT_LE(st.latency_min, r.min[s] + 1e-9) << name << " state " << s;
      EXPECT_GT(st.latency_min, r.min[s] - (s == 0 ? 0.003 : 0.03)) << name << " state " << s;
    }
    // The scenario block: a two-state chain with the realized share and dwell.
    std::string note;
    const NetworkParams p = fitted_network_params(f, to_seconds(kInterval), &note);
    EXPECT_EQ(p.condition, NetworkCondition::custom);
    EXPECT_NEAR(p.good_fraction, r.share[0], 0.02) << name;
    EXPECT_NEAR(p.mean_bad_dwell / r.bad_dwell_s, 1.0, 0.12) << name;
    EXPECT_TRUE(note.empty()) << note;
    EXPECT_NO_THROW(Network(p, 3, 1));  // a block run accepts
  }
}

TEST(NetworkFit, BicPrefersTwoStatesOnTwoStateDataAndOneOnOneStateData) {
  const Drawn d = draw_from_model(preset(NetworkCondition::medium), 8000, 5);
  double bic[4];
  for (int k = 1; k <= 3; ++k) {
    NetworkFitOptions o;
    o.states = k;
    bic[k] = fit_network(d.trace, o).bic;
  }
  EXPECT_LT(bic[2], bic[1]);
  EXPECT_LT(bic[2], bic[3]);
  // Independent shifted-gamma latencies, 2 % lost: one state.
  NetworkTrace iid;
  Rng rng(9, "test/iid");
  for (int i = 0; i < 8000; ++i) {
    iid.latency_s.push_back(rng.uniform() < 0.02 ? kNaN : 0.015 + rng.gamma(2.0, 0.01));
    iid.line.push_back(static_cast<std::size_t>(i) + 1);
  }
  NetworkFitOptions one, two;
  one.states = 1;
  two.states = 2;
  const NetworkFit f1 = fit_network(iid, one), f2 = fit_network(iid, two);
  EXPECT_LT(f1.bic, f2.bic);
  // And the one state is the law drawn from: shift, shape and scale within a few standard errors.
  EXPECT_NEAR(f1.state[0].loss, 0.02, 0.005);
  EXPECT_NEAR(f1.state[0].latency_mean(), 0.035, 0.0008);
  EXPECT_NEAR(f1.state[0].latency_sd(), std::sqrt(2.0) * 0.01, 0.0008);
  EXPECT_NEAR(f1.state[0].latency_min, 0.015, 0.002);
  EXPECT_DOUBLE_EQ(f1.p(0, 0), 1.0);
}

TEST(NetworkFit, HandCasesNoLossesAlternatingStatesAndTheOneStateBlock) {
  // Latencies 10 ms and 100 ms alternating, never lost: two states that switch every message.
  NetworkTrace t;
  Rng rng(2, "test/hand");
  for (int i = 0; i < 2000; ++i) {
    t.latency_s.push_back((i % 2 ? 0.100 : 0.010) + 0.002 * rng.uniform());
    t.line.push_back(static_cast<std::size_t>(i) + 1);
  }
  NetworkFitOptions o;
  const NetworkFit f = fit_network(t, o);
  EXPECT_NEAR(f.p(0, 1), 1.0, 1e-6);
  EXPECT_NEAR(f.p(1, 0), 1.0, 1e-6);
  EXPECT_NEAR(f.stationary[0], 0.5, 1e-6);
  EXPECT_EQ(f.state[0].loss, 0.0);
  EXPECT_EQ(f.state[1].loss, 0.0);
  EXPECT_NEAR(f.state[0].latency_mean(), 0.011, 1e-4);
  EXPECT_NEAR(f.state[1].latency_mean(), 0.101, 1e-4);
  // A chain that switches at every message cannot be a slower continuous one: the dwell is held
  // at its least and the block says so.
  std::string note;
  const NetworkParams p = fitted_network_params(f, 0.03, &note);
  EXPECT_DOUBLE_EQ(p.mean_bad_dwell, 1e-3);
  EXPECT_NE(note.find("mixes faster than the messages come"), std::string::npos) << note;
  // One state: always good.
  NetworkFitOptions one;
  one.states = 1;
  const NetworkParams p1 = fitted_network_params(fit_network(t, one), 0.03);
  EXPECT_DOUBLE_EQ(p1.good_fraction, 1.0);
  EXPECT_NEAR(p1.good.latency_mean, 0.056, 1e-3);
  NetworkFitOptions three;
  three.states = 3;
  EXPECT_THROW(fitted_network_params(fit_network(t, three), 0.03), std::invalid_argument);
}

TEST(NetworkFit, IsAPureFunctionOfTheTraceAndTheSeed) {
  const Drawn d = draw_from_model(preset(NetworkCondition::bad), 3000, 8);
  NetworkFitOptions o;
  const NetworkFit a = fit_network(d.trace, o), b = fit_network(d.trace, o);
  EXPECT_EQ(a.log_likelihood, b.log_likelihood);
  EXPECT_EQ(a.transition, b.transition);
  for (int s = 0; s < 2; ++s) {
    EXPECT_EQ(a.state[static_cast<std::size_t>(s)].latency_min, b.state[static_cast<std::size_t>(s)].latency_min);
    EXPECT_EQ(a.state[static_cast<std::size_t>(s)].shape, b.state[static_cast<std::size_t>(s)].shape);
  }
  const NetworkFitCheck ca = check_fit(d.trace, a, 1), cb = check_fit(d.trace, b, 1);
  EXPECT_EQ(ca.acf_model, cb.acf_model);
  EXPECT_EQ(ca.ks, cb.ks);
}

TEST(NetworkFit, TheChecksOfAGoodFitAgreeWithTheTrace) {
  const Drawn d = draw_from_model(preset(NetworkCondition::medium), 20000, 4);
  NetworkFitOptions o;
  const NetworkFit f = fit_network(d.trace, o);
  const NetworkFitCheck c = check_fit(d.trace, f, 1);
  // KS of a fitted distribution on ~13000 latencies: well under the 1 % critical value of a
  // known one, 1.63 / sqrt(n) = 0.014.
  EXPECT_LT(c.ks, 0.014);
  EXPECT_NEAR(c.loss_model, c.loss_trace, 0.01);
  ASSERT_EQ(c.acf_trace.size(), static_cast<std::size_t>(kFitMaxLag));
  // The latency's memory: autocorrelation at lags 1, 10 and 50 within 0.05 (the trace's
  // estimate alone has a standard error near 0.02 at this length and correlation).
  for (int lag : {1, 10, 50})
    EXPECT_NEAR(c.acf_model[static_cast<std::size_t>(lag - 1)], c.acf_trace[static_cast<std::size_t>(lag - 1)], 0.05)
        << lag;
  double sum_trace = 0, sum_model = 0;
  for (int i = 0; i < kFitLossRunBins; ++i) {
    sum_trace += c.loss_runs_trace[static_cast<std::size_t>(i)];
    sum_model += c.loss_runs_model[static_cast<std::size_t>(i)];
    EXPECT_NEAR(c.loss_runs_model[static_cast<std::size_t>(i)], c.loss_runs_trace[static_cast<std::size_t>(i)], 0.03)
        << "run length " << i + 1;
  }
  EXPECT_NEAR(sum_trace, 1.0, 1e-9);
  EXPECT_NEAR(sum_model, 1.0, 1e-9);
  // The model's CDF is a CDF, and the QQ quantiles rise.
  EXPECT_DOUBLE_EQ(fitted_latency_cdf(f, 0.0), 0.0);
  EXPECT_NEAR(fitted_latency_cdf(f, 100.0), 1.0, 1e-12);
  for (std::size_t i = 1; i < c.qq_model.size(); ++i) EXPECT_GE(c.qq_model[i], c.qq_model[i - 1]);
}

TEST(NetworkFit, RefusesATraceItCannotFit) {
  NetworkTrace lost;
  lost.source = "all-lost.csv";
  for (int i = 0; i < 100; ++i) lost.latency_s.push_back(kNaN), lost.line.push_back(1);
  NetworkFitOptions o;
  try {
    fit_network(lost, o);
    ADD_FAILURE() << "accepted";
  } catch (const InputError& e) {
    EXPECT_STREQ(e.what(), "all-lost.csv: no delivered message; a fit needs latencies");
  }
  NetworkTrace few;
  few.source = "few.csv";
  for (int i = 0; i < 30; ++i) few.latency_s.push_back(0.01 + 0.001 * i), few.line.push_back(1);
  try {
    fit_network(few, o);
    ADD_FAILURE() << "accepted";
  } catch (const InputError& e) {
    EXPECT_STREQ(e.what(), "few.csv: 30 messages are too few for 2 states; allowed: at least 20 per state");
  }
  o.states = 5;
  EXPECT_THROW(fit_network(few, o), InputError);
}

}  // namespace
}  // namespace wmsim
