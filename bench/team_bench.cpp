// Cost against team size: the real-time factor, peak memory and where the time goes (by phase of
// the period, model/run_phases.hpp) of one run of each variant at each thread count (run
// --threads), for teams of 3, 5, 7 and 11 a side with as many opponents and without, and 64
// robots alone. Each run is a forked child on this process's CPUs (pin it with taskset -c 0 for
// one core), at record level summary, seed 1. The phases are those of the run's own thread: with
// more than one thread the world models' work on the others is "other" (and the shares sum to
// less than the time those threads took).
// Usage: team_bench [simulated_seconds] [variant,...] [threads,...] [out.csv]
//        (defaults 30, T,U,UK, 1; out.csv: the same table as CSV, for scripts/team-size.sh)
// The worlds: the thesis world grown: 3 a side on its 9 x 6 m field, 5 on 12 x 8, 7 and 11 on
// 12 x 9, 64 on 30 x 20; the thesis's landmarks scaled to the field, the robots on a grid in their
// half facing the other, the opponents mirrored.
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include "base/phase_clock.hpp"
#include "model/run_phases.hpp"
#include "bench/bench_args.hpp"
#include "scenarios/scenario_io.hpp"
#include "sim/run.hpp"

namespace {

using namespace wmsim;

struct World {
  int team = 3;
  bool opponents = false;
  double length = 9, width = 6;
};

// n robots on a grid in the half x < 0 (mirror: x > 0), facing the other half.
std::vector<RobotSpec> lineup(int n, const World& w, bool mirror, const std::string& prefix) {
  std::vector<RobotSpec> team;
  int cols = 1;
  while (cols * cols < n) ++cols;
  const int rows = (n + cols - 1) / cols;
  for (int i = 0; i < n; ++i) {
    const int c = i % cols, r = i / cols;
    const double x = -0.5 * w.length * (0.2 + 0.6 * (c + 0.5) / cols);
    const double y = -0.5 * w.width + w.width * (r + 0.5) / rows;
    team.push_back({prefix + std::to_string(i + 1), {{mirror ? -x : x, y}, mirror ? 3.141592653589793 : 0.0}});
  }
  return team;
}

Scenario world_of(const World& w, const std::string& variant, double seconds) {
  Scenario s = load_default_scenario();
  const double sx = w.length / s.field.length, sy = w.width / s.field.width;
  s.field.length = w.length;
  s.field.width = w.width;
  for (Vec2& l : s.sensors.vision.landmarks) l = {l.x * sx, l.y * sy};
  s.robots.team = lineup(w.team, w, false, "r");
  if (w.opponents) s.opponents.team = lineup(w.team, w, true, "o");
  apply_override(s, "estimators.variant=" + variant);
  s.duration = seconds;
  validate_scenario(s, "team_bench");
  return s;
}

struct Measured {
  double wall = 0;
  double phase_s[run_phase::count] = {};
};

}  // namespace

int main(int argc, char** argv) {
  const double seconds = argc > 1 ? std::atof(argv[1]) : 30.0;
  const std::vector<std::string> variants = wmsim::bench::comma_list(argc > 2 ? argv[2] : nullptr, {"T", "U", "UK"});
  std::vector<int> thread_counts;
  for (const std::string& t : wmsim::bench::comma_list(argc > 3 ? argv[3] : nullptr, {"1"})) {
    const int n = std::atoi(t.c_str());
    if (n < 1 || n > 256) {
      std::fprintf(stderr, "team_bench: thread count '%s'; allowed: 1 to 256\n", t.c_str());
      return 2;
    }
    thread_counts.push_back(n);
  }
  std::ofstream csv;
  if (argc > 4) {
    csv.open(argv[4]);
    if (!csv) {
      std::fprintf(stderr, "team_bench: cannot write %s\n", argv[4]);
      return 2;
    }
    csv << "variant,team,with_opponents,threads,wall_s,real_time_factor,peak_mb";
    for (const auto name : run_phase::kNames) csv << "," << name;
    csv << ",other\n";
  }
  std::vector<World> worlds;
  for (int n : {3, 5, 7, 11}) {
    const double length = n == 3 ? 9 : 12, width = n == 3 ? 6 : n == 5 ? 8 : 9;
    for (bool opp : {false, true}) worlds.push_back({n, opp, length, width});
  }
  worlds.push_back({64, false, 30, 20});
  const auto dir = std::filesystem::temp_directory_path() / ("wmsim_team_bench_" + std::to_string(::getpid()));
  std::printf("%-4s %5s %4s %7s %8s %10s %8s", "var", "team", "opp", "threads", "wall s", "real-time", "peak MB");
  for (const auto name : run_phase::kNames) std::printf(" %12.12s", std::string(name).c_str());
  std::printf(" %8s\n", "other");
  for (const World& w : worlds) {
    for (const std::string& v : variants) {
      for (const int threads : thread_counts) {
        int pipe_fd[2];
        if (pipe(pipe_fd) != 0) return 1;
        const pid_t pid = fork();
        if (pid == 0) {
          close(pipe_fd[0]);
          Scenario s = world_of(w, v, seconds);
          RunConfig c;
          c.out_dir = (dir / v).string();
          c.record = RecordLevel::summary;
          c.threads = threads;
          PhaseClock::enable();
          const auto t0 = std::chrono::steady_clock::now();
          run_scenario(s, c);
          Measured m;
          m.wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
          for (std::size_t p = 0; p < run_phase::count; ++p) m.phase_s[p] = 1e-9 * PhaseClock::nanoseconds(p);
          if (write(pipe_fd[1], &m, sizeof m) != sizeof m) _exit(1);
          _exit(0);
        }
        close(pipe_fd[1]);
        Measured m;
        const bool ok = read(pipe_fd[0], &m, sizeof m) == sizeof m;
        close(pipe_fd[0]);
        int status = 0;
        rusage ru{};
        wait4(pid, &status, 0, &ru);
        if (!ok || !WIFEXITED(status) || WEXITSTATUS(status) != 0) {
          std::fprintf(stderr, "team_bench: variant %s, team %d failed\n", v.c_str(), w.team);
          return 1;
        }
        double timed = 0;
        std::printf("%-4s %5d %4s %7d %8.3f %9.3gx %8.1f", v.c_str(), w.team, w.opponents ? "yes" : "no", threads,
                    m.wall, seconds / m.wall, ru.ru_maxrss / 1024.0);
        if (csv.is_open()) {
          csv << v << "," << w.team << "," << (w.opponents ? "yes" : "no") << "," << threads << "," << m.wall << ","
              << seconds / m.wall << "," << ru.ru_maxrss / 1024.0;
        }
        for (double p : m.phase_s) {
          std::printf(" %11.1f%%", 100 * p / m.wall);
          if (csv.is_open()) csv << "," << p / m.wall;
          timed += p;
        }
        std::printf(" %7.1f%%\n", 100 * (m.wall - timed) / m.wall);
        if (csv.is_open()) csv << "," << (m.wall - timed) / m.wall << "\n" << std::flush;
        std::fflush(stdout);
      }
    }
  }
  std::filesystem::remove_all(dir);
  return 0;
}
