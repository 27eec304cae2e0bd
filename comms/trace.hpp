#pragma once
// A measured network trace (network.model: trace, docs/network.md): one row per measured message,
// its latency or its loss, optionally when it was sent and on which link.
//
// The file is CSV with a header naming its columns, in any order:
//   latency     required: the message's latency, in the trace's unit; an empty cell or `lost`: lost
//   send_time   optional: when the message was sent, in the same unit, never decreasing
//   link        optional: SENDER->RECEIVER, robot names of the scenario's team
// or, as measurement tools write them, a file of latencies alone, one per line, without a header;
// or a run's messages.csv (sent_t, sender and receiver, delivered, latency: the run's own network
// as a trace, in seconds).
// Blank lines are skipped, cells are trimmed of spaces, CRLF line ends and a last line without
// its end are accepted.

#include <cstddef>
#include <string>
#include <string_view>
#include <vector>

#include "model/params.hpp"

namespace wmsim {

struct NetworkTrace {
  std::string source;             ///< the file, as named in messages
  std::vector<double> latency_s;  ///< per row, seconds; NaN: lost
  std::vector<double> send_s;     ///< per row, seconds, never decreasing; empty: no send_time column
  std::vector<std::string> link;  ///< per row; empty: no link column
  std::vector<std::size_t> line;  ///< per row, its line in the file (1-based)

  std::size_t rows() const { return latency_s.size(); }
  bool timed() const { return !send_s.empty(); }
  bool has_links() const { return !link.empty(); }
};

// The most bytes a trace file may have (a trace of ten million messages fits).
inline constexpr std::size_t kMaxTraceBytes = std::size_t{512} << 20;

// Reads `path` through the bounded reader and checks it. InputError naming the file, the line
// and the column, the bad cell and what is allowed, for: no rows, an unknown, repeated or
// missing column, a cell that is not a number, a negative or non-finite latency or send time,
// send times that decrease, a link that is not SENDER->RECEIVER, a row with too many or too few
// cells.
NetworkTrace read_network_trace(const std::string& path, TraceUnit unit);
// The same from text in memory; `source` names it in messages.
NetworkTrace parse_network_trace(std::string_view text, const std::string& source, TraceUnit unit);

}  // namespace wmsim
