// Benchmarks of the estimators: one update of each filter (items are particles, so items per
// second is the particle-update rate and its inverse the time per particle), late inserts into
// the lag buffer with their replays, the assignment solver, and whole synthetic matches per
// variant. Inputs come from the synthetic world of the tests.

#include <benchmark/benchmark.h>

#include <string>
#include <vector>

#include "model/params.hpp"
#include "base/assignment.hpp"
#include "estimators/ball_kf.hpp"
#include "estimators/ball_pf.hpp"
#include "estimators/components.hpp"
#include "estimators/lag_buffer.hpp"
#include "estimators/pose_pf.hpp"
#include "estimators/pose_twist_ekf.hpp"
#include "estimators/pose_twist_pf.hpp"
#include "estimators/teammate_pf.hpp"
#include "estimators/world_model.hpp"
#include "tests/estimators/synthetic_team.hpp"

namespace wmsim {
namespace {

// 600 periods of robot 0's frames from the synthetic world, replayed in a loop.
std::vector<SensorFrame> frames_of_robot0() {
  synthetic::World w({}, 1);
  std::vector<SensorFrame> frames;
  for (int k = 0; k < 600; ++k) {
    w.step();
    frames.push_back(w.sense(0));
  }
  return frames;
}

template <class Pf, class Params>
void localization_update(benchmark::State& state) {
  const auto frames = frames_of_robot0();
  const SensorModel sm(SensorModelParams{});
  LandmarkModel lm(sm, VisionParams{}.landmarks, {5.5, 4.0});
  Params p;
  p.particles = static_cast<int>(state.range(0));
  Pf pf(p, sm, lm, {5.25, 3.75});
  Rng rng(1, "bench");
  typename Pf::State s;
  std::size_t k = 0;
  TimeNs t0 = 0;
  pf.initialize(s, {{-2.0, 0.0}, 0.0}, 0, rng);
  for (auto _ : state) {
    SensorFrame f = frames[k];
    f.t += t0;  // stamps keep increasing across laps
    pf.update(s, f, rng);
    if (++k == frames.size()) {
      k = 0;
      t0 = s.estimate.t;
    }
  }
  state.SetItemsProcessed(state.iterations() * state.range(0));
}

void BM_PosePfUpdate(benchmark::State& state) { localization_update<PosePf, PosePfParams>(state); }
void BM_PoseTwistPfUpdate(benchmark::State& state) { localization_update<PoseTwistPf, PoseTwistPfParams>(state); }
BENCHMARK(BM_PosePfUpdate)->Arg(100)->Arg(150)->Arg(300);
BENCHMARK(BM_PoseTwistPfUpdate)->Arg(100)->Arg(200)->Arg(400);

// The pose + twist EKF on the same frames (one "particle": items are updates).
void BM_PoseTwistEkfUpdate(benchmark::State& state) {
  const auto frames = frames_of_robot0();
  const SensorModel sm(SensorModelParams{});
  LandmarkModel lm(sm, VisionParams{}.landmarks, {5.5, 4.0});
  const PoseTwistEkf ekf(PoseTwistPfParams{}, sm, lm);
  PoseTwistEkf::State s;
  std::size_t k = 0;
  TimeNs t0 = 0;
  ekf.initialize(s, {{-2.0, 0.0}, 0.0}, 0);
  for (auto _ : state) {
    SensorFrame f = frames[k];
    f.t += t0;
    ekf.update(s, f);
    if (++k == frames.size()) {
      k = 0;
      t0 = s.estimate.t;
    }
  }
  state.SetItemsProcessed(state.iterations());
}
BENCHMARK(BM_PoseTwistEkfUpdate);

// The pose + twist filter fixed at range(0) particles against KLD-sampling with max_particles
// range(0) (other KLD parameters at their defaults) on the same frames: time per update, and the
// mean particle count after resampling (`particles`).
template <class Pf>
void pose_twist_update(benchmark::State& state) {
  const auto frames = frames_of_robot0();
  const SensorModel sm(SensorModelParams{});
  LandmarkModel lm(sm, VisionParams{}.landmarks, {5.5, 4.0});
  PoseTwistPfParams p;
  p.particles = static_cast<int>(state.range(0));
  p.kld.max_particles = static_cast<int>(state.range(0));
  Pf pf(p, sm, lm, {5.25, 3.75});
  Rng rng(1, "bench");
  PoseTwistPf::State s;
  std::size_t k = 0;
  TimeNs t0 = 0;
  double count = 0.0;
  pf.initialize(s, {{-2.0, 0.0}, 0.0}, 0, rng);
  for (auto _ : state) {
    SensorFrame f = frames[k];
    f.t += t0;
    pf.update(s, f, rng);
    count += static_cast<double>(s.x.size());
    if (++k == frames.size()) {
      k = 0;
      t0 = s.estimate.t;
    }
  }
  state.counters["particles"] = benchmark::Counter(count, benchmark::Counter::kAvgIterations);
  state.counters["ns_per_update"] = benchmark::Counter(static_cast<double>(state.iterations()) * 1e-9,
                                                       benchmark::Counter::kIsRate | benchmark::Counter::kInvert);
}
void BM_PoseTwistPfFixedVsKld_Fixed(benchmark::State& state) { pose_twist_update<PoseTwistPf>(state); }
void BM_PoseTwistPfFixedVsKld_Kld(benchmark::State& state) { pose_twist_update<PoseTwistPfKld>(state); }
BENCHMARK(BM_PoseTwistPfFixedVsKld_Fixed)->Arg(200)->Arg(400);
BENCHMARK(BM_PoseTwistPfFixedVsKld_Kld)->Arg(200)->Arg(400);

void BM_BallPfSighting(benchmark::State& state) {
  BallPfParams p;
  p.particles = static_cast<int>(state.range(0));
  const SensorModel sm(SensorModelParams{});
  BallPf pf(p, sm, {5.39, 3.89});
  Rng rng(2, "bench");
  BallPf::State s;
  const Pose2 observer{{-1.0, 0.0}, 0.2};
  TimeNs t = 0;
  for (auto _ : state) {
    t += 30 * kNsPerMs;
    pf.apply(s, {observer, true, {2.0 + 0.01 * rng.normal(), 0.5}, {}, 0.0}, t, rng);
  }
  state.SetItemsProcessed(state.iterations() * state.range(0));
}
BENCHMARK(BM_BallPfSighting)->Arg(50)->Arg(100)->Arg(200);

void BM_TeammatePfBroadcast(benchmark::State& state) {
  TeammatePfParams p;
  p.particles = static_cast<int>(state.range(0));
  const SensorModel sm(SensorModelParams{});
  TeammatePf pf(p, sm, {5.25, 3.75});
  Rng rng(3, "bench");
  TeammatePf::State s;
  TeammatePf::Measurement m;
  m.pose = {{1.0, 1.0}, 0.3};
  m.twist = {{1.0, 0.0}, 0.5};
  TimeNs t = 0;
  for (auto _ : state) {
    t += 30 * kNsPerMs;
    m.pose = integrate_twist(m.pose, m.twist, 0.03);
    pf.apply(s, m, t, rng);
  }
  state.SetItemsProcessed(state.iterations() * state.range(0));
}
BENCHMARK(BM_TeammatePfBroadcast)->Arg(50)->Arg(100)->Arg(200);

// A teammate broadcast `range(0)` periods late into a full history of 16 (a sighting each
// period): the buffer replays that many filter updates. Items are the updates applied, the late
// one included.
void BM_LagBufferLateTeammatePf(benchmark::State& state) {
  TeammatePfParams p;
  const SensorModel sm(SensorModelParams{});
  TeammatePf pf(p, sm, {5.25, 3.75});
  Rng rng(4, "bench");
  auto apply = [&](TeammatePf::State& s, const TeammatePf::Measurement& m, TimeNs t) { pf.apply(s, m, t, rng); };
  HistoryParams hp;
  hp.max_count = 16;
  hp.max_age = 1e3;
  LagBuffer<TeammatePf::State, TeammatePf::Measurement> buf(hp, {});
  const TimeNs period = 30 * kNsPerMs, late = state.range(0) * period;
  Pose2 pose{{1.0, 1.0}, 0.3};
  const Twist2 twist{{1.0, 0.0}, 0.5};
  TeammatePf::Measurement broadcast;
  broadcast.pose = pose;
  broadcast.twist = twist;
  TimeNs t = 0;
  for (int k = 0; k < 16; ++k) buf.insert(t += period, broadcast, apply);
  TeammatePf::Measurement sighting;
  sighting.kind = TeammatePf::Measurement::Kind::sighting;
  sighting.pose = {{-1.0, 0.0}, 0.0};
  for (auto _ : state) {
    t += period;
    pose = integrate_twist(pose, twist, 0.03);
    sighting.in_observer = to_frame(sighting.pose, pose.p);
    buf.insert(t, sighting, apply);
    broadcast.pose = integrate_twist(pose, twist, -to_seconds(late));
    buf.insert(t - late + 1, broadcast, apply);
  }
  state.SetItemsProcessed(state.iterations() * (state.range(0) + 2));
  state.counters["particles"] = p.particles;
}
BENCHMARK(BM_LagBufferLateTeammatePf)->Arg(1)->Arg(4)->Arg(12);

// A measurement `range(0)` periods late into a full Kalman history of 16: it replays that many.
void BM_LagBufferLateKf(benchmark::State& state) {
  const BallKfParams kp;
  const BallKf kf(kp);
  auto apply = [&](BallKf::State& s, const BallKf::Measurement& m, TimeNs t) { kf.apply(s, m, t); };
  HistoryParams hp;
  hp.max_count = 16;
  hp.max_age = 1e3;
  LagBuffer<BallKf::State, BallKf::Measurement> buf(hp, {});
  const TimeNs period = 30 * kNsPerMs, late = state.range(0) * period;
  TimeNs t = 0;
  for (int k = 0; k < 16; ++k) buf.insert(t += period, {{0.01 * k, 0.0}}, apply);
  for (auto _ : state) {
    buf.insert(t += period, {{0.0, 0.0}}, apply);
    buf.insert(t - late + 1, {{0.0, 0.1}}, apply);
  }
  state.SetItemsProcessed(state.iterations());
}
BENCHMARK(BM_LagBufferLateKf)->Arg(1)->Arg(4)->Arg(12);

// A registered ball tracker under a stream with late data: every 30 ms period an own sighting in
// order and a teammate's sighting of the same ball stamped `range(0)` periods earlier (a late
// one), in the default history (16 entries, 1 s). The counter per_take is the CPU time of one
// take(), averaged over both kinds, in seconds.
void ball_tracker_late(benchmark::State& state, const char* name) {
  const EstimatorParams p;
  const SensorModel sm(p.sensor_model);
  const LandmarkModel lm(sm, {}, {5.5, 4.0});
  const WorldModelSetup setup;
  Rng rng(5, "bench");
  auto tracker = find_component(ball_trackers(), name)->make({p, setup, sm, lm, {5.25, 3.75}, {5.39, 3.89}}, rng);
  const TimeNs period = 30 * kNsPerMs, late = state.range(0) * period;
  const Pose2 self{{-1.0, 0.0}, 0.2}, mate{{1.5, -1.0}, 2.0};
  // The ball rolls on a circle of 1 m about the centre at 1 rad/s.
  auto ball_at = [](TimeNs t) {
    const double s = to_seconds(t);
    return Vec2{std::cos(s), std::sin(s)};
  };
  TimeNs t = 0;
  for (int k = 0; k < 40; ++k) {
    t += period;
    tracker->take(t, self, true, to_frame(self, ball_at(t)));
  }
  for (auto _ : state) {
    t += period;
    tracker->take(t, self, true, to_frame(self, ball_at(t)) + Vec2{0.01 * rng.normal(), 0.01 * rng.normal()});
    const TimeNs tl = t - late + 1;
    tracker->take(tl, mate, true, to_frame(mate, ball_at(tl)) + Vec2{0.01 * rng.normal(), 0.01 * rng.normal()});
  }
  state.counters["per_take"] =
      benchmark::Counter(2.0, benchmark::Counter::kIsIterationInvariantRate | benchmark::Counter::kInvert);
}
void BM_BallOosmKfLate(benchmark::State& s) { ball_tracker_late(s, "oosm_kf"); }
void BM_BallOosmKfVisionLate(benchmark::State& s) { ball_tracker_late(s, "oosm_kf_vision"); }
void BM_BallOosmKfRetrodictionLate(benchmark::State& s) { ball_tracker_late(s, "oosm_kf_retrodiction"); }
void BM_BallOosmImmLate(benchmark::State& s) { ball_tracker_late(s, "oosm_imm"); }
BENCHMARK(BM_BallOosmKfLate)->Arg(1)->Arg(4);
BENCHMARK(BM_BallOosmKfVisionLate)->Arg(1)->Arg(4);
BENCHMARK(BM_BallOosmKfRetrodictionLate)->Arg(1)->Arg(4);
BENCHMARK(BM_BallOosmImmLate)->Arg(1)->Arg(4);

void BM_Assignment(benchmark::State& state) {
  const int n = static_cast<int>(state.range(0));
  Rng rng(4, "bench");
  std::vector<double> cost(static_cast<std::size_t>(n) * n);
  for (auto& c : cost) c = rng.uniform();
  std::vector<int> a(static_cast<std::size_t>(n));
  AssignmentSolver solver;
  for (auto _ : state) benchmark::DoNotOptimize(solver.solve(cost.data(), n, n, a.data()));
}
BENCHMARK(BM_Assignment)->Arg(2)->Arg(5)->Arg(20);

// A whole synthetic match: 3 robots, good network, `range(0)` seconds; the synthetic world and
// network are included (variant O costs little else, so it is their baseline).
void match(benchmark::State& state, const char* variant) {
  EstimatorParams p;
  p.variant = variant;
  const double seconds = static_cast<double>(state.range(0));
  for (auto _ : state) {
    synthetic::Team team(p, {}, 1);
    team.run(seconds);
    benchmark::DoNotOptimize(team.reports().data());
  }
  state.counters["robot_steps"] = benchmark::Counter(
      3.0 * seconds / 0.03, benchmark::Counter::kIsIterationInvariantRate, benchmark::Counter::OneK::kIs1000);
}
void BM_MatchO(benchmark::State& s) { match(s, "O"); }
void BM_MatchP(benchmark::State& s) { match(s, "P"); }
void BM_MatchS(benchmark::State& s) { match(s, "S"); }
void BM_MatchSB(benchmark::State& s) { match(s, "SB"); }
void BM_MatchSC(benchmark::State& s) { match(s, "SC"); }
void BM_MatchT(benchmark::State& s) { match(s, "T"); }
BENCHMARK(BM_MatchO)->Arg(180)->Unit(benchmark::kMillisecond)->Iterations(1);
BENCHMARK(BM_MatchP)->Arg(180)->Unit(benchmark::kMillisecond)->Iterations(1);
BENCHMARK(BM_MatchS)->Arg(180)->Unit(benchmark::kMillisecond)->Iterations(1);
BENCHMARK(BM_MatchSB)->Arg(180)->Unit(benchmark::kMillisecond)->Iterations(1);
BENCHMARK(BM_MatchSC)->Arg(180)->Unit(benchmark::kMillisecond)->Iterations(1);
BENCHMARK(BM_MatchT)->Arg(180)->Unit(benchmark::kMillisecond)->Iterations(1);

}  // namespace
}  // namespace wmsim
