// Microbenchmarks of the ground truth and the sensors on the thesis scenario: one Box2D physics
// step of the walled field with three robots and the ball, and one robot's sensor reading
// (odometry, compass, vision of landmarks, ball and teammates with occlusion and noise).

#include <benchmark/benchmark.h>

#include <vector>

#include "wmsim/types.hpp"
#include "physics/world.hpp"
#include "scenarios/scenario_io.hpp"
#include "sensors/sensors.hpp"

namespace wmsim {
namespace {

void BM_PhysicsStep(benchmark::State& state) {
  const Scenario s = load_default_scenario();
  World w(s);
  const long long steps_per_period = seconds_to_ns(s.period) / seconds_to_ns(s.physics_step);
  long long k = 0;
  for (auto _ : state) {
    w.step();
    if (++k % steps_per_period == 0) w.tick_period(s.period);
  }
  state.SetItemsProcessed(state.iterations());
  state.counters["real_time_factor"] =
      benchmark::Counter(s.physics_step * static_cast<double>(state.iterations()), benchmark::Counter::kIsRate);
}
BENCHMARK(BM_PhysicsStep);

// One robot's reading per iteration, over 600 recorded periods of the moving world.
void BM_VisionRead(benchmark::State& state) {
  const Scenario s = load_default_scenario();
  World w(s);
  const long long steps_per_period = seconds_to_ns(s.period) / seconds_to_ns(s.physics_step);
  struct Snapshot {
    TimeNs t;
    std::vector<BodyState> robots;
    BodyState ball;
  };
  std::vector<Snapshot> snapshots;
  for (int k = 0; k < 600; ++k) {
    for (long long i = 0; i < steps_per_period; ++i) w.step();
    w.tick_period(s.period);
    Snapshot snap{w.time(), {}, w.ball()};
    for (int i = 0; i < w.robot_count(); ++i) snap.robots.push_back(w.robot(i));
    snapshots.push_back(std::move(snap));
  }
  RobotSensors sensors(s, 0);
  SensorFrame frame;
  SensorTruth truth;
  std::size_t k = 0, seen = 0;
  TimeNs lap = 0;
  for (auto _ : state) {
    const Snapshot& snap = snapshots[k];
    sensors.read(snap.t + lap, snap.robots, snap.ball, frame, truth);
    seen += frame.landmarks.size();
    benchmark::DoNotOptimize(frame);
    if (++k == snapshots.size()) {
      k = 0;
      lap += snapshots.back().t;  // stamps keep increasing across laps
    }
  }
  state.SetItemsProcessed(state.iterations());
  state.counters["landmarks_seen"] = static_cast<double>(seen) / static_cast<double>(state.iterations());
}
BENCHMARK(BM_VisionRead);

}  // namespace
}  // namespace wmsim
