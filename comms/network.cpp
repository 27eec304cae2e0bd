#include "comms/network.hpp"

#include <cmath>
#include <sstream>
#include <stdexcept>
#include <string>

#include "base/assert.hpp"
#include "base/errors.hpp"

namespace wmsim {

namespace {

std::string num(double x) { return detail::field_text(x); }

std::string link_name(const char* what, int sender, int receiver) {
  return std::string("network/") + what + "/" + std::to_string(sender) + "->" + std::to_string(receiver);
}

}  // namespace

void validate(const NetworkParams& p, std::string_view path) {
  // Ranges and choices come from the parameters' own description (model/params.hpp).
  validate_fields(p, std::string(path));
  for (const auto& [state, name] : {std::pair{&p.good, ".good"}, std::pair{&p.bad, ".bad"}}) {
    if (!state->latency_mean_exceeds_min()) {
      throw InputError(std::string(path) + name + ".latency_mean: must exceed " + std::string(path) + name +
                       ".latency_min (" + num(state->latency_min) + " s), got " + num(state->latency_mean) + " s");
    }
  }
}

Network::Network(const NetworkParams& params, int n_robots, std::uint64_t seed)
    : n_robots_(n_robots), shared_(params.links == LinkSharing::shared) {
  validate(params);
  if (n_robots < 1) throw std::invalid_argument("Network: n_robots must be at least 1");
  models_[static_cast<int>(LinkState::good)] = {ShiftedGamma::of(params.good), params.good.loss};
  models_[static_cast<int>(LinkState::bad)] = {ShiftedGamma::of(params.bad), params.bad.loss};

  const double f = params.stationary_good_fraction();
  const std::size_t n_links = static_cast<std::size_t>(n_robots) * static_cast<std::size_t>(n_robots - 1);
  chains_.reserve(shared_ ? 1 : n_links);
  loss_rngs_.reserve(n_links);
  latency_rngs_.reserve(n_links);
  if (shared_) chains_.emplace_back(f, params.mean_bad_dwell, Rng(seed, "network/state"));
  for (int s = 0; s < n_robots; ++s) {
    for (int r = 0; r < n_robots; ++r) {
      if (r == s) continue;
      if (!shared_) chains_.emplace_back(f, params.mean_bad_dwell, Rng(seed, link_name("state", s, r)));
      loss_rngs_.emplace_back(seed, link_name("loss", s, r));
      latency_rngs_.emplace_back(seed, link_name("latency", s, r));
    }
  }
}

std::size_t Network::link_index(RobotId sender, RobotId receiver) const {
  WMSIM_ASSERT(sender >= 0 && sender < n_robots_ && receiver >= 0 && receiver < n_robots_ && sender != receiver,
               "Network: no such link");
  const int r = receiver < sender ? receiver : receiver - 1;
  return static_cast<std::size_t>(sender) * static_cast<std::size_t>(n_robots_ - 1) + static_cast<std::size_t>(r);
}

LinkState Network::state(RobotId sender, RobotId receiver, TimeNs t_ns) {
  return chain(link_index(sender, receiver)).state_at(t_ns);
}

void Network::send(RobotId sender, TimeNs t_ns, std::vector<Delivery>& out) {
  out.clear();
  WMSIM_ASSERT(sender >= 0 && sender < n_robots_, "Network: no such sender");
  for (RobotId receiver = 0; receiver < n_robots_; ++receiver) {
    if (receiver == sender) continue;
    const std::size_t link = link_index(sender, receiver);
    const LinkState s = chain(link).state_at(t_ns);
    const StateModel& m = models_[static_cast<int>(s)];
    // Both draws are made for every message, lost or not, so that each stream's use is fixed.
    const bool delivered = !(loss_rngs_[link].uniform() < m.loss);
    const TimeNs latency_ns = seconds_to_ns(m.latency.sample(latency_rngs_[link]));
    out.push_back({receiver, s, delivered, delivered ? t_ns + latency_ns : kNeverNs});
  }
}

}  // namespace wmsim
