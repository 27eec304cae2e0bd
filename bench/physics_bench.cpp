// Real-time factor of the ground truth alone: the Box2D world with its planner and random-walk ball.
// Usage: physics_bench [simulated_seconds]
#include <chrono>
#include <cstdio>
#include <cstdlib>

#include "model/params.hpp"
#include "physics/world.hpp"

int main(int argc, char** argv) {
  using namespace wmsim;
  const double seconds = argc > 1 ? std::atof(argv[1]) : 180.0;
  Scenario s;
  const long long steps_per_period = seconds_to_ns(s.period) / seconds_to_ns(s.physics_step);
  const long long periods = static_cast<long long>(seconds / s.period);
  double best = 1e300;
  for (int rep = 0; rep < 5; ++rep) {
    World w(s);
    const auto t0 = std::chrono::steady_clock::now();
    for (long long k = 0; k < periods; ++k) {
      for (long long i = 0; i < steps_per_period; ++i) w.step();
      w.tick_period(s.period);
    }
    const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    best = wall < best ? wall : best;
  }
  std::printf(
      "physics: %.0f s simulated (%lld steps of %.0f ms) in %.4f s wall: real-time factor %.0fx, %.2f us/step\n",
      seconds, periods * steps_per_period, s.physics_step * 1e3, best, seconds / best,
      best / static_cast<double>(periods * steps_per_period) * 1e6);
  return 0;
}
