// End-to-end speed: the real-time factor of one 180 s run of each variant on one core (record level
// summary), and its peak memory, each run in a forked child so the figures do not mix; or the wall
// time of the whole thesis grid (`wmsim sweep` with its defaults: 150 runs x 180 s).
// Usage: run_bench [simulated_seconds] [variant,variant,...] [scenario.yaml]
//        run_bench grid [jobs]   (default 2 jobs)
// The scenario defaults to the thesis world; scenarios/match.yaml times a match (three opponents
// tracked by every robot, scored by GOSPA).
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <string>
#include <vector>

#include "bench/bench_args.hpp"
#include "scenarios/scenario_io.hpp"
#include "sim/cli.hpp"
#include "sim/run.hpp"

namespace {

// The thesis grid through the command line's own sweep, into a fresh temporary folder.
int grid(const std::string& jobs) {
  const auto dir = std::filesystem::temp_directory_path() / "wmsim_run_bench_grid";
  std::filesystem::remove_all(dir);
  const auto t0 = std::chrono::steady_clock::now();
  const int status = wmsim::run_cli({"sweep", "--jobs", jobs, "--out", dir.string()});
  const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  rusage children{};
  getrusage(RUSAGE_CHILDREN, &children);
  std::filesystem::remove_all(dir);
  if (status != 0) return status;
  std::printf(
      "thesis grid (150 runs x 180 s, %s jobs): %.1f s of wall time, %.1f s of CPU in the workers, "
      "largest worker %.1f MB\n",
      jobs.c_str(), wall,
      static_cast<double>(children.ru_utime.tv_sec + children.ru_stime.tv_sec) +
          1e-6 * static_cast<double>(children.ru_utime.tv_usec + children.ru_stime.tv_usec),
      children.ru_maxrss / 1024.0);
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  using namespace wmsim;
  if (argc > 1 && std::string(argv[1]) == "grid") return grid(argc > 2 ? argv[2] : "2");
  const double seconds = argc > 1 ? std::atof(argv[1]) : 180.0;
  const std::vector<std::string> variants =
      wmsim::bench::comma_list(argc > 2 ? argv[2] : nullptr, {"O", "P", "Q", "R", "RB", "S", "SB", "SC", "SD", "T"});
  const auto dir = std::filesystem::temp_directory_path() / "wmsim_run_bench";
  double total = 0;
  std::printf("%-3s %9s %9s %10s %9s\n", "var", "sim s", "wall s", "real-time", "peak MB");
  for (const auto& v : variants) {
    int pipe_fd[2];
    if (pipe(pipe_fd) != 0) return 1;
    const pid_t pid = fork();
    if (pid == 0) {
      close(pipe_fd[0]);
      Scenario s = argc > 3 ? load_scenario_file(argv[3]) : load_default_scenario();
      apply_override(s, "estimators.variant=" + v);
      s.duration = seconds;
      RunConfig c;
      c.out_dir = (dir / v).string();
      c.record = RecordLevel::summary;
      const auto t0 = std::chrono::steady_clock::now();
      run_scenario(s, c);
      const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
      if (write(pipe_fd[1], &wall, sizeof wall) != sizeof wall) _exit(1);
      _exit(0);
    }
    close(pipe_fd[1]);
    double wall = 0;
    const bool ok = read(pipe_fd[0], &wall, sizeof wall) == sizeof wall;
    close(pipe_fd[0]);
    int status = 0;
    rusage ru{};
    wait4(pid, &status, 0, &ru);
    if (!ok || !WIFEXITED(status) || WEXITSTATUS(status) != 0) {
      std::fprintf(stderr, "run_bench: variant %s failed\n", v.c_str());
      return 1;
    }
    total += wall;
    std::printf("%-3s %9.0f %9.3f %9.0fx %9.1f\n", v.c_str(), seconds, wall, seconds / wall, ru.ru_maxrss / 1024.0);
  }
  if (argc > 3) {
    std::printf("all %zu variants: %.2f s of wall time for one seed on one network of %s\n", variants.size(), total,
                argv[3]);
  } else {
    std::printf(
        "all %zu variants: %.2f s of wall time for one seed on one network; the thesis grid (x 3 networks x 5 seeds)\n"
        "would take about %.0f s on one core, %.0f s on two\n",
        variants.size(), total, total * 15, total * 15 / 2);
  }
  std::filesystem::remove_all(dir);
  return 0;
}
