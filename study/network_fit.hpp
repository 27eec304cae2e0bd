#pragma once
// `wmsim network fit TRACE`: the network's hidden-Markov model fitted to a measured trace
// (comms/network_fit.hpp) with 1, 2 and 3 states compared by BIC, the scenario block `run`
// accepts as it is, and the goodness of fit of the chosen number of states (docs/network.md).
//
// The folder it writes (staged: DIR.partial, renamed when whole):
//   network.yaml    the scenario's network block (K <= 2), itself a scenario: wmsim run network.yaml
//   fit.yaml        every fit: log-likelihood, parameters, BIC, KS, its states and transitions
//   cdf.csv         latency_s, trace, model: the two latency CDFs
//   qq.csv          quantile, trace_s, model_s
//   acf.csv         lag, trace, model: latency autocorrelation at lags 1-50
//   loss_runs.csv   length, trace, model: shares of loss runs by length (the last: or longer)
//   fit.png         the four, drawn by gnuplot

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "comms/network_fit.hpp"
#include "comms/trace.hpp"
#include "study/plot.hpp"

namespace wmsim {

struct NetworkFitRequest {
  std::string trace_path;
  TraceUnit unit = TraceUnit::s;
  int states = 2;                    ///< the K whose scenario block and checks are written
  std::optional<double> interval_s;  ///< between messages, for mean_bad_dwell; default: the send times', else 0.03 s
  std::string link;                  ///< SENDER->RECEIVER: that link's rows only; empty: every row
  std::uint64_t seed = 1;            ///< of the EM starts and the simulated comparisons
  std::string out_dir;
  std::string trace_sha256;  ///< of the trace file, recorded in fit.yaml
  PlotOptions plot;
};

struct NetworkFitResult {
  NetworkTrace trace;                   ///< the rows fitted
  double interval_s = 0.03;             ///< between messages
  std::string interval_from;            ///< where interval_s came from, for the printout
  std::vector<NetworkFit> fits;         ///< by K: 1, 2, 3 where the trace is long enough, and the requested K
  std::vector<NetworkFitCheck> checks;  ///< one per fit
  std::size_t chosen = 0;               ///< index of the requested K in fits
  int bic_best = 0;                     ///< the K of least BIC
  std::string scenario_block;           ///< the network block as scenario YAML; empty for K > 2
  std::string note;                     ///< a value held to its key's range, or why there is no block
  std::string out_dir;
};

// Fits, checks and writes the folder. InputError for a bad trace, --link naming no rows, or a
// trace that cannot be fitted. The first reads request.trace_path; the second fits `trace`,
// already read from it (the command reads the file once, for its hash and its rows).
NetworkFitResult fit_network_trace(const NetworkFitRequest& request);
NetworkFitResult fit_network_trace(const NetworkFitRequest& request, const NetworkTrace& trace);

// What the command prints: the table of fits, the chosen states, the scenario block, the files.
std::string network_fit_text(const NetworkFitResult& result);

}  // namespace wmsim
