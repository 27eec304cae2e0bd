#pragma once
// Steps a world through one period and applies the ball's random walk, as the run loop does.
#include "model/params.hpp"
#include "wmsim/types.hpp"
#include "physics/world.hpp"

namespace wmsim {

inline void advance_period(World& w, const Scenario& s) {
  const long long steps = seconds_to_ns(s.period) / seconds_to_ns(s.physics_step);
  for (long long i = 0; i < steps; ++i) w.step();
  w.tick_period(s.period);
}

}  // namespace wmsim
