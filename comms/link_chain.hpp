#pragma once
// The hidden state of a network link (docs/thesis.md §3): a two-state Markov chain in continuous simulated
// time, good or bad, with exponential dwell times.

#include <limits>

#include "base/rng.hpp"
#include "wmsim/types.hpp"

namespace wmsim {

// trace: no hidden state; the message replayed a measured trace (network.model trace). ns3: the
// WiFi ns-3 simulated decided (network.model ns3).
enum class LinkState : unsigned char { good, bad, trace, ns3 };

const char* to_string(LinkState s);

inline constexpr TimeNs kNeverNs = std::numeric_limits<TimeNs>::max();

class LinkChain {
 public:
  // Mean dwell in the good state = mean_bad_dwell_s * f / (1 - f), so that the stationary
  // fraction of time in the good state is f = good_fraction. f = 1: always good; f = 0: always
  // bad. The state at time 0 is drawn from the stationary distribution; by memorylessness the
  // first dwell is then a full exponential dwell. All draws come from `rng`.
  LinkChain(double good_fraction, double mean_bad_dwell_s, Rng rng);

  // The state at t_ns, advancing the chain; t_ns must not decrease from one call to the next
  // (throws std::logic_error otherwise).
  LinkState state_at(TimeNs t_ns);

  // Current state and the time it ends (kNeverNs if it never does), as of the last state_at.
  LinkState state() const { return state_; }
  TimeNs next_switch_ns() const { return next_switch_ns_; }

  double mean_good_dwell_s() const { return mean_dwell_s_[0]; }
  double mean_bad_dwell_s() const { return mean_dwell_s_[1]; }

 private:
  TimeNs draw_dwell_ns(LinkState s);

  Rng rng_;
  double mean_dwell_s_[2];  ///< indexed by LinkState; infinity: the state is never left
  LinkState state_ = LinkState::good;
  TimeNs next_switch_ns_ = kNeverNs;
  TimeNs last_query_ns_ = 0;
};

}  // namespace wmsim
