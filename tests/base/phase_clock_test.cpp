// The phase clock: off, it measures nothing; on, a phase entered inside another pauses the outer
// one, so the phases' times are exclusive and add up to no more than the time that passed.

#include "base/phase_clock.hpp"

#include <gtest/gtest.h>

#include <chrono>

namespace wmsim {
namespace {

using Clock = std::chrono::steady_clock;

// Busy until `ns` nanoseconds of steady-clock time have passed.
void spin(std::int64_t ns) {
  const auto until = Clock::now() + std::chrono::nanoseconds(ns);
  while (Clock::now() < until) {
  }
}

TEST(PhaseClock, OffItMeasuresNothing) {
  PhaseClock::enable(false);
  {
    const ScopedPhase p(0);
    spin(1000000);
  }
  EXPECT_EQ(PhaseClock::nanoseconds(0), 0);
}

TEST(PhaseClock, NestedPhasesAreExclusiveAndAddUpToAtMostTheTimeThatPassed) {
  PhaseClock::enable();
  const auto t0 = Clock::now();
  {
    const ScopedPhase outer(2);
    spin(2000000);
    {
      const ScopedPhase inner(5);
      spin(3000000);
    }
    spin(1000000);
  }
  const std::int64_t passed = std::chrono::duration_cast<std::chrono::nanoseconds>(Clock::now() - t0).count();
  EXPECT_GE(PhaseClock::nanoseconds(2), 3000000);  // the two spins outside the inner phase
  EXPECT_GE(PhaseClock::nanoseconds(5), 3000000);
  EXPECT_LE(PhaseClock::nanoseconds(2) + PhaseClock::nanoseconds(5), passed);
  EXPECT_EQ(PhaseClock::nanoseconds(0), 0);
  // Enabling again starts from zero.
  PhaseClock::enable();
  EXPECT_EQ(PhaseClock::nanoseconds(2), 0);
  PhaseClock::enable(false);
}

}  // namespace
}  // namespace wmsim
