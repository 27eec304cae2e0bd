#pragma once
// network.model ns3 (docs/network.md): the run co-simulated with ns-3. Each robot is an 802.11n
// station (ad hoc, or associated to one access point at a field-side position) moved every period
// to its Box2D position; log-distance path loss with optional Rayleigh fading; every message a UDP
// broadcast of its wire size (wire_bytes); optional background stations loading the channel.
// What ns-3 delivers comes back with its latency; what it has not delivered `timeout` after the
// send is lost. Deterministic from the run's seed.
//
// Unlike the other models, a message's fate is known only when the simulation gets there: the run
// advances the channel every period, takes the arrivals, and records each message once its fate
// is settled for every receiver, in the order sent.
//
// Built when ns-3 was found (WMSIM_NS3, comms/CMakeLists.txt); otherwise the constructor says
// what is missing. ns-3 itself is in a module of its own, libwmsim_ns3.so, that the first
// Ns3Network loads (comms/ns3_module.hpp): a process that makes none never maps ns-3.

#include <cstdint>
#include <deque>
#include <string>
#include <vector>

#include "comms/network.hpp"
#include "model/params.hpp"
#include "wmsim/types.hpp"

namespace wmsim {

namespace ns3b {
struct Api;
struct Backend;
struct Reception;
}  // namespace ns3b

// The bytes a message takes on the air as UDP payload: a header (sender 2, padding 2, sequence 4,
// stamp 8), pose and twist (6 floats), the ball sighting (flag 1, 2 floats), the ball belief
// (flag 1, stamp 8, 4 + 16 floats), the opponent sightings (count 2, 2 floats each).
std::size_t wire_bytes(const TeammateMessage& m);

// Where the background stations stand: `stations` evenly on the circle around the field centre
// through the walls' corners pushed out by `distance`.
std::vector<Vec2> background_positions(const BackgroundParams& b, const FieldParams& field);

struct Ns3Arrival {
  std::uint64_t message;  ///< the id send returned
  RobotId sender;
  RobotId receiver;
  TimeNs arrival_ns;
  const TeammateMessage* payload;  ///< the message sent; valid until it is popped settled
};

// A message whose fate is known for every receiver: its deliveries in receiver order (state
// LinkState::ns3, lost ones with arrival kNeverNs).
struct SettledMessage {
  std::uint64_t message = 0;
  RobotId sender = 0;
  TimeNs sent_ns = 0;
  std::vector<Delivery> deliveries;
};

class Ns3Network {
 public:
  // std::runtime_error when this wmsim was built without ns-3, naming what to install, or when its
  // ns-3 module cannot be loaded, naming where it looked and why; InputError for keys ns-3 cannot
  // run with.
  Ns3Network(const NetworkParams& params, const FieldParams& field, int n_robots, std::uint64_t seed);
  ~Ns3Network();
  Ns3Network(const Ns3Network&) = delete;
  Ns3Network& operator=(const Ns3Network&) = delete;

  // Runs the WiFi up to t_ns (with the robots where the last call put them), appends the arrivals
  // since the last call in time order, then moves the robots to `positions` (their places at t_ns).
  void advance(TimeNs t_ns, const std::vector<Vec2>& positions, std::vector<Ns3Arrival>& out);
  // `payload` broadcast by its sender at t_ns (not before the last advance), `bytes` on the air
  // (a run sends wire_bytes(payload)); returns its id (0, 1, 2, ... in send order).
  std::uint64_t send(const TeammateMessage& payload, TimeNs t_ns, std::size_t bytes);
  // The oldest message not yet popped whose fate is settled by `now_ns`: delivered to every
  // receiver, or sent at least the timeout ago. false when it is not.
  bool pop_settled(TimeNs now_ns, SettledMessage& out);
  // Runs on until every message sent is settled (at most the timeout past the last send).
  void finish();

 private:
  struct Pending {
    TeammateMessage payload;
    TimeNs sent_ns;
    int received = 0;
    std::vector<Delivery> deliveries;
  };
  int n_;
  TimeNs timeout_ns_;
  TimeNs last_send_ns_ = 0;
  TimeNs now_ns_ = 0;
  std::uint64_t first_ = 0;  ///< id of pending_.front()
  std::deque<Pending> pending_;
  const ns3b::Api* ns3_ = nullptr;    ///< the loaded module's functions
  ns3b::Backend* backend_ = nullptr;  ///< made by ns3_->create, destroyed with this
  std::vector<ns3b::Reception> received_;
};

}  // namespace wmsim
