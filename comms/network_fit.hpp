#pragma once
// Fitting the network's hidden-Markov model to a measured trace (`wmsim network fit`,
// docs/network.md): K hidden states over the sequence of messages, each state a loss probability
// and a shifted-gamma latency, and the K x K matrix of per-message transitions, by
// expectation-maximization (Baum-Welch with scaled forward-backward passes). The M-step is exact
// for the initial distribution, the transitions and the losses; each state's latency takes the
// weighted maximum-likelihood gamma for each shift and the shift that maximizes that profile
// likelihood (a conditional maximization, so the likelihood never falls). Several starts with
// streams of a fixed seed, so that a fit is a pure function of the trace and the seed.
//
// And the goodness of fit: the trace's latency distribution against the model's, their
// Kolmogorov-Smirnov distance, the autocorrelation of latency at lags 1-50 and the lengths of
// loss runs, each against the fitted model's (simulated from the same seed).

#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

#include "comms/trace.hpp"
#include "model/params.hpp"

namespace wmsim {

struct FittedState {
  double loss = 0.0;         ///< probability that a message sent in this state is lost
  double latency_min = 0.0;  ///< s: the gamma's shift
  double shape = 1.0;        ///< the gamma's shape k
  double scale = 1.0;        ///< s: the gamma's scale theta
  double latency_mean() const { return latency_min + shape * scale; }
  double latency_sd() const;
};

struct NetworkFit {
  int states = 0;
  std::vector<FittedState> state;  ///< by mean latency, fastest first (for K = 2: good, then bad)
  std::vector<double> initial;     ///< the first message's state distribution
  std::vector<double> transition;  ///< K x K, row-major: P(next message's state j | state i)
  std::vector<double> stationary;  ///< the transitions' stationary distribution
  double log_likelihood = 0.0;     ///< of the whole trace, latencies in seconds
  int parameters = 0;              ///< free parameters: K(K-1) + (K-1) + 4K
  double bic = 0.0;                ///< -2 log L + parameters ln(messages)
  std::size_t messages = 0;
  int iterations = 0;  ///< of the start that won
  bool converged = false;

  double p(int i, int j) const { return transition[static_cast<std::size_t>(i * states + j)]; }
};

struct NetworkFitOptions {
  int states = 2;          ///< K, 1 to 4
  std::uint64_t seed = 1;  ///< of the starts and of the simulated comparisons
  int starts = 8;          ///< EM starts; each runs `trial_iterations`, the best goes on to convergence
  int trial_iterations = 25;
  int max_iterations = 500;
  double tolerance = 1e-8;  ///< stop when log L gains less than this times the number of messages
};

// The fit. InputError when the trace cannot be fitted: no delivered message, or fewer messages
// than 20 per state.
NetworkFit fit_network(const NetworkTrace& trace, const NetworkFitOptions& options);

// The scenario's network block for a fit of 1 or 2 states (model hidden_markov, condition custom)
// with messages `interval_s` apart, the per-message chain turned into the continuous-time one of
// docs/thesis.md §3: good_fraction the stationary share of the fast state, mean_bad_dwell from
// the chain's rate of mixing. Throws std::invalid_argument for K > 2. `note` gets a line when a
// value had to be held to its key's range (a chain that mixes faster than the messages come).
NetworkParams fitted_network_params(const NetworkFit& fit, double interval_s, std::string* note = nullptr);

// Goodness of fit.
struct NetworkFitCheck {
  double ks = 0.0;                      ///< sup |trace CDF - model CDF| of the delivered latencies
  std::vector<double> cdf_x;            ///< latencies, s, where both CDFs are given
  std::vector<double> cdf_trace;        ///< the trace's empirical CDF at cdf_x
  std::vector<double> cdf_model;        ///< the model's at cdf_x
  std::vector<double> qq_trace;         ///< the trace's latency quantiles at 1 %, 2 %, ... 99 %, s
  std::vector<double> qq_model;         ///< the model's
  std::vector<double> acf_trace;        ///< latency autocorrelation at lags 1..50 (pairs both delivered)
  std::vector<double> acf_model;        ///< the same of a simulated trace of the model
  std::vector<double> loss_runs_trace;  ///< share of loss runs of length 1, 2, ..., the last: longer
  std::vector<double> loss_runs_model;
  double loss_trace = 0.0, loss_model = 0.0;  ///< loss fractions
  std::size_t simulated = 0;                  ///< messages simulated from the model
};

inline constexpr int kFitMaxLag = 50;
inline constexpr int kFitLossRunBins = 10;

// The model's CDF of a delivered message's latency (the stationary mix of its states).
double fitted_latency_cdf(const NetworkFit& fit, double x_s);
// A trace drawn from the fitted model: `n` messages from stream `seed`/"network_fit/simulate".
NetworkTrace simulate_fit(const NetworkFit& fit, std::size_t n, std::uint64_t seed);
NetworkFitCheck check_fit(const NetworkTrace& trace, const NetworkFit& fit, std::uint64_t seed);

}  // namespace wmsim
