#pragma once
// The description that drives scenario loading, validation and writing.
//
// Every parameter struct has one member template
//     template <class V> void visit(V& v) { v("key", member_, "doc (unit)", Range{...}); ... }
// listing its keys in order. The YAML loader, the --set override, the writer of the resolved
// scenario and the documentation all walk this one list, so they cannot drift from the code.
//
// A visitor is called as
//     v(key, double|int|std::uint64_t& , doc, Range)      numbers, with their allowed range
//     v(key, bool&, doc)
//     v(key, std::string&, doc, Choices)                   one of a fixed set of words
//     v(key, std::string&, doc)                            free text (names)
//     v(key, Vec2&|Pose2&, doc, Range)                     [x, y] / [x, y, theta]; Range bounds x, y
//     v(key, std::vector<Vec2>&, doc, Range)
//     v(key, Struct&, doc)                                 a nested section (has visit())
//     v(key, std::vector<Struct>&, doc)                    a list of sections

#include <initializer_list>
#include <limits>
#include <string>
#include <vector>

namespace wmsim {

struct Range {
  double lo = -std::numeric_limits<double>::infinity();
  double hi = std::numeric_limits<double>::infinity();
  bool lo_open = false;  ///< true: lo itself is not allowed
  bool hi_open = false;

  static Range positive(double hi = std::numeric_limits<double>::infinity()) { return {0.0, hi, true, false}; }
  static Range non_negative(double hi = std::numeric_limits<double>::infinity()) { return {0.0, hi, false, false}; }
  static Range probability() { return {0.0, 1.0, false, false}; }
  static Range any() { return {}; }

  bool contains(double x) const {
    if (!(x == x)) return false;  // NaN
    if (lo_open ? !(x > lo) : !(x >= lo)) return false;
    if (hi_open ? !(x < hi) : !(x <= hi)) return false;
    return true;
  }
  std::string describe() const;
};

struct Choices {
  std::vector<std::string> words;
  Choices(std::initializer_list<const char*> w) : words(w.begin(), w.end()) {}
  bool contains(const std::string& s) const {
    for (const auto& w : words) if (w == s) return true;
    return false;
  }
  std::string describe() const;
};

}  // namespace wmsim
