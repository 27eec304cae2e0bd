#pragma once
// Simulated time: an integer count of nanoseconds since the start of a run.
// No wall clock is ever read inside a run.

#include <cmath>
#include <cstdint>

namespace wmsim {

using TimeNs = std::int64_t;

inline constexpr TimeNs kNsPerSecond = 1'000'000'000;
inline constexpr TimeNs kNsPerMs = 1'000'000;

constexpr double to_seconds(TimeNs t_ns) { return static_cast<double>(t_ns) * 1e-9; }

// Rounds to the nearest nanosecond; callers validate that s is finite and in range.
inline TimeNs seconds_to_ns(double s) { return static_cast<TimeNs>(std::llround(s * 1e9)); }

}  // namespace wmsim
