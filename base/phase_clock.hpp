#pragma once
// Where a program's time goes, by phase: the steady-clock time spent in each of up to
// kMaxPhases phases, exclusive (a phase entered inside another pauses the outer one), summed per
// thread. Off unless enabled (PhaseClock::enable), when a ScopedPhase costs one branch on a
// thread-local flag. Measuring changes no result. The team-size benchmark (bench/team_bench.cpp)
// enables it for the phases of a run (model/run_phases.hpp).

#include <array>
#include <chrono>
#include <cstddef>
#include <cstdint>

namespace wmsim {

class PhaseClock {
 public:
  static constexpr std::size_t kMaxPhases = 16;
  static constexpr std::size_t kNone = kMaxPhases;  ///< outside every phase

  // Clears the sums and starts measuring on this thread (or stops, enabled = false).
  static void enable(bool enabled = true) {
    State& s = state();
    s = State{};
    s.enabled = enabled;
  }
  static bool enabled() { return state().enabled; }
  // Nanoseconds spent in phase p on this thread since enable().
  static std::int64_t nanoseconds(std::size_t p) { return state().ns[p]; }

  // Enters phase p; returns the phase it paused (for leave).
  static std::size_t enter(std::size_t p) {
    State& s = state();
    const std::int64_t now = clock_ns();
    if (s.current != kNone) s.ns[s.current] += now - s.since;
    const std::size_t outer = s.current;
    s.current = p;
    s.since = now;
    return outer;
  }
  static void leave(std::size_t outer) {
    State& s = state();
    const std::int64_t now = clock_ns();
    if (s.current != kNone) s.ns[s.current] += now - s.since;
    s.current = outer;
    s.since = now;
  }

 private:
  struct State {
    bool enabled = false;
    std::size_t current = kNone;
    std::int64_t since = 0;
    std::array<std::int64_t, kMaxPhases + 1> ns{};
  };
  static State& state() {
    thread_local State s;
    return s;
  }
  static std::int64_t clock_ns() {
    return std::chrono::duration_cast<std::chrono::nanoseconds>(std::chrono::steady_clock::now().time_since_epoch())
        .count();
  }
};

// Measures its scope as phase p while the clock is enabled.
class ScopedPhase {
 public:
  explicit ScopedPhase(std::size_t p) : on_(PhaseClock::enabled()) {
    if (on_) outer_ = PhaseClock::enter(p);
  }
  ~ScopedPhase() {
    if (on_) PhaseClock::leave(outer_);
  }
  ScopedPhase(const ScopedPhase&) = delete;
  ScopedPhase& operator=(const ScopedPhase&) = delete;

 private:
  bool on_;
  std::size_t outer_ = PhaseClock::kNone;
};

}  // namespace wmsim
