#include "comms/ns3_network.hpp"

#include <cmath>
#include <stdexcept>

#include "base/errors.hpp"
#include "comms/ns3_backend.hpp"
#if WMSIM_WITH_NS3
#include "comms/ns3_module.hpp"
#endif

namespace wmsim {

std::size_t wire_bytes(const TeammateMessage& m) {
  const std::size_t header = 2 + 2 + 4 + 8, motion = 6 * 4, ball = 1 + 2 * 4, belief = 1 + 8 + (4 + 16) * 4;
  return header + motion + ball + belief + 2 + 2 * 4 * m.opponents.size();
}

std::vector<Vec2> background_positions(const BackgroundParams& b, const FieldParams& field) {
  std::vector<Vec2> out;
  const double r = std::hypot(field.wall_half_x(), field.wall_half_y()) + b.distance;
  for (int k = 0; k < b.stations; ++k) {
    const double a = 2.0 * kPi * k / b.stations;
    out.push_back({r * std::cos(a), r * std::sin(a)});
  }
  return out;
}

#if WMSIM_WITH_NS3

Ns3Network::Ns3Network(const NetworkParams& p, const FieldParams& field, int n_robots, std::uint64_t seed)
    : n_(n_robots), timeout_ns_(seconds_to_ns(p.ns3.timeout)) {
  ns3_ = &ns3b::module();  // like a build without ns-3, refused before the keys are looked at
  validate(p);
  if (n_robots < 1) throw std::invalid_argument("Ns3Network: n_robots must be at least 1");
  ns3b::Config c;
  c.robots = n_robots;
  c.seed = seed;
  c.access_point = p.ns3.mode == WifiMode::access_point;
  c.ap_x = p.ns3.access_point.x;
  c.ap_y = p.ns3.access_point.y;
  c.antenna_height = p.ns3.antenna_height;
  c.tx_power_dbm = p.ns3.tx_power;
  c.path_loss_exponent = p.ns3.path_loss_exponent;
  c.reference_loss_db = p.ns3.reference_loss;
  c.rayleigh_fading = p.ns3.fading == Fading::rayleigh;
  c.send_jitter_s = p.ns3.jitter;
  for (const Vec2& q : background_positions(p.ns3.background, field)) c.background.emplace_back(q.x, q.y);
  c.background_rate_hz = p.ns3.background.rate;
  c.background_bytes = static_cast<std::uint32_t>(p.ns3.background.bytes);
  std::string error;
  backend_ = ns3_->create(c, &error);
  if (backend_ == nullptr) throw std::runtime_error(error);
}

Ns3Network::~Ns3Network() { ns3_->destroy(backend_); }

void Ns3Network::advance(TimeNs t_ns, const std::vector<Vec2>& positions, std::vector<Ns3Arrival>& out) {
  received_.clear();
  ns3_->advance_to(backend_, t_ns, received_);
  now_ns_ = t_ns;
  for (const ns3b::Reception& r : received_) {
    if (r.seq < first_ || r.seq >= first_ + pending_.size()) continue;  // settled already: too late
    Pending& m = pending_[static_cast<std::size_t>(r.seq - first_)];
    const int slot = r.receiver < m.payload.sender ? r.receiver : r.receiver - 1;
    Delivery& d = m.deliveries[static_cast<std::size_t>(slot)];
    if (d.delivered) continue;
    d.delivered = true;
    d.arrival_ns = r.t_ns;
    ++m.received;
    out.push_back({r.seq, m.payload.sender, r.receiver, r.t_ns, &m.payload});
  }
  for (int i = 0; i < n_ && i < static_cast<int>(positions.size()); ++i)
    ns3_->set_position(backend_, i, positions[static_cast<std::size_t>(i)].x, positions[static_cast<std::size_t>(i)].y);
}

std::uint64_t Ns3Network::send(const TeammateMessage& payload, TimeNs t_ns, std::size_t bytes) {
  const RobotId sender = payload.sender;
  Pending m;
  m.payload = payload;
  m.sent_ns = t_ns;
  for (RobotId r = 0; r < n_; ++r)
    if (r != sender) m.deliveries.push_back({r, LinkState::ns3, false, kNeverNs});
  const std::uint64_t id = first_ + pending_.size();
  pending_.push_back(std::move(m));
  last_send_ns_ = t_ns;
  ns3_->send(backend_, sender, static_cast<std::uint32_t>(id), t_ns, static_cast<std::uint32_t>(bytes));
  return id;
}

bool Ns3Network::pop_settled(TimeNs now_ns, SettledMessage& out) {
  if (pending_.empty()) return false;
  Pending& m = pending_.front();
  if (m.received < n_ - 1 && now_ns < m.sent_ns + timeout_ns_) return false;
  out.message = first_;
  out.sender = m.payload.sender;
  out.sent_ns = m.sent_ns;
  out.deliveries = std::move(m.deliveries);
  pending_.pop_front();
  ++first_;
  return true;
}

void Ns3Network::finish() {
  std::vector<Ns3Arrival> ignored;
  const TimeNs until = last_send_ns_ + timeout_ns_;
  if (until > now_ns_) advance(until, {}, ignored);
}

#else

Ns3Network::Ns3Network(const NetworkParams&, const FieldParams&, int, std::uint64_t) : n_(0), timeout_ns_(0) {
  throw std::runtime_error(
      "network.model ns3: this wmsim was built without ns-3 (WMSIM_NS3=OFF, or libns3-dev 3.37 not found); "
      "install libns3-dev (scripts/install-deps.sh) and build with -DWMSIM_NS3=ON");
}
Ns3Network::~Ns3Network() = default;
void Ns3Network::advance(TimeNs, const std::vector<Vec2>&, std::vector<Ns3Arrival>&) {}
std::uint64_t Ns3Network::send(const TeammateMessage&, TimeNs, std::size_t) { return 0; }
bool Ns3Network::pop_settled(TimeNs, SettledMessage&) { return false; }
void Ns3Network::finish() {}

#endif

}  // namespace wmsim
