#include "eval/sweep.hpp"

#include <algorithm>
#include <charconv>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <set>
#include <tuple>

#include "core/errors.hpp"
#include "core/params.hpp"
#include "core/run_layout.hpp"
#include "core/variants.hpp"

namespace wmsim {

namespace fs = std::filesystem;

namespace {


bool job_less(const SweepJob& a, const SweepJob& b) {
  return canonical_less(a.variant, a.network, a.seed, b.variant, b.network, b.seed);
}

}  // namespace

bool is_finished_run(const std::string& run_dir) {
  return fs::is_regular_file(fs::path(run_dir) / run_layout::kSummary);
}

bool made_from_scenario(const SweepJob& job) {
  if (job.scenario.empty()) return true;
  std::ifstream in(fs::path(job.run_dir) / run_layout::kScenario, std::ios::binary);
  if (!in) return false;
  const std::string stored((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  return stored == job.scenario;
}

// ----- names and jobs ----------------------------------------------------------------------

std::string run_name(std::string_view variant, std::string_view network, std::uint64_t seed) {
  return std::string(variant) + "-" + std::string(network) + "-" + std::to_string(seed);
}

std::string SweepJob::name() const { return run_name(variant, network, seed); }


int network_rank(std::string_view network) {
  // The three presets in their order (good, medium, bad); any other name, custom included, after.
  constexpr int kOther = static_cast<int>(NetworkCondition::custom);
  const auto c = enum_from_name<NetworkCondition>(network);
  return c ? std::min(static_cast<int>(*c), kOther) : kOther;
}

bool canonical_less(std::string_view variant_a, std::string_view network_a, std::uint64_t seed_a,
                    std::string_view variant_b, std::string_view network_b, std::uint64_t seed_b) {
  return std::make_tuple(variant_rank(variant_a), variant_a, network_rank(network_a), network_a, seed_a) <
         std::make_tuple(variant_rank(variant_b), variant_b, network_rank(network_b), network_b, seed_b);
}

std::vector<SweepJob> make_sweep_jobs(const std::string& dir, const std::vector<std::string>& variants,
                                      const std::vector<std::string>& networks,
                                      const std::vector<std::uint64_t>& seeds) {
  if (variants.empty()) throw InputError("sweep: no variants given");
  if (networks.empty()) throw InputError("sweep: no networks given");
  if (seeds.empty()) throw InputError("sweep: no seeds given");
  for (const auto& v : variants) {
    if (!is_name_part(v)) throw InputError("sweep: variant '" + v + "' must be letters, digits or '_'");
  }
  for (const auto& n : networks) {
    if (!is_name_part(n)) throw InputError("sweep: network '" + n + "' must be letters, digits or '_'");
  }
  std::vector<SweepJob> jobs;
  std::set<std::string> names;
  for (const auto& v : variants) {
    for (const auto& n : networks) {
      for (auto s : seeds) {
        SweepJob j{v, n, s, (fs::path(dir) / "runs" / run_name(v, n, s)).string(), {}};
        if (!names.insert(j.name()).second) throw InputError("sweep: run " + j.name() + " listed twice");
        jobs.push_back(std::move(j));
      }
    }
  }
  std::sort(jobs.begin(), jobs.end(), job_less);
  return jobs;
}

// ----- pooling -----------------------------------------------------------------------------

namespace {

// Reads one finished run's samples, checked against its summary.csv.
ErrorSamples read_run(const SweepJob& job) {
  const fs::path dir(job.run_dir);
  const std::string summary_path = (dir / run_layout::kSummary).string();
  const std::vector<SummaryRow> rows = read_summary_csv(summary_path);
  ErrorSamples s = read_error_samples((dir / run_layout::kErrorsBin).string());
  if (rows.size() != kNumStatistics) {
    throw InputError(summary_path + ": " + std::to_string(rows.size()) + " rows, expected " +
                     std::to_string(kNumStatistics));
  }
  for (const auto& r : rows) {
    if (r.variant != job.variant || r.network != job.network) {
      throw InputError(summary_path + ": holds variant " + r.variant + " on network " + r.network +
                       ", but the folder is " + job.name());
    }
    if (r.summary.n != s.of(r.kind, r.quantity).size()) {
      throw InputError(summary_path + ": " + std::string(target_kind_name(r.kind)) + " " +
                       std::string(quantity_name(r.quantity)) + " has n = " + std::to_string(r.summary.n) +
                       " but errors.bin holds " + std::to_string(s.of(r.kind, r.quantity).size()) + " samples");
    }
  }
  return s;
}

}  // namespace

void write_sweep_summary(const std::string& path, const std::vector<SweepJob>& jobs) {
  std::vector<SweepJob> sorted = jobs;
  std::sort(sorted.begin(), sorted.end(), job_less);
  std::vector<SummaryRow> rows;
  for (std::size_t i = 0; i < sorted.size();) {
    std::size_t j = i;
    ErrorSamples pooled;
    while (j < sorted.size() && sorted[j].variant == sorted[i].variant && sorted[j].network == sorted[i].network) {
      pooled.append(read_run(sorted[j]));
      ++j;
    }
    for (auto& r : summary_rows(sorted[i].variant, sorted[i].network, pooled)) rows.push_back(std::move(r));
    i = j;
  }
  write_summary_csv(path, rows);
}

std::vector<std::string> SweepIndex::variants() const {
  std::vector<std::string> out;
  for (const auto& r : runs) {
    if (std::find(out.begin(), out.end(), r.variant) == out.end()) out.push_back(r.variant);
  }
  return out;  // runs are sorted, so these are in canonical order
}

std::vector<std::string> SweepIndex::networks() const {
  std::vector<std::string> out;
  for (const auto& r : runs) {
    if (std::find(out.begin(), out.end(), r.network) == out.end()) out.push_back(r.network);
  }
  std::sort(out.begin(), out.end(), [](const std::string& a, const std::string& b) {
    return std::make_tuple(network_rank(a), a) < std::make_tuple(network_rank(b), b);
  });
  return out;
}

std::vector<std::uint64_t> SweepIndex::seeds(std::string_view variant, std::string_view network) const {
  std::vector<std::uint64_t> out;
  for (const auto& r : runs) {
    if (r.variant == variant && r.network == network) out.push_back(r.seed);
  }
  return out;
}

bool SweepIndex::has(std::string_view variant, std::string_view network) const {
  return std::any_of(runs.begin(), runs.end(),
                     [&](const SweepJob& r) { return r.variant == variant && r.network == network; });
}

SweepIndex scan_sweep(const std::string& dir) {
  if (!fs::is_directory(dir)) throw InputError(dir + ": no such sweep folder");
  const fs::path runs_dir = fs::path(dir) / "runs";
  if (!fs::is_directory(runs_dir)) throw InputError(runs_dir.string() + ": missing; not a sweep folder");
  SweepIndex index;
  index.dir = dir;
  for (const auto& entry : fs::directory_iterator(runs_dir)) {
    if (!entry.is_directory()) continue;
    const std::string name = entry.path().filename().string();
    const auto d1 = name.find('-');
    const auto d2 = d1 == std::string::npos ? d1 : name.find('-', d1 + 1);
    if (d2 == std::string::npos || name.find('-', d2 + 1) != std::string::npos) continue;
    SweepJob job{name.substr(0, d1), name.substr(d1 + 1, d2 - d1 - 1), 0, entry.path().string(), {}};
    const std::string_view seed_text = std::string_view(name).substr(d2 + 1);
    const auto r = std::from_chars(seed_text.data(), seed_text.data() + seed_text.size(), job.seed);
    if (r.ec != std::errc() || r.ptr != seed_text.data() + seed_text.size() || !is_name_part(job.variant) ||
        !is_name_part(job.network) || seed_text.empty()) {
      continue;
    }
    if (is_finished_run(job.run_dir)) {
      index.runs.push_back(std::move(job));
    } else {
      index.unfinished.push_back(name);
    }
  }
  std::sort(index.runs.begin(), index.runs.end(), job_less);
  std::sort(index.unfinished.begin(), index.unfinished.end());
  return index;
}

ErrorSamples pooled_samples(const SweepIndex& index, std::string_view variant, std::string_view network) {
  ErrorSamples pooled;
  for (const auto& r : index.runs) {
    if (r.variant == variant && r.network == network) pooled.append(read_run(r));
  }
  return pooled;
}

}  // namespace wmsim
