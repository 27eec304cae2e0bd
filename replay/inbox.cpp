#include "replay/inbox.hpp"

#include <algorithm>
#include <cstddef>
#include <vector>

namespace wmsim::replay {

void inbox_at(const Recording& rec, int robot, double t, std::size_t max_done, double lookback_s,
              std::vector<std::size_t>* waiting, std::vector<InboxEvent>* done) {
  waiting->clear();
  done->clear();
  if (!rec.has_messages || robot < 0 || static_cast<std::size_t>(robot) >= rec.messages_to.size()) return;
  const auto& m = rec.messages;
  // The messages to this robot only (index_messages), in sent order.
  const std::vector<std::uint32_t>& mine = rec.messages_to[static_cast<std::size_t>(robot)];
  const auto sent_before = [&m](std::uint32_t i, double x) { return m[i].sent_t < x; };
  const std::size_t later = static_cast<std::size_t>(
      std::upper_bound(mine.begin(), mine.end(), t, [&m](double x, std::uint32_t i) { return x < m[i].sent_t; }) -
      mine.begin());
  // In flight at t: sent no earlier than t - max_latency_s (a little earlier, for rounding; the
  // test below is exact).
  const double max_lat = rec.max_latency_s;
  for (auto k =
           static_cast<std::size_t>(std::lower_bound(mine.begin(), mine.begin() + static_cast<std::ptrdiff_t>(later),
                                                     t - max_lat - 1e-9, sent_before) -
                                    mine.begin());
       k < later; ++k) {
    const MessageRow& r = m[mine[k]];
    if (r.delivered && t < r.sent_t + r.latency_s) waiting->push_back(mine[k]);
  }
  if (max_done == 0) return;
  // Arrivals and losses, latest first: back from the last message sent by t until no earlier one
  // can arrive late enough to make the list (an arrival is at most max_latency_s after sending).
  const double oldest = t - lookback_s;
  for (std::size_t k = later; k-- > 0;) {
    const std::size_t i = mine[k];
    const MessageRow& r = m[i];
    const double latest_arrival = r.sent_t + max_lat;
    if (latest_arrival < oldest) break;
    if (done->size() == max_done && latest_arrival < done->back().t) break;
    const double e = r.delivered ? r.sent_t + r.latency_s : r.sent_t;
    if (e > t || e < oldest) continue;
    // After the ones at the same time: they were sent later.
    auto at = static_cast<std::size_t>(
        std::upper_bound(done->begin(), done->end(), e, [](double x, const InboxEvent& ev) { return x > ev.t; }) -
        done->begin());
    if (done->size() == max_done) {
      if (at == done->size()) continue;
      done->pop_back();
    }
    done->insert(done->begin() + static_cast<std::ptrdiff_t>(at), InboxEvent{i, e});
  }
}

}  // namespace wmsim::replay
