#include "comms/trace.hpp"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <limits>

#include "base/errors.hpp"
#include "base/files.hpp"
#include "model/run_layout.hpp"

namespace wmsim {

namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

std::string_view trim(std::string_view s) {
  while (!s.empty() && (s.front() == ' ' || s.front() == '\t')) s.remove_prefix(1);
  while (!s.empty() && (s.back() == ' ' || s.back() == '\t' || s.back() == '\r')) s.remove_suffix(1);
  return s;
}

bool parse_number(std::string_view s, double& out) {
  if (s.empty()) return false;
  if (s.front() == '+') s.remove_prefix(1);
  const auto r = std::from_chars(s.data(), s.data() + s.size(), out);
  return r.ec == std::errc() && r.ptr == s.data() + s.size();
}

bool is_lost(std::string_view cell) { return cell.empty() || cell == "lost"; }

// One line of the file split into trimmed cells, with the column (1-based) each starts at.
struct Cells {
  std::vector<std::string_view> text;
  std::vector<std::size_t> column;
};

void split(std::string_view line, Cells& out) {
  out.text.clear();
  out.column.clear();
  std::size_t a = 0;
  for (;;) {
    const std::size_t c = line.find(',', a);
    const std::string_view raw = line.substr(a, c == std::string_view::npos ? std::string_view::npos : c - a);
    std::size_t lead = 0;
    while (lead < raw.size() && (raw[lead] == ' ' || raw[lead] == '\t')) ++lead;
    out.text.push_back(trim(raw));
    out.column.push_back(a + lead + 1);
    if (c == std::string_view::npos) break;
    a = c + 1;
  }
}

class TraceReader {
 public:
  TraceReader(const std::string& source, TraceUnit unit) : source_(source), scale_(unit == TraceUnit::ms ? 1e-3 : 1.0) {
    trace_.source = source;
  }

  NetworkTrace read(std::string_view text) {
    if (text.find('\0') != std::string_view::npos) throw InputError(source_ + ": not a CSV file (binary data)");
    Cells cells;
    std::size_t pos = 0, line = 0;
    bool first = true;
    while (pos < text.size()) {
      std::size_t eol = text.find('\n', pos);
      if (eol == std::string_view::npos) eol = text.size();
      const std::string_view ln = text.substr(pos, eol - pos);
      pos = eol + 1;
      ++line;
      if (trim(ln).empty()) continue;
      split(ln, cells);
      if (first) {
        first = false;
        if (header(cells, line)) continue;
      }
      row(cells, line);
    }
    if (first)
      throw InputError(source_ + ": no rows (expected a header such as latency,send_time,link and a row per message)");
    if (trace_.rows() == 0) throw InputError(source_ + ": no rows after the header; a trace needs one row per message");
    return std::move(trace_);
  }

 private:
  std::string where(std::size_t line, std::size_t column) const {
    return source_ + ":" + std::to_string(line) + ":" + std::to_string(column) + ": ";
  }

  // The first line: a header (true), or the first latency of a one-column file (false).
  bool header(const Cells& cells, std::size_t line) {
    double x = 0.0;
    if (cells.text.size() == 1 && (is_lost(cells.text[0]) || parse_number(cells.text[0], x))) {
      latency_col_ = 0;
      n_cols_ = 1;
      return false;
    }
    n_cols_ = cells.text.size();
    // A run's messages.csv: its messages as a trace (sent_t, sender->receiver, latency or lost).
    const std::vector<std::string>& run_columns = run_layout::messages_columns();
    if (cells.text.size() == run_columns.size() &&
        std::equal(run_columns.begin(), run_columns.end(), cells.text.begin())) {
      send_col_ = 0;
      sender_col_ = 1;
      link_col_ = 2;
      delivered_col_ = 4;
      latency_col_ = 5;
      return true;
    }
    for (std::size_t i = 0; i < cells.text.size(); ++i) {
      const std::string_view name = cells.text[i];
      std::size_t* slot = name == "latency"     ? &latency_col_
                          : name == "send_time" ? &send_col_
                          : name == "link"      ? &link_col_
                                                : nullptr;
      if (!slot)
        throw InputError(where(line, cells.column[i]) + "unknown column '" + std::string(name) +
                         "'; allowed: latency, send_time, link");
      if (*slot != kNone)
        throw InputError(where(line, cells.column[i]) + "column '" + std::string(name) + "' appears twice");
      *slot = i;
    }
    if (latency_col_ == kNone)
      throw InputError(where(line, 1) +
                       "no latency column; the header must name latency (and optionally send_time, link)");
    return true;
  }

  void row(const Cells& cells, std::size_t line) {
    if (cells.text.size() != n_cols_) {
      const std::size_t col = cells.text.size() > n_cols_ ? cells.column[n_cols_] : cells.column.back();
      throw InputError(where(line, col) + "row has " + std::to_string(cells.text.size()) + " cells, expected " +
                       std::to_string(n_cols_) + (n_cols_ == 1 ? " (a latency)" : " (one per header column)"));
    }
    const std::string_view lat = cells.text[latency_col_];
    double latency = kNaN;
    const bool run_lost = delivered_col_ != kNone && cells.text[delivered_col_] == "0";
    if (delivered_col_ != kNone && !run_lost && cells.text[delivered_col_] != "1")
      throw InputError(where(line, cells.column[delivered_col_]) + "delivered '" +
                       std::string(cells.text[delivered_col_]) + "' is not 0 or 1");
    if (!run_lost && !is_lost(lat)) {
      if (!parse_number(lat, latency) || !std::isfinite(latency))
        throw InputError(where(line, cells.column[latency_col_]) + "latency '" + std::string(lat) +
                         "' is not a number; allowed: a latency >= 0, or an empty cell or lost for a lost message");
      if (latency < 0.0)
        throw InputError(where(line, cells.column[latency_col_]) + "latency " + std::string(lat) +
                         " is negative; allowed: >= 0");
      latency *= scale_;
    }
    trace_.latency_s.push_back(latency);
    trace_.line.push_back(line);
    if (send_col_ != kNone) {
      const std::string_view st = cells.text[send_col_];
      double t = 0.0;
      if (!parse_number(st, t) || !std::isfinite(t))
        throw InputError(where(line, cells.column[send_col_]) + "send_time '" + std::string(st) +
                         "' is not a number; allowed: a time >= 0 in the trace's unit");
      if (t < 0.0)
        throw InputError(where(line, cells.column[send_col_]) + "send_time " + std::string(st) +
                         " is negative; allowed: >= 0");
      t *= scale_;
      if (!trace_.send_s.empty() && t < trace_.send_s.back())
        throw InputError(where(line, cells.column[send_col_]) + "send_time " + std::string(st) +
                         " is before the previous row's; the rows must be in the order they were sent");
      trace_.send_s.push_back(t);
    }
    if (sender_col_ != kNone) {
      // messages.csv: sender and receiver in two columns.
      trace_.link.push_back(std::string(cells.text[sender_col_]) + "->" + std::string(cells.text[link_col_]));
    } else if (link_col_ != kNone) {
      const std::string_view l = cells.text[link_col_];
      const std::size_t arrow = l.find("->");
      if (arrow == std::string_view::npos || arrow == 0 || arrow + 2 >= l.size() ||
          l.find("->", arrow + 2) != std::string_view::npos)
        throw InputError(where(line, cells.column[link_col_]) + "link '" + std::string(l) +
                         "' is not SENDER->RECEIVER (two robot names of the team)");
      trace_.link.emplace_back(l);
    }
  }

  static constexpr std::size_t kNone = static_cast<std::size_t>(-1);
  const std::string& source_;
  double scale_;
  NetworkTrace trace_;
  std::size_t n_cols_ = 0;
  std::size_t latency_col_ = kNone, send_col_ = kNone, link_col_ = kNone;
  std::size_t sender_col_ = kNone, delivered_col_ = kNone;  ///< a run's messages.csv only
};

}  // namespace

NetworkTrace parse_network_trace(std::string_view text, const std::string& source, TraceUnit unit) {
  return TraceReader(source, unit).read(text);
}

NetworkTrace read_network_trace(const std::string& path, TraceUnit unit) {
  const std::string text = read_file_bounded(path, kMaxTraceBytes, "network trace");
  return parse_network_trace(text, path, unit);
}

}  // namespace wmsim
