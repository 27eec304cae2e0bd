#pragma once
// The ns-3 side of network.model ns3 (comms/ns3_network.hpp, docs/network.md): an 802.11n WiFi
// network in ns-3, one station per robot, every message a UDP broadcast. This header and its
// source are C++17 with nothing of wmsim's own (ns-3 3.37's headers do not compile as C++20);
// comms/ns3_network.cpp turns the scenario into a Config.
//
// The source is built as its own shared module, libwmsim_ns3.so, the only object that links
// ns-3: comms/ns3_module.cpp loads it (dlopen) when the first Ns3Network is made, so a process
// that does not run ns-3 never maps it. Its one entry point, wmsim_ns3_api(), gives the table of
// functions below. Both sides are built by the same compiler against the same standard library,
// so the table passes Config and Reception as they are.
//
// ns-3 keeps one simulator per process: one backend may exist at a time (a second is refused).

#include <cstdint>
#include <string>
#include <utility>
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

// The module's interface version: raised whenever this table, Config or Reception change, so that
// a module built from other sources is refused rather than called.
inline constexpr std::uint32_t kApiVersion = 1;

struct Backend;  // the module's simulation, opaque to the caller

struct Api {
  std::uint32_t version;  ///< kApiVersion of the sources the module was built from; read first
  // SHA-256 of ns3_backend.hpp and ns3_backend.cpp as the module was built (WMSIM_NS3_SOURCES):
  // a module of other sources would give other receptions, so it is refused like another
  // version, and a run never takes a stale module's numbers.
  const char* sources;
  // A new simulation, or nullptr with the reason in *error (another backend exists).
  Backend* (*create)(const Config& config, std::string* error);
  void (*destroy)(Backend* backend);
  void (*set_position)(Backend* backend, int robot, double x, double y);
  // Runs the simulation up to and including t_ns; the robots' receptions in that time, in order,
  // are appended to out.
  void (*advance_to)(Backend* backend, std::int64_t t_ns, std::vector<Reception>& out);
  // A broadcast of `bytes` from `sender`, leaving at t_ns plus its jitter; t_ns >= the time
  // advanced to.
  void (*send)(Backend* backend, int sender, std::uint32_t seq, std::int64_t t_ns, std::uint32_t bytes);
};

}  // namespace wmsim::ns3b

// The module's entry point, by this name in every version (its table's version tells them apart).
extern "C" const wmsim::ns3b::Api* wmsim_ns3_api();
