#pragma once
// The simulated network between teammates (docs/thesis.md §3): a hidden two-state Markov chain, shared by
// all links or one per ordered sender->receiver link, picks for each message a state; the state
// gives a shifted-gamma latency and a loss probability.

#include <cstdint>
#include <string_view>
#include <vector>

#include "comms/link_chain.hpp"
#include "comms/shifted_gamma.hpp"
#include "wmsim/types.hpp"
#include "model/params.hpp"
#include "base/rng.hpp"

namespace wmsim {

// What became of one message for one receiver.
struct Delivery {
  RobotId receiver = 0;
  LinkState state = LinkState::good;  ///< the link's state when the message was sent
  bool delivered = false;
  TimeNs arrival_ns = kNeverNs;  ///< when it arrives; kNeverNs when lost
};

// Throws InputError naming the key (path + ".good.latency_mean", ...), the bad value and what is
// allowed, for anything the Network cannot run with.
void validate(const NetworkParams& params, std::string_view path = "network");

class Network {
 public:
  // Validates `params` (InputError) and derives every stream from `seed`: the hidden state from
  // "network/state" (shared) or "network/state/S->R" (per link, robot indices S and R), the loss
  // and latency draws of each link from "network/loss/S->R" and "network/latency/S->R", so that
  // changing a loss probability changes neither the states nor the latencies.
  Network(const NetworkParams& params, int n_robots, std::uint64_t seed);

  // A message sent by `sender` at t_ns to every other robot: fills `out` (cleared first) with one
  // Delivery per receiver, in receiver order. t_ns must not decrease between calls touching the
  // same chain. Allocation-free once `out` has room for n_robots - 1 entries.
  void send(RobotId sender, TimeNs t_ns, std::vector<Delivery>& out);

  // The state of the link sender -> receiver at t_ns (advances its chain to t_ns).
  LinkState state(RobotId sender, RobotId receiver, TimeNs t_ns);

  int n_robots() const { return n_robots_; }
  bool per_link() const { return !shared_; }

 private:
  struct StateModel {
    ShiftedGamma latency;
    double loss = 0.0;
  };

  // Index of the ordered pair among the n (n - 1) links, sender-major.
  std::size_t link_index(RobotId sender, RobotId receiver) const;
  LinkChain& chain(std::size_t link) { return chains_[shared_ ? 0 : link]; }

  StateModel models_[2];  ///< indexed by LinkState
  int n_robots_;
  bool shared_;
  std::vector<LinkChain> chains_;
  std::vector<Rng> loss_rngs_;
  std::vector<Rng> latency_rngs_;
};

}  // namespace wmsim
