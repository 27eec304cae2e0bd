#include "base/csv.hpp"

#include <charconv>
#include <cmath>
#include <cstring>
#include <fstream>
#include <limits>
#include <sstream>
#include <stdexcept>

#include "base/assert.hpp"
#include "base/errors.hpp"

namespace wmsim {

void append_number(std::string& out, double x) {
  if (!std::isfinite(x)) {
    out += std::isnan(x) ? "nan" : (x > 0 ? "inf" : "-inf");
    return;
  }
  char tmp[64];
  auto r = std::to_chars(tmp, tmp + sizeof tmp, x, std::chars_format::fixed, 6);
  std::string_view s(tmp, static_cast<std::size_t>(r.ptr - tmp));
  if (s == "-0.000000") s = "0.000000";
  out += s;
}

std::string format_number(double x) {
  std::string s;
  append_number(s, x);
  return s;
}

CsvWriter::CsvWriter(std::string path, std::vector<std::string> columns)
    : path_(std::move(path)), ncols_(columns.size()) {
  const std::string tmp = path_ + ".partial";
  f_ = std::fopen(tmp.c_str(), "wb");
  if (!f_) throw std::runtime_error("cannot write " + tmp + ": " + std::strerror(errno));
  buf_.reserve(1 << 20);
  for (std::size_t i = 0; i < columns.size(); ++i) {
    if (i) buf_ += ',';
    buf_ += columns[i];
  }
  buf_ += '\n';
}

CsvWriter::~CsvWriter() {
  if (f_) std::fclose(f_);
  if (!committed_) std::remove((path_ + ".partial").c_str());
}

void CsvWriter::sep() {
  WMSIM_ASSERT(col_ < ncols_, "a CSV row has more cells than the file has columns");
  if (col_++) buf_ += ',';
}

CsvWriter& CsvWriter::cell(double x) {
  sep();
  append_number(buf_, x);
  return *this;
}
CsvWriter& CsvWriter::cell(long long x) {
  sep();
  char tmp[32];
  auto r = std::to_chars(tmp, tmp + sizeof tmp, x);
  buf_.append(tmp, r.ptr);
  return *this;
}
CsvWriter& CsvWriter::cell(std::string_view s) {
  sep();
  buf_ += s;
  return *this;
}
std::string csv_field(std::string_view s) {
  if (s.find_first_of(",\"\r\n") == std::string_view::npos) return std::string(s);
  std::string out = "\"";
  for (char c : s) {
    if (c == '"') out += '"';
    out += c;
  }
  return out + "\"";
}

CsvWriter& CsvWriter::text(std::string_view s) { return cell(csv_field(s)); }
CsvWriter& CsvWriter::empty() {
  sep();
  return *this;
}

void CsvWriter::end_row() {
  WMSIM_ASSERT(col_ == ncols_, "a CSV row has fewer cells than the file has columns");
  col_ = 0;
  buf_ += '\n';
  if (buf_.size() > (1u << 20) - 4096) flush();
}

void CsvWriter::flush() {
  if (!buf_.empty() && std::fwrite(buf_.data(), 1, buf_.size(), f_) != buf_.size()) {
    throw std::runtime_error("cannot write " + path_ + ".partial: " + std::strerror(errno));
  }
  buf_.clear();
}

void CsvWriter::commit() {
  if (committed_) return;
  flush();
  const int rc = std::fclose(f_);
  f_ = nullptr;
  if (rc != 0) throw std::runtime_error("cannot write " + path_ + ".partial");
  if (std::rename((path_ + ".partial").c_str(), path_.c_str()) != 0) {
    throw std::runtime_error("cannot rename " + path_ + ".partial: " + std::strerror(errno));
  }
  committed_ = true;
}

CsvTable CsvTable::read(const std::string& path, const std::vector<std::string>& required_columns) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InputError(path + ": cannot open the file (missing or unreadable)");
  std::ostringstream ss;
  ss << in.rdbuf();
  return parse(ss.str(), path, required_columns);
}

CsvTable CsvTable::parse(std::string text, const std::string& source,
                         const std::vector<std::string>& required_columns) {
  CsvTable t;
  const std::string& path = source;
  t.path_ = source;
  t.data_ = std::move(text);
  if (t.data_.find('\0') != std::string::npos) throw InputError(path + ": not a CSV file (binary data)");

  std::string_view all(t.data_);
  std::size_t pos = 0, line = 0;
  bool header_done = false;
  while (pos < all.size()) {
    std::size_t eol = all.find('\n', pos);
    if (eol == std::string_view::npos) {
      // A last line without its newline is a truncated write.
      throw InputError(path + ":" + std::to_string(line + 1) + ": truncated file (last line has no end)");
    }
    std::string_view ln = all.substr(pos, eol - pos);
    if (!ln.empty() && ln.back() == '\r') ln.remove_suffix(1);
    ++line;
    pos = eol + 1;
    std::vector<std::string_view> cells;
    std::size_t a = 0;
    for (;;) {
      std::size_t c = ln.find(',', a);
      cells.push_back(ln.substr(a, c == std::string_view::npos ? std::string_view::npos : c - a));
      if (c == std::string_view::npos) break;
      a = c + 1;
    }
    if (!header_done) {
      for (auto c : cells) t.header_.emplace_back(c);
      header_done = true;
      continue;
    }
    if (cells.size() != t.header_.size()) {
      throw InputError(path + ":" + std::to_string(line) + ": row has " + std::to_string(cells.size()) +
                       " cells, the header has " + std::to_string(t.header_.size()));
    }
    t.rows_.push_back(std::move(cells));
    t.line_of_row_.push_back(line);
  }
  if (!header_done) throw InputError(path + ": empty file (no header row)");
  for (const auto& c : required_columns) t.column(c);
  return t;
}

std::size_t CsvTable::column(std::string_view name) const {
  for (std::size_t i = 0; i < header_.size(); ++i)
    if (header_[i] == name) return i;
  throw InputError(path_ + ":1: missing column '" + std::string(name) + "'");
}

bool CsvTable::has_column(std::string_view name) const {
  for (const std::string& h : header_)
    if (h == name) return true;
  return false;
}

double CsvTable::number(std::size_t row, std::size_t col, bool allow_empty) const {
  std::string_view s = rows_[row][col];
  if (s.empty()) {
    if (allow_empty) return std::numeric_limits<double>::quiet_NaN();
  } else {
    double x = 0;
    auto r = std::from_chars(s.data(), s.data() + s.size(), x);
    if (r.ec == std::errc() && r.ptr == s.data() + s.size()) return x;
  }
  throw InputError(path_ + ":" + std::to_string(line_of_row_[row]) + ": column '" + header_[col] + "': '" +
                   std::string(s) + "' is not a number");
}

}  // namespace wmsim
