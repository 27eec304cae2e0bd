#include "comms/network.hpp"

#include <algorithm>
#include <cmath>
#include <sstream>
#include <stdexcept>
#include <string>
#include <string_view>
#include <unordered_map>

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

namespace {
std::vector<std::string> index_names(int n) {
  std::vector<std::string> names;
  for (int i = 0; i < n; ++i) names.push_back(std::to_string(i));
  return names;
}
}  // namespace

Network::Network(const NetworkParams& params, int n_robots, std::uint64_t seed)
    : Network(params, index_names(n_robots), seed) {}

Network::Network(const NetworkParams& params, const std::vector<std::string>& robot_names, std::uint64_t seed)
    : n_robots_(static_cast<int>(robot_names.size())), shared_(params.links == LinkSharing::shared) {
  validate(params);
  const int n_robots = n_robots_;
  if (n_robots < 1) throw std::invalid_argument("Network: n_robots must be at least 1");
  if (params.model == NetworkModel::trace) {
    init_trace(params, robot_names, seed);
    return;
  }
  // ns-3's WiFi is comms/ns3_network.hpp's: this network draws nothing.
  ns3_ = params.model == NetworkModel::ns3;
  if (ns3_) return;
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

void Network::init_trace(const NetworkParams& params, const std::vector<std::string>& names, std::uint64_t seed) {
  if (params.trace.file.empty())
    throw InputError("network.trace.file: is empty; network.model trace replays the measured messages of a CSV file");
  trace_ = std::make_shared<const NetworkTrace>(read_network_trace(params.trace.file, params.trace.unit));
  const NetworkTrace& tr = *trace_;
  const std::string& file = tr.source;
  if (tr.has_links() && shared_) {
    throw InputError("network.links: shared replays one channel for every link, but the trace " + file +
                     " has a link column; set network.links: per_link to replay each link's own rows");
  }
  // The rows each stream reads: every row (nothing stored), or its link's.
  const std::size_t n = static_cast<std::size_t>(n_robots_);
  const std::size_t n_streams = shared_ ? 1 : n * (n - 1);
  streams_.resize(n_streams);
  if (tr.has_links()) {
    std::unordered_map<std::string_view, int> index;
    for (int k = 0; k < n_robots_; ++k) index[names[static_cast<std::size_t>(k)]] = k;
    const auto robot = [&index](std::string_view name) {
      const auto it = index.find(name);
      return it == index.end() ? -1 : it->second;
    };
    for (std::size_t i = 0; i < tr.rows(); ++i) {
      const std::string_view l = tr.link[i];
      const std::size_t arrow = l.find("->");
      const int s = robot(l.substr(0, arrow)), r = robot(l.substr(arrow + 2));
      if (s < 0 || r < 0 || s == r) {
        std::string team;
        for (const std::string& nm : names) team += (team.empty() ? "" : ", ") + nm;
        throw InputError(file + ":" + std::to_string(tr.line[i]) + ": link '" + std::string(l) +
                         "' is not a link of the team (" + (s == r && s >= 0 ? "a robot to itself" : "robots " + team) +
                         ")");
      }
      streams_[link_index(s, r)].rows.push_back(static_cast<std::uint32_t>(i));
    }
    for (int s = 0; s < n_robots_; ++s) {
      for (int r = 0; r < n_robots_; ++r) {
        if (r == s) continue;
        if (streams_[link_index(s, r)].rows.empty()) {
          throw InputError(file + ": no rows for link " + names[static_cast<std::size_t>(s)] + "->" +
                           names[static_cast<std::size_t>(r)] +
                           "; a trace with a link column needs rows for every link of the team");
        }
      }
    }
  }
  // Each stream starts at its own place of its rows, drawn from its own stream of the seed.
  for (std::size_t k = 0; k < streams_.size(); ++k) {
    TraceStream& st = streams_[k];
    std::string name = "network/trace", label = "its rows";
    if (!shared_) {
      const int s = static_cast<int>(k / (n - 1)), rr = static_cast<int>(k % (n - 1)), r = rr < s ? rr : rr + 1;
      name = link_name("trace", s, r);
      label = "link " + names[static_cast<std::size_t>(s)] + "->" + names[static_cast<std::size_t>(r)];
    }
    Rng rng(seed, name);
    if (!tr.timed()) {
      st.cursor = static_cast<std::size_t>(rng.below(stream_rows(st)));
      continue;
    }
    if (!st.rows.empty()) {
      st.times_s.reserve(st.rows.size());
      for (std::uint32_t row : st.rows) st.times_s.push_back(tr.send_s[row]);
    }
    const std::vector<double>& times = send_times(st);
    const std::size_t rows = times.size();
    // The rows repeat after their time span plus one mean gap between sends.
    st.span_s =
        rows > 1 ? (times.back() - times.front()) * static_cast<double>(rows) / static_cast<double>(rows - 1) : 0.0;
    if (rows > 1 && !(st.span_s > 0.0)) {
      throw InputError(file + ": the send times of " + label +
                       " span no time; give distinct send times, or leave out the send_time column");
    }
    st.offset_s = st.span_s > 0.0 ? rng.uniform(0.0, st.span_s) : 0.0;
  }
}

std::uint32_t Network::trace_row(TraceStream& st, TimeNs t_ns) {
  if (!trace_->timed()) {
    const std::uint32_t row = st.row(st.cursor);
    if (++st.cursor == stream_rows(st)) st.cursor = 0;
    return row;
  }
  if (st.span_s <= 0.0) return st.row(0);
  // Where the send time falls in the looped trace: the last row sent at or before it.
  const std::vector<double>& times = send_times(st);
  const double tau = times.front() + std::fmod(to_seconds(t_ns) + st.offset_s, st.span_s);
  const auto it = std::upper_bound(times.begin(), times.end(), tau);
  const std::size_t i = it == times.begin() ? 0 : static_cast<std::size_t>(it - times.begin()) - 1;
  return st.row(i);
}

std::size_t Network::link_index(RobotId sender, RobotId receiver) const {
  WMSIM_ASSERT(sender >= 0 && sender < n_robots_ && receiver >= 0 && receiver < n_robots_ && sender != receiver,
               "Network: no such link");
  const int r = receiver < sender ? receiver : receiver - 1;
  return static_cast<std::size_t>(sender) * static_cast<std::size_t>(n_robots_ - 1) + static_cast<std::size_t>(r);
}

LinkState Network::state(RobotId sender, RobotId receiver, TimeNs t_ns) {
  if (trace_) return LinkState::trace;
  if (ns3_) return LinkState::ns3;
  return chain(link_index(sender, receiver)).state_at(t_ns);
}

void Network::send(RobotId sender, TimeNs t_ns, std::vector<Delivery>& out) {
  out.clear();
  WMSIM_ASSERT(sender >= 0 && sender < n_robots_, "Network: no such sender");
  WMSIM_ASSERT(!ns3_, "Network: model ns3 sends through Ns3Network");
  if (trace_) {
    // Shared: one row per broadcast, the same for every receiver; per link: each link its own.
    const std::uint32_t shared_row = shared_ ? trace_row(streams_[0], t_ns) : 0;
    for (RobotId receiver = 0; receiver < n_robots_; ++receiver) {
      if (receiver == sender) continue;
      const std::uint32_t row = shared_ ? shared_row : trace_row(streams_[link_index(sender, receiver)], t_ns);
      const double latency_s = trace_->latency_s[row];
      const bool delivered = !std::isnan(latency_s);
      out.push_back({receiver, LinkState::trace, delivered, delivered ? t_ns + seconds_to_ns(latency_s) : kNeverNs});
    }
    return;
  }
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
