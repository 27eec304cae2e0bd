#pragma once
// The phases of a run's period that the team-size benchmark times (base/phase_clock.hpp), each
// exclusive of the others: the world model's components are timed apart from its own work.

#include <array>
#include <cstddef>
#include <string_view>

namespace wmsim::run_phase {

enum : std::size_t {
  physics,       ///< the Box2D world's steps and the planners
  sensors,       ///< odometry, compass, vision with its occlusion checks
  messages,      ///< the network's sends, the delivery queue, a world model taking a message
  localization,  ///< the own pose and twist filter
  ball,          ///< the ball filter (sightings, teammates' messages, estimates)
  teammates,     ///< the teammate tracker (sightings, messages, estimates)
  opponents,     ///< the opponent tracker (looks, reports)
  world_model,   ///< the rest of a world model: its broadcast, its report, time compensation
  evaluation,    ///< scoring every estimate against the truth
  recording,     ///< the run's files
  count
};

inline constexpr std::array<std::string_view, count> kNames = {"physics",    "sensors",   "messages",  "localization",
                                                               "ball",       "teammates", "opponents", "world model",
                                                               "evaluation", "recording"};

}  // namespace wmsim::run_phase
