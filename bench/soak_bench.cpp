// Soak: a long simulated run of one variant (default T, one hour), measuring that memory stays flat
// and the error statistics stay stable. Peak memory is measured for runs of increasing length, each
// in a forked child; the longest run's samples (errors.bin, in time order) are cut into equal
// windows whose medians are printed side by side.
// Usage: soak_bench [hours] [variant]
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <string>
#include <vector>

#include "eval/samples.hpp"
#include "eval/statistics.hpp"
#include "scenarios/scenario_io.hpp"
#include "sim/run.hpp"

namespace {

// Runs `seconds` of the variant into dir in a child; returns its peak resident memory in MB and
// the wall time.
std::pair<double, double> run_child(const std::string& variant, double seconds, const std::string& dir) {
  const auto t0 = std::chrono::steady_clock::now();
  const pid_t pid = fork();
  if (pid == 0) {
    wmsim::Scenario s = wmsim::load_default_scenario();
    wmsim::apply_override(s, "estimators.variant=" + variant);
    s.duration = seconds;
    wmsim::RunConfig c;
    c.out_dir = dir;
    c.record = wmsim::RecordLevel::samples;
    wmsim::run_scenario(s, c);
    _exit(0);
  }
  int status = 0;
  rusage ru{};
  wait4(pid, &status, 0, &ru);
  if (!WIFEXITED(status) || WEXITSTATUS(status) != 0) {
    std::fprintf(stderr, "soak_bench: the %.0f s run failed\n", seconds);
    std::exit(1);
  }
  const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return {ru.ru_maxrss / 1024.0, wall};
}

}  // namespace

int main(int argc, char** argv) {
  using namespace wmsim;
  const double hours = argc > 1 ? std::atof(argv[1]) : 1.0;
  const std::string variant = argc > 2 ? argv[2] : "T";
  const double total = hours * 3600.0;
  const auto dir = std::filesystem::temp_directory_path() / ("wmsim_soak_" + std::to_string(getpid()));

  // The run keeps every error sample (4 bytes each) for exact quantiles: that store grows with the
  // duration by design; everything else must stay flat.
  std::printf("variant %s, record level summary\n%10s %10s %10s %14s %16s\n", variant.c_str(), "sim s", "wall s",
              "peak MB", "samples MB", "peak - samples");
  for (double frac : {1.0 / 6, 1.0 / 2, 1.0}) {
    const std::string run_dir = (dir / std::to_string(static_cast<int>(frac * 100))).string();
    const auto [mb, wall] = run_child(variant, total * frac, run_dir);
    const ErrorSamples kept = read_error_samples(run_dir + "/errors.bin");
    std::size_t n = 0;
    for (const auto& series : kept.series) n += series.size();
    const double samples_mb = static_cast<double>(n) * sizeof(float) / (1024.0 * 1024.0);
    std::printf("%10.0f %10.2f %10.1f %14.1f %16.1f\n", total * frac, wall, mb, samples_mb, mb - samples_mb);
  }

  // Stability: medians of six consecutive windows of the longest run.
  const ErrorSamples samples = read_error_samples((dir / "100" / "errors.bin").string());
  const int windows = 6;
  std::printf("\nmedian error per %.0f-minute window of the %.0f s run\n%-18s", total / windows / 60, total, "");
  for (int w = 0; w < windows; ++w) std::printf(" %8d", w + 1);
  std::printf("\n");
  for (const Statistic& st : kStatistics) {
    const std::vector<float>& xs = samples.of(st.kind, st.quantity);
    std::printf("%-8s %-9s", std::string(target_kind_name(st.kind)).c_str(),
                std::string(quantity_name(st.quantity)).c_str());
    for (int w = 0; w < windows; ++w) {
      const std::size_t a = xs.size() * static_cast<std::size_t>(w) / windows,
                        b = xs.size() * static_cast<std::size_t>(w + 1) / windows;
      const Summary m = summarize(std::span<const float>(xs.data() + a, b - a));
      std::printf(" %8.4f", m.median);
    }
    std::printf("\n");
  }
  std::filesystem::remove_all(dir);
  return 0;
}
