#include "eval/samples.hpp"

#include <algorithm>
#include <bit>
#include <cerrno>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <iterator>
#include <limits>
#include <stdexcept>

#include "base/csv.hpp"
#include "base/errors.hpp"
#include "base/files.hpp"
#include "base/rng.hpp"
#include "eval/binary_io.hpp"

namespace wmsim {

using namespace binary_io;

namespace {

constexpr char kMagic[8] = {'W', 'M', 'S', 'E', 'R', 'R', 'S', '\0'};
constexpr std::uint32_t kVersion = 1;
constexpr std::size_t kHeaderBytes = 16, kSeriesBytes = 16, kTrailerBytes = 8;

const std::vector<std::string> kSummaryColumns = {"variant", "network", "target_kind", "quantity", "n",   "min",
                                                  "q1",      "median",  "q3",          "max",      "mean"};

bool parse_kind(std::string_view s, TargetKind& k) {
  const auto c = enum_from_name<TargetKind>(s);
  if (c) k = *c;
  return c.has_value();
}
bool parse_quantity(std::string_view s, Quantity& q) {
  const auto c = enum_from_name<Quantity>(s);
  if (c) q = *c;
  return c.has_value();
}

}  // namespace

std::string_view quantity_unit(Quantity q) {
  switch (q) {
    case Quantity::pose:
      return "m-equiv.";
    case Quantity::twist:
      return "m/s-equiv.";
    case Quantity::position:
      return "m";
    case Quantity::velocity:
      return "m/s";
    case Quantity::cardinality_error:
      return "targets";
    case Quantity::gospa:
    case Quantity::gospa_localization:
    case Quantity::gospa_missed:
    case Quantity::gospa_false:
    case Quantity::ospa:
    case Quantity::assigned_error:
      return "m";
  }
  return "?";
}

void detail::no_statistic(TargetKind k, Quantity q) {
  throw std::invalid_argument("no statistic " + std::string(target_kind_name(k)) + " " + std::string(quantity_name(q)));
}

bool ErrorSamples::has_opponents() const {
  for (std::size_t i = kNumStatistics; i < kNumAllStatistics; ++i)
    if (!series[i].empty()) return true;
  return false;
}

void ErrorSamples::append(const ErrorSamples& other) {
  for (std::size_t i = 0; i < kNumAllStatistics; ++i) {
    series[i].insert(series[i].end(), other.series[i].begin(), other.series[i].end());
  }
}

void write_error_samples(const std::string& path, const ErrorSamples& samples) {
  // A run without opponents writes the six series of the thesis world only.
  const std::size_t nseries = samples.has_opponents() ? kNumAllStatistics : kNumStatistics;
  std::size_t total = 0;
  for (std::size_t i = 0; i < nseries; ++i) total += samples.series[i].size();
  std::vector<unsigned char> out;
  out.reserve(kHeaderBytes + nseries * kSeriesBytes + 4 * total + kTrailerBytes);
  out.insert(out.end(), std::begin(kMagic), std::end(kMagic));
  put_u32(out, kVersion);
  put_u32(out, static_cast<std::uint32_t>(nseries));
  for (std::size_t i = 0; i < nseries; ++i) {
    out.push_back(static_cast<unsigned char>(kAllStatistics[i].kind));
    out.push_back(static_cast<unsigned char>(kAllStatistics[i].quantity));
    out.insert(out.end(), 6, 0);
    put_u64(out, samples.series[i].size());
  }
  for (std::size_t i = 0; i < nseries; ++i) {
    for (float x : samples.series[i]) {
      if (!std::isfinite(x) || x < 0.0f) throw std::logic_error(path + ": an error sample is negative or not finite");
      put_u32(out, std::bit_cast<std::uint32_t>(x));
    }
  }
  put_u64(out, checksum(out.data(), out.size()));

  write_file_atomically(path, std::string_view(reinterpret_cast<const char*>(out.data()), out.size()));
}

ErrorSamples read_error_samples(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InputError(path + ": cannot open the file (missing or unreadable)");
  const std::vector<unsigned char> data((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  const auto bad = [&](const std::string& why) { return InputError(path + ": not a valid errors.bin: " + why); };

  if (data.size() < kHeaderBytes) throw bad("truncated header (" + std::to_string(data.size()) + " bytes)");
  if (std::memcmp(data.data(), kMagic, sizeof kMagic) != 0) throw bad("wrong magic bytes");
  const std::uint32_t version = get_u32(data.data() + 8);
  if (version != kVersion) throw bad("format version " + std::to_string(version) + ", expected 1");
  const std::uint32_t nseries = get_u32(data.data() + 12);
  if (!known_series_count(nseries)) {
    throw bad(std::to_string(nseries) + " series, expected 6 (12 or 13 with opponents)");
  }
  if (data.size() < kHeaderBytes + nseries * kSeriesBytes) throw bad("truncated series table");

  ErrorSamples out;
  std::array<std::uint64_t, kNumAllStatistics> counts{};
  std::array<std::size_t, kNumAllStatistics> slot{};
  std::array<bool, kNumAllStatistics> seen{};
  std::uint64_t total = 0;
  for (std::size_t i = 0; i < nseries; ++i) {
    const unsigned char* e = data.data() + kHeaderBytes + i * kSeriesBytes;
    if (!known_statistic_codes(e[0], e[1])) throw bad("unknown statistic code in series " + std::to_string(i));
    std::size_t idx;
    try {
      idx = statistic_index(static_cast<TargetKind>(e[0]), static_cast<Quantity>(e[1]));
    } catch (const std::invalid_argument&) {
      throw bad("unknown statistic in series " + std::to_string(i));
    }
    if (seen[idx]) throw bad("statistic listed twice");
    seen[idx] = true;
    slot[i] = idx;
    counts[i] = get_u64(e + 8);
    if (counts[i] > data.size()) throw bad("sample count larger than the file");
    total += counts[i];
  }
  const std::uint64_t expected = kHeaderBytes + nseries * kSeriesBytes + 4 * total + kTrailerBytes;
  if (data.size() != expected) {
    throw bad(data.size() < expected
                  ? "truncated (" + std::to_string(data.size()) + " of " + std::to_string(expected) + " bytes)"
                  : "trailing bytes after the samples");
  }
  const std::size_t body = data.size() - kTrailerBytes;
  if (checksum(data.data(), body) != get_u64(data.data() + body)) throw bad("checksum mismatch (corrupt)");

  const unsigned char* p = data.data() + kHeaderBytes + nseries * kSeriesBytes;
  for (std::size_t i = 0; i < nseries; ++i) {
    auto& s = out.series[slot[i]];
    s.resize(counts[i]);
    for (auto& x : s) {
      x = std::bit_cast<float>(get_u32(p));
      p += 4;
      if (!std::isfinite(x) || x < 0.0f) throw bad("a sample is negative or not finite");
    }
  }
  return out;
}

std::vector<SummaryRow> summary_rows(std::string_view variant, std::string_view network, const ErrorSamples& samples) {
  std::vector<SummaryRow> rows;
  const std::size_t n = samples.has_opponents() ? kNumAllStatistics : kNumStatistics;
  for (std::size_t i = 0; i < n; ++i) {
    rows.push_back({std::string(variant),
                    std::string(network),
                    kAllStatistics[i].kind,
                    kAllStatistics[i].quantity,
                    summarize(std::span<const float>(samples.series[i])),
                    0,
                    {},
                    {}});
  }
  return rows;
}

void write_summary_csv(const std::string& path, const std::vector<SummaryRow>& rows,
                       const std::vector<std::string>& axis_keys, bool with_made_by) {
  std::vector<std::string> columns = kSummaryColumns;
  columns.insert(columns.begin() + 2, axis_keys.begin(), axis_keys.end());
  columns.push_back("report_times");
  columns.push_back("coverage");
  if (with_made_by) columns.push_back("made_by");
  CsvWriter w(path, columns);
  for (const auto& r : rows) {
    if (r.axis_values.size() != axis_keys.size())
      throw std::logic_error(path + ": a row's axis values do not match the columns");
    w.cell(r.variant).cell(r.network);
    for (const auto& v : r.axis_values) w.text(v);
    w.cell(target_kind_name(r.kind)).cell(quantity_name(r.quantity));
    w.cell(static_cast<long long>(r.summary.n));
    for (double x : {r.summary.min, r.summary.q1, r.summary.median, r.summary.q3, r.summary.max, r.summary.mean}) {
      if (r.summary.n == 0) {
        w.empty();
      } else {
        w.cell(x);
      }
    }
    if (r.report_times > 0) {
      w.cell(static_cast<long long>(r.report_times));
      w.cell(r.coverage());
    } else {
      w.empty().empty();
    }
    if (with_made_by) w.text(r.made_by);
    w.end_row();
  }
  w.commit();
}

bool coverages_differ(double a, double b) {
  return std::isfinite(a) && std::isfinite(b) && std::abs(a - b) > kCoverageTolerance;
}

std::string coverage_note(double a, double b) {
  char s[160];
  std::snprintf(s, sizeof s, "coverage differs: A scored on %.1f %% of report times, B on %.1f %%", 100.0 * a,
                100.0 * b);
  return s;
}

double SummaryRow::coverage() const {
  return report_times > 0 ? static_cast<double>(summary.n) / static_cast<double>(report_times)
                          : std::numeric_limits<double>::quiet_NaN();
}

std::vector<SummaryRow> read_summary_csv(const std::string& path) {
  const CsvTable t = CsvTable::read(path, kSummaryColumns);
  std::vector<std::size_t> col;
  for (const auto& c : kSummaryColumns) col.push_back(t.column(c));
  // report_times is optional: a summary written before it has none.
  const bool has_report_times = t.has_column("report_times");
  const std::size_t report_col = has_report_times ? t.column("report_times") : 0;
  std::vector<SummaryRow> rows;
  for (std::size_t r = 0; r < t.rows(); ++r) {
    // Data rows start on line 2.
    const std::string where = path + ":" + std::to_string(r + 2) + ": ";
    SummaryRow row;
    row.variant = std::string(t.text(r, col[0]));
    row.network = std::string(t.text(r, col[1]));
    if (row.variant.empty() || row.network.empty()) throw InputError(where + "empty variant or network");
    if (!parse_kind(t.text(r, col[2]), row.kind)) {
      throw InputError(where + "target_kind '" + std::string(t.text(r, col[2])) +
                       "' is not self, teammate, ball or opponents");
    }
    if (!parse_quantity(t.text(r, col[3]), row.quantity)) {
      throw InputError(where + "quantity '" + std::string(t.text(r, col[3])) +
                       "' is not pose, twist, position, velocity, gospa, gospa_localization, gospa_missed, "
                       "gospa_false, cardinality_error, ospa or assigned_error");
    }
    if (std::none_of(kAllStatistics.begin(), kAllStatistics.end(),
                     [&](const Statistic& st) { return st.kind == row.kind && st.quantity == row.quantity; })) {
      throw InputError(where + "target_kind " + std::string(target_kind_name(row.kind)) + " has no quantity " +
                       std::string(quantity_name(row.quantity)));
    }
    const double n = t.number(r, col[4]);
    if (!(n >= 0) || n != std::floor(n) || n > 1e15) {
      throw InputError(where + "n '" + std::string(t.text(r, col[4])) + "' is not a count");
    }
    row.summary.n = static_cast<std::size_t>(n);
    double* fields[] = {&row.summary.min, &row.summary.q1,  &row.summary.median,
                        &row.summary.q3,  &row.summary.max, &row.summary.mean};
    for (int i = 0; i < 6; ++i) {
      *fields[i] = t.number(r, col[5 + i], row.summary.n == 0);
      if (row.summary.n > 0 && !std::isfinite(*fields[i])) {
        throw InputError(where + "column '" + kSummaryColumns[5 + i] + "' is not finite");
      }
    }
    const Summary& s = row.summary;
    if (s.n > 0 && !(s.min <= s.q1 && s.q1 <= s.median && s.median <= s.q3 && s.q3 <= s.max && s.min - 1e-6 <= s.mean &&
                     s.mean <= s.max + 1e-6)) {
      throw InputError(where + "statistics out of order (need min <= q1 <= median <= q3 <= max, min <= mean <= max)");
    }
    if (has_report_times && !t.text(r, report_col).empty()) {
      const double m = t.number(r, report_col);
      if (!(m >= static_cast<double>(s.n)) || m != std::floor(m) || m > 1e15) {
        throw InputError(where + "report_times '" + std::string(t.text(r, report_col)) +
                         "' is not a count of at least n = " + std::to_string(s.n));
      }
      row.report_times = static_cast<std::size_t>(m);
    }
    rows.push_back(std::move(row));
  }
  return rows;
}

}  // namespace wmsim
