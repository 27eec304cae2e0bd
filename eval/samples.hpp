#pragma once
// The six error statistics of docs/thesis.md §6 and the two files a run keeps them in:
//
// summary.csv: `variant,network,target_kind,quantity,n,min,q1,median,q3,max,mean`, one row per
//   statistic in the fixed order of kStatistics; numbers as base/csv.hpp writes them; a statistic
//   without samples has n = 0 and empty cells.
//
// errors.bin: every sample, so that runs pool exactly across seeds. Little-endian:
//   offset 0   8 bytes  magic "WMSERRS\0"
//          8   u32      format version, 1
//         12   u32      number of series S (6; with opponents 13, or 12 from before assigned_error)
//         16   S x 16 bytes, one per series in file order:
//                u8 target_kind (0 self, 1 teammate, 2 ball), u8 quantity (0 pose, 1 twist,
//                2 position, 3 velocity), 6 zero bytes, u64 sample count
//              then the samples of each series in header order, IEEE-754 float32, in the order
//              they were scored (time, then observer, then target)
//   last       u64      FNV-1a 64 of every byte before it
//   Samples are finite and non-negative (the writer refuses others, the reader rejects them).
//   The file is written as errors.bin.partial and renamed when whole.

#include <array>
#include <cstddef>
#include <iterator>
#include <string>
#include <string_view>
#include <vector>

#include "base/reflect.hpp"
#include "eval/statistics.hpp"

namespace wmsim {

enum class TargetKind : unsigned char { self = 0, teammate = 1, ball = 2, opponents = 3 };
// The opponents' quantities (eval/gospa.hpp): GOSPA (c = 1 m, p = 2, alpha = 2) and its parts in
// metres, whose squares add up to its square at each report time (localization, missed, false),
// the cardinality error | |tracks| - |opponents| | (a count), OSPA (c = 1 m, p = 2), and the error
// per assigned target (the p-mean distance of the assigned pairs; no sample at a report time
// with no pair assigned).
enum class Quantity : unsigned char {
  pose = 0,
  twist = 1,
  position = 2,
  velocity = 3,
  gospa = 4,
  gospa_localization = 5,
  gospa_missed = 6,
  gospa_false = 7,
  cardinality_error = 8,
  ospa = 9,
  assigned_error = 10,
};
WMSIM_ENUM_NAMES(TargetKind, "self", "teammate", "ball", "opponents");
WMSIM_ENUM_NAMES(Quantity, "pose", "twist", "position", "velocity", "gospa", "gospa_localization", "gospa_missed",
                 "gospa_false", "cardinality_error", "ospa", "assigned_error");

struct Statistic {
  TargetKind kind;
  Quantity quantity;
};

// Every statistic a run may have, in the order of its rows: first the six of docs/thesis.md §6, which every
// run has (kStatistics), then those of a run with opponents. The files of a run without opponents
// (the thesis world) hold the first six only, exactly as before opponents existed.
inline constexpr std::size_t kNumStatistics = 6;
inline constexpr std::size_t kNumAllStatistics = 13;
inline constexpr std::array<Statistic, kNumAllStatistics> kAllStatistics = {{
    {TargetKind::self, Quantity::pose},
    {TargetKind::self, Quantity::twist},
    {TargetKind::teammate, Quantity::pose},
    {TargetKind::teammate, Quantity::twist},
    {TargetKind::ball, Quantity::position},
    {TargetKind::ball, Quantity::velocity},
    {TargetKind::opponents, Quantity::gospa},
    {TargetKind::opponents, Quantity::gospa_localization},
    {TargetKind::opponents, Quantity::gospa_missed},
    {TargetKind::opponents, Quantity::gospa_false},
    {TargetKind::opponents, Quantity::cardinality_error},
    {TargetKind::opponents, Quantity::ospa},
    {TargetKind::opponents, Quantity::assigned_error},
}};
// The rows of every summary, in order (docs/thesis.md §6).
inline constexpr std::array<Statistic, kNumStatistics> kStatistics = [] {
  std::array<Statistic, kNumStatistics> first{};
  for (std::size_t i = 0; i < kNumStatistics; ++i) first[i] = kAllStatistics[i];
  return first;
}();

// Whether a binary file's series count is one a run writes (errors.bin, errors.sketch): the six,
// all of them with opponents, or all but assigned_error, from a run with opponents made before it
// (that series is then empty).
constexpr bool known_series_count(std::size_t n) {
  return n == kNumStatistics || n == kNumAllStatistics - 1 || n == kNumAllStatistics;
}
// Whether a series entry's codes name a target kind and a quantity.
constexpr bool known_statistic_codes(unsigned kind, unsigned quantity) {
  return kind < std::size(EnumNames<TargetKind>::names) && quantity < std::size(EnumNames<Quantity>::names);
}

// Their names (the files' columns), as WMSIM_ENUM_NAMES gives them.
inline std::string_view target_kind_name(TargetKind k) { return enum_name(k); }
inline std::string_view quantity_name(Quantity q) { return enum_name(q); }
// Index of a statistic in kAllStatistics (so in kStatistics for the first six); every sample
// recorded asks, so it is a table's look-up. std::invalid_argument for a pair that is none.
namespace detail {
inline constexpr std::size_t kTargetKinds = std::size(EnumNames<TargetKind>::names);
inline constexpr std::size_t kQuantities = std::size(EnumNames<Quantity>::names);
inline constexpr auto kStatisticIndex = [] {
  std::array<std::array<signed char, kQuantities>, kTargetKinds> index{};
  for (auto& row : index) row.fill(-1);
  for (std::size_t i = 0; i < kNumAllStatistics; ++i)
    index[static_cast<std::size_t>(kAllStatistics[i].kind)][static_cast<std::size_t>(kAllStatistics[i].quantity)] =
        static_cast<signed char>(i);
  return index;
}();
[[noreturn]] void no_statistic(TargetKind k, Quantity q);
}  // namespace detail
inline std::size_t statistic_index(TargetKind k, Quantity q) {
  const auto kind = static_cast<std::size_t>(k), quantity = static_cast<std::size_t>(q);
  if (kind < detail::kTargetKinds && quantity < detail::kQuantities) {
    if (const signed char i = detail::kStatisticIndex[kind][quantity]; i >= 0) return static_cast<std::size_t>(i);
  }
  detail::no_statistic(k, q);
}
// Axis unit of a statistic's errors: "m", "m/s", "m-equiv." (pose), "m/s-equiv." (twist),
// "targets" (cardinality error).
std::string_view quantity_unit(Quantity q);

// The samples of every statistic, indexed as kAllStatistics.
struct ErrorSamples {
  std::array<std::vector<float>, kNumAllStatistics> series;

  // Whether any opponent statistic has samples: then the files list all thirteen series.
  bool has_opponents() const;

  std::vector<float>& of(TargetKind k, Quantity q) { return series[statistic_index(k, q)]; }
  const std::vector<float>& of(TargetKind k, Quantity q) const { return series[statistic_index(k, q)]; }
  // Appends other's samples after this one's, series by series.
  void append(const ErrorSamples& other);
};

// Writes errors.bin atomically; throws std::runtime_error when it cannot.
void write_error_samples(const std::string& path, const ErrorSamples& samples);
// Reads and checks errors.bin; a missing, truncated or corrupt file is an InputError naming it.
ErrorSamples read_error_samples(const std::string& path);

// One row of a summary.csv.
struct SummaryRow {
  std::string variant;
  std::string network;
  TargetKind kind = TargetKind::self;
  Quantity quantity = Quantity::pose;
  Summary summary;
  // Report slots of the target: one per observer (and, for teammates, per observed teammate) per
  // scored period, whether the world model had an estimate then or not; summary.n of them were
  // scored. coverage() = n / report_times: a model that reports only when it is sure is seen.
  // 0: not known (a summary.csv from before the column).
  std::size_t report_times = 0;
  double coverage() const;               ///< NaN when report_times is 0
  std::vector<std::string> axis_values;  ///< a sweep's summary: the cell's values, one per axis
  std::string made_by;                   ///< a sweep's summary: the code that made the runs (eval/provenance.hpp)
};

// Two coverages (shares of the report times scored) further apart than this are flagged by
// compare and report: a model that reports only when it is sure would look better.
inline constexpr double kCoverageTolerance = 0.01;
bool coverages_differ(double coverage_a, double coverage_b);  ///< both known and apart by more than the tolerance
// "coverage differs: A scored on 71.0 % of report times, B on 100.0 %".
std::string coverage_note(double coverage_a, double coverage_b);

// The rows of one (variant, network) in kAllStatistics order: six, or twelve with opponents.
std::vector<SummaryRow> summary_rows(std::string_view variant, std::string_view network, const ErrorSamples& samples);
// Writes rows as summary.csv atomically (written under .partial, renamed when whole), with the
// columns report_times and coverage after mean (empty where report_times is 0). A sweep's
// summary has a column per axis, named axis_keys[i], between network and target_kind, holding
// each row's axis_values[i]; with_made_by: a last column made_by holding each row's made_by.
void write_summary_csv(const std::string& path, const std::vector<SummaryRow>& rows,
                       const std::vector<std::string>& axis_keys = {}, bool with_made_by = false);
// Reads and checks a summary.csv (columns, names, numbers, min <= q1 <= median <= q3 <= max);
// problems are InputErrors naming the file and line.
std::vector<SummaryRow> read_summary_csv(const std::string& path);

}  // namespace wmsim
