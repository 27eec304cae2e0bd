// Pooling at scale (docs/scale.md): how long a sweep of N finished runs takes to pool, and what a
// run folder at record level summary holds. One real 180 s thesis run per variant (medium
// network) is made, then copied into the folders of N runs (10 variants x N/10 seeds); the
// sweep is scanned and pooled as `wmsim sweep --collect` does, timed on the wall clock.
// Usage: pool_bench [N=10000] [DIR=/tmp/wmsim-pool-bench] [DURATION_S=180]

#include <unistd.h>

#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <string>

#include "model/variants.hpp"
#include "study/sweep.hpp"
#include "scenarios/scenario_io.hpp"
#include "sim/run.hpp"

using namespace wmsim;
namespace fs = std::filesystem;

namespace {

double seconds_since(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

std::uintmax_t folder_bytes(const fs::path& dir) {
  std::uintmax_t b = 0;
  for (const auto& e : fs::directory_iterator(dir)) b += e.file_size();
  return b;
}

}  // namespace

int main(int argc, char** argv) {
  const std::size_t n = argc > 1 ? std::strtoull(argv[1], nullptr, 10) : 10000;
  const fs::path dir = argc > 2 ? argv[2] : "/tmp/wmsim-pool-bench";
  const double duration = argc > 3 ? std::atof(argv[3]) : 180.0;
  const std::vector<std::string> variants = thesis_variant_names();
  const std::size_t seeds = std::max<std::size_t>(1, n / variants.size());
  fs::remove_all(dir);

  // One real run per variant: the templates.
  std::printf("pool_bench: %zu runs (%zu variants x %zu seeds), templates of %.0f s\n", variants.size() * seeds,
              variants.size(), seeds, duration);
  const auto t_runs = std::chrono::steady_clock::now();
  for (const auto& v : variants) {
    Scenario s = load_default_scenario();
    apply_override(s, "estimators.variant=" + v);
    apply_override(s, "network.condition=medium");
    s.duration = duration;
    RunConfig c;
    c.record = RecordLevel::summary;
    c.out_dir = (dir / "templates" / v).string();
    run_scenario(s, c);
  }
  std::printf("  template runs: %.1f s for %zu runs\n", seconds_since(t_runs), variants.size());
  std::uintmax_t bytes = 0;
  for (const auto& v : variants) bytes = std::max(bytes, folder_bytes(dir / "templates" / v));
  std::printf("  largest run folder at record level summary: %ju bytes\n", bytes);

  SweepGrid grid{variants, {"medium"}, {}, {}, {}, {}};
  for (std::size_t k = 1; k <= seeds; ++k) grid.seeds.push_back(k);
  const std::string sweep_dir = (dir / "sweep").string();
  write_sweep_definition(sweep_dir, grid);
  const auto jobs = make_sweep_jobs(sweep_dir, grid);
  for (const auto& j : jobs) {
    fs::create_directories(j.run_dir());
    for (const auto& e : fs::directory_iterator(dir / "templates" / j.variant())) {
      fs::copy_file(e.path(), fs::path(j.run_dir()) / e.path().filename());
    }
  }
  std::printf("  %zu run folders written\n", jobs.size());

  // Cold: the page cache dropped first (needs root; skipped, and said so, otherwise), as on a
  // cluster file system seen for the first time; then warm, as right after the runs.
  for (const char* cache : {"cold", "warm"}) {
    if (std::string(cache) == "cold") {
      ::sync();
      std::FILE* f = std::fopen("/proc/sys/vm/drop_caches", "w");
      if (!f || std::fputs("3\n", f) < 0) {
        std::printf("  cold: cannot drop the page cache (not root), skipped\n");
        if (f) std::fclose(f);
        continue;
      }
      std::fclose(f);
    }
    const auto t_scan = std::chrono::steady_clock::now();
    const SweepIndex index = scan_sweep(sweep_dir);
    const double scan_s = seconds_since(t_scan);
    const auto t_pool = std::chrono::steady_clock::now();
    write_sweep_summary(sweep_dir + "/summary.csv", index.runs, grid.axes);
    const double pool_s = seconds_since(t_pool);
    std::printf("  %s: scan of %zu finished runs %.2f s; pooling them into summary.csv %.2f s (%.0f runs/s)\n", cache,
                index.runs.size(), scan_s, pool_s, static_cast<double>(index.runs.size()) / pool_s);
  }
  return 0;
}
