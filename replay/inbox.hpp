#pragma once
// What each robot's inbox held at a time of a recorded run: the messages in flight to it and the
// latest that arrived or were lost. The replay's focus panel (render/scene.cpp) and the MCAP
// export's /inbox channels (export/mcap_export.cpp) both show it.

#include <cstddef>
#include <vector>

#include "replay/recording.hpp"

namespace wmsim::replay {

// What one robot's inbox holds at a time, for the focus view. Indices are into
// Recording::messages.
struct InboxEvent {
  std::size_t message;
  double t;  ///< s: when it arrived (sent_t + latency_s), or, for a lost one, when it was sent
};
// `waiting`: the messages to `robot` sent at or before t that are delivered after t (in flight
// at t; a lost message is never waited for in this sense), in sent order. `done`: the latest
// `max_done` messages to it that arrived or were lost at or before t and no earlier than
// t - lookback_s, latest first (ties: the later-sent first). Both are cleared first; neither
// allocates once it holds its largest size.
void inbox_at(const Recording& recording, int robot, double t, std::size_t max_done, double lookback_s,
              std::vector<std::size_t>* waiting, std::vector<InboxEvent>* done);
// What the focus view lists (and the MCAP export's /inbox channels): the latest kInboxRows
// messages that arrived or were lost, no older than kInboxLookbackS.
inline constexpr std::size_t kInboxRows = 4;
inline constexpr double kInboxLookbackS = 10.0;

}  // namespace wmsim::replay
