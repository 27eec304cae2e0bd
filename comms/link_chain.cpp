#include "comms/link_chain.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

namespace wmsim {

const char* to_string(LinkState s) {
  switch (s) {
    case LinkState::good:
      return "good";
    case LinkState::bad:
      return "bad";
    case LinkState::trace:
      return "trace";
    case LinkState::ns3:
      break;
  }
  return "ns3";
}

namespace {
// Dwells are capped at about 31 years of simulated time: long enough to mean "never switches"
// in any run, short enough to add to a time without overflow.
constexpr double kMaxDwellNs = 1e18;
constexpr double kInf = std::numeric_limits<double>::infinity();
}  // namespace

LinkChain::LinkChain(double good_fraction, double mean_bad_dwell_s, Rng rng) : rng_(rng) {
  const double f = good_fraction;
  if (!(f >= 0.0 && f <= 1.0) || !(mean_bad_dwell_s > 0.0) || std::isinf(mean_bad_dwell_s)) {
    throw std::invalid_argument("LinkChain: good_fraction must lie in [0, 1] and mean_bad_dwell_s be positive");
  }
  mean_dwell_s_[0] = f >= 1.0 ? kInf : mean_bad_dwell_s * f / (1.0 - f);
  mean_dwell_s_[1] = f >= 1.0 ? 0.0 : (f <= 0.0 ? kInf : mean_bad_dwell_s);
  // Drawn even when f is 0 or 1 so that the stream's use does not depend on f.
  state_ = rng_.uniform() < f ? LinkState::good : LinkState::bad;
  next_switch_ns_ = draw_dwell_ns(state_);
}

TimeNs LinkChain::draw_dwell_ns(LinkState s) {
  const double mean_s = mean_dwell_s_[static_cast<int>(s)];
  if (std::isinf(mean_s)) return kNeverNs;
  // Exponential by inversion; 1 - u lies in (0, 1], so the log is finite.
  const double dwell_ns = -mean_s * 1e9 * std::log(1.0 - rng_.uniform());
  // At least 1 ns so that time always advances.
  return dwell_ns < kMaxDwellNs ? std::max<TimeNs>(1, std::llround(dwell_ns)) : static_cast<TimeNs>(kMaxDwellNs);
}

LinkState LinkChain::state_at(TimeNs t_ns) {
  if (t_ns < last_query_ns_) {
    throw std::logic_error("LinkChain::state_at: time went backwards (" + std::to_string(t_ns) + " ns after " +
                           std::to_string(last_query_ns_) + " ns)");
  }
  last_query_ns_ = t_ns;
  while (t_ns >= next_switch_ns_ && next_switch_ns_ != kNeverNs) {
    state_ = state_ == LinkState::good ? LinkState::bad : LinkState::good;
    const TimeNs dwell_ns = draw_dwell_ns(state_);
    next_switch_ns_ = dwell_ns >= kNeverNs - next_switch_ns_ ? kNeverNs : next_switch_ns_ + dwell_ns;
  }
  return state_;
}

}  // namespace wmsim
