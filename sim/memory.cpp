#include "sim/memory.hpp"

#include <unistd.h>

#include <algorithm>
#include <cctype>
#include <charconv>
#include <cmath>
#include <cstdio>

#include "base/errors.hpp"
#include "wmsim/types.hpp"
#include "estimators/world_model.hpp"

namespace wmsim {

namespace {
// The program, its libraries, the Box2D world and the recorders' write buffers: measured peak of
// a 1 s run of the shipped scenario with variant O is about 8 MB; the margin covers the rest.
constexpr double kBaseBytes = 32.0 * 1024 * 1024;
}  // namespace

MemoryEstimate estimate_run_memory(const Scenario& s) {
  MemoryEstimate e;
  const int n = static_cast<int>(s.robots.team.size());
  // Every robot runs the same world model. The particle arrays are most of it; the per-frame
  // buffers (landmark likelihoods per particle, assignment costs) and the allocator add up to
  // 15 % more (measured with 64 robots), so 1.5 x keeps this an upper bound.
  constexpr double kWorkingSetFactor = 1.5;
  for (const MemoryCost& c : world_model_memory(s.estimators, n)) {
    e.items.push_back({c.keys + " (x " + std::to_string(n) + " robots)", kWorkingSetFactor * c.bytes * n});
  }
  // The evaluator keeps every error sample as float32: per period n self, n (n - 1) teammate and
  // n ball samples of two quantities each; writing errors.bin and summarizing copies them, so
  // three times that at the end of the run.
  const double periods =
      std::floor(static_cast<double>(seconds_to_ns(s.duration)) / static_cast<double>(seconds_to_ns(s.period))) + 1.0;
  const double samples = periods * n * (n + 1.0) * 2.0;
  e.items.push_back({"duration / period x robots.team^2 (error samples)", samples * 4.0 * 3.0});
  // With opponents, every observer's six set statistics per period too.
  if (!s.opponents.team.empty()) {
    e.items.push_back(
        {"duration / period x robots.team (the opponents' error samples)", periods * n * 6.0 * 4.0 * 3.0});
  }
  e.items.push_back({"the program, the physics and the recorders", kBaseBytes});
  std::stable_sort(e.items.begin(), e.items.end(),
                   [](const MemoryItem& a, const MemoryItem& b) { return a.bytes > b.bytes; });
  for (const MemoryItem& i : e.items) e.total += i.bytes;
  return e;
}

double estimate_run_seconds(const Scenario& s) {
  const double n = static_cast<double>(s.robots.team.size());
  const double bodies = n + static_cast<double>(s.opponents.team.size()) + 1.0;
  const double periods =
      std::floor(static_cast<double>(seconds_to_ns(s.duration)) / static_cast<double>(seconds_to_ns(s.period))) + 1.0;
  const double steps = periods * std::max(1.0, std::floor(s.period / s.physics_step + 0.5));
  // Per robot and period the world model's work grows with the memory its filters touch (their
  // particles and histories); per physics step, with the bodies. Measured on the thesis world
  // (T: about 5 ms of CPU per simulated second on one core, estimated at about 7 ms).
  double model_bytes = 0;
  for (const MemoryCost& c : world_model_memory(s.estimators, static_cast<int>(n))) model_bytes += c.bytes;
  return periods * n * (20e-6 + 1e-10 * model_bytes + 3e-6 * n) + steps * bodies * 1e-6;
}

void check_run_time(const Scenario& s, double limit_s) {
  const double need = estimate_run_seconds(s);
  if (need <= limit_s) return;
  char b[320];
  std::snprintf(
      b, sizeof b,
      "the run would take about %.3g hours of CPU, more than the limit of %.3g hours (duration %g s at period %g s "
      "and physics_step %g s, %zu robots)",
      need / 3600.0, limit_s / 3600.0, s.duration, s.period, s.physics_step, s.robots.team.size());
  throw InputError(std::string(b) + "; shorten duration, lengthen physics_step, or raise the limit with --max-hours H");
}

double default_memory_limit() {
  const long pages = ::sysconf(_SC_PHYS_PAGES), page = ::sysconf(_SC_PAGESIZE);
  if (pages <= 0 || page <= 0) return 4.0 * 1024 * 1024 * 1024;
  return 0.5 * static_cast<double>(pages) * static_cast<double>(page);
}

double parse_memory_size(const std::string& option, const std::string& text) {
  double v = 0;
  const char* end = text.data() + text.size();
  auto r = std::from_chars(text.data(), end, v);
  double unit = 1;
  bool ok = !text.empty() && r.ec == std::errc() && std::isfinite(v) && v > 0;
  if (ok && r.ptr != end) {
    const char u = static_cast<char>(std::toupper(static_cast<unsigned char>(*r.ptr)));
    const std::string rest(r.ptr + 1, end);
    ok = rest.empty() || rest == "B" || rest == "iB" || rest == "b";
    if (u == 'K')
      unit = 1024.0;
    else if (u == 'M')
      unit = 1024.0 * 1024;
    else if (u == 'G')
      unit = 1024.0 * 1024 * 1024;
    else if (u == 'T')
      unit = 1024.0 * 1024 * 1024 * 1024;
    else
      ok = false;
  }
  if (!ok) throw InputError(option + " " + text + ": expected a size such as 800M, 16G or 2.5G (bytes, or K, M, G, T)");
  return v * unit;
}

std::string format_bytes(double bytes) {
  char buf[64];
  const char* units[] = {"B", "KiB", "MiB", "GiB", "TiB", "PiB", "EiB"};
  int u = 0;
  while (bytes >= 1024.0 && u < 6) {
    bytes /= 1024.0;
    ++u;
  }
  std::snprintf(buf, sizeof buf, u == 0 ? "%.0f %s" : "%.1f %s", bytes, units[u]);
  return buf;
}

void check_run_memory(const Scenario& s, double limit_bytes, unsigned concurrent) {
  const MemoryEstimate e = estimate_run_memory(s);
  const double need = e.total * std::max(1u, concurrent);
  if (need <= limit_bytes) return;
  std::string parts;
  for (std::size_t i = 0; i < e.items.size() && i < 2; ++i) {
    parts += (i ? "; " : "") + e.items[i].keys + ": " + format_bytes(e.items[i].bytes);
  }
  std::string who = "the run needs about " + format_bytes(e.total);
  if (concurrent > 1) who += " per run, " + format_bytes(need) + " for " + std::to_string(concurrent) + " runs at once";
  throw InputError(who + ", more than the limit of " + format_bytes(limit_bytes) + " (" + parts +
                   "); lower those keys, or raise the limit with --max-memory SIZE");
}

}  // namespace wmsim
