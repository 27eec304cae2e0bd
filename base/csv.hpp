#pragma once
// CSV tables: the run's recordings. Written with a header row, one fact per row, numbers in fixed
// notation with 6 decimals; written under a temporary name and renamed when complete, so a file
// that exists under its real name is whole.

#include <cstdint>
#include <cstdio>
#include <memory>
#include <string>
#include <string_view>
#include <vector>

namespace wmsim {

// A CSV field of free text: as it is, or quoted (RFC 4180, inner quotes doubled) when it holds a
// comma, a quote or a line break.
std::string csv_field(std::string_view s);

class CsvWriter {
 public:
  // Opens `path`.partial for writing; throws std::runtime_error when it cannot.
  CsvWriter(std::string path, std::vector<std::string> columns);
  ~CsvWriter();  // an uncommitted file is removed
  CsvWriter(const CsvWriter&) = delete;
  CsvWriter& operator=(const CsvWriter&) = delete;

  CsvWriter& cell(double x);
  CsvWriter& cell(long long x);
  CsvWriter& cell(int x) { return cell(static_cast<long long>(x)); }
  CsvWriter& cell(std::string_view s);
  // Free text: quoted (RFC 4180, inner quotes doubled) when it holds a comma, a quote or a line break.
  CsvWriter& text(std::string_view s);
  CsvWriter& empty();  // an empty cell
  void end_row();      // checks the row has one cell per column

  // Flushes, closes and renames the file to its real name.
  void commit();
  const std::string& path() const { return path_; }

 private:
  void sep();
  void flush();
  std::string path_;
  std::size_t ncols_;
  std::size_t col_ = 0;
  std::FILE* f_ = nullptr;
  std::string buf_;
  bool committed_ = false;
};

// Formats x as the recordings do (fixed, 6 decimals, no negative zero).
std::string format_number(double x);
// Appends it to out.
void append_number(std::string& out, double x);
// What std::to_chars(first, last, x) writes (the shortest text that reads back as x, fixed or
// scientific, whichever is shorter), found without its general search when x is a number as the
// recordings write them read back (a decimal of at most 6 decimals, below 2^31 in magnitude).
// `last - first` must be at least 32. Returns the end of the text.
char* shortest_chars(char* first, char* last, double x);

// A whole CSV file in memory. Reading checks the header and that every row has as many cells;
// problems are InputErrors naming the file, line and column.
class CsvTable {
 public:
  static CsvTable read(const std::string& path, const std::vector<std::string>& required_columns);
  // The same from text in memory; `source` names it in messages.
  static CsvTable parse(std::string text, const std::string& source, const std::vector<std::string>& required_columns);

  std::size_t rows() const { return rows_; }
  // Column index of a header name; throws InputError if absent.
  std::size_t column(std::string_view name) const;
  bool has_column(std::string_view name) const;
  std::string_view text(std::size_t row, std::size_t col) const {
    const std::uint32_t* c = cell_start_ + row * (header_.size() + 1) + col;
    return {text_ + row_start_[row] + c[0], static_cast<std::size_t>(c[1] - c[0] - 1)};
  }
  // The cell as a number; an empty cell gives NaN only when allow_empty, else an InputError.
  double number(std::size_t row, std::size_t col, bool allow_empty = false) const;
  const std::string& path() const { return path_; }
  const std::vector<std::string>& header() const { return header_; }

 private:
  struct Storage;
  static CsvTable from_storage(std::shared_ptr<Storage> storage, const std::string& path,
                               const std::vector<std::string>& required_columns);
  std::string path_;
  std::vector<std::string> header_;
  // The text and where the cells start (kept by every copy); row r is line r + 2 of the file.
  std::shared_ptr<const Storage> storage_;
  const char* text_ = nullptr;
  const std::uint64_t* row_start_ = nullptr;
  const std::uint32_t* cell_start_ = nullptr;
  std::size_t rows_ = 0;
};

}  // namespace wmsim
