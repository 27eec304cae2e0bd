#pragma once
// The description that drives scenario loading, validation and writing.
//
// Every parameter struct has one static member template
//     template <class S, class V> static void fields(S& s, V& v) { v("key", s.member, "doc (unit)", Range{...}); ... }
// listing its keys in order; S is the struct, const or not, so one list serves readers and
// writers alike. visit(obj, v) walks it. The YAML loader, the --set override, the writer of the
// resolved scenario and the documentation all walk this one list, so they cannot drift from the
// code.
//
// A visitor is called as (each reference const when the object is)
//     v(key, double|int|std::uint64_t& , doc, Range)      numbers, with their allowed range
//     v(key, bool&, doc)
//     v(key, Enum&, doc)                                   an enum with WMSIM_ENUM_NAMES: one of its names
//     v(key, std::string&, doc, Choices)                   one of a set of words known at run time
//     v(key, std::string&, doc)                            free text (names)
//     v(key, Vec2&|Pose2&, doc, Range)                     [x, y] / [x, y, theta]; Range bounds x, y
//     v(key, std::vector<Vec2>&, doc, Range)
//     v(key, Struct&, doc)                                 a nested section (has visit())
//     v(key, std::vector<Struct>&, doc)                    a list of sections

#include <cstddef>
#include <initializer_list>
#include <limits>
#include <optional>
#include <string>
#include <string_view>
#include <type_traits>
#include <vector>

namespace wmsim {

// Walks the keys of a parameter struct (see above), const or not.
template <class T, class V>
void visit(T& obj, V& v) {
  std::remove_const_t<T>::fields(obj, v);
}

namespace detail {
struct NoVisitor {
  template <class... A>
  void operator()(A&&...) const {}
};
}  // namespace detail

// A struct with a key list.
template <class T>
concept Reflected = requires(T& t, detail::NoVisitor& v) {
  std::remove_const_t<T>::fields(t, v);
};

// The names of an enum's values, in the order of its enumerators (0, 1, ...), declared once beside
// the enum with WMSIM_ENUM_NAMES(Enum, "first", "second", ...) in namespace wmsim. The loader, the
// writer, --set and the messages all use these names.
template <class E>
struct EnumNames;

#define WMSIM_ENUM_NAMES(Enum, ...)                            \
  template <>                                                  \
  struct EnumNames<Enum> {                                     \
    static constexpr std::string_view names[] = {__VA_ARGS__}; \
  }

template <class E>
concept NamedEnum = std::is_enum_v<E> && requires {
  EnumNames<E>::names;
};

template <NamedEnum E>
constexpr std::string_view enum_name(E e) {
  const auto i = static_cast<std::size_t>(e);
  return i < std::size(EnumNames<E>::names) ? EnumNames<E>::names[i] : std::string_view("?");
}

template <NamedEnum E>
constexpr std::optional<E> enum_from_name(std::string_view name) {
  for (std::size_t i = 0; i < std::size(EnumNames<E>::names); ++i)
    if (EnumNames<E>::names[i] == name) return static_cast<E>(i);
  return std::nullopt;
}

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
  // Said after the list when a word is refused (where the other allowed words come from).
  std::string hint;
  Choices(std::initializer_list<const char*> w) : words(w.begin(), w.end()) {}
  explicit Choices(std::vector<std::string> w, std::string hint_text = {})
      : words(std::move(w)), hint(std::move(hint_text)) {}
  template <NamedEnum E>
  static Choices of() {
    std::vector<std::string> w;
    for (std::string_view n : EnumNames<E>::names) w.emplace_back(n);
    return Choices(std::move(w));
  }
  bool contains(const std::string& s) const {
    for (const auto& w : words)
      if (w == s) return true;
    return false;
  }
  std::string describe() const;
};

// Checks every number of a params struct against its Range and every word against its Choices,
// walking its visit() list (nested sections too); throws InputError "path.key: value is out of
// range; allowed: ...". For components built from params that did not come through the loader.
template <class T>
void validate_fields(const T& params, const std::string& path);

namespace detail {
std::string field_text(double x);
[[noreturn]] void field_error(const std::string& path, const std::string& what);

struct FieldChecker {
  std::string path;
  template <class M>
  void operator()(const char* key, const M& member, const char*, const Range& r) {
    if constexpr (std::is_arithmetic_v<M>) {
      if (!r.contains(static_cast<double>(member)))
        field_error(path + "." + key,
                    field_text(static_cast<double>(member)) + " is out of range; allowed: " + r.describe());
    }
  }
  void operator()(const char* key, const std::string& member, const char*, const Choices& c) {
    if (!c.contains(member))
      field_error(path + "." + key, "'" + member + "' is not allowed; allowed: " + c.describe() + c.hint);
  }
  template <class M>
  void operator()(const char* key, const M& member, const char*) {
    if constexpr (NamedEnum<M>) {
      if (enum_name(member) == "?") field_error(path + "." + key, "not one of its names");
    } else if constexpr (Reflected<const M>) {
      validate_fields(member, path + "." + key);
    }
  }
};
}  // namespace detail

template <class T>
void validate_fields(const T& params, const std::string& path) {
  detail::FieldChecker checker{path};
  visit(params, checker);
}

}  // namespace wmsim
