#pragma once
// The simulated network between teammates. network.model hidden_markov (docs/thesis.md §3): a
// hidden two-state Markov chain, shared by all links or one per ordered sender->receiver link,
// picks for each message a state; the state gives a shifted-gamma latency and a loss probability.
// network.model trace (docs/network.md): each message takes the latency or the loss of a row of
// a measured trace (comms/trace.hpp), read on each link or on the shared channel from an offset
// drawn from the seed, looping where the trace is shorter than the run.

#include <cstdint>
#include <memory>
#include <string>
#include <string_view>
#include <vector>

#include "comms/link_chain.hpp"
#include "comms/shifted_gamma.hpp"
#include "comms/trace.hpp"
#include "wmsim/types.hpp"
#include "model/params.hpp"
#include "base/rng.hpp"

namespace wmsim {

// What became of one message for one receiver.
struct Delivery {
  RobotId receiver = 0;
  LinkState state = LinkState::good;  ///< the link's state when the message was sent (trace: LinkState::trace)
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
  //
  // Model trace: reads network.trace.file (InputError naming the file, line and column for a bad
  // trace, or naming the key when the trace cannot serve this team: a link column with links
  // shared, a link of the team the trace has no row for, a link naming no robot of the team).
  // Each link's offset comes from "network/trace/S->R", the shared channel's from "network/trace".
  // `robot_names` name the links of a trace's link column.
  Network(const NetworkParams& params, const std::vector<std::string>& robot_names, std::uint64_t seed);
  // Model ns3: validates the keys and draws nothing; its messages go through Ns3Network
  // (comms/ns3_network.hpp).
  // The robots named by their indices, "0", "1", ...
  Network(const NetworkParams& params, int n_robots, std::uint64_t seed);

  // A message sent by `sender` at t_ns to every other robot: fills `out` (cleared first) with one
  // Delivery per receiver, in receiver order. t_ns must not decrease between calls touching the
  // same chain. Allocation-free once `out` has room for n_robots - 1 entries.
  void send(RobotId sender, TimeNs t_ns, std::vector<Delivery>& out);

  // The state of the link sender -> receiver at t_ns (advances its chain to t_ns); LinkState::trace
  // under a trace, LinkState::ns3 under ns-3.
  LinkState state(RobotId sender, RobotId receiver, TimeNs t_ns);

  int n_robots() const { return n_robots_; }
  bool per_link() const { return !shared_; }
  // The trace replayed (model trace), else null.
  const NetworkTrace* trace() const { return trace_.get(); }

 private:
  // One reader of the trace: a link's (per_link) or the shared channel's.
  // Without a link column every stream reads every row, and keeps no list of them: a team of 64
  // has 4032 links, and a copy of a long trace's rows per link would not fit in memory.
  struct TraceStream {
    std::vector<std::uint32_t> rows;  ///< link column: the link's rows, in order; else empty (every row)
    std::vector<double> times_s;      ///< link column, timed: those rows' send times; else empty
    double span_s = 0.0;              ///< timed: the time after which the rows repeat
    double offset_s = 0.0;            ///< timed: where in the trace the run's time 0 falls
    std::size_t cursor = 0;           ///< untimed: the next row
    std::uint32_t row(std::size_t i) const { return rows.empty() ? static_cast<std::uint32_t>(i) : rows[i]; }
  };
  void init_trace(const NetworkParams& params, const std::vector<std::string>& robot_names, std::uint64_t seed);
  // How many rows a stream reads, and (timed) their send times: its own, or the whole trace's.
  std::size_t stream_rows(const TraceStream& stream) const {
    return stream.rows.empty() ? trace_->rows() : stream.rows.size();
  }
  const std::vector<double>& send_times(const TraceStream& stream) const {
    return stream.rows.empty() ? trace_->send_s : stream.times_s;
  }
  // The trace row a message sent at t_ns reads from `stream` (advancing an untimed one).
  std::uint32_t trace_row(TraceStream& stream, TimeNs t_ns);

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
  std::shared_ptr<const NetworkTrace> trace_;
  std::vector<TraceStream> streams_;  ///< one (shared) or one per link
  bool ns3_ = false;                  ///< model ns3: nothing is sent here
};

}  // namespace wmsim
