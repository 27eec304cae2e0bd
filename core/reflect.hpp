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
#include <type_traits>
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

// Checks every number of a params struct against its Range and every word against its Choices,
// walking its visit() list (nested sections too); throws InputError "path.key: value is out of
// range; allowed: ...". For components built from params that did not come through the loader.
template <class T>
void validate_fields(T& params, const std::string& path);

namespace detail {
std::string field_text(double x);
[[noreturn]] void field_error(const std::string& path, const std::string& what);

struct FieldChecker {
  std::string path;
  template <class M>
  void operator()(const char* key, M& member, const char*, const Range& r) {
    if constexpr (std::is_arithmetic_v<M>) {
      if (!r.contains(static_cast<double>(member)))
        field_error(path + "." + key, field_text(static_cast<double>(member)) + " is out of range; allowed: " + r.describe());
    }
  }
  void operator()(const char* key, std::string& member, const char*, const Choices& c) {
    if (!c.contains(member)) field_error(path + "." + key, "'" + member + "' is not allowed; allowed: " + c.describe());
  }
  template <class M>
  void operator()(const char* key, M& member, const char*) {
    if constexpr (requires(M& m, FieldChecker& v) { m.visit(v); }) validate_fields(member, path + "." + key);
  }
};
}  // namespace detail

template <class T>
void validate_fields(T& params, const std::string& path) {
  detail::FieldChecker checker{path};
  params.visit(checker);
}

}  // namespace wmsim
