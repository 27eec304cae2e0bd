#include "base/reflect.hpp"

#include "base/errors.hpp"

#include <cmath>
#include <sstream>

namespace wmsim {

namespace {
std::string num(double x) {
  std::ostringstream os;
  os.precision(10);
  os << x;
  return os.str();
}
}  // namespace

std::string Range::describe() const {
  const bool has_lo = std::isfinite(lo), has_hi = std::isfinite(hi);
  if (has_lo && has_hi) {
    return std::string(lo_open ? "(" : "[") + num(lo) + ", " + num(hi) + (hi_open ? ")" : "]");
  }
  if (has_lo) return std::string(lo_open ? "> " : ">= ") + num(lo);
  if (has_hi) return std::string(hi_open ? "< " : "<= ") + num(hi);
  return "any finite number";
}

namespace detail {
std::string field_text(double x) { return num(x); }
void field_error(const std::string& path, const std::string& what) { throw InputError(path + ": " + what); }
}  // namespace detail

std::string Choices::describe() const {
  std::string s = "one of ";
  for (std::size_t i = 0; i < words.size(); ++i) {
    if (i) s += i + 1 == words.size() ? " or " : ", ";
    s += words[i];
  }
  return s;
}

}  // namespace wmsim
