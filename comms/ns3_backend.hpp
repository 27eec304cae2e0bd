#pragma once
// The ns-3 side of network.model ns3 (comms/ns3_network.hpp, docs/network.md): an 802.11n WiFi
// network in ns-3, one station per robot, every message a UDP broadcast. This header and its
// source are C++17 with nothing of wmsim's own (ns-3 3.37's headers do not compile as C++20);
// comms/ns3_network.cpp turns the scenario into a Config.
//
// ns-3 keeps one simulator per process: one Backend may exist at a time (a second throws).

#include <cstdint>
#include <memory>
#include <string>
#include <vector>

namespace wmsim::ns3b {

struct Config {
  int robots = 0;
  std::uint64_t seed = 1;
  bool access_point = false;      ///< false: ad hoc; true: every station associated to one access point
  double ap_x = 0.0, ap_y = 0.0;  ///< m, field frame
  double antenna_height = 0.5;    ///< m, of every station and the access point
  double tx_power_dbm = 16.0206;
  double path_loss_exponent = 3.0;
  double reference_loss_db = 40.046;  ///< at 1 m
  bool rayleigh_fading = false;       ///< Nakagami m = 1 on top of the log-distance loss
  std::string data_mode = "HtMcs7";   ///< unicast (to the access point)
  std::string broadcast_mode = "HtMcs0";
  double send_jitter_s = 0.001;  ///< a message leaves within this long after its period tick
  // Background stations loading the channel: broadcasts of `bytes` at `rate_hz` each (Poisson),
  // at the given positions.
  std::vector<std::pair<double, double>> background;
  double background_rate_hz = 0.0;
  std::uint32_t background_bytes = 1000;
};

struct Reception {
  int receiver;
  int sender;
  std::uint32_t seq;
  std::int64_t t_ns;
};

class Backend {
 public:
  explicit Backend(const Config& config);  // std::runtime_error when another Backend exists
  ~Backend();
  Backend(const Backend&) = delete;
  Backend& operator=(const Backend&) = delete;

  void set_position(int robot, double x, double y);
  // Runs the simulation up to and including t_ns; the robots' receptions in that time, in order,
  // are appended to out.
  void advance_to(std::int64_t t_ns, std::vector<Reception>& out);
  // A broadcast of `bytes` from `sender`, leaving at t_ns plus its jitter; t_ns >= the time
  // advanced to.
  void send(int sender, std::uint32_t seq, std::int64_t t_ns, std::uint32_t bytes);

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace wmsim::ns3b
