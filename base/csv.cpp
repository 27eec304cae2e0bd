#include "base/csv.hpp"

#include <sys/mman.h>

#include <algorithm>
#include <charconv>
#include <cstdlib>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <filesystem>
#include <memory>
#include <utility>
#include <fstream>
#include <limits>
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

char* shortest_chars(char* first, char* last, double x) {
  // x is the double nearest a decimal m / 10^6 (the check is exact: below 2^31 both m and 10^6 are
  // exact doubles and the quotient is rounded once, and doubles there are less than 1e-6 apart,
  // so m is the only one). Every other decimal with at most 6 decimals is at least 1e-6 from
  // m / 10^6, and one with more decimals has more digits; a double's rounding interval there is
  // narrower than 2.4e-7, so the shortest text that reads back as x has the digits of m without
  // its trailing zeros: d, k of them, times 10^p.
  const double a = std::fabs(x);
  if (!(a >= 1e-6 && a < 2147483648.0)) return std::to_chars(first, last, x).ptr;
  auto m = static_cast<std::uint64_t>(std::llround(a * 1e6));
  if (static_cast<double>(m) / 1e6 != a) return std::to_chars(first, last, x).ptr;
  int p = -6;
  while (m % 10 == 0) {
    m /= 10;
    ++p;
  }
  char d[16];
  int k = 0;
  for (std::uint64_t v = m; v > 0; v /= 10) d[k++] = static_cast<char>('0' + v % 10);
  std::reverse(d, d + k);
  const int e = k - 1 + p;  // the scientific exponent, -6 to 9
  // std::to_chars's choice: fixed unless scientific (d.ddde+XX, two exponent digits here) is
  // shorter.
  const int scientific = k + (k > 1 ? 1 : 0) + 4;
  const int fixed = p >= 0 ? k + p : (e >= 0 ? k + 1 : 1 - e + k);
  char* out = first;
  if (x < 0) *out++ = '-';
  if (fixed <= scientific) {
    if (p >= 0) {
      out = std::copy(d, d + k, out);
      out = std::fill_n(out, p, '0');
    } else if (e >= 0) {
      out = std::copy(d, d + e + 1, out);
      *out++ = '.';
      out = std::copy(d + e + 1, d + k, out);
    } else {
      *out++ = '0';
      *out++ = '.';
      out = std::fill_n(out, -e - 1, '0');
      out = std::copy(d, d + k, out);
    }
  } else {
    *out++ = d[0];
    if (k > 1) {
      *out++ = '.';
      out = std::copy(d + 1, d + k, out);
    }
    *out++ = 'e';
    *out++ = e < 0 ? '-' : '+';
    const int ae = e < 0 ? -e : e;
    *out++ = static_cast<char>('0' + ae / 10);
    *out++ = static_cast<char>('0' + ae % 10);
  }
  return out;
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

namespace {

// An array of trivial values, not initialized, for the large ones a recording is read into (its
// text, where its rows and cells start): above 4 MiB it is aligned to 2 MiB and asks the kernel for
// transparent huge pages, so that touching it takes one page fault a 2 MiB page instead of one
// each 4 KiB (advice only: nothing changes where the kernel does not give them).
template <class T>
class LargeArray {
 public:
  LargeArray() = default;
  explicit LargeArray(std::size_t n) : size_(n) {
    constexpr std::size_t kHuge = std::size_t{2} << 20;
    std::size_t bytes = std::max<std::size_t>(n, 1) * sizeof(T);
    void* p = nullptr;
    if (bytes >= 2 * kHuge) {
      bytes = (bytes + kHuge - 1) / kHuge * kHuge;
      p = std::aligned_alloc(kHuge, bytes);
      if (p) ::madvise(p, bytes, MADV_HUGEPAGE);
    } else {
      p = std::malloc(bytes);
    }
    if (!p) throw std::bad_alloc();
    data_.reset(static_cast<T*>(p));
  }
  T* data() const { return data_.get(); }
  std::size_t size() const { return size_; }

 private:
  struct Free {
    void operator()(T* p) const { std::free(p); }
  };
  std::unique_ptr<T, Free> data_;
  std::size_t size_ = 0;
};

}  // namespace

// The table's text and where its rows and cells start, shared by copies of the table.
struct CsvTable::Storage {
  LargeArray<char> text;
  std::size_t text_size = 0;
  LargeArray<std::uint64_t> row_start;   // offset of each row's line in text
  LargeArray<std::uint32_t> cell_start;  // columns + 1 a row: each cell's offset in its line, then
                                         // the line's length + 1
};

CsvTable CsvTable::read(const std::string& path, const std::vector<std::string>& required_columns) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InputError(path + ": cannot open the file (missing or unreadable)");
  // Read straight into the table's text (a recording can be hundreds of MB): sized by a regular
  // file's size and grown if it reads on (a file that grows; a pipe, which has no size and no
  // seeking, starts small).
  auto st = std::make_shared<Storage>();
  std::size_t capacity = std::size_t{1} << 16;
  std::error_code ec;
  if (std::filesystem::is_regular_file(path, ec)) {
    if (const std::uintmax_t size = std::filesystem::file_size(path, ec); !ec) {
      capacity = std::max<std::size_t>(capacity, static_cast<std::size_t>(size) + 1);
    }
  }
  st->text = LargeArray<char>(capacity);
  for (;;) {
    in.read(st->text.data() + st->text_size, static_cast<std::streamsize>(st->text.size() - st->text_size));
    st->text_size += static_cast<std::size_t>(in.gcount());
    if (!in) break;
    LargeArray<char> more(2 * st->text.size());
    std::memcpy(more.data(), st->text.data(), st->text_size);
    st->text = std::move(more);
  }
  if (in.bad()) throw InputError(path + ": cannot read the file");
  return from_storage(std::move(st), path, required_columns);
}

CsvTable CsvTable::parse(std::string text, const std::string& source,
                         const std::vector<std::string>& required_columns) {
  auto st = std::make_shared<Storage>();
  st->text = LargeArray<char>(text.size());
  st->text_size = text.size();
  std::memcpy(st->text.data(), text.data(), text.size());
  return from_storage(std::move(st), source, required_columns);
}

CsvTable CsvTable::from_storage(std::shared_ptr<Storage> st, const std::string& path,
                                const std::vector<std::string>& required_columns) {
  CsvTable t;
  t.path_ = path;
  const std::string_view all(st->text.data(), st->text_size);
  if (all.find('\0') != std::string_view::npos) throw InputError(path + ": not a CSV file (binary data)");
  // A last line without its newline is a truncated write.
  const auto truncated = [&](std::size_t line) {
    return InputError(path + ":" + std::to_string(line) + ": truncated file (last line has no end)");
  };
  const auto line_at = [&](std::size_t pos) {
    const std::size_t eol = all.find('\n', pos);
    std::string_view ln = all.substr(pos, eol == std::string_view::npos ? std::string_view::npos : eol - pos);
    if (!ln.empty() && ln.back() == '\r') ln.remove_suffix(1);
    return std::pair{ln, eol};
  };
  if (all.empty()) throw InputError(path + ": empty file (no header row)");
  const auto [head, head_end] = line_at(0);
  if (head_end == std::string_view::npos) throw truncated(1);
  for (std::size_t a = 0;;) {
    const std::size_t c = head.find(',', a);
    t.header_.emplace_back(head.substr(a, c == std::string_view::npos ? std::string_view::npos : c - a));
    if (c == std::string_view::npos) break;
    a = c + 1;
  }
  const std::size_t columns = t.header_.size(), stride = columns + 1;
  // One line a row. A well-formed row takes at least `columns` separators, so the rows before a
  // malformed one never need more cells than the rest of the text has characters, whatever the
  // header claims: the cells are allocated once, and never beyond that.
  std::size_t pos = head_end + 1;
  const auto rows =
      static_cast<std::size_t>(std::count(all.begin() + static_cast<std::ptrdiff_t>(pos), all.end(), '\n'));
  const std::size_t by_text = all.size() - pos + rows;
  const std::size_t cells = rows > by_text / stride ? by_text : rows * stride;  // (and no overflow)
  st->row_start = LargeArray<std::uint64_t>(rows);
  st->cell_start = LargeArray<std::uint32_t>(cells);
  std::uint32_t* cell = st->cell_start.data();
  for (std::size_t r = 0; pos < all.size(); ++r) {
    const auto [ln, eol] = line_at(pos);
    const std::size_t line = r + 2;
    if (eol == std::string_view::npos) throw truncated(line);
    if (ln.size() >= std::numeric_limits<std::uint32_t>::max()) {
      throw InputError(path + ":" + std::to_string(line) + ": line longer than 4 GiB");
    }
    const bool room = (r + 1) * stride <= cells;
    std::uint32_t* row = cell + r * stride;
    std::size_t count = 0;
    for (std::size_t a = 0;;) {
      const std::size_t c = ln.find(',', a);
      if (room && count < columns) row[count] = static_cast<std::uint32_t>(a);
      ++count;
      if (c == std::string_view::npos) break;
      a = c + 1;
    }
    if (count != columns) {
      throw InputError(path + ":" + std::to_string(line) + ": row has " + std::to_string(count) +
                       " cells, the header has " + std::to_string(columns));
    }
    if (!room) throw std::logic_error("csv: a well-formed row beyond the cells allocated");
    row[columns] = static_cast<std::uint32_t>(ln.size() + 1);
    st->row_start.data()[r] = pos;
    pos = eol + 1;
  }
  t.rows_ = rows;
  t.text_ = st->text.data();
  t.row_start_ = st->row_start.data();
  t.cell_start_ = st->cell_start.data();
  t.storage_ = std::move(st);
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

namespace {

// The value of s when it is a plain decimal, an optional '-', digits and optionally a '.' and
// digits, of at most 15 digits in all (what the recordings write): then the digits as an integer
// and the power of ten below them are both exact doubles, and their quotient is rounded once, to
// the double nearest the decimal, which is what std::from_chars gives. False for anything else,
// which from_chars reads or refuses.
bool plain_decimal(std::string_view s, double* x) {
  static constexpr double kPow10[] = {1e0, 1e1, 1e2,  1e3,  1e4,  1e5,  1e6,  1e7,
                                      1e8, 1e9, 1e10, 1e11, 1e12, 1e13, 1e14, 1e15};
  std::size_t i = 0;
  const bool negative = !s.empty() && s[0] == '-';
  if (negative) ++i;
  std::uint64_t digits = 0;
  int count = 0, decimals = 0;
  const auto digit_run = [&](int* run) {
    const std::size_t start = i;
    for (; i < s.size() && s[i] >= '0' && s[i] <= '9'; ++i) {
      digits = digits * 10 + static_cast<std::uint64_t>(s[i] - '0');  // wraps past 19 digits: refused below
      ++count;
      if (run) ++*run;
    }
    return i > start;
  };
  if (!digit_run(nullptr)) return false;
  if (i < s.size() && s[i] == '.') {
    ++i;
    if (!digit_run(&decimals)) return false;
  }
  if (i != s.size() || count > 15) return false;
  const double v = static_cast<double>(digits) / kPow10[decimals];
  *x = negative ? -v : v;
  return true;
}

}  // namespace

double CsvTable::number(std::size_t row, std::size_t col, bool allow_empty) const {
  std::string_view s = text(row, col);
  if (s.empty()) {
    if (allow_empty) return std::numeric_limits<double>::quiet_NaN();
  } else {
    double x = 0;
    if (plain_decimal(s, &x)) return x;
    auto r = std::from_chars(s.data(), s.data() + s.size(), x);
    if (r.ec == std::errc() && r.ptr == s.data() + s.size()) return x;
  }
  throw InputError(path_ + ":" + std::to_string(row + 2) + ": column '" + header_[col] + "': '" + std::string(s) +
                   "' is not a number");
}

}  // namespace wmsim
