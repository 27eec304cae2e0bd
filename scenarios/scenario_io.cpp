#include "scenarios/scenario_io.hpp"

#include <yaml-cpp/depthguard.h>
#include <yaml-cpp/eventhandler.h>
#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <cctype>
#include <charconv>
#include <cstdio>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>
#include <type_traits>
#include <typeinfo>
#include <utility>
#include <vector>

#include "base/errors.hpp"
#include "base/files.hpp"
#include "wmsim/types.hpp"

namespace wmsim {

extern const char* const kThesisScenarioYaml;  // generated from scenarios/thesis.yaml

namespace {

constexpr std::size_t kMaxScenarioBytes = 1 << 20;

template <class T>
concept Section = Reflected<T>;
template <class T>
struct IsVector : std::false_type {};
template <class T>
struct IsVector<std::vector<T>> : std::true_type {};
template <class T>
struct IsSectionList : std::false_type {};
template <Section T>
struct IsSectionList<std::vector<T>> : std::true_type {};

using Marks = std::map<std::string, YAML::Mark>;

// Where an error points: "file:line:col: key.path: message".
struct Where {
  std::string source;
  int line = -1;  // 0-based, as yaml-cpp counts; -1 when unknown
  int column = -1;
};

[[noreturn]] void fail(const Where& w, const std::string& path, const std::string& msg) {
  std::string s = w.source;
  if (w.line >= 0) s += ":" + std::to_string(w.line + 1) + ":" + std::to_string(w.column + 1);
  s += ": ";
  if (!path.empty()) s += path + ": ";
  throw InputError(s + msg);
}

Where where(const std::string& source, const YAML::Node& n) {
  const YAML::Mark m = n.Mark();
  return {source, m.line, m.column};
}

std::string kind_of(const YAML::Node& n) {
  switch (n.Type()) {
    case YAML::NodeType::Null:
      return "nothing";
    case YAML::NodeType::Scalar:
      return "'" + n.Scalar() + "'";
    case YAML::NodeType::Sequence:
      return "a list";
    case YAML::NodeType::Map:
      return "a mapping";
    default:
      return "an undefined value";
  }
}

std::string join_path(const std::string& base, const std::string& key) { return base.empty() ? key : base + "." + key; }

void check_range(double x, const Range& r, const Where& w, const std::string& path, const std::string& text) {
  if (!r.contains(x)) fail(w, path, text + " is out of range; allowed: " + r.describe());
}

// Loads values of the visit() lists from YAML nodes.
class Loader {
 public:
  // `positions`: whether YAML marks point into a file the user wrote (not into a --set value).
  explicit Loader(std::string source, Marks* marks = nullptr, bool positions = true)
      : source_(std::move(source)), marks_(marks), positions_(positions) {}

  Where at(const YAML::Node& n) const { return positions_ ? where(source_, n) : Where{source_}; }

  // Strict number parsing: the whole scalar, finite.
  double parse_number(const YAML::Node& n, const std::string& path) {
    if (!n.IsScalar()) fail(at(n), path, "expected a number, got " + kind_of(n));
    const std::string& s = n.Scalar();
    static const char* const kNonFinite[] = {".nan",  ".NaN",  ".NAN",  ".inf", ".Inf", ".INF", "-.inf",
                                             "-.Inf", "-.INF", "+.inf", "nan",  "inf",  "-inf"};
    for (const char* bad : kNonFinite)
      if (s == bad) fail(at(n), path, s + " is not allowed: the value must be a finite number");
    double x = 0;
    const char* b = s.data();
    const char* e = s.data() + s.size();
    if (b != e && *b == '+') ++b;
    auto r = std::from_chars(b, e, x);
    if (s.empty() || r.ec == std::errc::invalid_argument || r.ptr != e)
      fail(at(n), path, "expected a number, got " + kind_of(n));
    if (r.ec == std::errc::result_out_of_range || !std::isfinite(x)) fail(at(n), path, s + " is not a finite number");
    return x;
  }

  template <class T>
  void load_struct(T& obj, const YAML::Node& node, const std::string& path) {
    if (!node.IsMap()) {
      fail(at(node), path, "expected a mapping of keys, got " + kind_of(node));
    }
    // Collect the keys, refusing duplicates (yaml-cpp keeps both).
    std::vector<std::pair<YAML::Node, YAML::Node>> entries;
    for (auto it = node.begin(); it != node.end(); ++it) {
      const YAML::Node k = it->first;
      if (!k.IsScalar()) fail(at(k), path, "keys must be plain words, got " + kind_of(k));
      for (const auto& [prev, _] : entries) {
        if (prev.Scalar() == k.Scalar()) {
          fail(at(k), join_path(path, k.Scalar()),
               "duplicated key (first given on line " + std::to_string(prev.Mark().line + 1) + ")");
        }
      }
      entries.emplace_back(k, it->second);
    }
    std::vector<bool> used(entries.size(), false);
    std::vector<std::string> allowed;
    auto visitor = [&](const char* key, auto& member, const char* /*doc*/, auto&&... extra) {
      allowed.emplace_back(key);
      for (std::size_t i = 0; i < entries.size(); ++i) {
        if (entries[i].first.Scalar() == key) {
          used[i] = true;
          if (marks_) (*marks_)[join_path(path, key)] = entries[i].first.Mark();
          load_value(member, entries[i].second, join_path(path, key), extra...);
        }
      }
    };
    visit(obj, visitor);
    for (std::size_t i = 0; i < entries.size(); ++i) {
      if (!used[i]) {
        std::string list;
        for (std::size_t j = 0; j < allowed.size(); ++j) list += (j ? ", " : "") + allowed[j];
        fail(at(entries[i].first), join_path(path, entries[i].first.Scalar()), "unknown key; allowed here: " + list);
      }
    }
  }

  void load_value(double& x, const YAML::Node& n, const std::string& path, const Range& r) {
    const double v = parse_number(n, path);
    check_range(v, r, at(n), path, n.Scalar());
    x = v;
  }
  void load_value(int& x, const YAML::Node& n, const std::string& path, const Range& r) {
    x = static_cast<int>(parse_integer(n, path, r));
  }
  void load_value(std::uint64_t& x, const YAML::Node& n, const std::string& path, const Range& r) {
    x = parse_integer(n, path, r);
  }
  void load_value(bool& x, const YAML::Node& n, const std::string& path) {
    if (n.IsScalar() && n.Scalar() == "true") {
      x = true;
      return;
    }
    if (n.IsScalar() && n.Scalar() == "false") {
      x = false;
      return;
    }
    fail(at(n), path, "expected true or false, got " + kind_of(n));
  }
  void load_value(std::string& x, const YAML::Node& n, const std::string& path, const Choices& c) {
    if (!n.IsScalar() || !c.contains(n.Scalar()))
      fail(at(n), path, kind_of(n) + " is not allowed; allowed: " + c.describe() + c.hint);
    x = n.Scalar();
  }
  void load_value(std::string& x, const YAML::Node& n, const std::string& path) {
    if (!n.IsScalar()) fail(at(n), path, "expected a word, got " + kind_of(n));
    x = n.Scalar();
  }
  template <NamedEnum E>
  void load_value(E& x, const YAML::Node& n, const std::string& path) {
    const std::optional<E> e = n.IsScalar() ? enum_from_name<E>(n.Scalar()) : std::nullopt;
    if (!e) fail(at(n), path, kind_of(n) + " is not allowed; allowed: " + Choices::of<E>().describe());
    x = *e;
  }
  void load_value(Vec2& x, const YAML::Node& n, const std::string& path, const Range& r) {
    double v[2];
    load_tuple(v, 2, n, path, r, "[x, y]");
    x = {v[0], v[1]};
  }
  void load_value(Pose2& x, const YAML::Node& n, const std::string& path, const Range& r) {
    double v[3];
    load_tuple(v, 3, n, path, r, "[x, y, theta]");
    x = {{v[0], v[1]}, v[2]};
  }
  void load_value(std::vector<Vec2>& x, const YAML::Node& n, const std::string& path, const Range& r) {
    if (!n.IsSequence()) fail(at(n), path, "expected a list of [x, y] points, got " + kind_of(n));
    std::vector<Vec2> out(n.size());
    for (std::size_t i = 0; i < n.size(); ++i) load_value(out[i], n[i], path + "[" + std::to_string(i) + "]", r);
    x = std::move(out);
  }
  // plugins: {NAME: {KEY: VALUE}}, NAME and KEY plain words, VALUE a scalar or a flow list of
  // scalars, kept as its YAML text for the plugin to read.
  void load_value(std::map<std::string, PluginParams>& x, const YAML::Node& n, const std::string& path) {
    std::map<std::string, PluginParams> out;
    load_word_map(
        n, path, "expected a mapping of plugin names to their parameters, got ",
        " is not a plugin's name; allowed: the letters, digits and '_' of a variant or tracker name",
        [&](const std::string& name, const YAML::Node& v, const std::string& p) { load_section(out[name], v, p); });
    x = std::move(out);
  }
  void load_section(PluginParams& x, const YAML::Node& n, const std::string& path) {
    PluginParams out;
    load_word_map(
        n, path, "expected a mapping of the plugin's keys to values, got ",
        " is not a parameter's name; allowed: letters, digits and '_'",
        [&](const std::string& key, const YAML::Node& v, const std::string& p) { out[key] = param_text(v, p); });
    x = std::move(out);
  }
  // A mapping (or nothing) whose keys are plain words, each given once: `each(key, value, path)`
  // for every entry, its key's mark recorded.
  template <class F>
  void load_word_map(const YAML::Node& n, const std::string& path, const char* not_a_map, const char* not_a_word,
                     F&& each) {
    if (n.IsNull()) return;
    if (!n.IsMap()) fail(at(n), path, not_a_map + kind_of(n));
    std::vector<std::string> seen;
    for (auto it = n.begin(); it != n.end(); ++it) {
      const YAML::Node k = it->first;
      if (!k.IsScalar() || !is_word(k.Scalar())) fail(at(k), path, kind_of(k) + not_a_word);
      const std::string p = join_path(path, k.Scalar());
      if (std::find(seen.begin(), seen.end(), k.Scalar()) != seen.end()) fail(at(k), p, "duplicated key");
      seen.push_back(k.Scalar());
      if (marks_) (*marks_)[p] = k.Mark();
      each(k.Scalar(), it->second, p);
    }
  }
  std::string param_text(const YAML::Node& v, const std::string& path) {
    if (v.IsScalar()) return v.Scalar();
    if (v.IsSequence()) {
      for (std::size_t i = 0; i < v.size(); ++i) {
        if (!v[i].IsScalar()) fail(at(v[i]), path, "a list of plain values only, got " + kind_of(v[i]) + " in it");
      }
      YAML::Emitter e;
      e << YAML::Flow << v;
      return e.c_str();
    }
    fail(at(v), path, "expected a value or a list of values, got " + kind_of(v));
  }
  static bool is_word(const std::string& s) {
    if (s.empty() || s.size() > 64) return false;
    for (char c : s)
      if (!(std::isalnum(static_cast<unsigned char>(c)) || c == '_')) return false;
    return true;
  }

  template <class T>
  void load_value(std::vector<T>& x, const YAML::Node& n, const std::string& path) {
    if (!n.IsSequence()) fail(at(n), path, "expected a list, got " + kind_of(n));
    std::vector<T> out(n.size());
    for (std::size_t i = 0; i < n.size(); ++i) {
      const std::string p = path + "[" + std::to_string(i) + "]";
      if (marks_) (*marks_)[p] = n[i].Mark();
      load_struct(out[i], n[i], p);
    }
    x = std::move(out);
  }
  template <class T>
  void load_value(T& x, const YAML::Node& n, const std::string& path) {
    load_struct(x, n, path);
  }

 private:
  std::uint64_t parse_integer(const YAML::Node& n, const std::string& path, const Range& r) {
    if (!n.IsScalar()) fail(at(n), path, "expected a whole number, got " + kind_of(n));
    const std::string& s = n.Scalar();
    std::uint64_t v = 0;
    auto res = std::from_chars(s.data(), s.data() + s.size(), v);
    if (s.empty() || res.ec != std::errc() || res.ptr != s.data() + s.size()) {
      fail(at(n), path, kind_of(n) + " is not allowed; allowed: a whole number " + r.describe());
    }
    check_range(static_cast<double>(v), r, at(n), path, s);
    return v;
  }
  void load_tuple(double* v, std::size_t count, const YAML::Node& n, const std::string& path, const Range& r,
                  const char* shape) {
    if (!n.IsSequence() || n.size() != count)
      fail(at(n), path,
           std::string("expected ") + shape + ", got " + kind_of(n) +
               (n.IsSequence() ? " of " + std::to_string(n.size()) : ""));
    for (std::size_t i = 0; i < count; ++i) {
      v[i] = parse_number(n[i], path + "[" + std::to_string(i) + "]");
      // The range bounds positions; angles (the third entry) only need to be finite.
      if (i < 2) check_range(v[i], r, at(n[i]), path + "[" + std::to_string(i) + "]", n[i].Scalar());
    }
  }

  std::string source_;
  Marks* marks_;
  bool positions_;
};

// Listens to the parser for where documents start, and to nothing else.
struct DocumentMarks final : YAML::EventHandler {
  YAML::Mark last_start = YAML::Mark::null_mark();
  void OnDocumentStart(const YAML::Mark& mark) override { last_start = mark; }
  void OnDocumentEnd() override {}
  void OnNull(const YAML::Mark&, YAML::anchor_t) override {}
  void OnAlias(const YAML::Mark&, YAML::anchor_t) override {}
  void OnScalar(const YAML::Mark&, const std::string&, YAML::anchor_t, const std::string&) override {}
  void OnSequenceStart(const YAML::Mark&, const std::string&, YAML::anchor_t, YAML::EmitterStyle::value) override {}
  void OnSequenceEnd() override {}
  void OnMapStart(const YAML::Mark&, const std::string&, YAML::anchor_t, YAML::EmitterStyle::value) override {}
  void OnMapEnd() override {}
};

YAML::Node parse_yaml(const std::string& text, const std::string& source) {
  if (text.size() > kMaxScenarioBytes) {
    throw InputError(source + ": file too large (" + std::to_string(text.size()) + " bytes; a scenario is at most " +
                     std::to_string(kMaxScenarioBytes) + " bytes)");
  }
  if (text.find('\0') != std::string::npos) throw InputError(source + ": not a YAML text file (binary data)");
  // YAML indents with spaces only; say so plainly instead of the parser's "illegal map value".
  for (std::size_t pos = 0, line = 0; pos < text.size(); ++line) {
    std::size_t eol = text.find('\n', pos);
    if (eol == std::string::npos) eol = text.size();
    for (std::size_t i = pos; i < eol && (text[i] == ' ' || text[i] == '\t'); ++i) {
      if (text[i] == '\t') {
        fail({source, static_cast<int>(line), static_cast<int>(i - pos)}, "",
             "tab character in the indentation (YAML indents with spaces only)");
      }
    }
    pos = eol + 1;
  }
  try {
    YAML::Node root = YAML::Load(text);
    // A scenario is one YAML document: a second one would be silently ignored by a plain load.
    // The parser is asked for at most two documents (YAML::LoadAll can loop for ever on some
    // malformed input).
    std::istringstream in(text);
    YAML::Parser parser(in);
    DocumentMarks marks;
    if (parser.HandleNextDocument(marks) && parser.HandleNextDocument(marks)) {
      const YAML::Mark m = marks.last_start;
      Where w{source, m.line, m.column};
      if (m.is_null()) w.line = -1;
      fail(w, "", "a second YAML document (after '---'); a scenario file holds exactly one");
    }
    return root;
  } catch (const YAML::DeepRecursion& e) {
    fail({source, e.mark.line, e.mark.column}, "",
         "nesting too deep (more than " + std::to_string(e.depth()) + " levels)");
  } catch (const YAML::Exception& e) {
    Where w{source, e.mark.line, e.mark.column};
    if (e.mark.is_null()) w.line = -1;
    fail(w, "", "YAML syntax error: " + e.msg);
  }
}

// --- writing --------------------------------------------------------------------------------------

// The shortest text that reads back as exactly x, in plain decimals where that stays short.
std::string shortest(double x) {
  char buf[400];
  auto r = std::to_chars(buf, buf + sizeof buf, x, std::chars_format::fixed);
  if (r.ec != std::errc() || r.ptr - buf > 18) r = std::to_chars(buf, buf + sizeof buf, x);
  std::string s(buf, r.ptr);
  if (s == "-0") s = "0";
  return s;
}

// A computed value for a message: 6 significant digits.
std::string pretty(double x) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.6g", x);
  return buf;
}

class Writer {
 public:
  std::string out;
  // Keys left out of the text altogether. A member is named by its address and its type: a
  // struct's first member has the struct's address.
  template <class T>
  void leave_out(const T& member) {
    omit_.emplace_back(static_cast<const void*>(&member), &typeid(T));
  }

  template <class T>
  void write_struct(const T& obj, int indent) {
    auto v = [&](const char* key, auto& member, const char* doc, auto&&...) {
      const std::pair<const void*, const std::type_info*> id{static_cast<const void*>(&member),
                                                             &typeid(std::remove_cvref_t<decltype(member)>)};
      const bool left_out = std::any_of(omit_.begin(), omit_.end(),
                                        [&](const auto& o) { return o.first == id.first && *o.second == *id.second; });
      if (!left_out) write_key(key, member, doc, indent);
    };
    visit(obj, v);
  }

 private:
  std::vector<std::pair<const void*, const std::type_info*>> omit_;

  void line(int indent, const std::string& key, const std::string& value, const char* doc) {
    std::string l(static_cast<std::size_t>(indent), ' ');
    l += key + ":";
    if (!value.empty()) l += " " + value;
    if (doc && *doc) {
      if (l.size() < 40) l.resize(40, ' ');
      l += "  # ";
      l += doc;
    }
    out += l + "\n";
  }
  static std::string value_text(double x) { return shortest(x); }
  static std::string value_text(int x) { return std::to_string(x); }
  static std::string value_text(std::uint64_t x) { return std::to_string(x); }
  static std::string value_text(bool x) { return x ? "true" : "false"; }
  static std::string value_text(const std::string& x) { return x; }
  template <NamedEnum E>
  static std::string value_text(E e) {
    return std::string(enum_name(e));
  }
  static std::string value_text(const Vec2& v) { return "[" + shortest(v.x) + ", " + shortest(v.y) + "]"; }
  static std::string value_text(const Pose2& p) {
    return "[" + shortest(p.p.x) + ", " + shortest(p.p.y) + ", " + shortest(p.theta) + "]";
  }

  template <class T>
  void write_key(const char* key, const T& member, const char* doc, int indent) {
    const std::string pad(static_cast<std::size_t>(indent + 2), ' ');
    if constexpr (Section<T>) {
      line(indent, key, "", doc);
      write_struct(member, indent + 2);
    } else if constexpr (std::is_same_v<T, std::map<std::string, PluginParams>>) {
      line(indent, key, member.empty() ? "{}" : "", doc);
      for (const auto& [name, params] : member) {
        line(indent + 2, name, params.empty() ? "{}" : "", nullptr);
        for (const auto& [k, value] : params) line(indent + 4, k, value, nullptr);
      }
    } else if constexpr (IsVector<T>::value) {
      line(indent, key, member.empty() ? "[]" : "", doc);
      for (auto& item : member) {
        if constexpr (Section<typename T::value_type>) {
          // A list entry as a flow mapping: - {name: alpha, start: [x, y, theta]}
          std::string flow;
          auto v = [&](const char* k, auto& m, const char*, auto&&...) {
            flow += (flow.empty() ? "" : ", ") + std::string(k) + ": " + value_text(m);
          };
          visit(item, v);
          out += pad + "- {" + flow + "}\n";
        } else {
          out += pad + "- " + value_text(item) + "\n";
        }
      }
    } else {
      line(indent, key, value_text(member), doc);
    }
  }
};

// --- overrides ------------------------------------------------------------------------------------

std::vector<std::string> split_path(std::string_view key) {
  // robots.team[1].name and robots.team.1.name are the same path.
  std::vector<std::string> parts;
  std::string cur;
  for (char c : key) {
    if (c == '.' || c == '[' || c == ']') {
      if (!cur.empty()) parts.push_back(cur);
      cur.clear();
    } else {
      cur += c;
    }
  }
  if (!cur.empty()) parts.push_back(cur);
  return parts;
}

class Setter {
 public:
  Setter(std::vector<std::string> parts, YAML::Node value, std::string source)
      : parts_(std::move(parts)),
        value_(std::move(value)),
        loader_(source, nullptr, false),
        source_(std::move(source)) {}

  template <class T>
  void descend(T& obj, std::size_t depth, const std::string& path) {
    bool found = false;
    std::vector<std::string> allowed;
    auto v = [&](const char* key, auto& member, const char*, auto&&... extra) {
      allowed.emplace_back(key);
      if (found || parts_[depth] != key) return;
      found = true;
      const std::string p = join_path(path, key);
      if (depth + 1 == parts_.size()) {
        loader_.load_value(member, value_, p, extra...);
      } else {
        step(member, depth + 1, p);
      }
    };
    visit(obj, v);
    if (!found) {
      std::string list;
      for (std::size_t j = 0; j < allowed.size(); ++j) list += (j ? ", " : "") + allowed[j];
      fail({source_}, join_path(path, parts_[depth]), "unknown key; allowed here: " + list);
    }
  }

 private:
  template <class T>
  void step(T& member, std::size_t depth, const std::string& path) {
    if constexpr (Section<T>) {
      descend(member, depth, path);
    } else if constexpr (IsSectionList<T>::value) {
      const std::string& idx = parts_[depth];
      std::size_t i = 0;
      auto r = std::from_chars(idx.data(), idx.data() + idx.size(), i);
      if (r.ec != std::errc() || r.ptr != idx.data() + idx.size() || i >= member.size()) {
        fail({source_}, path,
             "'" + idx + "' is not an entry; allowed: 0 to " + std::to_string(member.size()) + " (exclusive)");
      }
      const std::string p = path + "[" + idx + "]";
      if (depth + 1 == parts_.size()) {
        loader_.load_struct(member[i], value_, p);
      } else {
        descend(member[i], depth + 1, p);
      }
    } else if constexpr (std::is_same_v<T, std::map<std::string, PluginParams>>) {
      // plugins.NAME (a whole section) or plugins.NAME.KEY (one value).
      const std::string& name = parts_[depth];
      if (!Loader::is_word(name))
        fail({source_}, path, "'" + name + "' is not a plugin's name; allowed: letters, digits and '_'");
      const std::string p = join_path(path, name);
      if (depth + 1 == parts_.size()) {
        loader_.load_section(member[name], value_, p);
      } else if (depth + 2 == parts_.size()) {
        const std::string& key = parts_[depth + 1];
        if (!Loader::is_word(key))
          fail({source_}, p, "'" + key + "' is not a parameter's name; allowed: letters, digits and '_'");
        member[name][key] = loader_.param_text(value_, join_path(p, key));
      } else {
        fail({source_}, join_path(p, parts_[depth + 1]), "unknown key: a plugin's parameter has no keys below it");
      }
    } else {
      fail({source_}, path + "." + parts_[depth], "unknown key: " + path + " has no keys below it");
    }
  }

  std::vector<std::string> parts_;
  YAML::Node value_;
  Loader loader_;
  std::string source_;
};

bool valid_name(const std::string& s) {
  if (s.empty() || s.size() > 32) return false;
  for (char c : s)
    if (!(std::isalnum(static_cast<unsigned char>(c)) || c == '_' || c == '-')) return false;
  return s != "ball" && s != "self";
}

void validate_impl(const Scenario& s, const std::string& source, const Marks* marks);

}  // namespace

Scenario load_scenario_text(const std::string& text, const std::string& source) {
  const YAML::Node root = parse_yaml(text, source);
  if (root.IsNull())
    throw InputError(source + ": empty scenario (expected a mapping of keys such as duration, robots, ball)");
  Scenario s;
  Marks marks;
  try {
    Loader loader(source, &marks);
    loader.load_struct(s, root, "");
    // Keys of opponents that the file leaves out take the values of its robots (not their team):
    // the section is loaded once more, over those. The first load has checked it already.
    if (const YAML::Node opponents = root["opponents"]) {
      s.opponents = s.robots;
      s.opponents.team.clear();
      loader.load_struct(s.opponents, opponents, "opponents");
    }
  } catch (const YAML::Exception& e) {
    fail({source, e.mark.line, e.mark.column}, "", "YAML error: " + e.msg);
  }
  // Where each plugin parameter was written, for the plugin's refusals (sim/plugins.hpp).
  for (const auto& [name, params] : s.plugins) {
    for (const auto& [key, value] : params) {
      const std::string path = "plugins." + name + "." + key;
      const auto m = marks.find(path);
      s.plugin_param_sources[path] = m == marks.end() ? source
                                                      : source + ":" + std::to_string(m->second.line + 1) + ":" +
                                                            std::to_string(m->second.column + 1);
    }
  }
  // A trace file is found beside the scenario file that names it (else in the working folder)
  // and written made absolute, so the run's scenario.yaml names it wherever it is read.
  if (std::string& file = s.network.trace.file; !file.empty() && std::filesystem::path(file).is_relative()) {
    std::error_code ec;
    const std::filesystem::path src(source);
    const bool beside = std::filesystem::is_regular_file(src, ec);
    file = (beside ? std::filesystem::absolute(src, ec).parent_path() / file : std::filesystem::absolute(file, ec))
               .lexically_normal()
               .string();
  }
  validate_impl(s, source, &marks);
  return s;
}

Scenario load_scenario_file(const std::string& path) {
  // Bounded whatever the file is: a device or a pipe never costs more than the cap.
  const std::string text = read_file_bounded(path, kMaxScenarioBytes, "scenario file");
  return load_scenario_text(text, path == "-" ? std::string("standard input") : path);
}

const std::string& default_scenario_text() {
  static const std::string text = kThesisScenarioYaml;
  return text;
}

Scenario load_default_scenario() { return load_scenario_text(default_scenario_text(), "scenarios/thesis.yaml"); }

void apply_override(Scenario& s, std::string_view assignment, std::string_view origin) {
  const std::string source = "--set " + std::string(assignment);
  const auto eq = assignment.find('=');
  if (eq == std::string_view::npos || eq == 0) {
    throw InputError(source + ": expected key.path=value, e.g. --set robots.max_speed=1.5");
  }
  const auto parts = split_path(assignment.substr(0, eq));
  if (parts.empty()) throw InputError(source + ": empty key path");
  const std::string value_text(assignment.substr(eq + 1));
  YAML::Node value;
  try {
    value = YAML::Load(value_text);
  } catch (const YAML::Exception& e) {
    throw InputError(source + ": the value is not valid YAML: " + e.msg);
  }
  Setter(parts, value, source).descend(s, 0, "");
  // A trace file given here is found from the working folder.
  if (std::string& file = s.network.trace.file; !file.empty() && std::filesystem::path(file).is_relative()) {
    std::error_code ec;
    file = std::filesystem::absolute(file, ec).lexically_normal().string();
  }
  // A plugin parameter set here is reported as this option's.
  if (parts.size() >= 2 && parts[0] == "plugins") {
    for (const auto& [key, v] : s.plugins[parts[1]]) {
      const std::string path = "plugins." + parts[1] + "." + key;
      if (parts.size() == 2 || parts[2] == key)
        s.plugin_param_sources[path] = origin.empty() ? source : std::string(origin);
    }
  }
}

namespace {
void validate_impl(const Scenario& s, const std::string& source, const Marks* marks) {
  auto bad = [&](const std::string& path, const std::string& msg) {
    Where w{source};
    // Point at the key itself, or at the nearest enclosing key that was written in the file.
    for (std::string p = path; marks && !p.empty();) {
      if (auto it = marks->find(p); it != marks->end()) {
        w.line = it->second.line;
        w.column = it->second.column;
        break;
      }
      const auto cut = p.find_last_of(".[");
      if (cut == std::string::npos) break;
      p.resize(cut);
    }
    fail(w, path, msg);
  };
  // The period must hold a whole number of physics steps, so sensing happens on step boundaries.
  const TimeNs period_ns = seconds_to_ns(s.period), step_ns = seconds_to_ns(s.physics_step);
  if (step_ns <= 0 || period_ns % step_ns != 0)
    bad("physics_step", shortest(s.physics_step) + " does not divide the period " + shortest(s.period) + " s");
  if (s.duration / s.period > 1e8) bad("duration", shortest(s.duration) + " s is more than 1e8 periods");
  if (step_ns > 0 && period_ns > 0 && seconds_to_ns(s.duration) < period_ns)
    bad("duration", shortest(s.duration) + " s is shorter than one period (" + shortest(s.period) +
                        " s); a run needs at least one period");

  const auto& team = s.robots.team;
  if (team.empty() || team.size() > 64) bad("robots.team", std::to_string(team.size()) + " robots; allowed: 1 to 64");
  if (s.opponents.team.size() > 64)
    bad("opponents.team", std::to_string(s.opponents.team.size()) + " opponents; allowed: 0 to 64");
  const double hx = s.field.wall_half_x(), hy = s.field.wall_half_y();
  // Every body of both teams, the robots first: names are unique across the teams, and no two
  // bodies start in each other.
  struct Body {
    std::string path;
    const RobotSpec* spec;
    double radius;
  };
  std::vector<Body> bodies;
  const std::pair<const char*, const RobotsParams*> teams[] = {{"robots", &s.robots}, {"opponents", &s.opponents}};
  for (const auto& [key, rp] : teams) {
    for (std::size_t i = 0; i < rp->team.size(); ++i)
      bodies.push_back({std::string(key) + ".team[" + std::to_string(i) + "]", &rp->team[i], rp->radius});
  }
  for (std::size_t i = 0; i < bodies.size(); ++i) {
    const std::string& p = bodies[i].path;
    const RobotSpec& spec = *bodies[i].spec;
    const double r = bodies[i].radius;
    if (!valid_name(spec.name))
      bad(p + ".name",
          "'" + spec.name + "' is not allowed; allowed: 1 to 32 letters, digits, '_' or '-', not 'ball' or 'self'");
    for (std::size_t j = 0; j < i; ++j)
      if (bodies[j].spec->name == spec.name)
        bad(p + ".name", "'" + spec.name + "' is the name of " + bodies[j].path + " too");
    const Vec2 q = spec.start.p;
    if (std::abs(q.x) + r > hx || std::abs(q.y) + r > hy)
      bad(p + ".start", "[" + shortest(q.x) + ", " + shortest(q.y) + "] puts the robot (radius " + shortest(r) +
                            ") through the walls at x = +-" + shortest(hx) + ", y = +-" + shortest(hy));
    for (std::size_t j = 0; j < i; ++j) {
      const double d = norm(bodies[j].spec->start.p - q), rr = bodies[j].radius + r;
      if (d < rr)
        bad(p + ".start", "overlaps " + bodies[j].path + " (centres " + pretty(d) + " m apart, less than " +
                              (bodies[j].radius == r ? "two radii " : "their radii summed, ") + shortest(rr) + " m)");
    }
  }
  const Vec2 b = s.ball.start;
  if (std::abs(b.x) + s.ball.radius > hx || std::abs(b.y) + s.ball.radius > hy)
    bad("ball.start", "[" + shortest(b.x) + ", " + shortest(b.y) + "] is outside the walls");
  // A body on the ball: the key the file wrote is the one to blame (the robot's start when the
  // file moved the robot and left the ball where it was).
  for (const Body& body : bodies) {
    const double d = norm(body.spec->start.p - b), rr = body.radius + s.ball.radius;
    if (d >= rr) continue;
    const std::string apart = "centres " + pretty(d) + " m apart, less than the radii summed, " + shortest(rr) + " m";
    const bool body_written = marks && marks->count(body.path + ".start"),
               ball_written = marks && marks->count("ball.start");
    if (body_written && !ball_written) {
      bad(body.path + ".start", "[" + shortest(body.spec->start.p.x) + ", " + shortest(body.spec->start.p.y) +
                                    "] overlaps the ball at ball.start [" + shortest(b.x) + ", " + shortest(b.y) +
                                    "] (" + apart + ")");
    }
    bad("ball.start", "[" + shortest(b.x) + ", " + shortest(b.y) + "] overlaps " + body.path + " (its start [" +
                          shortest(body.spec->start.p.x) + ", " + shortest(body.spec->start.p.y) + "]; " + apart + ")");
  }
  if (2 * (s.robots.radius + s.robots.planner.target_margin) >= std::min(2 * hx, 2 * hy))
    bad("robots.planner.target_margin", "leaves no room for targets inside the walls");
  // An empty team's parameters move nothing: a small field without opponents needs no room for them.
  if (!s.opponents.team.empty() &&
      2 * (s.opponents.radius + s.opponents.planner.target_margin) >= std::min(2 * hx, 2 * hy))
    bad("opponents.planner.target_margin", "leaves no room for targets inside the walls");
  for (std::size_t i = 0; i < s.events.size(); ++i) {
    const EventSpec& e = s.events[i];
    const std::string p = "events[" + std::to_string(i) + "]";
    const Body* body = nullptr;
    for (const Body& c : bodies)
      if (c.spec->name == e.object) body = &c;
    if (!body && e.object != "ball") bad(p + ".object", "'" + e.object + "' is not a robot of either team or ball");
    if (e.t > s.duration)
      bad(p + ".t", shortest(e.t) + " s is after the end of the run (duration " + shortest(s.duration) +
                        " s); allowed: 0 to the duration");
    if (e.kind == EventKind::teleport) {
      const double rad = body ? body->radius : s.ball.radius;
      if (std::abs(e.to.p.x) + rad > hx || std::abs(e.to.p.y) + rad > hy)
        bad(p + ".to", "[" + shortest(e.to.p.x) + ", " + shortest(e.to.p.y) + "] is outside the walls");
    }
  }
  for (std::size_t i = 0; i < s.sensors.vision.landmarks.size(); ++i) {
    const Vec2 l = s.sensors.vision.landmarks[i];
    if (std::abs(l.x) > hx || std::abs(l.y) > hy)
      bad("sensors.vision.landmarks[" + std::to_string(i) + "]", "[" + shortest(l.x) + ", " + shortest(l.y) +
                                                                     "] is outside the walls (x = +-" + shortest(hx) +
                                                                     ", y = +-" + shortest(hy) + ")");
  }
  if (s.network.model == NetworkModel::trace && s.network.trace.file.empty())
    bad("network.trace.file",
        "is empty; network.model trace replays the measured messages of a CSV file (docs/network.md)");
  for (const char* state : {"good", "bad"}) {
    const LinkStateParams& ls = std::string(state) == "good" ? s.network.good : s.network.bad;
    if (!ls.latency_mean_exceeds_min())
      bad(std::string("network.") + state + ".latency_mean",
          shortest(ls.latency_mean) + " must exceed latency_min " + shortest(ls.latency_min));
  }
}

}  // namespace

void validate_scenario(const Scenario& s, const std::string& source) { validate_impl(s, source, nullptr); }

std::string scenario_to_yaml(const Scenario& s) {
  Writer w;
  w.out = "# wmsim scenario (fully resolved: every key, with the defaults filled in)\n";
  // A scenario without opponents is written without the section: an empty team's parameters move
  // nothing, and the text stays the thesis world's.
  if (s.opponents.team.empty()) w.leave_out(s.opponents);
  // Likewise without plugins' parameters.
  if (s.plugins.empty()) w.leave_out(s.plugins);
  // The thesis's network is written without the keys of the other models.
  if (s.network.model == NetworkModel::hidden_markov) w.leave_out(s.network.model);
  if (s.network.model != NetworkModel::trace) w.leave_out(s.network.trace);
  if (s.network.model != NetworkModel::ns3) w.leave_out(s.network.ns3);
  w.write_struct(s, 0);
  return w.out;
}

std::vector<std::string> scenario_values_yaml(const Scenario& s, const std::vector<std::string>& keys) {
  const YAML::Node root = YAML::Load(scenario_to_yaml(s));
  std::vector<std::string> out;
  out.reserve(keys.size());
  for (const std::string& key : keys) {
    YAML::Node node;
    node.reset(root);
    std::string path;
    for (const auto& part : split_path(key)) {
      path += (path.empty() ? "" : ".") + part;
      const YAML::Node here = node;
      YAML::Node next;
      bool found = false;
      if (here.IsMap()) {
        const YAML::Node child = here[part];  // a missing key gives an invalid node, which reset() refuses
        found = child.IsDefined();
        if (found) next.reset(child);
      } else if (here.IsSequence()) {
        std::size_t i = 0;
        const auto r = std::from_chars(part.data(), part.data() + part.size(), i);
        found = r.ec == std::errc() && r.ptr == part.data() + part.size() && i < here.size();
        if (found) next.reset(here[i]);
      }
      if (!found) throw InputError(path + ": no such key in the scenario");
      node.reset(next);
    }
    if (node.IsScalar()) {
      out.push_back(node.Scalar());
    } else {
      YAML::Emitter e;
      e << YAML::Flow << node;
      out.emplace_back(e.c_str());
    }
  }
  return out;
}

std::string scenario_value_yaml(const Scenario& s, std::string_view key) {
  return scenario_values_yaml(s, {std::string(key)}).front();
}

std::string canonical_key_path(std::string_view key) {
  std::string out;
  for (const auto& p : split_path(key)) out += (out.empty() ? "" : ".") + p;
  return out;
}

}  // namespace wmsim
